// A strict ASCII OFF reader (see off_reader.hpp for why loadMesh does not use assimp's).
#include "off_reader.hpp"

#include <cdist/error.hpp>

#include <algorithm>
#include <string_view>
#include <vector>

#include "message_text.hpp"
#include "parse_number.hpp"

namespace cdist::detail {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::UnreadableFile, path + ": " + what);
}

// The file as a sequence of non-empty lines of words (views into the text), comments removed.
class Lines {
 public:
  explicit Lines(const std::string& text) : text_(text) {}

  /// The next line holding at least one word; false at the end of the file.
  bool next(std::vector<std::string_view>& words) {
    std::string_view line;
    while (nextLine(text_, pos_, number_, line)) {
      if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      cut_ = pos_ >= text_.size() && text_.back() != '\n';
      splitWords(line, words);
      if (!words.empty()) return true;
    }
    return false;
  }
  /// "line N" of the line last returned.
  std::string where() const { return "line " + std::to_string(number_); }
  /// A note for an incomplete line that ends the file without a newline.
  std::string cutHint() const { return cut_ ? " (the file ends inside this line: truncated?)" : ""; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
  bool cut_ = false;
};

// "the 3 faces", "the 1 face" (or the vertices when there are no faces), for a message.
std::string declared(std::uint32_t vertex_count, std::uint32_t face_count) {
  auto count = [](std::uint32_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (face_count == 0) return "the " + count(vertex_count, "vertex", "vertices") + " and no faces";
  return "the " + count(face_count, "face", "faces");
}

}  // namespace

bool isOffKeyword(std::string_view word) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  for (const std::string_view part : {"ST", "C", "N"})
    if (prefix.substr(0, part.size()) == part) prefix.remove_prefix(part.size());
  return prefix.empty();
}

Mesh readOff(const std::string& path, std::string text) {
  if (text.empty()) fail(path, "the file is empty");
  // A UTF-8 byte-order mark (Windows editors write one) is not part of the "OFF" keyword.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  if (text.find('\0') != std::string::npos) fail(path, "binary data in a text OFF file (binary OFF is not supported)");

  Lines lines(text);
  std::vector<std::string_view> words;
  if (!lines.next(words)) fail(path, "the file holds no data");
  // The keyword [ST][C][N]OFF; optional (some writers start with the counts), and the
  // counts may follow it on the same line.
  const std::string_view key = words[0];
  if (key.size() >= 3 && key.substr(key.size() - 3) == "OFF") {
    if (!isOffKeyword(key))
      fail(path, lines.where() + ": " + quoted(key) + " is not a supported OFF variant (only 3-D [ST][C][N]OFF)");
    if (words.size() > 1 && words[1] == "BINARY") fail(path, lines.where() + ": binary OFF is not supported");
    words.erase(words.begin());
    if (words.empty() && !lines.next(words)) fail(path, "the file ends before the 'vertices faces edges' line");
  }
  std::uint32_t vertex_count = 0, face_count = 0;
  if (words.size() < 2 || words.size() > 3 || !parseIndex(words[0], vertex_count) || !parseIndex(words[1], face_count))
    fail(path, lines.where() + ": expected the counts 'vertices faces [edges]'");

  Mesh mesh;
  // Reserve only what the file can hold (a header may lie about its counts).
  mesh.vertices.reserve(std::min<std::size_t>(vertex_count, text.size() / 6));
  for (std::uint32_t i = 0; i < vertex_count; ++i) {
    if (!lines.next(words))
      fail(path, "the file ends after " + std::to_string(i) + " of the " + std::to_string(vertex_count) +
                     " vertices the header promises (truncated?)");
    if (words.size() < 3)
      fail(path, lines.where() + " (vertex " + std::to_string(i) + "): fewer than 3 coordinates" + lines.cutHint());
    Vec3 p;
    for (int c = 0; c < 3; ++c)
      if (!parseNumber(words[static_cast<std::size_t>(c)], p[c]))
        fail(path, lines.where() + " (vertex " + std::to_string(i) + "): " +
                       quoted(words[static_cast<std::size_t>(c)]) + " is not a number" + lines.cutHint());
    mesh.vertices.push_back(p);
  }
  std::vector<std::uint32_t> polygon;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    if (!lines.next(words))
      fail(path, "the file ends after " + std::to_string(f) + " of the " + std::to_string(face_count) +
                     " faces the header promises (truncated?)");
    // Built only for a message (not per line).
    auto where = [&]() { return lines.where() + " (face " + std::to_string(f) + ")"; };
    std::uint32_t n = 0;
    if (!parseIndex(words[0], n)) fail(path, where() + ": " + quoted(words[0]) + " is not a vertex count");
    if (n < 3)
      fail(path, where() + ": a face of " + std::to_string(n) +
                     " vertices (a face needs at least 3: is the header's vertex count too small?)");
    if (words.size() < 1 + static_cast<std::size_t>(n))
      fail(path, where() + ": " + std::to_string(words.size() - 1) + " indices for a face of " + std::to_string(n) +
                     lines.cutHint());
    polygon.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      if (!parseIndex(words[1 + k], polygon[k]))
        fail(path, where() + ": " + quoted(words[1 + k]) + " is not a vertex index");
      if (polygon[k] >= vertex_count)
        fail(path, where() + ": refers to vertex " + std::string(words[1 + k]) + ", but there are " +
                       std::to_string(vertex_count) + " vertices");
    }
    // Polygons are fanned.
    for (std::size_t j = 2; j < polygon.size(); ++j) mesh.triangles.push_back({polygon[0], polygon[j - 1], polygon[j]});
  }
  // More data means counts smaller than the data: what was read is not what the file holds.
  if (lines.next(words))
    fail(path, lines.where() + ": data after " + declared(vertex_count, face_count) + " the header declares");
  return mesh;
}

}  // namespace cdist::detail
