// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// BUNDLE and ML: starts, convergence, gauge, calibration.

#include "test_precomp.hpp"

// The BUNDLE and ML methods of refineHomographies: exact recovery, calibrated motion, gauge
// handling over many scenes, one minimum from different starts, termination and bad input.

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/multihomography.hpp>

#include <cstdio>

namespace opencv_test {
namespace {

using namespace cv;

multihomography::SyntheticScene scene(int seed, double sigma = 1.0, double ratio = 1.0,
                                      int planes = 3)
{
    multihomography::SyntheticSceneParams sp;
    sp.numPlanes = planes;
    sp.sigma = sigma;
    sp.ratio = ratio;
    return multihomography::generateSyntheticScene(sp, seed);
}

std::vector<Mat> allInliers(const multihomography::SyntheticScene& sc)
{
    std::vector<Mat> masks;
    for (const Mat& m : sc.srcPoints)
        masks.push_back(Mat::ones(m.rows, 1, CV_8U));
    return masks;
}

// Runs a method; START_INITIAL starts from the true homographies (all points kept).
double run(const multihomography::SyntheticScene& sc, RefineHomographiesParams p,
           std::vector<Mat>& H, RefineHomographiesReport& rep)
{
    if (p.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL)
        return refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p, allInliers(sc),
                                  sc.homographies);
    return refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
}

double relativeError(const Mat& H, const Mat& truth)
{
    return cv::norm(H / H.at<double>(2, 2) - truth / truth.at<double>(2, 2)) / cv::norm(truth);
}

struct Variant
{
    const char* name;
    int method, objective;
};
const Variant kVariants[] = {
    {"BUNDLE (18)", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED},
    {"BUNDLE (17)", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER},
    {"ML", REFINE_HOMOGRAPHIES_ML, 0},
};
const int kStarts[] = {REFINE_HOMOGRAPHIES_START_SUBSPACE, REFINE_HOMOGRAPHIES_START_DLT,
                       REFINE_HOMOGRAPHIES_START_INITIAL};

RefineHomographiesParams paramsFor(const Variant& v, int start)
{
    RefineHomographiesParams p;
    p.method = v.method;
    p.bundleObjective = v.objective;
    p.refinementStart = start;
    return p;
}

TEST(MultiHomography_Refinement, noise_free_recovers_truth_from_every_start)
{
    for (int seed = 0; seed < 5; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 0.0);
        for (const Variant& v : kVariants)
            for (int start : kStarts)
            {
                const RefineHomographiesParams p = paramsFor(v, start);
                std::vector<Mat> H;
                RefineHomographiesReport rep;
                const double rms = run(sc, p, H, rep);
                SCOPED_TRACE(cv::format("seed %d, %s, start %d", seed, v.name, start));
                EXPECT_LT(rms, 1e-7);
                EXPECT_EQ(rep.status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED, 0);
                EXPECT_LE(rep.refinementCost, rep.refinementInitialCost);
                ASSERT_EQ(H.size(), 3u);
                for (int k = 0; k < 3; k++)
                    EXPECT_LT(relativeError(H[k], sc.homographies[k]), 1e-9) << "plane " << k;
                // The translation in pixels is the scene's (up to the documented sign).
                ASSERT_FALSE(rep.t.empty());
                EXPECT_GT(std::abs(rep.t.dot(sc.t)), 1 - 1e-9);
                EXPECT_TRUE(rep.rotation.empty());
            }
    }
}

// K, the true rotation and the unit translation (X2 = R X1 + t) of a synthetic scene.
void trueMotion(const multihomography::SyntheticScene& sc, Mat& K, Mat& R, Mat& t)
{
    Mat K1, R1, C1, K2, R2, C2;
    decomposeProjectionMatrix(sc.P1, K1, R1, C1);
    decomposeProjectionMatrix(sc.P2, K2, R2, C2);
    K = K1 / K1.at<double>(2, 2);
    R = R2 * R1.t();
    const Mat c1 = C1.rowRange(0, 3) / C1.at<double>(3), c2 = C2.rowRange(0, 3) / C2.at<double>(3);
    t = R2 * (c1 - c2);
    t /= cv::norm(t);
}

