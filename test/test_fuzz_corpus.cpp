// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Replays the fuzzer's corpus (test/fuzz/corpus, minimized with libFuzzer's -merge=1) through the
// same decoding and checks as the libFuzzer target (test/fuzz/fuzz_decode.hpp): every input
// must end in a cv::Exception or in one finite homography per plane.

#include "fuzz/fuzz_decode.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#ifndef MH_FUZZ_CORPUS_DIR
#error "MH_FUZZ_CORPUS_DIR must name the folder test/fuzz/corpus"
#endif

namespace {

TEST(FuzzCorpus, EveryInputIsRejectedOrGivesFiniteHomographies)
{
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(MH_FUZZ_CORPUS_DIR))
        if (e.is_regular_file())
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty()) << "no inputs in " << MH_FUZZ_CORPUS_DIR;
    for (const fs::path& f : files)
    {
        std::ifstream in(f, std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        EXPECT_EQ("", mhfuzz::checkFuzzInput(bytes.data(), bytes.size())) << f.filename();
    }
}

} // namespace
