// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// libFuzzer target, one binary per mhfuzz::Target (MH_FUZZ_TARGET, test/fuzz/CMakeLists.txt):
// arbitrary bytes decoded (fuzz_decode.hpp) into a call of cv::refineHomographies or
// cv::findMultipleHomographies. A cv::Exception naming an argument is a documented rejection;
// any other exception, a non-finite result or an inconsistent output aborts.

#include "fuzz_decode.hpp"

#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <cstdlib>

#ifndef MH_FUZZ_TARGET
#error "MH_FUZZ_TARGET must be one of mhfuzz::Target"
#endif

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    cv::setNumThreads(0);  // one thread: libFuzzer's own parallelism is -jobs/-workers
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const mhfuzz::Target target = mhfuzz::MH_FUZZ_TARGET;
    const std::string failure = mhfuzz::checkFuzzInput(target, data, size);
    if (!failure.empty())
    {
        std::fprintf(stderr, "fuzz_%s: %s\n", mhfuzz::targetName(target), failure.c_str());
        std::abort();
    }
    return 0;
}
