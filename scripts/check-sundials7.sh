#!/usr/bin/env bash
# Builds ricimaf's IDA layer against SUNDIALS 7.x built from a source tree, and runs the tests that
# use IDA (docs/reliability.md, "SUNDIALS 7"). Not part of .ci/run (CI has no network and no
# SUNDIALS 7 source): run it by hand, or in an optional CI job that provides the source.
#
#   bash scripts/check-sundials7.sh SUNDIALS_SOURCE_DIR [WORK_DIR]
#
# SUNDIALS_SOURCE_DIR: an unpacked SUNDIALS 7 release (e.g. sundials-7.5.0, or
#   `git archive v7.5.0 | tar -x -C DIR` of its repository). Nothing is downloaded.
# WORK_DIR (default build-sundials7/ in the repository, untracked): SUNDIALS' build tree and
#   install prefix, and ricimaf's build tree.
#
# Only what ricimaf needs is built: IDA, the serial N_Vector, the dense matrix and dense linear
# solver (shared libraries, double precision, no examples). Then ricimaf is configured with
# -DSUNDIALS_DIR=<prefix>/lib/cmake/sundials and -DRICIMAF_SUNDIALS_SOURCE_DIR=SUNDIALS_SOURCE_DIR
# (cmake/FindRicimafSundials.cmake: IDA's internal header for the velocity projection, which a
# SUNDIALS 7 install lacks), and test_ida, test_inputs, test_paper_holonomic, test_drive, test_tracking_ida, test_cli
# and test_cli_faults are built and run. Exit status: that of the first step that fails.
set -euo pipefail
if [[ $# -lt 1 || ! -f "$1/CMakeLists.txt" || ! -d "$1/src/ida" ]]; then
  echo "usage: $0 SUNDIALS_SOURCE_DIR [WORK_DIR]  (a SUNDIALS 7 source tree with src/ida)" >&2
  exit 2
fi
src=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$repo/build-sundials7}
mkdir -p "$work"
work=$(cd "$work" && pwd)
jobs=${JOBS:-2}

echo "== SUNDIALS from $src into $work/install" >&2
cmake -S "$src" -B "$work/sundials-build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$work/install" \
  -DBUILD_ARKODE=OFF -DBUILD_CVODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=ON -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
  -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=OFF -DSUNDIALS_PRECISION=double -DSUNDIALS_INDEX_SIZE=64 \
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF \
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF >&2
cmake --build "$work/sundials-build" -j"$jobs" >&2
cmake --install "$work/sundials-build" >&2
version=$(sed -n 's/^#define SUNDIALS_VERSION "\(.*\)"/\1/p' "$work/install/include/sundials/sundials_config.h")
echo "== SUNDIALS $version installed" >&2
case "$version" in
7.*) ;;
*)
  echo "$0: $src is SUNDIALS $version, not 7.x" >&2
  exit 2
  ;;
esac

echo "== ricimaf against SUNDIALS $version" >&2
# The static-archive link of ricimaf-sim would pick Debian's libsundials_*.a (6.4): off here.
cmake -S "$repo" -B "$work/ricimaf-build" -DCMAKE_BUILD_TYPE=Release -DRICIMAF_WERROR=ON \
  -DRICIMAF_STATIC_SIM=OFF -DRICIMAF_BUILD_BENCH=OFF -DRICIMAF_BUILD_EXAMPLES=OFF \
  -DSUNDIALS_DIR="$work/install/lib/cmake/sundials" -DRICIMAF_SUNDIALS_SOURCE_DIR="$src" >&2
grep -q "RICIMAF_SUNDIALS_VERSION:INTERNAL=$version" "$work/ricimaf-build/CMakeCache.txt" || {
  echo "$0: ricimaf did not configure against SUNDIALS $version (see the cmake output)" >&2
  exit 1
}
targets=(test_ida test_inputs test_paper_holonomic test_drive test_tracking_ida test_cli test_cli_faults ricimaf-sim)
cmake --build "$work/ricimaf-build" -j"$jobs" --target "${targets[@]}" >&2
export LD_LIBRARY_PATH="$work/install/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
ldd "$work/ricimaf-build/src/cli/ricimaf-sim" | grep sundials >&2
ctest --test-dir "$work/ricimaf-build" --output-on-failure -R '^(test_ida|test_inputs|test_paper_holonomic|test_drive|test_tracking_ida|test_cli|test_cli_faults)$'
echo "== ricimaf's IDA tests pass against SUNDIALS $version" >&2