TEST(MultiHomography_Refinement, calibrated_noise_free_recovers_rotation_and_translation)
{
    for (int seed = 0; seed < 5; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 0.0);
        Mat K, R, t;
        trueMotion(sc, K, R, t);
        for (const Variant& v : kVariants)
            for (int start : kStarts)
            {
                RefineHomographiesParams p = paramsFor(v, start);
                p.cameraMatrix1 = K;
                p.cameraMatrix2 = K;
                std::vector<Mat> H;
                RefineHomographiesReport rep;
                run(sc, p, H, rep);
                SCOPED_TRACE(cv::format("seed %d, %s, start %d", seed, v.name, start));
                for (int k = 0; k < 3; k++)
                    EXPECT_LT(relativeError(H[k], sc.homographies[k]), 1e-9) << "plane " << k;
                ASSERT_EQ(rep.rotation.size(), Size(3, 3));
                ASSERT_EQ(rep.translation.size(), Size(1, 3));
                EXPECT_LT(cv::norm(rep.rotation - R), 1e-8);
                EXPECT_LT(cv::norm(rep.translation - t), 1e-8);
            }
    }
}

TEST(MultiHomography_Refinement, calibrated_noisy_homographies_have_the_calibrated_form)
{
    const multihomography::SyntheticScene sc = scene(3);
    Mat K, R, t;
    trueMotion(sc, K, R, t);
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_ML;
    p.cameraMatrix1 = K;
    p.cameraMatrix2 = K;
    std::vector<Mat> H;
    RefineHomographiesReport rep;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
    const Mat& Rh = rep.rotation;
    EXPECT_LT(cv::norm(Rh.t() * Rh - Mat::eye(3, 3, CV_64F)), 1e-12);
    EXPECT_NEAR(determinant(Rh), 1.0, 1e-12);
    EXPECT_NEAR(cv::norm(rep.translation), 1.0, 1e-12);
    EXPECT_LT(cv::norm(Rh - R), 0.05); // sigma 1 px: close to the truth, not equal
    // H_k ~ K (R + t v_k^T) K^-1 with the reported R and t.
    for (int k = 0; k < 3; k++)
    {
        const Mat G = K.inv() * H[k] * K;
        // Projecting out t: (I - t t^T) G = lambda (I - t t^T) R for the calibrated form.
        const Mat P = Mat::eye(3, 3, CV_64F) - rep.translation * rep.translation.t();
        const Mat PG = P * G, PR = P * Rh;
        const double lambda = PG.dot(PR) / PR.dot(PR);
        EXPECT_LT(cv::norm(PG - lambda * PR), 1e-9 * cv::norm(PG)) << "plane " << k;
    }
}

// Gauge: without the gauge fixed, the Jacobian of the refinement is rank-deficient. Over 1000
// scenes (r = 1 and 5 alternately) the objective must decrease to a finite value every time;
// the solver may stop at the iteration limit in a slow valley (weak parallax), which the status
// reports: rare, and counted.
TEST(MultiHomography_Refinement, gauge_no_failure_over_1000_scenes)
{
    int failures = 0, limit = 0, maxIterations = 0;
    for (int seed = 0; seed < 1000; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 1.0, seed % 2 ? 5.0 : 1.0);
        for (int method : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
        {
            RefineHomographiesParams p;
            p.method = method;
            std::vector<Mat> H;
            RefineHomographiesReport rep;
            refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
            const bool ok = std::isfinite(rep.refinementCost) &&
                            rep.refinementCost <= rep.refinementInitialCost;
            failures += !ok;
            limit += (rep.status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED) != 0;
            maxIterations = std::max(maxIterations, rep.refinementIterations);
            if (!ok || (rep.status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED))
                std::printf("[ INFO ] seed %d method %d: status %d cost %g -> %g, %d its\n",
                            seed, method, rep.status, rep.refinementInitialCost,
                            rep.refinementCost, rep.refinementIterations);
        }
    }
    std::printf("[ INFO ] 1000 scenes x (BUNDLE, ML): %d failures, %d stops at the iteration "
                "limit, at most %d iterations\n", failures, limit, maxIterations);
    EXPECT_EQ(failures, 0);
    EXPECT_LE(limit, 20); // 1 % of the 2000 runs (10 at the time of writing)
}

// The report of BUNDLE (18) from `start`.
RefineHomographiesReport bundleFrom(const multihomography::SyntheticScene& sc, int start)
{
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_BUNDLE;
    p.refinementStart = start;
    std::vector<Mat> H;
    RefineHomographiesReport report;
    run(sc, p, H, report);
    return report;
}

