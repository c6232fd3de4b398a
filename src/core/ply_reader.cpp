// A strict PLY reader (see ply_reader.hpp for why loadMesh does not use assimp's).
#include "ply_reader.hpp"

#include <cdist/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include "message_text.hpp"
#include "parse_number.hpp"

namespace cdist::detail {
namespace {

enum class Scalar { I8, U8, I16, U16, I32, U32, F32, F64 };
enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Property {
  std::string name;
  bool list = false;
  Scalar count_type = Scalar::U8;  // lists only
  Scalar type = Scalar::F32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

std::size_t sizeOf(Scalar s) {
  switch (s) {
    case Scalar::I8:
    case Scalar::U8: return 1;
    case Scalar::I16:
    case Scalar::U16: return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32: return 4;
    case Scalar::F64: return 8;
  }
  return 0;
}

bool isInteger(Scalar s) { return s != Scalar::F32 && s != Scalar::F64; }

// Whether an ASCII value can be of its declared type: an integer type takes only whole
// numbers in its range (a 'uchar' of 300 or 1.5 is a corrupt file, not a value); float and
// double take any number (extra digits, or doubles declared float, are common and harmless).
bool fitsType(double v, Scalar type) {
  if (!isInteger(type)) return true;
  if (v != std::floor(v)) return false;
  switch (type) {
    case Scalar::I8: return v >= -128 && v <= 127;
    case Scalar::U8: return v >= 0 && v <= 255;
    case Scalar::I16: return v >= -32768 && v <= 32767;
    case Scalar::U16: return v >= 0 && v <= 65535;
    case Scalar::I32: return v >= -2147483648.0 && v <= 2147483647.0;
    case Scalar::U32: return v >= 0 && v <= 4294967295.0;
    default: return true;
  }
}


// The fewest bytes one binary instance of `element` takes (a list at least its length).
std::uint64_t minimumSize(const Element& element) {
  std::uint64_t size = 0;
  for (const Property& prop : element.properties) size += sizeOf(prop.list ? prop.count_type : prop.type);
  return size;
}

// The PLY type names; the first of each type is the one messages use.
constexpr std::pair<const char*, Scalar> kScalarNames[] = {
    {"char", Scalar::I8},   {"int8", Scalar::I8},     {"uchar", Scalar::U8},   {"uint8", Scalar::U8},
    {"short", Scalar::I16}, {"int16", Scalar::I16},   {"ushort", Scalar::U16}, {"uint16", Scalar::U16},
    {"int", Scalar::I32},   {"int32", Scalar::I32},   {"uint", Scalar::U32},   {"uint32", Scalar::U32},
    {"float", Scalar::F32}, {"float32", Scalar::F32}, {"double", Scalar::F64}, {"float64", Scalar::F64}};

bool parseScalar(const std::string& word, Scalar& out) {
  for (const auto& [name, scalar] : kScalarNames)
    if (word == name) return out = scalar, true;
  return false;
}

const char* scalarName(Scalar s) {
  for (const auto& [name, scalar] : kScalarNames)
    if (scalar == s) return name;
  return "?";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::UnreadableFile, path + ": " + what);
}

// The words of a header line, as strings.
std::vector<std::string> headerWords(const std::string& line) {
  std::vector<std::string_view> views;
  splitWords(line, views);
  return {views.begin(), views.end()};
}

// Where x, y, z and the face indices sit among the properties.
struct Layout {
  int vertex_element = -1, face_element = -1;
  int x = -1, y = -1, z = -1, indices = -1;
};

// Collects what the elements deliver into the mesh.
struct Sink {
  const std::string& path;
  const Layout& layout;
  std::uint64_t vertex_count;
  Mesh mesh;
  std::vector<std::uint32_t> polygon;

