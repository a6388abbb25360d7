// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstddef>
#include <vector>

namespace surfel_nav::detail {

/// Asks the kernel to map [p, p + bytes) now, in one system call, instead of taking a page fault on the first
/// write of every 4 KiB page (Linux >= 5.14: madvise MADV_POPULATE_WRITE; elsewhere, and for buffers under
/// 1 MiB, nothing). Only an optimisation: the memory's contents and the program's results do not change, and
/// a refusal by the kernel is ignored.
void prepareLargeBuffer(void* p, std::size_t bytes);

/// Reserves room for n elements in v and prepares it with prepareLargeBuffer(), for the big arrays a build
/// writes once in full (points, surfels, grids). On virtual machines a page fault can cost microseconds.
template <class T>
void reserveLarge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  prepareLargeBuffer(v.data(), v.capacity() * sizeof(T));
}

}  // namespace surfel_nav::detail
