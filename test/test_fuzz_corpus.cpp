// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Replays the fuzzers' corpora (test/fuzz/corpus/<target>, minimized with libFuzzer's -merge=1)
// through the same decoding and checks as the libFuzzer targets (test/fuzz/fuzz_decode.hpp):
// every input must end in a cv::Exception naming an argument or in a consistent result.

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

class FuzzCorpus : public testing::TestWithParam<int>
{
};

TEST_P(FuzzCorpus, EveryInputIsRejectedOrGivesAConsistentResult)
{
    namespace fs = std::filesystem;
    const mhfuzz::Target target = (mhfuzz::Target)GetParam();
    const fs::path dir = fs::path(MH_FUZZ_CORPUS_DIR) / mhfuzz::targetName(target);
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.is_regular_file())
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty()) << "no inputs in " << dir;
    for (const fs::path& f : files)
    {
        std::ifstream in(f, std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        EXPECT_EQ("", mhfuzz::checkFuzzInput(target, bytes.data(), bytes.size()))
            << f.filename();
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, testing::Range(0, (int)mhfuzz::TARGET_COUNT),
                         [](const testing::TestParamInfo<int>& info) {
                             return std::string(mhfuzz::targetName(info.param));
                         });

} // namespace
