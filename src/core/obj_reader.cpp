// A strict Wavefront OBJ reader (see obj_reader.hpp for why loadMesh does not use assimp's).
#include "obj_reader.hpp"

#include <cdist/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "message_text.hpp"
#include "parse_number.hpp"

namespace cdist::detail {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw Error(ErrorCode::UnreadableFile, path + ": line " + std::to_string(line) + ": " + what);
}

// OBJ statements that carry no polygonal geometry: skipped, their values unchecked.
bool isSkippedStatement(std::string_view key) {
  static constexpr std::string_view kSkipped[] = {
      "vt",       "vn",     "vp",        "o",          "g",         "s",     "mg",    "usemtl", "mtllib",
      "maplib",   "usemap", "lod",       "bevel",      "c_interp",  "d_interp", "shadow_obj", "trace_obj",
      "ctech",    "stech",  "cstype",    "deg",        "bmat",      "step",  "curv",  "curv2",  "surf",
      "parm",     "trim",   "hole",      "scrv",       "sp",        "end",   "con",   "call",   "csh"};
  for (const std::string_view skipped : kSkipped)
    if (key == skipped) return true;
  return false;
}

// The lines of the file as words (views into the text, or into a buffer when a line is
// continued with '\'), comments removed.
class Statements {
 public:
  Statements(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  /// The next line holding at least one word; false at the end of the file.
  bool next(std::vector<std::string_view>& words) {
    std::string_view line;
    while (nextLine(text_, pos_, number_, line)) {
      first_ = number_;
      requireText(line);
      if (continues(line)) {
        joined_.assign(line.substr(0, line.size() - 1));
        while (nextLine(text_, pos_, number_, line)) {
          requireText(line);
          const bool more = continues(line);
          joined_ += ' ';
          joined_.append(line.substr(0, line.size() - (more ? 1 : 0)));
          if (!more) break;
        }
        line = joined_;
      }
      if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      splitWords(line, words);
      if (!words.empty()) return true;
    }
    return false;
  }
  /// The number of the (first) line last returned.
  std::size_t line() const { return first_; }

 private:
  // Whether `line` ends in '\' (before a CR), and if so drops the CR. Not in a comment: a
  // Windows path such as "# C:\dir\" would swallow the statement after it.
  static bool continues(std::string_view& line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return !line.empty() && line.back() == '\\' && line.find('#') == std::string_view::npos;
  }
  void requireText(std::string_view line) const {
    for (const char byte : line) {
      const auto c = static_cast<unsigned char>(byte);
      if (c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v')
        fail(path_, number_, "binary data (byte " + printable(std::string_view(&byte, 1)) + ") in a text OBJ file");
    }
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
  std::size_t first_ = 0;
  std::string joined_;
};

// Reads the statements into vertices and triangles, marking the vertices elements use.
class ObjParser {
 public:
  ObjParser(const std::string& path, std::string_view text) : path_(path), statements_(path, text) {}

  Mesh run() {
    std::vector<std::string_view> words;
    while (statements_.next(words)) {
      const std::string_view key = words[0];
      if (key == "v") {
        vertex(words);
      } else if (key == "f") {
        element(words, 3, "a face");
        for (std::size_t j = 2; j < corners_.size(); ++j)
          mesh_.triangles.push_back({corners_[0], corners_[j - 1], corners_[j]});
      } else if (key == "l") {
        element(words, 2, "a line");
      } else if (key == "p") {
        element(words, 1, "a point");
      } else if (!isSkippedStatement(key)) {
        fail(path_, statements_.line(), quoted(key) + " is not an OBJ statement");
      }
    }
    if (has_elements_) keepUsedVertices();
    return std::move(mesh_);
  }

 private:
  // v x y z [w] | v x y z r g b
  void vertex(const std::vector<std::string_view>& words) {
    const std::size_t n = words.size() - 1;
    if (n != 3 && n != 4 && n != 6)
      fail(path_, statements_.line(),
           "a vertex of " + std::to_string(n) + " numbers (expected x y z, x y z w or x y z r g b)");
    double values[6];
    for (std::size_t k = 0; k < n; ++k)
      if (!parseNumber(words[k + 1], values[k]))
        fail(path_, statements_.line(), quoted(words[k + 1]) + " is not a number");
    auto nonFinite = [&](const std::string& what) {
      throw Error(ErrorCode::NonFiniteValue, path_ + ": line " + std::to_string(statements_.line()) + ": vertex " +
                                                 std::to_string(mesh_.vertices.size()) + " " + what);
    };
    Vec3 p(values[0], values[1], values[2]);
    if (!p.allFinite()) nonFinite("has a NaN or infinite coordinate");
    if (n == 4) {  // homogeneous weight, as assimp reads it
      if (!std::isfinite(values[3])) nonFinite("has a NaN or infinite weight w");
      if (values[3] == 0) nonFinite("has weight w = 0 (a point at infinity)");
      p /= values[3];
      if (!p.allFinite()) nonFinite("is beyond the double range once divided by its weight w");
    }
    if (mesh_.vertices.size() == std::numeric_limits<std::uint32_t>::max())
      fail(path_, statements_.line(), "more than 2^32 - 1 vertices");
    mesh_.vertices.push_back(p);
  }

  // f|l|p corner corner ...: the vertex indices of the corners into corners_.
  void element(const std::vector<std::string_view>& words, std::size_t minimum, const char* what) {
    has_elements_ = true;
    if (words.size() - 1 < minimum)
      fail(path_, statements_.line(),
           std::string(what) + " of " + std::to_string(words.size() - 1) + " vertices (it needs " +
               std::to_string(minimum) + ")");
    corners_.clear();
    for (std::size_t k = 1; k < words.size(); ++k) corners_.push_back(corner(words[k]));
    if (used_.size() < mesh_.vertices.size()) used_.resize(mesh_.vertices.size(), 0);
    for (const std::uint32_t index : corners_) used_[index] = 1;
  }

  // "v", "v/vt", "v//vn" or "v/vt/vn": the 0-based vertex index. Texture and normal indices
  // must be integers; what they refer to is not checked (they carry no geometry).
  std::uint32_t corner(std::string_view word) {
    const std::size_t slash = word.find('/');
    const std::string_view v = word.substr(0, slash);
    if (slash != std::string_view::npos) {
      const std::string_view rest = word.substr(slash + 1);
      const std::size_t second = rest.find('/');
      const std::string_view vt = rest.substr(0, second);
      const std::string_view vn = second == std::string_view::npos ? std::string_view() : rest.substr(second + 1);
      // Index 0 is not an OBJ index (1-based, or negative from the end).
      long long ignored = 0;
      const bool vt_ok = vt.empty() ? second != std::string_view::npos : parseInteger(vt, ignored) && ignored != 0;
      const bool vn_ok = second == std::string_view::npos || (parseInteger(vn, ignored) && ignored != 0);
      if (!vt_ok || !vn_ok)
        fail(path_, statements_.line(), quoted(word) + " is not a corner (v, v/vt, v//vn or v/vt/vn)");
    }
    long long index = 0;
    if (!parseInteger(v, index))
      fail(path_, statements_.line(), quoted(word) + " is not a corner (v, v/vt, v//vn or v/vt/vn)");
    const auto count = static_cast<long long>(mesh_.vertices.size());
    // 1-based, or negative: -1 is the last vertex read so far.
    const long long zero_based = index > 0 ? index - 1 : count + index;
    if (index == 0 || zero_based < 0 || zero_based >= count)
      fail(path_, statements_.line(),
           "corner " + quoted(word) + " refers to vertex " + std::string(v) + ", but " + std::to_string(count) +
               (count == 1 ? " vertex is" : " vertices are") + " defined before it");
    return static_cast<std::uint32_t>(zero_based);
  }

  static bool parseInteger(std::string_view word, long long& value) {
    const auto result = std::from_chars(word.data(), word.data() + word.size(), value);
    return !word.empty() && result.ec == std::errc() && result.ptr == word.data() + word.size();
  }

  // Drops the vertices no element uses, keeping the others in file order.
  void keepUsedVertices() {
    used_.resize(mesh_.vertices.size(), 0);
    std::vector<std::uint32_t> new_index(mesh_.vertices.size());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
      if (!used_[i]) continue;
      new_index[i] = static_cast<std::uint32_t>(kept);
      mesh_.vertices[kept++] = mesh_.vertices[i];
    }
    mesh_.vertices.resize(kept);
    for (auto& triangle : mesh_.triangles)
      for (auto& index : triangle) index = new_index[index];
  }

  const std::string& path_;
  Statements statements_;
  Mesh mesh_;
  std::vector<std::uint32_t> corners_;
  std::vector<char> used_;
  bool has_elements_ = false;
};

}  // namespace

Mesh readObj(const std::string& path, const std::string& text) {
  std::string_view body(text);
  // A UTF-8 byte-order mark (Windows editors write one) is not part of the first statement.
  if (body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);
  // A CR not followed by LF ends a line too (classic Mac OS files, or one such line among
  // others): taken as a blank, it let a comment or a `g` statement swallow the vertex after it.
  bool lone_cr = false;
  for (std::size_t i = body.find('\r'); i != std::string_view::npos && !lone_cr; i = body.find('\r', i + 1))
    lone_cr = i + 1 == body.size() || body[i + 1] != '\n';
  if (lone_cr) {
    std::string unix_lines(body);
    for (std::size_t i = 0; i < unix_lines.size(); ++i)
      if (unix_lines[i] == '\r' && (i + 1 == unix_lines.size() || unix_lines[i + 1] != '\n')) unix_lines[i] = '\n';
    return ObjParser(path, unix_lines).run();
  }
  return ObjParser(path, body).run();
}

}  // namespace cdist::detail
