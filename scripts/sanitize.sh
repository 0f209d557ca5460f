#!/usr/bin/env bash
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Builds the standalone C++ build with AddressSanitizer + UndefinedBehaviorSanitizer (gcc,
# -DMH_SANITIZE=ON) in <repository>/build/sanitize and runs the whole GoogleTest suite with ctest.
# Leaks are reported, any UB report aborts the test. Exits non-zero when a test fails or a
# sanitizer reports an error. Run at least once per change to the estimator.
#   scripts/sanitize.sh [extra ctest arguments]
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${REPO_ROOT}/build/sanitize"
source "${REPO_ROOT}/scripts/standalone_env.sh"

# intercept_tls_get_addr=0: up to GCC 13 the runtime's __tls_get_addr interceptor takes a
# dynamic TLS block whose address is 16 mod 4096 for glibc 2.19's layout and records a bogus
# range, and LeakSanitizer's tracer then dies scanning it at exit ("Tracer caught signal 11",
# google/sanitizers#1322). Whether it happens depends on where malloc puts the block: at stop 39
# it hit test_fuzz_corpus's validation target in every run, the test itself passing.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:intercept_tls_get_addr=0${ASAN_OPTIONS:+:${ASAN_OPTIONS}}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:${UBSAN_OPTIONS}}"
if [[ -f "${REPO_ROOT}/test/lsan.supp" ]]; then
    export LSAN_OPTIONS="suppressions=${REPO_ROOT}/test/lsan.supp${LSAN_OPTIONS:+:${LSAN_OPTIONS}}"
fi

echo "== C++ with ASan + UBSan: build in ${BUILD_DIR}"
cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DMH_SANITIZE=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build "${BUILD_DIR}" -j "${MH_JOBS:-2}"
echo "== GoogleTest suite under ASan + UBSan"
ctest --test-dir "${BUILD_DIR}" --output-on-failure -j "${MH_JOBS:-2}" "$@"
echo "All tests passed under ASan + UBSan."
