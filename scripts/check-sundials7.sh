#!/usr/bin/env bash
# Opt-in check of the CVODE backend against SUNDIALS 7 (not part of CI; nothing is downloaded).
#
#   scripts/check-sundials7.sh [SUNDIALS_SOURCE_DIR]
#
# SUNDIALS_SOURCE_DIR (or $SECTAN_SUNDIALS7_SOURCE) is an unpacked SUNDIALS 7.x source tree, the
# folder holding SUNDIALS' top-level CMakeLists.txt (see docs/containment.md, "SUNDIALS 6 and 7",
# for where to find one offline). The script
#   1. builds CVODE, nvecserial, sunmatrixdense and sunlinsoldense (shared, no examples; SUNDIALS
#      always adds its other small matrix/linear/nonlinear solver modules) and installs them into
#      $SECTAN_SUNDIALS7_PREFIX (default /tmp/sundials7);
#   2. configures sectan against that prefix (CMAKE_PREFIX_PATH, Debug, SECTAN_WERROR=ON) in
#      $SECTAN_SUNDIALS7_BUILD (default build/sundials7) and checks that sectan::cvode picked up
#      SUNDIALS 7;
#   3. builds the tests of the ctest label cvode and the self-containment check of the CVODE
#      headers, and runs `ctest -L cvode -LE property-long` and the package tests (install, then
#      find_package(sectan COMPONENTS cvode) in a consumer, which must find the same SUNDIALS 7).
# Environment: SECTAN_SUNDIALS7_JOBS (default 1) build jobs; SECTAN_CONTAINMENT_COUNT (default
# 10000) problems in the containment campaign.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

src="${1:-${SECTAN_SUNDIALS7_SOURCE:-}}"
prefix="${SECTAN_SUNDIALS7_PREFIX:-/tmp/sundials7}"
build="${SECTAN_SUNDIALS7_BUILD:-build/sundials7}"
jobs="${SECTAN_SUNDIALS7_JOBS:-1}"
count="${SECTAN_CONTAINMENT_COUNT:-10000}"

fail() {
    echo "check-sundials7: $*" >&2
    exit 1
}

[[ -n "$src" ]] || fail "give the SUNDIALS 7 source folder as argument or in SECTAN_SUNDIALS7_SOURCE"
[[ -f "$src/CMakeLists.txt" && -f "$src/src/cvode/cvode.c" ]] ||
    fail "$src is not a SUNDIALS source tree (no CMakeLists.txt and src/cvode/cvode.c)"
major=$(sed -n 's/^ *set(PACKAGE_VERSION_MAJOR "\([0-9]*\)").*/\1/p' "$src/CMakeLists.txt")
minor=$(sed -n 's/^ *set(PACKAGE_VERSION_MINOR "\([0-9]*\)").*/\1/p' "$src/CMakeLists.txt")
patch=$(sed -n 's/^ *set(PACKAGE_VERSION_PATCH "\([0-9]*\)").*/\1/p' "$src/CMakeLists.txt")
[[ -n "$major" ]] || fail "cannot read PACKAGE_VERSION_MAJOR from $src/CMakeLists.txt"
((major >= 7)) || fail "$src is SUNDIALS $major.$minor.$patch, not 7.x"
version="$major.$minor.$patch"
echo "== SUNDIALS $version from $src"

# The folders this script starts afresh; it refuses to delete one that it did not create.
sbuild="$prefix-build"
for dir in "$sbuild" "$prefix" "$build"; do
    if [[ -e "$dir" && ! -e "$dir/.sectan-check-sundials7" ]] && [[ -n "$(ls -A "$dir" 2>/dev/null)" ]]; then
        fail "$dir exists and was not made by this script; remove it or choose another folder"
    fi
done
fresh_dir() {
    local dir="$1"
    rm -rf "$dir"
    mkdir -p "$dir"
    touch "$dir/.sectan-check-sundials7"
}

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)

# --- 1. SUNDIALS -------------------------------------------------------------------------------
fresh_dir "$sbuild"
fresh_dir "$prefix"
cmake -S "$src" -B "$sbuild" "${generator[@]}" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
    -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=OFF \
    -DBUILD_CVODE=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
    -DBUILD_NVECTOR_MANYVECTOR=OFF -DBUILD_NVECTOR_OPENMP=OFF -DBUILD_NVECTOR_PTHREADS=OFF \
    -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DBUILD_BENCHMARKS=OFF \
    -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF \
    -DSUNDIALS_ENABLE_ERROR_CHECKS=ON
cmake --build "$sbuild" -j"$jobs"
cmake --install "$sbuild"
for lib in cvode nvecserial sunmatrixdense sunlinsoldense; do
    compgen -G "$prefix/lib*/libsundials_$lib.so" >/dev/null || fail "libsundials_$lib.so not installed in $prefix"
done

# --- 2. sectan against it ----------------------------------------------------------------------
fresh_dir "$build"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
cmake -S . -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_PREFIX_PATH="$prefix" \
    -DSECTAN_WERROR=ON -DSECTAN_HEADER_CHECK=ON -DSECTAN_BUILD_TOOLS=OFF -DSECTAN_BUILD_BENCHMARKS=OFF \
    -DSECTAN_BUILD_EXAMPLES=OFF -DSECTAN_CONTAINMENT_COUNT="$count" | tee "$log"
grep -q "sectan::cvode enabled (SUNDIALS $version)" "$log" ||
    fail "sectan::cvode was not configured with SUNDIALS $version (see the configure output above)"

# --- 3. build and run --------------------------------------------------------------------------
mapfile -t tests < <(ctest --test-dir "$build" -N -L cvode | sed -n 's/^ *Test *#[0-9]*: *//p')
((${#tests[@]} > 0)) || fail "no tests with the label cvode"
cmake --build "$build" -j"$jobs" --target "${tests[@]}" sectan_header_check_cvode
ctest --test-dir "$build" -L cvode -LE property-long --output-on-failure
ctest --test-dir "$build" -L package --output-on-failure
echo "== sectan's CVODE backend builds and passes with SUNDIALS $version ($prefix)"
