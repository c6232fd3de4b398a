#include "xml_nesting.hpp"

#include <cdist/error.hpp>

namespace cdist::robot::detail {

void checkXmlNesting(const std::string& xml, const std::string& where, int max_depth) {
  int depth = 0, line = 1;
  // Skips to just past `end`, counting lines; false if the text ends first.
  auto skipPast = [&](std::size_t& i, const char* end) {
    const std::size_t at = xml.find(end, i);
    const std::size_t stop = at == std::string::npos ? xml.size() : at + std::char_traits<char>::length(end);
    for (; i < stop; ++i) line += xml[i] == '\n';
    return at != std::string::npos;
  };
  for (std::size_t i = 0; i < xml.size();) {
    if (xml[i] != '<') {
      line += xml[i++] == '\n';
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      if (!skipPast(i, "-->")) return;
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      if (!skipPast(i, "]]>")) return;
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      if (!skipPast(i, ">")) return;
    } else {
      const bool closing = xml.compare(i, 2, "</") == 0;
      const std::size_t tag_line = std::size_t(line);
      // The tag ends at the first '>' outside quotes: an attribute value may hold a raw '>'
      // (well-formed XML allows it), and `<x a="/>">` is a start tag, not an empty element.
      bool empty = false;
      char quote = 0;
      for (++i; i < xml.size(); ++i) {
        const char c = xml[i];
        line += c == '\n';
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          empty = !closing && xml[i - 1] == '/';
          break;
        }
      }
      if (i++ >= xml.size()) return;  // unterminated: the parser reports it
      if (closing) {
        --depth;
      } else if (!empty && ++depth > max_depth) {
        throw Error(ErrorCode::UnreadableFile, where + ":" + std::to_string(tag_line) + ": elements nest deeper than " +
                                                   std::to_string(max_depth) + " levels");
      }
    }
  }
}

}  // namespace cdist::robot::detail
