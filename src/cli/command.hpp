#pragma once
// Internal to the CLI: each subcommand lives in its own cmd_*.cpp and registers itself here,
// so that adding a subcommand touches no other file.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace cdist::cli {

/// A subcommand added to the app, and the function that runs it once parsed (returning the
/// process exit code).
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;
  /// Options for which "" is a value. Every other option refuses an empty value (main.cpp),
  /// so that an unset shell variable does not silently change what a command does.
  std::vector<const CLI::Option*> empty_allowed = {};
};

/// A subcommand's set-up: adds it (with its options) to the top-level app.
struct Command {
  std::function<Subcommand(CLI::App& top)> setup;
};

std::vector<Command>& commands();

/// Registers a subcommand at static-initialisation time.
struct RegisterCommand {
  explicit RegisterCommand(Command c) { commands().push_back(std::move(c)); }
};

/// Exit codes of FORMATS.md.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

}  // namespace cdist::cli
