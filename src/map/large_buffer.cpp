// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/large_buffer.hpp"

#include <algorithm>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace surfel_nav::detail {

void prepareLargeBuffer(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::size_t kMinBytes = std::size_t{1} << 20;  // below this, faults cost little
  constexpr std::uintptr_t kPage = 4096;
  if (p == nullptr || bytes < kMinBytes) return;
  // madvise needs page-aligned bounds: only the whole pages inside the buffer are advised.
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  if (e <= b) return;
  // Ordinary pages, not MADV_HUGEPAGE: a huge page needs a free 2 MiB block, and under a balloon driver's
  // free page reporting those are the blocks the host has taken back. Here a fresh process populated 400 MB
  // in 1.1-1.4 s as huge pages and 0.17-0.22 s as 4 KiB pages; a 10 M-point build went from 3.1-3.7 s to
  // 2.0-2.4 s, and the queries on the map did not measurably change.
  // Chunks of 64 pages over the team: a fresh 64 MB buffer then written once took 82-85 ms populated in one
  // call, 45-47 ms on two threads populated and read chunk by chunk, 72-75 ms so on one thread.
  constexpr std::uintptr_t kChunk = 64 * kPage;
  const std::int64_t chunks = static_cast<std::int64_t>((e - b + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static)
  for (std::int64_t c = 0; c < chunks; ++c) {
    const std::uintptr_t cb = b + static_cast<std::uintptr_t>(c) * kChunk, ce = std::min(e, cb + kChunk);
    (void)madvise(reinterpret_cast<void*>(cb), ce - cb, MADV_POPULATE_WRITE);  // Linux >= 5.14; else refused: fine
    // One read a page (unsigned char: any bytes may be read, even those no object holds yet).
    const volatile unsigned char* q = reinterpret_cast<const volatile unsigned char*>(cb);
    for (std::uintptr_t k = 0; k < ce - cb; k += kPage) (void)q[k];
  }
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace surfel_nav::detail
