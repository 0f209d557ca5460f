#!/usr/bin/env bash
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Quick start on Debian 12: installs the build dependencies (only when some are missing), builds
# the standalone build in <repository>/build/cpp and runs samples/cpp/refine_homographies on the
# bundled data (samples/data), then samples/cpp/discover_planes (SIFT matches of the AdelaideRMF
# neem images -> cv::findMultipleHomographies), writing the pictures to
# <repository>/build/sample-output. The options go to refine_homographies.
#
# Usage (as root, or as a user with sudo, from any folder):
#   samples/run_sample.sh [sample options, e.g. --scene=neem --folds=5 --seed=1]
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${REPO_ROOT}/build/cpp"
OUT_DIR="${REPO_ROOT}/build/sample-output"
source "${REPO_ROOT}/scripts/standalone_env.sh"

cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build "${BUILD_DIR}" --target refine_homographies discover_planes

mkdir -p "${OUT_DIR}"
"${BUILD_DIR}/samples/refine_homographies" --data="${REPO_ROOT}/samples/data" \
    --out="${OUT_DIR}" "$@"
echo
echo "== From raw matches: SIFT -> cv::findMultipleHomographies (AdelaideRMF neem images)"
"${BUILD_DIR}/samples/discover_planes" --data="${REPO_ROOT}/samples/data" --out="${OUT_DIR}"
echo "Pictures written to ${OUT_DIR}"
