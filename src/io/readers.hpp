// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Our own PCD and PLY readers (PCL's segfault on malformed files). Each reads the whole file into memory and
// parses it with bounds checked at every step: any malformed, truncated or hostile input gives an IoError
// "cannot read 'PATH': reason", never a crash, an out-of-bounds read or an allocation the file cannot justify.

#include <Eigen/Core>

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <sys/stat.h>
#include <vector>

#include "surfel_nav/errors.hpp"

namespace surfel_nav::detail {

/// x, y, z of every point of a PCD file (v0.5 to v0.7; DATA ascii, binary or binary_compressed). @throws IoError.
std::vector<Eigen::Vector3d> readPcd(const std::string& path);

/// x, y, z of element 'vertex' of a PLY file (ascii, binary_little_endian or binary_big_endian). @throws IoError.
std::vector<Eigen::Vector3d> readPly(const std::string& path);

/// The same on file contents already in memory; `path` only names the file in messages (fuzzing entry points).
std::vector<Eigen::Vector3d> parsePcd(std::string_view bytes, const std::string& path);
std::vector<Eigen::Vector3d> parsePly(std::string_view bytes, const std::string& path);

// ---- Helpers shared by both readers -------------------------------------------------------------------------

inline constexpr std::uint64_t kMaxCloudFileBytes = std::uint64_t{8} << 30;  // 8 GiB

[[noreturn]] inline void failRead(const std::string& path, const std::string& reason) {
  throw IoError("cannot read '" + path + "': " + reason);
}

/// The whole content of `path`; refuses a file larger than kMaxCloudFileBytes. @throws IoError.
inline std::string readWholeFile(const std::string& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) failRead(path, std::strerror(errno));
  struct stat st {};
  const bool regular = ::fstat(::fileno(file.get()), &st) == 0 && S_ISREG(st.st_mode);
  const std::uint64_t expected = regular && st.st_size > 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
  if (expected > kMaxCloudFileBytes) failRead(path, "the file is larger than 8 GiB");
  std::string bytes(static_cast<std::size_t>(expected), '\0');
  bytes.resize(std::fread(bytes.data(), 1, bytes.size(), file.get()));
  char chunk[1 << 16];  // the rest, if the file grew or is not a regular file
  for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, file.get())) > 0;) {
    if (bytes.size() + n > kMaxCloudFileBytes) failRead(path, "the file is larger than 8 GiB");
    bytes.append(chunk, n);
  }
  if (std::ferror(file.get())) failRead(path, std::strerror(errno));
  return bytes;
}

/// `text` in quotes, safe for a one-line message: at most 40 characters, bytes outside printable ASCII as '?'.
inline std::string quoted(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  return out + (text.size() > kMax ? "...'" : "'");
}

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// The whitespace-separated words of one line, into `words` (cleared first; its capacity is reused).
inline void splitWords(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
}

/// A whole token as a decimal unsigned integer: no sign, no trailing characters, no overflow.
inline bool parseUnsigned(std::string_view token, std::uint64_t& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return !token.empty() && ec == std::errc() && ptr == end;
}

/// A whole token as a number (decimal, exponent, "nan", "inf"; an optional leading '+').
inline bool parseDouble(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value, std::chars_format::general);
  return !token.empty() && ec == std::errc() && ptr == end;
}

/// out = a * b, or false when that overflows 64 bits.
inline bool multiplyFits(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return false;
  out = a * b;
  return true;
}

/// Successive lines of `text` from byte `pos`, without their '\n'; counts line numbers (the first is `first`).
class Lines {
public:
  explicit Lines(std::string_view text, std::size_t pos = 0, std::size_t first = 1)
      : text_(text), pos_(pos), number_(first - 1) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++number_;
    return true;
  }
  std::size_t pos() const { return pos_; }        ///< byte just after the last line returned
  std::size_t number() const { return number_; }  ///< number of the last line returned

private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_;
};

}  // namespace surfel_nav::detail
