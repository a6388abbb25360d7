// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The saved map's checksums: XXH64 (seed 0), as the xxHash specification defines it, since format version 3;
// FNV-1a 64 before.
#pragma once

#include <cstddef>
#include <cstdint>

#include "surfel_nav/map/export.hpp"

namespace surfel_nav {
namespace detail {

/// @brief XXH64 with seed 0, fed piece by piece: the digest of any split of the bytes equals that of the whole.
/// Four independent multiply chains over 32-byte stripes: 1.15 ms for the bridge demo's 22 MB map file, where
/// the byte-serial FNV-1a of format version 2 (a multiply's latency a byte) takes 24.6 ms.
class SURFEL_NAV_CORE_EXPORT Xxh64 {
public:
  void update(const void* data, std::size_t n);
  std::uint64_t digest() const;

private:
  std::uint64_t acc_[4] = {0x9E3779B185EBCA87ull + 0xC2B2AE3D27D4EB4Full, 0xC2B2AE3D27D4EB4Full, 0,
                           0 - 0x9E3779B185EBCA87ull};
  unsigned char carry_[32] = {};  // bytes short of a stripe
  std::size_t carried_ = 0;
  std::uint64_t total_ = 0;
};

/// XXH64 (seed 0) of data[0, n).
SURFEL_NAV_CORE_EXPORT std::uint64_t xxh64(const void* data, std::size_t n);

/// FNV-1a 64 of data[0, n): the checksum of format version 2 (still read).
SURFEL_NAV_CORE_EXPORT std::uint64_t fnv1a64(const void* data, std::size_t n);

/// The checksum a saved map of format `version` ends in, of data[0, n): FNV-1a 64 in version 2, XXH64 from
/// version 3 on. What loadMap checks, and what the fuzzer forges.
SURFEL_NAV_CORE_EXPORT std::uint64_t mapFileChecksum(std::uint32_t version, const void* data, std::size_t n);

}  // namespace detail
}  // namespace surfel_nav
