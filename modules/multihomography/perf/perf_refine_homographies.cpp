// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Performance of cv::refineHomographies (every method at 3 x 20, 10 x 100 and 100 x 20 points)
// and of cv::findMultipleHomographies on a bundled AdelaideRMF scene. Figures only: the ratios
// to findHomography that the targets are stated in are printed by samples/cpp/perf_refine.

#include "perf_precomp.hpp"
#include "perf_scene.hpp"

#ifndef MH_DATA_DIR
#error "MH_DATA_DIR must name the samples/data folder"
#endif

namespace opencv_test {
namespace {

CV_ENUM(RefineMethod, REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_RANK4,
        REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML)

// (planes, points per plane)
typedef tuple<RefineMethod, tuple<int, int>> MethodAndSize;
typedef perf::TestBaseWithParam<MethodAndSize> RefineHomographiesPerf;

PERF_TEST_P(RefineHomographiesPerf, refineHomographies,
            testing::Combine(RefineMethod::all(),
                             testing::Values(make_tuple(3, 20), make_tuple(10, 100),
                                             make_tuple(100, 20))))
{
    const int method = get<0>(GetParam());
    const int planes = get<0>(get<1>(GetParam())), points = get<1>(get<1>(GetParam()));
    if (method == REFINE_HOMOGRAPHIES_RANK4 && planes < 5)
        throw SkipTestException("RANK4 needs at least 5 planes");
    const multihomography_perf::Scene sc = multihomography_perf::makeScene(planes, points, 1);
    RefineHomographiesParams params;
    params.method = method;
    std::vector<Mat> H;

    TEST_CYCLE() refineHomographies(sc.src, sc.dst, H, params);

    ASSERT_EQ((size_t)planes, H.size());
    SANITY_CHECK_NOTHING();
}

typedef perf::TestBaseWithParam<std::string> FindMultipleHomographiesPerf;

PERF_TEST_P(FindMultipleHomographiesPerf, findMultipleHomographies,
            testing::Values(std::string("neem"), std::string("bonhall")))
{
    FileStorage fs(std::string(MH_DATA_DIR) + "/adelaidermf/" + GetParam() + ".yml",
                   FileStorage::READ);
    ASSERT_TRUE(fs.isOpened()) << GetParam();
    Mat src, dst;
    fs["src"] >> src;
    fs["dst"] >> dst;
    std::vector<Mat> H;
    Mat labels;
    int planes = 0;

    TEST_CYCLE() planes = findMultipleHomographies(src, dst, H, labels);

    ASSERT_GT(planes, 0);
    SANITY_CHECK_NOTHING();
}

} // namespace
} // namespace opencv_test
