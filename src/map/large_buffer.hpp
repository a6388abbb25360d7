// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstddef>
#include <vector>

namespace surfel_nav::detail {

/// Maps [p, p + bytes) now, on the threads of the OpenMP team (the build's num_threads), instead of one page
/// fault on the first write of every 4 KiB page in whatever serial code writes it first (Linux >= 5.14:
/// madvise MADV_POPULATE_WRITE, then one read of each page; elsewhere, and for buffers under 1 MiB, nothing).
/// On this project's VMs the guest's populate does not spare the hypervisor its own fault on the first user
/// access of a page (~4 us): the read takes that one too, in parallel. Only an optimisation: nothing is
/// written, the memory's contents and the program's results do not change, a refusal by the kernel is ignored.
void prepareLargeBuffer(void* p, std::size_t bytes);

/// Reserves room for n elements in v and prepares it with prepareLargeBuffer(), for the big arrays a build
/// writes once in full (points, surfels, grids). On virtual machines a page fault can cost microseconds.
template <class T>
void reserveLarge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  prepareLargeBuffer(v.data(), v.capacity() * sizeof(T));
}

}  // namespace surfel_nav::detail
