// The cdist command-line tool: dispatches to the subcommands registered in cmd_*.cpp.
#include <cdist/error.hpp>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <string>

#include "command.hpp"
#include "number_option.hpp"
#include "quote.hpp"

namespace cdist::cli {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace cdist::cli

int main(int argc, char** argv) {
  // A reader that goes away (`cdist disp ... | head`) makes a write fail like any other failed
  // write to stdout — one error line and exit 2 (docs/cli.md) — instead of killing the
  // process with SIGPIPE (exit status 141, no message).
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"cdist: distance in configuration space (DISP) and certified continuous collision detection"};
  // At most one subcommand; that there is one is checked after parsing, so that an unknown
  // option or subcommand is reported as such (CLI11 would first say "A subcommand is required").
  app.require_subcommand(0, 1);
  // Every usage error is one line, like every other error (FORMATS.md).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "cdist: error: " + cdist::cli::escapeControl(e.what()) + " (see --help)\n";
  });
  std::vector<cdist::cli::Subcommand> subcommands;
  for (auto& command : cdist::cli::commands()) subcommands.push_back(command.setup(app));
  // A flag given twice is a usage error, like a repeated option with a value (docs/cli.md);
  // so is an empty value (`--tolerance ""` was taken as not given, `--output ""` as stdout:
  // an unset shell variable should not silently change what a command does).
  const CLI::Validator not_empty([](std::string& value) { return value.empty() ? std::string("an empty value") : std::string(); },
                                 "", "not empty");
  // Numbers are read as everywhere else in the CLI (decimal only: number_option.hpp).
  const CLI::Validator decimal_number = cdist::cli::decimalNumber(), decimal_integer = cdist::cli::decimalInteger();
  for (const auto& sub : subcommands)
    for (CLI::Option* option : sub.app->get_options()) {
      if (option->get_expected_max() == 0) {
        option->multi_option_policy(CLI::MultiOptionPolicy::Throw);
        continue;
      }
      // Except where the subcommand takes "" as a value.
      if (std::find(sub.empty_allowed.begin(), sub.empty_allowed.end(), option) == sub.empty_allowed.end())
        option->check(not_empty);
      const std::string type = option->get_type_name();
      if (type == "FLOAT") option->transform(decimal_number);
      else if (type == "INT" || type == "UINT") option->transform(decimal_integer);
    }
  if (argc <= 1) {
    // No arguments: the usage (on stderr, as for any bad usage) says what there is to run.
    app.name(argv[0]);  // as parse() would name it, for the usage line
    std::cerr << app.help() << "cdist: error: a subcommand is required\n";
    return cdist::cli::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RequiredError& e) {
    // CLI11 checks required options before unknown ones, so `--mseh m.obj` said "--mesh is
    // required": the unknown argument, most often a typo of the missing one, says more.
    std::vector<std::string> unknown = app.remaining();
    for (const auto& sub : subcommands)
      for (const std::string& arg : sub.app->remaining()) unknown.push_back(arg);
    if (unknown.empty()) app.exit(e);
    else app.exit(CLI::ExtrasError(unknown));
    return cdist::cli::kExitBadInput;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : cdist::cli::kExitBadInput;
  }
  try {
    for (auto& sub : subcommands)
      if (sub.app->parsed()) return sub.run();
  } catch (const cdist::Error& e) {
    // One line whatever the message quotes (a file's bytes, an option's newline).
    std::cerr << "cdist: error: " << cdist::cli::escapeControl(e.what()) << "\n";
    return cdist::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cdist: error: " << cdist::cli::escapeControl(e.what()) << "\n";
    return 1;
  }
  std::cerr << "cdist: error: a subcommand is required (see --help)\n";
  return cdist::cli::kExitBadInput;
}
