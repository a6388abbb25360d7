// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Canary of the TSan stage: a deliberate data race inside an OpenMP loop, built with the same flags as
// surfel_nav. The test expects ThreadSanitizer to report it, proving that the OpenMP set-up of the stage
// (libomp + Archer, and the libomp entry of tests/sanitizers/tsan.supp) leaves races in OpenMP regions
// visible. A race-free reduction and disjoint writes follow, which must not be reported.
#include <cstdio>
#include <vector>

namespace {
long racyOpenMpSum(const std::vector<int>& v) {
  long sum = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int i = 0; i < static_cast<int>(v.size()); ++i) sum += v[i];  // the race
  return sum;
}
}  // namespace

int main() {
  std::vector<int> v(4096, 1);
  long ok = 0;
#pragma omp parallel for num_threads(2) reduction(+ : ok)
  for (int i = 0; i < static_cast<int>(v.size()); ++i) ok += v[i];
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < static_cast<int>(v.size()); ++i) v[i] += 1;
  std::printf("race-free parts done (%ld)\n", ok);
  std::fflush(stdout);
  std::printf("%ld\n", racyOpenMpSum(v));
  return 0;
}
