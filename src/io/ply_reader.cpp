// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// PLY reader: a text header of elements and their scalar or list properties, then the element records in
// order (ascii, or binary of either byte order). Elements before 'vertex' are parsed to skip them; reading
// stops after 'vertex'.
#include <algorithm>
#include <array>
#include <cstring>
#include <optional>

#include "io/readers.hpp"

namespace surfel_nav::detail {
namespace {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parseType(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> kTypes[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : kTypes)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t sizeOf(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 8;
}

bool isInteger(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

/// A value of type T at p (which has sizeof(T) readable bytes), byte-swapped when `swap`.
template <class T>
T load(const char* p, bool swap) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof b);
  if (swap) std::reverse(b, b + sizeof b);
  T v;
  std::memcpy(&v, b, sizeof v);
  return v;
}

double loadScalar(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return load<std::int8_t>(p, swap);
    case PlyType::UInt8: return load<std::uint8_t>(p, swap);
    case PlyType::Int16: return load<std::int16_t>(p, swap);
    case PlyType::UInt16: return load<std::uint16_t>(p, swap);
    case PlyType::Int32: return load<std::int32_t>(p, swap);
    case PlyType::UInt32: return load<std::uint32_t>(p, swap);
    case PlyType::Float32: return load<float>(p, swap);
    case PlyType::Float64: return load<double>(p, swap);
  }
  return 0.0;
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
constexpr bool kHostBigEndian = true;
#else
constexpr bool kHostBigEndian = false;
#endif

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;  ///< of the value, or of the items of a list
  bool list = false;
  PlyType count_type = PlyType::UInt8;  ///< of a list's length
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;

  /// Bytes of a binary record, lists counted as empty: >= 1 when there is any property.
  std::uint64_t minRecordBytes() const {
    std::uint64_t n = 0;
    for (const Property& p : props) n += sizeOf(p.list ? p.count_type : p.type);
    return n;
  }
  bool hasLists() const {
    return std::any_of(props.begin(), props.end(), [](const Property& p) { return p.list; });
  }
};

enum class Format { Ascii, LittleEndian, BigEndian };

/// Whitespace-separated tokens of the ascii data, across lines, counting line numbers.
class Tokens {
public:
  Tokens(std::string_view text, std::size_t pos, std::size_t line) : text_(text), pos_(pos), line_(line) {}

  bool next(std::string_view& token) {
    while (pos_ < text_.size() && (isBlank(text_[pos_]) || text_[pos_] == '\n')) line_ += text_[pos_++] == '\n';
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isBlank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  std::size_t line() const { return line_; }
  std::size_t bytesLeft() const { return text_.size() - pos_; }

private:
  std::string_view text_;
  std::size_t pos_, line_;
};

class PlyParser {
public:
  PlyParser(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  std::vector<Eigen::Vector3d> parse() {
    readHeader();
    const auto vertex =
        std::find_if(elements_.begin(), elements_.end(), [](const Element& e) { return e.name == "vertex"; });
    if (vertex == elements_.end()) failRead(path_, "no 'vertex' element (a cloud needs x, y, z)");
    const std::vector<int> roles = coordinateRoles(*vertex);
    if (*format_ == Format::Ascii) {
      Tokens tokens(bytes_, data_start_, data_line_);
      for (auto e = elements_.begin(); e != vertex; ++e) readAsciiElement(tokens, *e, {}, nullptr);
      return readAsciiVertices(tokens, *vertex, roles);
    }
    std::size_t pos = data_start_;
    for (auto e = elements_.begin(); e != vertex; ++e) skipBinaryElement(pos, *e);
    return readBinaryVertices(pos, *vertex, roles);
  }

private:
  [[noreturn]] void malformed(const std::string& why) const {
    failRead(path_, "malformed PLY header: " + (line_ ? "line " + std::to_string(line_) + ": " : "") + why);
  }
  [[noreturn]] void truncatedIn(const Element& e, std::uint64_t record) const {
    failRead(path_, "truncated: element " + quoted(e.name) + " has " + std::to_string(e.count) +
                        " records, the data ends in record " + std::to_string(record));
  }
  [[noreturn]] void truncatedVertices(std::uint64_t count, std::uint64_t held) const {
    failRead(path_,
             "truncated: header says " + std::to_string(count) + " vertices, data holds " + std::to_string(held));
  }

  // ---- header ----

  void readHeader() {
    Lines lines(bytes_);
    std::string_view line;
    std::vector<std::string_view> w;
    if (!lines.next(line) || (splitWords(line, w), w.size() != 1 || w[0] != "ply"))
      malformed("the file does not start with a 'ply' line");
    while (lines.next(line)) {
      line_ = lines.number();
      splitWords(line, w);
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        readFormat(w);
      } else if (w[0] == "element") {
        readElement(w);
      } else if (w[0] == "property") {
        readProperty(w);
      } else if (w[0] == "end_header") {
        if (w.size() != 1) malformed("end_header takes no argument");
        if (!format_) malformed("no format line");
        data_start_ = lines.pos();
        data_line_ = lines.number() + 1;
        line_ = 0;
        return;
      } else {
        malformed("unknown keyword " + quoted(w[0]));
      }
    }
    line_ = 0;
    malformed("no end_header line");
  }

