// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/large_buffer.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace surfel_nav::detail {

void prepareLargeBuffer(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kMinBytes = std::size_t{1} << 20;  // below this, faults cost little
  constexpr std::uintptr_t kPage = 4096;
  if (p == nullptr || bytes < kMinBytes) return;
  // madvise needs page-aligned bounds: only the whole pages inside the buffer are advised.
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  if (e <= b) return;
  void* const start = reinterpret_cast<void*>(b);
  (void)madvise(start, e - b, MADV_HUGEPAGE);  // EINVAL where THP is off: ordinary pages, still correct
#if defined(MADV_POPULATE_WRITE)
  (void)madvise(start, e - b, MADV_POPULATE_WRITE);  // Linux >= 5.14; older kernels refuse, which is fine
#endif
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace surfel_nav::detail
