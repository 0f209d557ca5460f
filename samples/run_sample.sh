#!/usr/bin/env bash
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Quick start on Debian 12: installs the build dependencies (only when some are missing), builds
# the standalone build in <repository>/build and runs samples/cpp/refine_homographies on the
# bundled data (samples/data), writing its pictures to <repository>/build/sample-output.
#
# Usage (as root, or as a user with sudo, from any folder):
#   samples/run_sample.sh [sample options, e.g. --scene=neem --folds=5 --seed=1]
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${REPO_ROOT}/build"
OUT_DIR="${BUILD_DIR}/sample-output"
PACKAGES=(build-essential cmake ninja-build ccache libopencv-dev libeigen3-dev libceres-dev
          libgtest-dev)

install_missing_packages() {
    local missing=() pkg
    for pkg in "${PACKAGES[@]}"; do
        if ! dpkg-query -W -f='${Status}' "${pkg}" 2>/dev/null | grep -q "install ok installed"
        then
            missing+=("${pkg}")
        fi
    done
    if [ "${#missing[@]}" -eq 0 ]; then
        echo "All build dependencies are installed."
        return
    fi
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        if ! command -v sudo >/dev/null; then
            echo "error: missing packages ${missing[*]}; run as root to install them" >&2
            exit 1
        fi
        sudo=(sudo)
    fi
    echo "Installing ${missing[*]}"
    "${sudo[@]}" apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        "${missing[@]}"
}

install_missing_packages

cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
cmake --build "${BUILD_DIR}" --target refine_homographies

mkdir -p "${OUT_DIR}"
"${BUILD_DIR}/samples/refine_homographies" --data="${REPO_ROOT}/samples/data" \
    --out="${OUT_DIR}" "$@"
echo "Pictures written to ${OUT_DIR}"
