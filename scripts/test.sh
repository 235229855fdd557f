#!/usr/bin/env bash
# The whole test suite, from a fresh clone on a fresh Debian 12 machine:
# installs what is missing, builds, runs the libFuzzer check of the case loader, then every CTest.
#   scripts/test.sh                 # everything
#   CTEST_ARGS="-L unit" scripts/test.sh   # a subset (labels: unit, cli, mpi, validation, fuzz)
#   FUZZ=0 scripts/test.sh          # skip the fuzz build and run
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

scripts/install-deps.sh
start=$(date +%s)

if [ "${FUZZ:-1}" != "0" ]; then
  echo "== fuzz build (clang, libFuzzer + ASan/UBSan) =="
  cmake -S "$root" -B "$root/build-fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DFREEFLIGHT_FUZZ=ON -DFREEFLIGHT_TESTS=OFF -DFREEFLIGHT_BENCH=OFF >/dev/null
  cmake --build "$root/build-fuzz" --target fuzz_case_loader fuzz_snapshot_reader -j "$(nproc)"
  (cd "$root/build-fuzz" && ctest --output-on-failure)
fi

echo "== build (Release) =="
scripts/build.sh
echo "== tests =="
cd "$root/build"
# shellcheck disable=SC2086
ctest --output-on-failure -j "$(nproc)" ${CTEST_ARGS:-}
echo "test.sh: finished in $(( $(date +%s) - start )) s"