  void vertex(const double* values) {
    mesh.vertices.emplace_back(values[layout.x], values[layout.y], values[layout.z]);
  }
  void face(std::size_t f) {
    for (auto index : polygon)
      if (index >= vertex_count)
        fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + ", but there are " +
                       std::to_string(vertex_count) + " vertices");
    // Polygons are fanned; faces of one or two indices (points, edges) add no triangle.
    for (std::size_t j = 2; j < polygon.size(); ++j) mesh.triangles.push_back({polygon[0], polygon[j - 1], polygon[j]});
  }
};

// An index or list length must be a non-negative integer below 2^32.
bool asIndex(double v, std::uint32_t& out) {
  if (!(v >= 0 && v < 4294967296.0) || v != std::floor(v)) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

void readAscii(const std::string& path, const std::string& data, std::size_t pos, std::size_t line_number,
               const std::vector<Element>& elements, Sink& sink) {
  const std::string_view text(data);
  std::vector<double> values;
  std::vector<std::string_view> words;
  auto nextWords = [&]() {
    std::string_view line;
    while (nextLine(text, pos, line_number, line)) {
      splitWords(line, words);
      if (!words.empty()) return true;
    }
    return false;
  };
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const Element& element = elements[e];
    // An element without properties has empty lines, which are skipped like any blank line;
    // counting to its count (up to 2^64 - 1) would read nothing.
    if (element.properties.empty()) continue;
    for (std::uint64_t i = 0; i < element.count; ++i) {
      if (!nextWords())
        fail(path, "the file ends after " + std::to_string(i) + " of the " + std::to_string(element.count) + " " +
                       quoted(element.name) + " lines the header promises (truncated?)");
      // Built only for a message (not per line: this loop reads millions of lines).
      auto where = [&]() {
        return "line " + std::to_string(line_number) + " (" + quoted(element.name) + " " + std::to_string(i) + ")";
      };
      std::size_t w = 0;
      values.clear();
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& prop = element.properties[p];
        auto take = [&](const char* what, Scalar type) {
          if (w >= words.size())
            fail(path, where() + ": too few values (missing " + what + " " + quoted(prop.name) + ")");
          double v = 0;
          if (!parseNumber(words[w], v)) fail(path, where() + ": " + quoted(words[w]) + " is not a number");
          if (!fitsType(v, type))
            fail(path, where() + ": " + quoted(words[w]) + " is not a value of type " + scalarName(type) + " (" + what +
                           " " + quoted(prop.name) + ")");
          ++w;
          return v;
        };
        if (!prop.list) {
          values.push_back(take("property", prop.type));
          continue;
        }
        std::uint32_t n = 0;
        if (!asIndex(take("the length of list", prop.count_type), n))
          fail(path, where() + ": bad list length for " + quoted(prop.name));
        values.push_back(0);  // a list takes a slot too, so property p stays values[p]
        const bool indices =
            static_cast<int>(e) == sink.layout.face_element && static_cast<int>(p) == sink.layout.indices;
        if (indices) sink.polygon.clear();
        for (std::uint32_t k = 0; k < n; ++k) {
          const double v = take("an entry of list", prop.type);
          if (!indices) continue;
          std::uint32_t index = 0;
          if (!asIndex(v, index))
            fail(path, where() + ": vertex index " + quoted(words[w - 1]) + " is not a non-negative integer");
          sink.polygon.push_back(index);
        }
        if (indices) sink.face(static_cast<std::size_t>(i));
      }
      if (w != words.size())
        fail(path,
             where() + ": " + std::to_string(words.size()) + " values, but the header declares " + std::to_string(w));
      if (static_cast<int>(e) == sink.layout.vertex_element) sink.vertex(values.data());
    }
  }
  if (nextWords())
    fail(path, "line " + std::to_string(line_number) + ": data after the last element the header declares");
}

bool hostIsBigEndian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