  void readFormat(const std::vector<std::string_view>& w) {
    if (format_) malformed("a second format line");
    if (!elements_.empty()) malformed("format after an element");
    if (w.size() != 3) malformed("format needs an encoding and a version");
    if (w[1] == "ascii")
      format_ = Format::Ascii;
    else if (w[1] == "binary_little_endian")
      format_ = Format::LittleEndian;
    else if (w[1] == "binary_big_endian")
      format_ = Format::BigEndian;
    else
      malformed("unknown format " + quoted(w[1]) + " (expected ascii, binary_little_endian or binary_big_endian)");
    if (w[2] != "1.0" && w[2] != "1") malformed("unsupported version " + quoted(w[2]) + " (expected 1.0)");
  }

  void readElement(const std::vector<std::string_view>& w) {
    Element e;
    if (w.size() != 3 || !parseUnsigned(w[2], e.count)) malformed("element needs a name and a non-negative count");
    e.name = std::string(w[1]);
    elements_.push_back(std::move(e));
  }

  void readProperty(const std::vector<std::string_view>& w) {
    if (elements_.empty()) malformed("property before any element");
    Property p;
    if (w.size() >= 2 && w[1] == "list") {
      if (w.size() != 5) malformed("property list needs a count type, an item type and a name");
      if (!parseType(w[2], p.count_type) || !isInteger(p.count_type))
        malformed("list count type " + quoted(w[2]) + " is not an integer type");
      if (!parseType(w[3], p.type)) malformed("unknown type " + quoted(w[3]));
      p.list = true;
      p.name = std::string(w[4]);
    } else {
      if (w.size() != 3) malformed("property needs a type and a name");
      if (!parseType(w[1], p.type)) malformed("unknown type " + quoted(w[1]));
      p.name = std::string(w[2]);
    }
    elements_.back().props.push_back(std::move(p));
  }

  /// For each property of `vertex`: 0, 1, 2 for x, y, z, -1 for any other.
  std::vector<int> coordinateRoles(const Element& vertex) const {
    std::vector<int> roles(vertex.props.size(), -1);
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      int found = -1;
      for (std::size_t i = 0; i < vertex.props.size(); ++i) {
        if (vertex.props[i].name != names[k]) continue;
        if (found >= 0) malformed(std::string("property '") + names[k] + "' appears twice in element 'vertex'");
        if (vertex.props[i].list) malformed(std::string("property '") + names[k] + "' of element 'vertex' is a list");
        found = static_cast<int>(i);
        roles[i] = k;
      }
      if (found < 0)
        failRead(path_, std::string("no '") + names[k] + "' property in element 'vertex' (a cloud needs x, y, z)");
    }
    return roles;
  }

  // ---- binary data ----

  bool swap() const { return (*format_ == Format::BigEndian) != kHostBigEndian; }

  void skipBinaryElement(std::size_t& pos, const Element& e) const {
    const std::uint64_t min_bytes = e.minRecordBytes();
    if (e.count == 0 || min_bytes == 0) return;  // no record, or records of no property
    if (e.count > (bytes_.size() - pos) / min_bytes) truncatedIn(e, (bytes_.size() - pos) / min_bytes);
    if (!e.hasLists()) {
      pos += e.count * min_bytes;
      return;
    }
    for (std::uint64_t r = 0; r < e.count; ++r) readBinaryRecord(pos, e, r, {}, nullptr);
  }

  /// Reads record `r` of `e` at `pos` (advanced past it); stores the properties of role 0-2 in `out`.
  void readBinaryRecord(std::size_t& pos, const Element& e, std::uint64_t r, const std::vector<int>& roles,
                        Eigen::Vector3d* out) const {
    for (std::size_t i = 0; i < e.props.size(); ++i) {
      const Property& p = e.props[i];
      const std::size_t size = sizeOf(p.list ? p.count_type : p.type);
      if (size > bytes_.size() - pos) truncatedIn(e, r);
      const double v = loadScalar(bytes_.data() + pos, p.list ? p.count_type : p.type, swap());
      pos += size;
      if (!p.list) {
        if (out && roles[i] >= 0) (*out)[roles[i]] = v;
        continue;
      }
      if (v < 0)
        failRead(path_, "malformed PLY data: record " + std::to_string(r) + " of element " + quoted(e.name) +
                            " has a negative list length");
      const auto items = static_cast<std::uint64_t>(v);  // an integer of at most 32 bits
      if (items > (bytes_.size() - pos) / sizeOf(p.type)) truncatedIn(e, r);
      pos += items * sizeOf(p.type);
    }
  }

