#pragma once
// Internal: a guard before TinyXML parses a document. TinyXML parses nested elements by
// recursion, so a document nested tens of thousands of levels deep overflows the stack (a
// crash, not an error). URDF and SRDF files are a few levels deep.
#include <string>

namespace cdist::robot::detail {

/// Throws Error UnreadableFile, naming `where` and the line, if elements in `xml` nest deeper
/// than `max_depth`. A scan of the text (tags, comments, CDATA, processing instructions and
/// declarations), not a parse: a document it lets through may still be malformed.
void checkXmlNesting(const std::string& xml, const std::string& where, int max_depth = 256);

/// The message for a document TinyXML could not parse: `where:row: not a valid XML document:
/// desc`, without the row where TinyXML has none (a text with no element in it: row 0).
inline std::string xmlParseError(const std::string& where, int row, const std::string& desc) {
  return where + (row > 0 ? ":" + std::to_string(row) : std::string()) + ": not a valid XML document: " + desc;
}

}  // namespace cdist::robot::detail