// One binary scalar at data[pos], converted to double.
double loadScalar(const char* at, Scalar type, bool swap) {
  unsigned char bytes[8];
  const std::size_t n = sizeOf(type);
  std::memcpy(bytes, at, n);
  if (swap) std::reverse(bytes, bytes + n);
  switch (type) {
    case Scalar::I8: {
      std::int8_t v;
      std::memcpy(&v, bytes, 1);
      return v;
    }
    case Scalar::U8: {
      std::uint8_t v;
      std::memcpy(&v, bytes, 1);
      return v;
    }
    case Scalar::I16: {
      std::int16_t v;
      std::memcpy(&v, bytes, 2);
      return v;
    }
    case Scalar::U16: {
      std::uint16_t v;
      std::memcpy(&v, bytes, 2);
      return v;
    }
    case Scalar::I32: {
      std::int32_t v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case Scalar::U32: {
      std::uint32_t v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case Scalar::F32: {
      float v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case Scalar::F64: {
      double v;
      std::memcpy(&v, bytes, 8);
      return v;
    }
  }
  return 0;
}

void readBinary(const std::string& path, const std::string& data, std::size_t pos, bool big_endian,
                const std::vector<Element>& elements, Sink& sink) {
  const bool swap = big_endian != hostIsBigEndian();
  std::vector<double> values;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const Element& element = elements[e];
    // Checked before the loop, which would otherwise run to a count of up to 2^64 - 1 for an
    // element of no bytes (no properties: skipped) or fail only at the end of the file.
    const std::uint64_t size = minimumSize(element);
    if (size == 0) continue;
    if (element.count > (data.size() - pos) / size)
      fail(path, "the header promises " + std::to_string(element.count) + " " + quoted(element.name) +
                     " elements of at least " + std::to_string(size) + (size == 1 ? " byte" : " bytes") +
                     " each, but the file has " +
                     std::to_string(data.size() - pos) + " bytes left after byte " + std::to_string(pos) +
                     " (truncated?)");
    for (std::uint64_t i = 0; i < element.count; ++i) {
      auto truncated = [&]() {
        fail(path, "the file ends at byte " + std::to_string(data.size()) + " inside " + quoted(element.name) + " " +
                       std::to_string(i) + " of the " + std::to_string(element.count) +
                       " the header promises (truncated?)");
      };
      auto take = [&](Scalar type) {
        if (data.size() - pos < sizeOf(type)) truncated();
        const double v = loadScalar(data.data() + pos, type, swap);
        pos += sizeOf(type);
        return v;
      };
      values.clear();
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& prop = element.properties[p];
        if (!prop.list) {
          values.push_back(take(prop.type));
          continue;
        }
        const std::size_t at = pos;
        std::uint32_t n = 0;
        if (!asIndex(take(prop.count_type), n))
          fail(path, "byte " + std::to_string(at) + " (" + quoted(element.name) + " " + std::to_string(i) +
                         "): bad list length for " + quoted(prop.name));
        values.push_back(0);
        const bool indices =
            static_cast<int>(e) == sink.layout.face_element && static_cast<int>(p) == sink.layout.indices;
        if (!indices) {
          if ((data.size() - pos) / sizeOf(prop.type) < n) truncated();
          pos += static_cast<std::size_t>(n) * sizeOf(prop.type);
          continue;
        }
        sink.polygon.clear();
        for (std::uint32_t k = 0; k < n; ++k) {
          const std::size_t index_at = pos;
          std::uint32_t index = 0;
          if (!asIndex(take(prop.type), index))
            fail(path, "byte " + std::to_string(index_at) + " (face " + std::to_string(i) +
                           "): a vertex index is not a non-negative integer");
          sink.polygon.push_back(index);
        }
        sink.face(static_cast<std::size_t>(i));
      }
      if (static_cast<int>(e) == sink.layout.vertex_element) sink.vertex(values.data());
    }
  }
  if (pos != data.size())
    fail(path, std::to_string(data.size() - pos) + " bytes after the last element the header declares (byte " +
                   std::to_string(pos) + ")");
}

}  // namespace

