#!/usr/bin/env bash
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Runs every test on a fresh Debian 12 machine (as root): installs what is missing, builds the
# standalone C++ build against Debian's OpenCV 4.6 in <repository>/build/cpp and runs its
# GoogleTest suite with ctest; then builds OpenCV 5.1 with this module (scripts/build_cv2.sh,
# cached outside the clone) and runs the same C++ tests as opencv_test_multihomography, the perf
# tests once, and the Python tests against its cv2 with pytest; last the standalone suite again
# under ASan + UBSan (scripts/sanitize.sh). Exits non-zero when any step or test fails.
#   test/run_all.sh
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${REPO_ROOT}/build/cpp"
source "${REPO_ROOT}/scripts/standalone_env.sh"

echo "== C++: standalone build and GoogleTest suite"
cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build "${BUILD_DIR}"
ctest --test-dir "${BUILD_DIR}" --output-on-failure

echo "== OpenCV 5 build with the module: cv2, opencv_test_multihomography, opencv_perf_multihomography"
"${REPO_ROOT}/scripts/build_cv2.sh"
OPENCV_BIN="${REPO_ROOT}/build/opencv/bin"

echo "== C++: opencv_test_multihomography (OpenCV's test framework, the same test sources)"
"${OPENCV_BIN}/opencv_test_multihomography"

echo "== C++: opencv_perf_multihomography, one sample per test (that it runs; figures are not checked)"
"${OPENCV_BIN}/opencv_perf_multihomography" --perf_min_samples=1 --perf_force_samples=1

echo "== Python: cv2 from the OpenCV build, pytest"
MH_CXX_REFERENCE="${BUILD_DIR}/cxx_reference.yml"
"${BUILD_DIR}/test/write_cxx_reference" "${MH_CXX_REFERENCE}"
cd "${REPO_ROOT}"
# tests_common (NewOpenCVTests) comes from OpenCV's source tree, as for OpenCV's own runner.
MH_CXX_REFERENCE="${MH_CXX_REFERENCE}" \
    PYTHONPATH="${REPO_ROOT}/build/python:${REPO_ROOT}/build/opencv-src/modules/python/test" \
    "${PYTHON:-python3}" -m pytest -q modules/multihomography/misc/python/test

echo "== C++ under AddressSanitizer + UndefinedBehaviorSanitizer"
"${REPO_ROOT}/scripts/sanitize.sh"
echo "All tests passed."