  std::vector<Eigen::Vector3d> readBinaryVertices(std::size_t pos, const Element& e,
                                                  const std::vector<int>& roles) const {
    const std::uint64_t min_bytes = e.minRecordBytes();  // >= 3: x, y, z are scalars
    const std::uint64_t held = (bytes_.size() - pos) / min_bytes;
    if (e.count > held) truncatedVertices(e.count, held);
    std::vector<Eigen::Vector3d> pts(e.count, Eigen::Vector3d::Zero());
    if (e.hasLists()) {
      for (std::uint64_t r = 0; r < e.count; ++r) readBinaryRecord(pos, e, r, roles, &pts[r]);
      return pts;
    }
    std::size_t offset[3] = {0, 0, 0};  // fixed records: direct access
    PlyType type[3] = {};
    for (std::size_t i = 0, o = 0; i < e.props.size(); o += sizeOf(e.props[i].type), ++i)
      if (roles[i] >= 0) {
        offset[roles[i]] = o;
        type[roles[i]] = e.props[i].type;
      }
    const bool sw = swap();
    for (std::uint64_t r = 0; r < e.count; ++r) {
      const char* rec = bytes_.data() + pos + r * min_bytes;
      pts[r] = {loadScalar(rec + offset[0], type[0], sw), loadScalar(rec + offset[1], type[1], sw),
                loadScalar(rec + offset[2], type[2], sw)};
    }
    return pts;
  }

  // ---- ascii data ----

  std::string_view nextToken(Tokens& tokens, const Element& e, std::uint64_t r) const {
    std::string_view t;
    if (!tokens.next(t)) {
      if (e.name == "vertex") truncatedVertices(e.count, r);
      truncatedIn(e, r);
    }
    return t;
  }

  double number(Tokens& tokens, const Element& e, std::uint64_t r) const {
    const std::string_view t = nextToken(tokens, e, r);
    double v;
    if (!parseDouble(t, v))
      failRead(path_, "line " + std::to_string(tokens.line()) + ": " + quoted(t) + " is not a number");
    return v;
  }

  /// Reads the `e.count` records of `e`; stores the properties of role 0-2 of record r in out[r] if `out`.
  void readAsciiElement(Tokens& tokens, const Element& e, const std::vector<int>& roles,
                        std::vector<Eigen::Vector3d>* out) const {
    if (e.props.empty()) return;                   // records of no property take no token
    for (std::uint64_t r = 0; r < e.count; ++r) {  // each record takes >= 1 token: ends with the data
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < e.props.size(); ++i) {
        if (!e.props[i].list) {
          const double v = number(tokens, e, r);
          if (out && roles[i] >= 0) p[roles[i]] = v;
          continue;
        }
        const std::string_view t = nextToken(tokens, e, r);
        std::uint64_t items = 0;
        if (!parseUnsigned(t, items))
          failRead(path_, "line " + std::to_string(tokens.line()) + ": list length " + quoted(t) +
                              " is not a non-negative integer");
        for (std::uint64_t k = 0; k < items; ++k) number(tokens, e, r);
      }
      if (out) out->push_back(p);
    }
  }

  std::vector<Eigen::Vector3d> readAsciiVertices(Tokens& tokens, const Element& e,
                                                 const std::vector<int>& roles) const {
    std::vector<Eigen::Vector3d> pts;  // a vertex takes >= 2 bytes a property
    pts.reserve(std::min<std::uint64_t>(e.count, tokens.bytesLeft() / (2 * e.props.size()) + 1));
    readAsciiElement(tokens, e, roles, &pts);
    return pts;
  }

  std::string_view bytes_;
  const std::string& path_;
  std::size_t line_ = 0;  ///< header line being read, for messages; 0 once past it
  std::optional<Format> format_;
  std::vector<Element> elements_;
  std::size_t data_start_ = 0, data_line_ = 0;
};

}  // namespace

std::vector<Eigen::Vector3d> parsePly(std::string_view bytes, const std::string& path) {
  return PlyParser(bytes, path).parse();
}

std::vector<Eigen::Vector3d> readPly(const std::string& path) { return parsePly(readWholeFile(path), path); }

}  // namespace surfel_nav::detail
