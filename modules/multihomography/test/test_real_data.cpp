// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Real data (bundled AdelaideRMF and Merton College I copies): the refinement against the DLT.

#include "test_precomp.hpp"

// cv::refineHomographies on the bundled real data (samples/data, see its README.md): Merton
// College I, whose true homographies are known, and the labelled planes of AdelaideRMF.

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>

#include "test_common.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#ifndef MH_DATA_DIR
#error "MH_DATA_DIR must name the samples/data folder"
#endif

namespace opencv_test {
namespace {

using namespace cv;
using namespace mhtest;

//! Error index (20) of H against the true homography: the measured view-1 corners x and
//! x' = H_true x as the noise-free correspondences.
double errorIndexAgainstTruth(const Mat& H, const Mat& Htrue, const Mat& src)
{
    Mat dst;
    perspectiveTransform(src.reshape(2), dst, Htrue);
    return multihomography::homographyErrorIndex(H, src, dst.reshape(1));
}

bool allFinite(const std::vector<Mat>& H, size_t n)
{
    if (H.size() != n)
        return false;
    for (const Mat& h : H)
        if (h.size() != Size(3, 3) || h.type() != CV_64F || !checkRange(h))
            return false;
    return true;
}

RefineHomographiesParams withMethod(int method)
{
    RefineHomographiesParams p;
    p.method = method;
    return p;
}

std::string join(const std::vector<double>& v, const char* fmt)
{
    std::string s;
    for (double x : v)
        s += (s.empty() ? "" : " ") + cv::format(fmt, x);
    return s;
}

//! The measured corners of Merton College I's 6 planes and their true homographies.
void loadMerton(std::vector<Mat>& src, std::vector<Mat>& dst, std::vector<Mat>& truth)
{
    FileStorage fs(std::string(MH_DATA_DIR) + "/merton1/merton1.yml", FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    const int n = (int)fs["numPlanes"];
    ASSERT_EQ(6, n);
    src.resize(n);
    dst.resize(n);
    truth.resize(n);
    for (int k = 0; k < n; k++)
    {
        fs[cv::format("src_%d", k + 1)] >> src[k];
        fs[cv::format("dst_%d", k + 1)] >> dst[k];
        fs[cv::format("H_%d", k + 1)] >> truth[k];
        ASSERT_EQ(src[k].rows, dst[k].rows);
        ASSERT_EQ(Size(3, 3), truth[k].size());
    }
}

TEST(MultiHomography_RealData, merton1_subspace_beats_dlt)
{
    std::vector<Mat> src, dst, truth;
    ASSERT_NO_FATAL_FAILURE(loadMerton(src, dst, truth));
    const int n = (int)src.size();
    std::vector<Mat> Hd, Hs;
    RefineHomographiesReport rd, rs;
    const double rmsD = refineHomographies(src, dst, Hd, rd, withMethod(REFINE_HOMOGRAPHIES_DLT));
    const double rmsS = refineHomographies(src, dst, Hs, rs);
    ASSERT_TRUE(allFinite(Hd, n));
    ASSERT_TRUE(allFinite(Hs, n));
    EXPECT_NEAR(rmsD, rmsSymmetricTransfer(src, dst, Hd), 1e-9 * rmsD);
    EXPECT_NEAR(rmsS, rmsSymmetricTransfer(src, dst, Hs), 1e-9 * rmsS);

    double totalD = 0, totalS = 0;
    std::printf("[merton1] error index (20) against the true H, x' = H_true x:\n");
    std::printf("[merton1] plane points      DLT  SUBSPACE  planeConsistency\n");
    for (int k = 0; k < n; k++)
    {
        const double ed = errorIndexAgainstTruth(Hd[k], truth[k], src[k]);
        const double es = errorIndexAgainstTruth(Hs[k], truth[k], src[k]);
        totalD += ed;
        totalS += es;
        std::printf("[merton1] %5d %6d %8.4f %9.4f %12.2f\n", k + 1, src[k].rows, ed, es,
                    rs.planeConsistency.empty() ? -1.0 : rs.planeConsistency[k]);
    }
    std::printf("[merton1] total %12.4f %9.4f   RMS on the corners: DLT %.4f, SUBSPACE %.4f; "
                "status %d (%s)\n", totalD, totalS, rmsD, rmsS, rs.status, rs.message.c_str());
    EXPECT_EQ(0, rs.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY);
    EXPECT_LT(totalS, totalD);
}

struct AdelaideScene
{
    std::string name;
    std::vector<Mat> src, dst, masks;  //!< per labelled plane, masks from RANSAC
};

//! The labelled planes of one AdelaideRMF scene, each with its cv::findHomography RANSAC mask
//! (3 px); planes whose RANSAC fails are left out.
AdelaideScene loadAdelaide(const std::string& path)
{
    FileStorage fs(path, FileStorage::READ);
    CV_Assert(fs.isOpened());
    AdelaideScene sc;
    sc.name = path.substr(path.find_last_of('/') + 1);
    sc.name = sc.name.substr(0, sc.name.size() - 4);
    Mat src, dst, labels;
    fs["src"] >> src;
    fs["dst"] >> dst;
    fs["labels"] >> labels;
    const int n = (int)fs["numPlanes"];
    CV_Assert(src.rows == dst.rows && labels.total() == (size_t)src.rows);
    for (int k = 1; k <= n; k++)
    {
        Mat s, d;
        for (int j = 0; j < src.rows; j++)
            if (labels.at<int>(j) == k)
            {
                s.push_back(src.row(j));
                d.push_back(dst.row(j));
            }
        if (s.rows < 4)
            continue;
        theRNG().state = 0x5eed + k;
        Mat mask;
        const Mat H = findHomography(s, d, RANSAC, 3.0, mask);
        if (H.empty() || countNonZero(mask) < 4)
            continue;
        sc.src.push_back(s);
        sc.dst.push_back(d);
        sc.masks.push_back(mask);
    }
    return sc;
}

TEST(MultiHomography_RealData, adelaidermf_with_ransac_masks)
{
    std::vector<String> files;
    glob(std::string(MH_DATA_DIR) + "/adelaidermf/*.yml", files);
    ASSERT_EQ(17u, files.size());
    int tested = 0;
    std::printf("[adelaidermf] scene          planes inliers  RMS DLT  RMS SUBSPACE  status  "
                "planeConsistency\n");
    for (const String& file : files)
    {
        const AdelaideScene sc = loadAdelaide(file);
        if (sc.src.size() < 2)
            continue;
        SCOPED_TRACE(sc.name);
        tested++;
        const size_t n = sc.src.size();
        std::vector<Mat> Hd, Hs;
        RefineHomographiesReport rd, rs;
        double rmsD = 0, rmsS = 0;
        ASSERT_NO_THROW(rmsD = refineHomographies(sc.src, sc.dst, Hd, rd,
                                                  withMethod(REFINE_HOMOGRAPHIES_DLT), sc.masks));
        ASSERT_NO_THROW(rmsS = refineHomographies(sc.src, sc.dst, Hs, rs,
                                                  RefineHomographiesParams(), sc.masks));
        EXPECT_TRUE(allFinite(Hd, n));
        ASSERT_TRUE(allFinite(Hs, n));
        ASSERT_TRUE(std::isfinite(rmsS));
        EXPECT_NEAR(rmsS, rmsSymmetricTransfer(sc.src, sc.dst, Hs, sc.masks), 1e-9 * rmsS);
        EXPECT_NEAR(rmsD, rmsSymmetricTransfer(sc.src, sc.dst, Hd, sc.masks), 1e-9 * rmsD);
        int inliers = 0;
        for (const Mat& m : sc.masks)
            inliers += countNonZero(m);
        std::printf("[adelaidermf] %-15s %5d %7d %8.4f %13.4f %7d  %s\n", sc.name.c_str(), (int)n,
                    inliers, rmsD, rmsS, rs.status, join(rs.planeConsistency, "%.1f").c_str());
    }
    // Every scene with two labelled planes or more (14 of the 17).
    EXPECT_EQ(14, tested);
}

// The model test of BUNDLE on real data. Merton College I's planes were segmented in 3D and
// its joint estimate is closer to the true homographies than the DLT (above): the test keeps
// it. AdelaideRMF's bonhall (hand-labelled facades with relief) is where the joint estimate
// predicts held-out points worse than the DLT (doc/experiments.md): the test rejects it, and
// independentIfRejected then returns exactly the DLT homographies.
TEST(MultiHomography_RealData, model_test_keeps_merton1_rejects_bonhall)
{
    RefineHomographiesParams p = withMethod(REFINE_HOMOGRAPHIES_BUNDLE);
    std::vector<Mat> src, dst, truth, H;
    ASSERT_NO_FATAL_FAILURE(loadMerton(src, dst, truth));
    RefineHomographiesReport r;
    refineHomographies(src, dst, H, r, p);
    std::printf("[model test] merton1 BUNDLE: T = %.1f on %d dof, p = %.3g\n", r.modelTest,
                r.modelTestDof, r.modelTestPValue);
    EXPECT_EQ(5 * 6 - 7, r.modelTestDof);
    EXPECT_GT(r.modelTestPValue, p.modelSignificance);
    EXPECT_EQ(0, r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED);

    const AdelaideScene sc = loadAdelaide(std::string(MH_DATA_DIR) + "/adelaidermf/bonhall.yml");
    ASSERT_EQ(6u, sc.src.size());
    p.independentIfRejected = true;
    refineHomographies(sc.src, sc.dst, H, r, p, sc.masks);
    std::printf("[model test] bonhall BUNDLE: T = %.1f on %d dof, p = %.3g\n", r.modelTest,
                r.modelTestDof, r.modelTestPValue);
    EXPECT_LT(r.modelTestPValue, p.modelSignificance);
    EXPECT_NE(0, r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED);
    EXPECT_NE(0, r.status & REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED);
    std::vector<Mat> Hd;
    refineHomographies(sc.src, sc.dst, Hd, r, withMethod(REFINE_HOMOGRAPHIES_DLT), sc.masks);
    EXPECT_TRUE(bitIdentical(Hd, H));
}

} // namespace

} // namespace opencv_test
