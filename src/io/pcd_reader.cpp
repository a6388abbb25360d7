// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// PCD reader (formats v0.5 to v0.7 as PCL writes them): a text header, then the points as ascii lines, native
// binary records, or binary_compressed (two uint32 sizes, then LZF of the data stored field by field).
#include <algorithm>
#include <array>
#include <cstring>
#include <optional>

#include "io/readers.hpp"

namespace surfel_nav::detail {
namespace {

/// LZF expands a back reference of 3 bytes to at most 264 bytes: no stream expands more than 88 times.
constexpr std::uint64_t kLzfMaxExpansion = 88;

/// Decodes the LZF stream `in` into exactly `out_len` bytes at `out`; false on a corrupt stream or another size.
bool lzfDecode(std::string_view in, unsigned char* out, std::size_t out_len) {
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (len > in.size() - ip || len > out_len - op) return false;
      std::memcpy(out + op, in.data() + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;  // back reference: copy len + 2 bytes from `back` bytes before
    if (len == 7) {
      if (ip >= in.size()) return false;
      len += static_cast<unsigned char>(in[ip++]);
    }
    if (ip >= in.size()) return false;
    const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    len += 2;
    if (back > op || len > out_len - op) return false;
    if (back >= len) {
      std::memcpy(out + op, out + op - back, len);
      op += len;
    } else {
      for (const std::size_t end = op + len; op < end; ++op) out[op] = out[op - back];  // overlapping: repeats
    }
  }
  return op == out_len;
}

struct Field {
  std::string name;
  char type = 'F';  ///< F (float), I (signed), U (unsigned)
  std::uint64_t size = 0, count = 1;
  std::uint64_t offset = 0;  ///< in a point record
};

/// Where one coordinate lies in a data block: value i at byte offset + i * stride, a float or a double.
struct Column {
  std::size_t offset, stride, size;
};

double valueAt(const char* data, const Column& c, std::size_t i) {
  const char* p = data + c.offset + i * c.stride;
  if (c.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

/// `n` points of coordinates x, y, z in `data`; the caller has checked that every value lies inside it.
std::vector<Eigen::Vector3d> gather(const char* data, std::size_t n, const Column& x, const Column& y,
                                    const Column& z) {
  std::vector<Eigen::Vector3d> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = {valueAt(data, x, i), valueAt(data, y, i), valueAt(data, z, i)};
  return pts;
}

class PcdParser {
public:
  PcdParser(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  std::vector<Eigen::Vector3d> parse() {
    readHeader();
    buildLayout();
    xyz_ = {&coordinate("x"), &coordinate("y"), &coordinate("z")};
    const std::string_view data = bytes_.substr(data_start_);
    if (encoding_ == "ascii") return readAscii();
    if (encoding_ == "binary") return readBinary(data);
    return readCompressed(data);
  }

private:
  enum class Keyword { Version, Fields, Size, Type, Count, Width, Height, Viewpoint, Points, Data };

  [[noreturn]] void malformed(const std::string& why) const {
    failRead(path_, "malformed PCD header: " + (line_ ? "line " + std::to_string(line_) + ": " : "") + why);
  }
  [[noreturn]] void truncated(std::uint64_t held) const {
    failRead(path_,
             "truncated: header says " + std::to_string(points_) + " points, data holds " + std::to_string(held));
  }

  // ---- header ----

  void readHeader() {
    Lines lines(bytes_);
    std::string_view line;
    std::vector<std::string_view> words;
    while (lines.next(line)) {
      splitWords(line, words);
      if (words.empty() || words[0].front() == '#') continue;
      line_ = lines.number();
      const std::vector<std::string_view> args(words.begin() + 1, words.end());
      if (readKeyword(words[0], args)) {
        data_start_ = lines.pos();
        data_line_ = lines.number() + 1;
        line_ = 0;
        return;
      }
    }
    line_ = 0;
    malformed("no DATA line");
  }

  /// Records one header line; true for DATA, the last one.
  bool readKeyword(std::string_view key, const std::vector<std::string_view>& args) {
    static const std::pair<std::string_view, Keyword> kKeywords[] = {
        {"VERSION", Keyword::Version}, {"FIELDS", Keyword::Fields}, {"COLUMNS", Keyword::Fields},
        {"SIZE", Keyword::Size},       {"TYPE", Keyword::Type},     {"COUNT", Keyword::Count},
        {"WIDTH", Keyword::Width},     {"HEIGHT", Keyword::Height}, {"VIEWPOINT", Keyword::Viewpoint},
        {"POINTS", Keyword::Points},   {"DATA", Keyword::Data}};
    const auto* it =
        std::find_if(std::begin(kKeywords), std::end(kKeywords), [&](const auto& k) { return k.first == key; });
    if (it == std::end(kKeywords)) malformed("unknown keyword " + quoted(key));
    if (std::find(seen_.begin(), seen_.end(), it->second) != seen_.end()) malformed(quoted(key) + " appears twice");
    seen_.push_back(it->second);
    switch (it->second) {
      case Keyword::Version: readVersion(args); break;
      case Keyword::Fields: names_ = args; break;
      case Keyword::Size: sizes_ = args; break;
      case Keyword::Type: types_ = args; break;
      case Keyword::Count: counts_ = args; break;
      case Keyword::Width: width_ = oneNumber(key, args); break;
      case Keyword::Height: height_ = oneNumber(key, args); break;
      case Keyword::Points: points_given_ = oneNumber(key, args); break;
      case Keyword::Viewpoint: readViewpoint(args); break;
      case Keyword::Data: readEncoding(args); return true;
    }
    return false;
  }

  void readVersion(const std::vector<std::string_view>& args) const {
    double v = 0;
    if (args.size() != 1 || !parseDouble(args[0], v)) malformed("VERSION needs one number");
    if (!(v > 0.45 && v < 0.75))
      failRead(path_, "unsupported PCD version " + quoted(args[0]) + " (expected 0.5 to 0.7)");
  }

  void readViewpoint(const std::vector<std::string_view>& args) const {
    double v;
    if (args.size() != 7 ||
        !std::all_of(args.begin(), args.end(), [&](std::string_view a) { return parseDouble(a, v); }))
      malformed("VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
  }

  std::uint64_t oneNumber(std::string_view key, const std::vector<std::string_view>& args) const {
    std::uint64_t v = 0;
    if (args.size() != 1 || !parseUnsigned(args[0], v)) malformed(std::string(key) + " needs one non-negative integer");
    return v;
  }

  void readEncoding(const std::vector<std::string_view>& args) {
    if (args.size() != 1 || (args[0] != "ascii" && args[0] != "binary" && args[0] != "binary_compressed"))
      malformed("DATA must be ascii, binary or binary_compressed" + (args.empty() ? "" : ", not " + quoted(args[0])));
    encoding_ = args[0];
  }

  // ---- layout ----

  /// Fields with sizes, types, counts and offsets; the point record size and the number of points.
  void buildLayout() {
    if (!names_ || names_->empty()) malformed("no FIELDS line (or it names no field)");
    const std::size_t n = names_->size();
    if (!sizes_) malformed("no SIZE line");
    sameLength("SIZE", *sizes_, n);
    if (types_) sameLength("TYPE", *types_, n);
    if (counts_) sameLength("COUNT", *counts_, n);
    std::uint64_t offset = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Field f = field(i);
      f.offset = offset;
      std::uint64_t bytes = 0;
      if (!multiplyFits(f.size, f.count, bytes) || bytes > std::numeric_limits<std::uint64_t>::max() - offset)
        malformed("the point record size overflows");
      offset += bytes;
      fields_.push_back(std::move(f));
    }
    point_step_ = offset;
    points_ = pointCount();
  }

  void sameLength(const char* key, const std::vector<std::string_view>& values, std::size_t n) const {
    if (values.size() != n)
      malformed(std::string(key) + " has " + std::to_string(values.size()) + " entries but FIELDS has " +
                std::to_string(n));
  }

  /// Field i, validated: TYPE F with SIZE 4 or 8, I or U with SIZE 1, 2, 4 or 8, COUNT >= 1.
  Field field(std::size_t i) const {
    Field f;
    f.name = std::string((*names_)[i]);
    const std::string what = "field " + quoted(f.name);
    if (!parseUnsigned((*sizes_)[i], f.size)) malformed(what + " has SIZE " + quoted((*sizes_)[i]));
    if (types_) {
      const std::string_view t = (*types_)[i];
      if (t.size() != 1 || (t[0] != 'F' && t[0] != 'I' && t[0] != 'U'))
        malformed(what + " has TYPE " + quoted(t) + " (expected F, I or U)");
      f.type = t[0];
    } else if (f.size != 4 && f.size != 8) {
      malformed("no TYPE line, and " + what + " of SIZE " + std::to_string(f.size) + " cannot be a float");
    }
    const bool size_ok =
        f.type == 'F' ? (f.size == 4 || f.size == 8) : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!size_ok)
      malformed(what + " has TYPE " + f.type + " and SIZE " + std::to_string(f.size) +
                (f.type == 'F' ? " (F needs 4 or 8)" : " (I and U need 1, 2, 4 or 8)"));
    if (counts_ && (!parseUnsigned((*counts_)[i], f.count) || f.count == 0))
      malformed(what + " has COUNT " + quoted((*counts_)[i]) + " (expected an integer >= 1)");
    return f;
  }

  /// WIDTH x HEIGHT, checked against POINTS; files without WIDTH give POINTS.
  std::uint64_t pointCount() const {
    if (!width_) {
      if (!points_given_) malformed("no WIDTH or POINTS line");
      return *points_given_;
    }
    std::uint64_t n = 0;
    if (!multiplyFits(*width_, height_.value_or(1), n)) malformed("WIDTH x HEIGHT overflows");
    if (points_given_ && *points_given_ != n)
      malformed("WIDTH x HEIGHT is " + std::to_string(n) + " but POINTS is " + std::to_string(*points_given_));
    return n;
  }

  const Field& coordinate(const char* name) const {
    const Field* found = nullptr;
    for (const Field& f : fields_) {
      if (f.name != name) continue;
      if (found) malformed(std::string("field '") + name + "' appears twice");
      found = &f;
    }
    if (!found) failRead(path_, std::string("no '") + name + "' field (a cloud needs x, y, z)");
    if (found->type != 'F')
      failRead(path_, std::string("field '") + name + "' is not float or double (TYPE F, SIZE 4 or 8)");
    return *found;
  }

  // ---- data ----

  std::vector<Eigen::Vector3d> readBinary(std::string_view data) const {
    const std::uint64_t held = data.size() / point_step_;
    if (points_ > held) truncated(held);
    const auto column = [&](const Field* f) { return Column{f->offset, point_step_, f->size}; };
    return gather(data.data(), points_, column(xyz_[0]), column(xyz_[1]), column(xyz_[2]));
  }

  std::vector<Eigen::Vector3d> readCompressed(std::string_view data) const {
    std::uint32_t packed = 0, unpacked = 0;  // so an allocation never exceeds 4 GiB
    if (data.size() < 8) failRead(path_, "truncated: binary_compressed data lacks its two sizes");
    std::memcpy(&packed, data.data(), 4);
    std::memcpy(&unpacked, data.data() + 4, 4);
    std::uint64_t expected = 0;
    if (!multiplyFits(points_, point_step_, expected) || unpacked != expected)
      failRead(path_, "malformed binary_compressed data: uncompressed size " + std::to_string(unpacked) + " is not " +
                          std::to_string(points_) + " points of " + std::to_string(point_step_) + " bytes");
    if (packed > data.size() - 8)
      failRead(path_, "truncated: compressed data of " + std::to_string(packed) + " bytes, the file holds " +
                          std::to_string(data.size() - 8));
    if (unpacked > packed * kLzfMaxExpansion)
      failRead(path_, "malformed binary_compressed data: " + std::to_string(packed) +
                          " compressed bytes cannot expand to " + std::to_string(unpacked));
    if (unpacked == 0) return {};
    std::vector<unsigned char> soa(unpacked);
    if (!lzfDecode(data.substr(8, packed), soa.data(), soa.size()))
      failRead(path_, "malformed binary_compressed data: corrupt LZF stream");
    // Field by field: field f holds points * size * count bytes from points * (its record offset).
    const auto column = [&](const Field* f) { return Column{points_ * f->offset, f->size * f->count, f->size}; };
    return gather(reinterpret_cast<const char*>(soa.data()), points_, column(xyz_[0]), column(xyz_[1]),
                  column(xyz_[2]));
  }

  std::vector<Eigen::Vector3d> readAscii() const {
    std::uint64_t needed = 0;  // values per line; <= point_step_, so no overflow
    std::uint64_t index[3] = {0, 0, 0};
    for (const Field& f : fields_) {
      for (int k = 0; k < 3; ++k)
        if (&f == xyz_[k]) index[k] = needed;
      needed += f.count;
    }
    const std::size_t data_bytes = bytes_.size() - data_start_;  // a point takes >= 2 bytes a value
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(std::min<std::uint64_t>(points_, needed > data_bytes ? 1 : data_bytes / (2 * needed) + 1));
    Lines lines(bytes_, data_start_, data_line_);
    std::string_view line;
    std::vector<std::string_view> words;
    while (pts.size() < points_ && lines.next(line)) {
      splitWords(line, words);
      if (words.empty()) continue;
      if (words.size() < needed)
        failRead(path_, "line " + std::to_string(lines.number()) + " has " + std::to_string(words.size()) +
                            " values, the fields need " + std::to_string(needed));
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < needed; ++k) {
        double v;
        if (!parseDouble(words[k], v))
          failRead(path_, "line " + std::to_string(lines.number()) + ": " + quoted(words[k]) + " is not a number");
        for (int c = 0; c < 3; ++c)
          if (k == index[c]) p[c] = v;
      }
      pts.push_back(p);
    }
    if (pts.size() < points_) truncated(pts.size());
    return pts;
  }

  std::string_view bytes_;
  const std::string& path_;
  std::size_t line_ = 0;  ///< header line being read, for messages; 0 once past it
  std::vector<Keyword> seen_;
  std::optional<std::vector<std::string_view>> names_, sizes_, types_, counts_;
  std::optional<std::uint64_t> width_, height_, points_given_;
  std::string_view encoding_;
  std::size_t data_start_ = 0, data_line_ = 0;
  std::vector<Field> fields_;
  std::uint64_t point_step_ = 0, points_ = 0;
  std::array<const Field*, 3> xyz_{};
};

}  // namespace

std::vector<Eigen::Vector3d> parsePcd(std::string_view bytes, const std::string& path) {
  return PcdParser(bytes, path).parse();
}

std::vector<Eigen::Vector3d> readPcd(const std::string& path) { return parsePcd(readWholeFile(path), path); }

}  // namespace surfel_nav::detail