Mesh readPly(const std::string& path, const std::string& data) {
  if (data.empty()) fail(path, "the file is empty");

  // Header: one declaration per line, up to `end_header`.
  Format format = Format::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  // A UTF-8 byte-order mark (Windows editors write one) is skipped; byte offsets in messages
  // still count from the start of the file.
  std::size_t pos = data.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0, line_number = 0;
  bool ended = false;
  while (pos < data.size() && !ended) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string line = data.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "line " + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (line != "ply") fail(path, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    const auto words = headerWords(line);
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "format") {
      if (have_format) fail(path, where + "a second 'format' line");
      if (words.size() != 3) fail(path, where + "malformed 'format' line");
      if (words[1] == "ascii")
        format = Format::Ascii;
      else if (words[1] == "binary_little_endian")
        format = Format::BinaryLittle;
      else if (words[1] == "binary_big_endian")
        format = Format::BinaryBig;
      else
        fail(path, where + "unknown format " + quoted(words[1]));
      // 1.0 is the only version there is; another is a format this reader does not know.
      if (words[2] != "1.0") fail(path, where + "PLY version " + quoted(words[2]) + " is not supported (only 1.0)");
      have_format = true;
    } else if (words[0] == "element") {
      Element element;
      bool ok = words.size() == 3;
      if (ok) {
        element.name = words[1];
        const auto r = std::from_chars(words[2].data(), words[2].data() + words[2].size(), element.count);
        ok = r.ec == std::errc() && r.ptr == words[2].data() + words[2].size();
      }
      if (!ok) fail(path, where + "malformed 'element' line (want: element NAME COUNT)");
      // A second 'vertex' or 'face' element would be read past and ignored.
      for (const Element& other : elements)
        if (other.name == element.name && (element.name == "vertex" || element.name == "face"))
          fail(path, where + "a second " + quoted(element.name) + " element");
      elements.push_back(element);
    } else if (words[0] == "property") {
      if (elements.empty()) fail(path, where + "'property' before any 'element'");
      Property prop;
      bool ok;
      if (words.size() == 5 && words[1] == "list") {
        prop.list = true;
        ok = parseScalar(words[2], prop.count_type) && isInteger(prop.count_type) && parseScalar(words[3], prop.type);
        prop.name = words[4];
      } else {
        ok = words.size() == 3 && parseScalar(words[1], prop.type);
        prop.name = words.size() == 3 ? words[2] : "";
      }
      if (!ok) fail(path, where + "malformed 'property' line " + quoted(line));
      // A second x would be read and ignored (the first one found is used).
      for (const Property& other : elements.back().properties)
        if (other.name == prop.name)
          fail(path, where + "property " + quoted(prop.name) + " is declared twice in element " +
                         quoted(elements.back().name));
      elements.back().properties.push_back(prop);
    } else if (words[0] == "end_header") {
      ended = true;
    } else {
      fail(path, where + "unknown header keyword " + quoted(words[0]));
    }
  }
  if (!ended) fail(path, "the header has no 'end_header' line (truncated?)");
  if (!have_format) fail(path, "the header has no 'format' line");

  Layout layout;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& props = elements[e].properties;
    auto find = [&](const char* name) {
      for (std::size_t p = 0; p < props.size(); ++p)
        if (props[p].name == name) return static_cast<int>(p);
      return -1;
    };
    if (elements[e].name == "vertex" && layout.vertex_element < 0) {
      layout.vertex_element = static_cast<int>(e);
      layout.x = find("x"), layout.y = find("y"), layout.z = find("z");
      for (int c : {layout.x, layout.y, layout.z})
        if (c < 0 || props[static_cast<std::size_t>(c)].list)
          fail(path, "the 'vertex' element lacks one of the scalar properties x, y, z");
    } else if (elements[e].name == "face" && layout.face_element < 0) {
      layout.face_element = static_cast<int>(e);
      layout.indices = find("vertex_indices");
      if (layout.indices < 0) layout.indices = find("vertex_index");
      if (layout.indices < 0 || !props[static_cast<std::size_t>(layout.indices)].list ||
          !isInteger(props[static_cast<std::size_t>(layout.indices)].type))
        fail(path, "the 'face' element has no integer list property 'vertex_indices' (or 'vertex_index')");
    }
  }
  if (layout.vertex_element < 0) throw Error(ErrorCode::EmptyModel, path + ": the file has no 'vertex' element");

  const std::uint64_t vertex_count = elements[static_cast<std::size_t>(layout.vertex_element)].count;
  Sink sink{path, layout, vertex_count, {}, {}};
  // Reserve only what the file can hold (a header may lie about its counts).
  const std::uint64_t fit = (data.size() - std::min(pos, data.size())) / (format == Format::Ascii ? 6 : 12);
  sink.mesh.vertices.reserve(static_cast<std::size_t>(std::min(vertex_count, fit)));
  if (layout.face_element >= 0) {
    const std::uint64_t faces = elements[static_cast<std::size_t>(layout.face_element)].count;
    sink.mesh.triangles.reserve(static_cast<std::size_t>(std::min(faces, fit)));
  }
  if (pos > data.size()) pos = data.size();
  if (format == Format::Ascii)
    readAscii(path, data, pos, line_number, elements, sink);
  else
    readBinary(path, data, pos, format == Format::BinaryBig, elements, sink);
  return std::move(sink.mesh);
}

}  // namespace cdist::detail
