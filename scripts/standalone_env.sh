# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
#
# Sourced by test/run_all.sh and samples/run_sample.sh: installs what the standalone C++ build
# needs (when missing) and points ccache at the cache folder outside the clone, with paths
# relative to the clone so that every clone shares the cached objects. Expects REPO_ROOT.

"${REPO_ROOT}/scripts/apt_install.sh" build-essential cmake ninja-build ccache libopencv-dev \
    libeigen3-dev libceres-dev libgtest-dev
export CCACHE_DIR="${MULTIHOMOGRAPHY_CACHE:-$HOME/.cache/multihomography}/ccache"
export CCACHE_BASEDIR="${REPO_ROOT}"
export CCACHE_NOHASHDIR=1