// From the ground truth and from SUBSPACE, BA (18) reaches the same minimum (1e-9 relative),
// except where the objective has several minima (the paper's Sect. 5.1.3): counted and printed,
// with which start found the lower one.
TEST(MultiHomography_Refinement, same_minimum_from_truth_and_from_subspace)
{
    const int seeds = 300;
    int same = 0, subspaceLower = 0;
    for (int seed = 0; seed < seeds; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 1.0, seed % 2 ? 5.0 : 1.0);
        const RefineHomographiesReport fromSubspace =
            bundleFrom(sc, REFINE_HOMOGRAPHIES_START_SUBSPACE);
        const RefineHomographiesReport fromTruth =
            bundleFrom(sc, REFINE_HOMOGRAPHIES_START_INITIAL);
        const double a = fromSubspace.refinementCost, b = fromTruth.refinementCost;
        const bool equal = std::abs(a - b) <= 1e-9 * std::max(a, b);
        same += equal;
        subspaceLower += !equal && a < b;
    }
    std::printf("[ INFO ] BA (18): same minimum (1e-9 relative) from SUBSPACE and from the truth "
                "in %d of %d scenes; of the others, SUBSPACE's is lower in %d\n", same, seeds,
                subspaceLower);
    EXPECT_GE(same, seeds * 90 / 100);
}

// Where BA (18) from SUBSPACE's starts ends improbably high (its objective above that of the
// separate DLTs, sum of 2p_i - 8, by more than the 0.9 quantile of chi^2_{5n-7}), the DLT's
// starts are tried as well: BUNDLE's objective is then at most BA-DLT's. 5 planes x 20 points,
// sigma 1.5, the third plane 5 times noisier, 45 seeded scenes (without the DLT's starts, seed 25
// ends at 470.1 against BA-DLT's 144.6, and seed 41 at 254.2 against 225.0).
TEST(MultiHomography_Refinement, improbable_minimum_also_tries_the_dlt_starts)
{
    int improbable = 0, same = 0;
    for (int seed = 0; seed < 45; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 1.5, 5, 5);
        const RefineHomographiesReport bundle = bundleFrom(sc, REFINE_HOMOGRAPHIES_START_SUBSPACE);
        const RefineHomographiesReport fromDlt = bundleFrom(sc, REFINE_HOMOGRAPHIES_START_DLT);
        double separate = 0;
        for (const Mat& m : sc.srcPoints)
            separate += 2 * m.rows - 8;
        // chi^2_{18} 0.9 quantile (Wilson-Hilferty): 25.99 (tables: 25.99).
        const double dof = 5 * 5 - 7, a = 2 / (9 * dof), c = 1 - a + 1.2816 * std::sqrt(a);
        if (!(bundle.refinementCost - separate > dof * c * c * c))
            continue;
        improbable++;
        EXPECT_LE(bundle.refinementCost, fromDlt.refinementCost * (1 + 1e-9)) << "seed " << seed;
        same += fromDlt.refinementCost <= bundle.refinementCost * (1 + 1e-9);
    }
    std::printf("[ INFO ] BA (18) improbable from SUBSPACE's starts in %d of 45 scenes; BUNDLE's "
                "objective equals BA-DLT's in %d of them\n", improbable, same);
    EXPECT_GT(improbable, 0);
}

// ML continues from BUNDLE's solution except where some plane is PLANE_UNDETERMINED: the Gold
// Standard then slides that plane's corrected points along their line and its homography
// arbitrarily far (before: 807 px against BUNDLE's 4.8 px, seed 25 below). There ML returns
// BUNDLE's homographies. 5 planes x 20 points, sigma 2, the third 5 times noisier, 26 seeds.
TEST(MultiHomography_Refinement, ml_returns_bundle_where_a_plane_is_undetermined)
{
    int undetermined = 0;
    for (int seed = 0; seed <= 25; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed, 2, 5, 5);
        RefineHomographiesParams p;
        p.method = REFINE_HOMOGRAPHIES_ML;
        std::vector<Mat> Hml, Hb;
        RefineHomographiesReport ml, bundle;
        run(sc, p, Hml, ml);
        if (!(ml.status & REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED))
            continue;
        undetermined++;
        p.method = REFINE_HOMOGRAPHIES_BUNDLE;
        run(sc, p, Hb, bundle);
        for (int k = 0; k < 5; k++)
            EXPECT_EQ(cv::norm(Hml[k], Hb[k], NORM_INF), 0.0) << "seed " << seed << " plane " << k;
    }
    std::printf("[ INFO ] %d of 26 scenes with an undetermined plane\n", undetermined);
    EXPECT_GT(undetermined, 3);
}

