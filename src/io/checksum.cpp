// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "io/checksum.hpp"

#include <cstring>

namespace surfel_nav {
namespace detail {
namespace {

constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ull, kP2 = 0xC2B2AE3D27D4EB4Full, kP3 = 0x165667B19E3779F9ull,
                        kP4 = 0x85EBCA77C2B2AE63ull, kP5 = 0x27D4EB2F165667C5ull;

inline std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
inline std::uint64_t read64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);  // little endian: the format's byte order
  return v;
}
inline std::uint32_t read32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
inline std::uint64_t round(std::uint64_t acc, std::uint64_t lane) { return rotl(acc + lane * kP2, 31) * kP1; }
inline std::uint64_t merge(std::uint64_t h, std::uint64_t acc) { return (h ^ round(0, acc)) * kP1 + kP4; }

/// The four accumulators over the whole stripes of p[0, n); returns the bytes consumed.
std::size_t stripes(std::uint64_t* acc, const unsigned char* p, std::size_t n) {
  std::uint64_t a0 = acc[0], a1 = acc[1], a2 = acc[2], a3 = acc[3];
  std::size_t k = 0;
  for (; k + 32 <= n; k += 32) {
    a0 = round(a0, read64(p + k));
    a1 = round(a1, read64(p + k + 8));
    a2 = round(a2, read64(p + k + 16));
    a3 = round(a3, read64(p + k + 24));
  }
  acc[0] = a0, acc[1] = a1, acc[2] = a2, acc[3] = a3;
  return k;
}

}  // namespace

void Xxh64::update(const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  total_ += n;
  if (carried_ + n < 32) {
    std::memcpy(carry_ + carried_, p, n);
    carried_ += n;
    return;
  }
  if (carried_ > 0) {  // complete the carried stripe
    const std::size_t fill = 32 - carried_;
    std::memcpy(carry_ + carried_, p, fill);
    stripes(acc_, carry_, 32);
    p += fill;
    n -= fill;
    carried_ = 0;
  }
  const std::size_t done = stripes(acc_, p, n);
  carried_ = n - done;
  std::memcpy(carry_, p + done, carried_);
}

std::uint64_t Xxh64::digest() const {
  std::uint64_t h;
  if (total_ >= 32) {
    h = rotl(acc_[0], 1) + rotl(acc_[1], 7) + rotl(acc_[2], 12) + rotl(acc_[3], 18);
    for (const std::uint64_t a : acc_) h = merge(h, a);
  } else {
    h = kP5;  // seed 0
  }
  h += total_;
  const unsigned char* p = carry_;
  std::size_t n = carried_;
  for (; n >= 8; p += 8, n -= 8) h = rotl(h ^ round(0, read64(p)), 27) * kP1 + kP4;
  if (n >= 4) {
    h = rotl(h ^ (std::uint64_t{read32(p)} * kP1), 23) * kP2 + kP3;
    p += 4;
    n -= 4;
  }
  for (; n > 0; ++p, --n) h = rotl(h ^ (*p * kP5), 11) * kP1;
  h ^= h >> 33;
  h *= kP2;
  h ^= h >> 29;
  h *= kP3;
  h ^= h >> 32;
  return h;
}

std::uint64_t xxh64(const void* data, std::size_t n) {
  Xxh64 h;
  h.update(data, n);
  return h.digest();
}

std::uint64_t fnv1a64(const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::uint64_t mapFileChecksum(std::uint32_t version, const void* data, std::size_t n) {
  return version == 2 ? fnv1a64(data, n) : xxh64(data, n);
}

}  // namespace detail
}  // namespace surfel_nav
