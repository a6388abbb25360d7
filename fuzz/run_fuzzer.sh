#!/usr/bin/env bash
# run_fuzzer.sh FUZZER CORPUS WORK [libFuzzer options...]
# Runs FUZZER on the read-only committed CORPUS plus the scratch corpus WORK (where new inputs and crash
# artifacts go), so a run never modifies the source tree. Exits non-zero on any crash, leak, timeout or OOM.
set -euo pipefail
fuzzer=$1 corpus=$2 work=$3
shift 3
# SURFEL_NAV_FUZZ_FRESH=1 (the ctest runs): start from an empty scratch corpus, so the run is repeatable.
if [ "${SURFEL_NAV_FUZZ_FRESH:-0}" = 1 ]; then rm -rf "$work"; fi
mkdir -p "$work/artifacts"
exec "$fuzzer" -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$@" "$work" "$corpus"
