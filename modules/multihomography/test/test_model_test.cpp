// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The model test of BUNDLE and ML: its level on valid scenes, its power on invalid ones.

#include "test_precomp.hpp"

// The model test of cv::refineHomographies (RefineHomographiesReport::modelTest, BUNDLE and ML):
// its statistic, degrees of freedom and p-value, its rejection rate when one motion does explain
// all planes, its power when one plane moves on its own, and the fallback to the DLT.

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "test_common.hpp"

#include <cmath>
#include <numeric>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace cv::multihomography;
using namespace mhtest;

RefineHomographiesParams params(int method, bool fallback = false)
{
    RefineHomographiesParams p;
    p.method = method;
    p.independentIfRejected = fallback;
    return p;
}

SyntheticScene scene(int seed, int planes)
{
    SyntheticSceneParams sp;
    sp.numPlanes = planes;
    return sceneWithRetries(sp, seed);
}

// The statistic is the sum of planeConsistency, on 5n - 7 degrees of freedom (5n - 5 for a
// calibrated motion), with a p-value in (0, 1); the other methods leave the fields empty.
TEST(MultiHomography_ModelTest, statistic_dof_and_p_value)
{
    const SyntheticScene sc = scene(3, 4);
    for (int method : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
    {
        SCOPED_TRACE(method);
        std::vector<Mat> H;
        RefineHomographiesReport r;
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, params(method));
        ASSERT_EQ(4u, r.planeConsistency.size());
        EXPECT_NEAR(std::accumulate(r.planeConsistency.begin(), r.planeConsistency.end(), 0.0),
                    r.modelTest, 1e-12 * r.modelTest);
        EXPECT_EQ(13, r.modelTestDof);
        EXPECT_GT(r.modelTestPValue, 0);
        EXPECT_LT(r.modelTestPValue, 1);
    }
    std::vector<Mat> H;
    RefineHomographiesReport r;
    for (int method : {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE})
    {
        RefineHomographiesParams p = params(method, true);
        p.modelSignificance = 0.999;  // would reject anything
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, p);
        EXPECT_EQ(-1, r.modelTest);
        EXPECT_EQ(0, r.modelTestDof);
        EXPECT_EQ(-1, r.modelTestPValue);
        EXPECT_EQ(0, r.status & (REFINE_HOMOGRAPHIES_MODEL_REJECTED |
                                 REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED));
    }

    // Calibrated: K = diag(s, s, 1), read off P1 = K R1 [I | -C1] (R1's rows have unit norm).
    RefineHomographiesParams pc = params(REFINE_HOMOGRAPHIES_BUNDLE);
    const double f = cv::norm(sc.P1.row(0).colRange(0, 3)) / cv::norm(sc.P1.row(2).colRange(0, 3));
    pc.cameraMatrix1 = Mat(Matx33d(f, 0, 0, 0, f, 0, 0, 0, 1));
    pc.cameraMatrix2 = pc.cameraMatrix1.clone();
    refineHomographies(sc.srcPoints, sc.dstPoints, H, r, pc);
    EXPECT_EQ(15, r.modelTestDof);
}

// When the model holds (the paper's protocol, 3 planes, sigma 1), BUNDLE's test rejects at the
// nominal rate of its default significance (0.001; 1 of 200 scenes measured): at most 3 of 100.
TEST(MultiHomography_ModelTest, rarely_rejects_a_shared_motion)
{
    int rejected = 0;
    double sum = 0;
    for (int seed = 0; seed < 100; seed++)
    {
        const SyntheticScene sc = scene(seed, 3);
        std::vector<Mat> H;
        RefineHomographiesReport r;
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, params(REFINE_HOMOGRAPHIES_BUNDLE));
        rejected += (r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED) != 0;
        sum += r.modelTest;
    }
    EXPECT_LE(rejected, 3);
    EXPECT_LT(sum / 100, 2.0 * 8);  // the mean statistic is near its dof (8)
}

// Few points per plane estimate each plane's noise poorly (8 points: 8 degrees of freedom), and T
// then has a heavier tail than chi^2(5n - 7): the p-value allows for it. Read against chi^2, 27 of
// these 200 scenes were rejected at 0.01 (mean T / dof 1.37); now at most 6 (4 measured), and the
// p-values are about uniform (mean 0.5; 0.52 measured).
TEST(MultiHomography_ModelTest, level_holds_with_few_points_per_plane)
{
    SyntheticSceneParams sp;
    sp.numPlanes = 5;
    sp.pointsPerPlane = 8;
    int rejected = 0, scenes = 0;
    double sumP = 0;
    for (int seed = 0; seed < 200; seed++)
    {
        const SyntheticScene sc = sceneWithRetries(sp, seed);
        RefineHomographiesParams p = params(REFINE_HOMOGRAPHIES_BUNDLE);
        p.modelSignificance = 0.01;
        std::vector<Mat> H;
        RefineHomographiesReport r;
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, p);
        ASSERT_GT(r.modelTestDof, 0);  // 28 of these scenes leave out a PLANE_UNDETERMINED plane
        rejected += (r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED) != 0;
        sumP += r.modelTestPValue;
        scenes++;
    }
    EXPECT_LE(rejected, 6);
    EXPECT_NEAR(0.5, sumP / scenes, 0.1);
}

