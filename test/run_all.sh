#!/usr/bin/env bash
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Runs every test on a fresh Debian 12 machine (as root): installs what is missing, builds the
# standalone C++ build in <repository>/build/cpp and runs its GoogleTest suite with ctest, then
# builds OpenCV's cv2 with this module (scripts/build_cv2.sh, cached outside the clone) and runs
# the Python tests with pytest, and last the C++ suite again under ASan + UBSan
# (scripts/sanitize.sh). Exits non-zero when any step or test fails.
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

echo "== Python: cv2 built with the module, pytest"
"${REPO_ROOT}/scripts/build_cv2.sh"
python3 -m pip show pytest >/dev/null 2>&1 || python3 -m pip install -q pytest
MH_CXX_REFERENCE="${BUILD_DIR}/cxx_reference.yml"
"${BUILD_DIR}/test/write_cxx_reference" "${MH_CXX_REFERENCE}"
cd "${REPO_ROOT}"
MH_CXX_REFERENCE="${MH_CXX_REFERENCE}" PYTHONPATH="${REPO_ROOT}/build/python" \
    python3 -m pytest -q modules/multihomography/misc/python/test

echo "== C++ under AddressSanitizer + UndefinedBehaviorSanitizer"
"${REPO_ROOT}/scripts/sanitize.sh"
echo "All tests passed."