TEST(MultiHomography_Refinement, subspace_start_needs_fewer_iterations_than_dlt_start)
{
    double fromSubspace = 0, fromDlt = 0;
    for (int seed = 0; seed < 100; seed++)
    {
        const multihomography::SyntheticScene sc = scene(seed);
        RefineHomographiesParams p;
        p.method = REFINE_HOMOGRAPHIES_BUNDLE;
        std::vector<Mat> H;
        RefineHomographiesReport rep;
        run(sc, p, H, rep);
        fromSubspace += rep.refinementIterations;
        p.refinementStart = REFINE_HOMOGRAPHIES_START_DLT;
        run(sc, p, H, rep);
        fromDlt += rep.refinementIterations;
    }
    std::printf("[ INFO ] mean iterations of BUNDLE (18): from SUBSPACE %.2f, from DLT %.2f\n",
                fromSubspace / 100, fromDlt / 100);
    EXPECT_LT(fromSubspace, fromDlt);
}

TEST(MultiHomography_Refinement, termination_by_refinement_criteria)
{
    const multihomography::SyntheticScene sc = scene(1);
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_BUNDLE;
    p.refinementStart = REFINE_HOMOGRAPHIES_START_DLT;
    p.refinementCriteria = TermCriteria(TermCriteria::COUNT, 1, 0);
    std::vector<Mat> H;
    RefineHomographiesReport rep;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
    EXPECT_EQ(rep.refinementIterations, 1);
    EXPECT_NE(rep.status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED, 0);
    p.refinementCriteria = TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 500, 1e-10);
    refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
    EXPECT_EQ(rep.status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED, 0);
    EXPECT_GT(rep.refinementIterations, 1);
}

TEST(MultiHomography_Refinement, other_methods_leave_the_refinement_fields_empty)
{
    const multihomography::SyntheticScene sc = scene(2);
    RefineHomographiesParams p;
    Mat K = Mat::eye(3, 3, CV_64F);
    p.cameraMatrix1 = K;
    p.cameraMatrix2 = K;
    std::vector<Mat> H;
    RefineHomographiesReport rep;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
    EXPECT_EQ(rep.refinementCost, -1);
    EXPECT_EQ(rep.refinementInitialCost, -1);
    EXPECT_EQ(rep.refinementIterations, 0);
    EXPECT_TRUE(rep.rotation.empty());
    EXPECT_TRUE(rep.translation.empty());
}

void expectError(const RefineHomographiesParams& p, const char* needle,
                 InputArrayOfArrays initial = noArray(), int planes = 3)
{
    const multihomography::SyntheticScene sc = scene(4);
    std::vector<Mat> src(sc.srcPoints.begin(), sc.srcPoints.begin() + planes);
    std::vector<Mat> dst(sc.dstPoints.begin(), sc.dstPoints.begin() + planes);
    std::vector<Mat> H;
    RefineHomographiesReport rep;
    try
    {
        refineHomographies(src, dst, H, rep, p, noArray(), initial);
        ADD_FAILURE() << "no exception, expected one naming " << needle;
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find(needle), std::string::npos) << e.err;
    }
}

TEST(MultiHomography_Refinement, bad_input)
{
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_BUNDLE;
    p.refinementStart = REFINE_HOMOGRAPHIES_START_INITIAL;
    expectError(p, "initialHomographies");
    expectError(p, "initialHomographies", std::vector<Mat>(3, Mat::zeros(3, 3, CV_64F)));
    expectError(p, "initialHomographies", std::vector<Mat>(2, Mat::eye(3, 3, CV_64F)));
    p = RefineHomographiesParams();
    p.method = REFINE_HOMOGRAPHIES_ML;
    expectError(p, "srcPoints", noArray(), 1);
    p.refinementStart = 3;
    expectError(p, "params.refinementStart");
    p = RefineHomographiesParams();
    p.method = REFINE_HOMOGRAPHIES_BUNDLE;
    p.bundleObjective = 2;
    expectError(p, "params.bundleObjective");
    p = RefineHomographiesParams();
    p.method = 5;
    expectError(p, "params.method");
    p = RefineHomographiesParams();
    p.refinementCriteria = TermCriteria(TermCriteria::COUNT, 0, 0);
    expectError(p, "params.refinementCriteria");
    p = RefineHomographiesParams();
    p.cameraMatrix1 = Mat::eye(3, 3, CV_64F);
    expectError(p, "params.cameraMatrix1, params.cameraMatrix2");
    p.cameraMatrix2 = Mat::eye(3, 4, CV_64F);
    expectError(p, "params.cameraMatrix2");
    p.cameraMatrix2 = Mat::zeros(3, 3, CV_64F);
    expectError(p, "params.cameraMatrix2");
    p.cameraMatrix1 = Mat::eye(3, 3, CV_8U);
    p.cameraMatrix2 = Mat::eye(3, 3, CV_64F);
    expectError(p, "params.cameraMatrix1");
}

} // namespace

} // namespace opencv_test