// A plane whose points lie in a band 1 px wide in the first view (PLANE_UNDETERMINED) is left
// out: T sums the other planes' consistencies, on 5 * 3 - 7 degrees of freedom.
TEST(MultiHomography_ModelTest, leaves_out_an_undetermined_plane)
{
    SyntheticScene sc = scene(4, 4);
    RNG rng(7);
    Mat& src = sc.srcPoints[3];
    Mat& dst = sc.dstPoints[3];
    const Mat clean = sc.cleanSrc[3];
    const double mid = cv::mean(clean.col(1))[0];
    const Matx33d H = sc.homographies[3];
    for (int j = 0; j < clean.rows; j++)
    {
        const Vec3d x(clean.at<double>(j, 0), mid + 0.5 * rng.uniform(-1.0, 1.0), 1);
        const Vec3d y = H * x;
        src.at<double>(j, 0) = x[0] + rng.gaussian(1.0);
        src.at<double>(j, 1) = x[1] + rng.gaussian(1.0);
        dst.at<double>(j, 0) = y[0] / y[2] + rng.gaussian(1.0);
        dst.at<double>(j, 1) = y[1] / y[2] + rng.gaussian(1.0);
    }
    for (int method : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
    {
        SCOPED_TRACE(method);
        std::vector<Mat> H4;
        RefineHomographiesReport r;
        refineHomographies(sc.srcPoints, sc.dstPoints, H4, r, params(method));
        ASSERT_NE(0, r.status & REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED);
        ASSERT_EQ(4u, r.planeConsistency.size());
        EXPECT_EQ(8, r.modelTestDof);
        EXPECT_NEAR(r.planeConsistency[0] + r.planeConsistency[1] + r.planeConsistency[2],
                    r.modelTest, 1e-12 * r.modelTest);
    }
}

// With 4 points on every plane no noise level can be estimated: the test is not run.
TEST(MultiHomography_ModelTest, not_run_without_a_noise_level)
{
    SyntheticSceneParams sp;
    sp.numPlanes = 4;
    sp.pointsPerPlane = 4;
    const SyntheticScene sc = sceneWithRetries(sp, 2);
    std::vector<Mat> H;
    RefineHomographiesReport r;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, r, params(REFINE_HOMOGRAPHIES_BUNDLE));
    EXPECT_EQ(-1, r.modelTest);
    EXPECT_EQ(0, r.modelTestDof);
    EXPECT_EQ(-1, r.modelTestPValue);
    EXPECT_EQ(0, r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED);
}

// One plane moves on its own: plane 4 is taken from another scene, seen by other cameras. No
// shared motion explains it: BUNDLE's and ML's tests reject, and with independentIfRejected the
// homographies are exactly the DLT's.
TEST(MultiHomography_ModelTest, rejects_an_independently_moving_plane)
{
    SyntheticScene sc = scene(5, 4);
    const SyntheticScene other = scene(6, 4);
    sc.srcPoints[3] = other.srcPoints[3];
    sc.dstPoints[3] = other.dstPoints[3];
    std::vector<Mat> Hd;
    refineHomographies(sc.srcPoints, sc.dstPoints, Hd, params(REFINE_HOMOGRAPHIES_DLT));
    for (int method : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
    {
        SCOPED_TRACE(method);
        std::vector<Mat> H;
        RefineHomographiesReport r;
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, params(method));
        EXPECT_LT(r.modelTestPValue, 1e-6);
        EXPECT_EQ(REFINE_HOMOGRAPHIES_MODEL_REJECTED,
                  r.status & (REFINE_HOMOGRAPHIES_MODEL_REJECTED |
                              REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED));
        EXPECT_FALSE(bitIdentical(Hd, H));

        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, params(method, true));
        EXPECT_NE(0, r.status & REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED);
        EXPECT_NE(std::string::npos, r.message.find("independentIfRejected"));
        EXPECT_TRUE(bitIdentical(Hd, H));

        // Significance 0 never rejects.
        RefineHomographiesParams never = params(method, true);
        never.modelSignificance = 0;
        refineHomographies(sc.srcPoints, sc.dstPoints, H, r, never);
        EXPECT_EQ(0, r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED);
    }
}

TEST(MultiHomography_ModelTest, bad_significance)
{
    const SyntheticScene sc = scene(1, 3);
    for (double bad : {-0.1, 1.0, 2.0, std::nan("")})
    {
        RefineHomographiesParams p;
        p.modelSignificance = bad;
        std::vector<Mat> H;
        try
        {
            refineHomographies(sc.srcPoints, sc.dstPoints, H, p);
            ADD_FAILURE() << "accepted modelSignificance " << bad;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string::npos, e.err.find("params.modelSignificance")) << e.err;
        }
    }
}

} // namespace

} // namespace opencv_test
