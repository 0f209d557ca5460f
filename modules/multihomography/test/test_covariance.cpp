// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The reported covariances against Monte-Carlo: the normalized estimation error squared of
// every method's homographies, and the share of the error outside the covariance's range.

#include "test_precomp.hpp"
#include "scene_builder.hpp"
#include "test_common.hpp"

#include <opencv2/multihomography.hpp>

#include <random>

namespace opencv_test { namespace {

using namespace mhtest;
using cv::multihomography::SyntheticScene;
using cv::multihomography::SyntheticSceneParams;

// What Monte-Carlo found for one method: per plane, and for all planes stacked.
struct Consistency
{
    std::vector<double> nees;     // per plane: mean of e^T C^+ e (8 when C is right)
    std::vector<double> outside;  // per plane: largest share of |e| outside the range of C
    std::vector<int> rank;        // per plane: the smallest rank of C seen
    double jointNees = 0;         // the stacked errors with report.jointCovariance
    int jointRank = 0;
    double tAngleMedian = 0;      // degrees, the reported t against the truth
};

// Per-entry scaling D for homographies of pixel coordinates up to L: D h has entries of one
// magnitude, so the eigenvalues of D C D stay resolvable. The form e^T C^+ e and the share of e
// outside the range of C are the same in these units.
Mat entryScaling(int planes)
{
    const double L = 256;
    const double d[9] = {1, 1, 1 / L, 1, 1, 1 / L, L, L, 1};
    Mat D = Mat::zeros(9 * planes, 9 * planes, CV_64F);
    for (int k = 0; k < 9 * planes; k++)
        D.at<double>(k, k) = d[k % 9];
    return D;
}

// e^T C^+ e, the rank of C and |e outside range(C)| / |e| (C symmetric, eigenvalues below
// 1e-12 of the largest taken as zero).
void quadraticForm(const Mat& e, const Mat& C, double& form, int& rank, double& outside)
{
    Mat values, vectors;
    eigen(C, values, vectors);  // descending
    const double largest = values.at<double>(0);
    form = 0;
    rank = 0;
    double inside2 = 0;
    for (int k = 0; k < values.rows; k++)
    {
        const double l = values.at<double>(k);
        if (!(l > 1e-12 * largest))
            continue;
        rank++;
        const double c = vectors.row(k).dot(e.t());
        form += c * c / l;
        inside2 += c * c;
    }
    const double e2 = e.dot(e);
    outside = e2 > 0 ? std::sqrt(std::max(0.0, e2 - inside2) / e2) : 0.0;
}

// Monte-Carlo over `draws` noisy copies of the clean points of `scene` (noise sigmas[i] on
// plane i in both views, seeded), for one method with its report and joint covariance.
Consistency monteCarlo(const SyntheticScene& scene, int method, int draws, unsigned seed)
{
    const int n = (int)scene.cleanSrc.size();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    RefineHomographiesParams params;
    params.method = method;
    params.modelSignificance = 0;
    params.jointCovariance = true;
    const Mat D1 = entryScaling(1), Dn = entryScaling(n);
    Consistency c;
    c.nees.assign(n, 0);
    c.outside.assign(n, 0);
    c.rank.assign(n, 9);
    c.jointRank = 9 * n;
    std::vector<double> angles;
    for (int k = 0; k < draws; k++)
    {
        std::vector<Mat> src(n), dst(n);
        for (int i = 0; i < n; i++)
        {
            src[i] = scene.cleanSrc[i].clone();
            dst[i] = scene.cleanDst[i].clone();
            for (int j = 0; j < src[i].rows; j++)
                for (int a = 0; a < 2; a++)
                {
                    src[i].at<double>(j, a) += scene.sigmas[i] * gauss(rng);
                    dst[i].at<double>(j, a) += scene.sigmas[i] * gauss(rng);
                }
        }
        std::vector<Mat> H;
        RefineHomographiesReport report;
        refineHomographies(src, dst, H, report, params);
        Mat stacked(9 * n, 1, CV_64F);
        for (int i = 0; i < n; i++)
        {
            const Mat e = H[i].reshape(1, 9) - scene.homographies[i].reshape(1, 9);
            e.copyTo(stacked.rowRange(9 * i, 9 * i + 9));
            double form, outside;
            int rank;
            quadraticForm(D1 * e, D1 * report.covariances[i] * D1, form, rank, outside);
            c.nees[i] += form / draws;
            c.outside[i] = std::max(c.outside[i], outside);
            c.rank[i] = std::min(c.rank[i], rank);
            // The diagonal blocks of the joint covariance are the per-plane ones.
            EXPECT_EQ(0, cv::norm(report.jointCovariance(Rect(9 * i, 9 * i, 9, 9)),
                                      report.covariances[i], NORM_INF));
        }
        double form, outside;
        int rank;
        quadraticForm(Dn * stacked, Dn * report.jointCovariance * Dn, form, rank, outside);
        c.jointNees += form / draws;
        c.jointRank = std::min(c.jointRank, rank);
        if (!report.t.empty())
            angles.push_back(std::acos(std::min(1.0, std::abs(report.t.dot(scene.t)))) * 180 /
                             CV_PI);
    }
    if (!angles.empty())
        c.tAngleMedian = median(angles);
    return c;
}

const char* methodName(int method)
{
    switch (method)
    {
    case REFINE_HOMOGRAPHIES_DLT: return "DLT";
    case REFINE_HOMOGRAPHIES_SUBSPACE: return "SUBSPACE";
    case REFINE_HOMOGRAPHIES_BUNDLE: return "BUNDLE";
    case REFINE_HOMOGRAPHIES_ML: return "ML";
    default: return "RANK4";
    }
}

void print(const char* label, int method, const Consistency& c)
{
    std::printf("%s, %-8s NEES per plane (8):", label, methodName(method));
    for (size_t i = 0; i < c.nees.size(); i++)
        std::printf(" %.3f", c.nees[i]);
    std::printf("; stacked %.2f (rank %d)", c.jointNees, c.jointRank);
    if (method != REFINE_HOMOGRAPHIES_DLT && method != REFINE_HOMOGRAPHIES_RANK4)
        std::printf("; median error of t %.2f deg", c.tAngleMedian);
    std::printf("\n");
}

// Three (or five) distinct planes in front of a camera that moves sideways (good parallax, so
// the motion is well determined), `points` each, and optionally a small far plane (1/6 of the
// width, off to the side, about 50 pixels across).
SyntheticScene distinctPlanes(double sigma, int points, bool smallFarPlane, unsigned seed,
                              bool five = false)
{
    std::mt19937_64 rng(seed);
    const Matx33d K(800, 0, 0, 0, 800, 0, 0, 0, 1);
    Matx33d R;
    Rodrigues(Vec3d(0.02, -0.08, 0.03), R);
    const Vec3d t(1.5, 0.2, 0.3);
    const double c = std::cos(0.7), s = std::sin(0.7);
    const std::vector<PlaneSpec> big = {{Vec3d(0, 0, -1), Vec3d(0, 0, 10)},
                                        {Vec3d(s, 0, -c), Vec3d(-3, 0.5, 11)},
                                        {Vec3d(0, -s, -c), Vec3d(2.5, -1, 9)}};
    std::vector<PlaneSpec> planes = big;
    if (five)
    {
        planes.push_back({Vec3d(-0.5, 0.3, -0.81), Vec3d(0, 3.5, 12)});
        planes.push_back({Vec3d(0.4, 0.5, -0.77), Vec3d(0.5, -3.5, 10)});
    }
    SyntheticScene sc = buildScene(K, R, t, planes, points, 2.0, sigma, rng);
    if (smallFarPlane)
    {
        const std::vector<PlaneSpec> small = {{Vec3d(0.3, 0.2, -0.93), Vec3d(5, 3.5, 12)}};
        const SyntheticScene far = buildScene(K, R, t, small, points, 0.35, sigma, rng);
        sc.srcPoints.push_back(far.srcPoints[0]);
        sc.dstPoints.push_back(far.dstPoints[0]);
        sc.cleanSrc.push_back(far.cleanSrc[0]);
        sc.cleanDst.push_back(far.cleanDst[0]);
        sc.homographies.push_back(far.homographies[0]);
        sc.sigmas.push_back(sigma);
    }
    return sc;
}

// Every plane's NEES within `tolerance` of 8 (plane `looser` within `looserTolerance`), every
// covariance of rank 8 with the error inside its range, the stacked errors' NEES within
// `tolerance` of the joint covariance's rank, 3n + 7 for the joint methods.
void expectConsistent(const char* label, const SyntheticScene& scene, int method, int draws,
                      double tolerance, int looser = -1, double looserTolerance = 0)
{
    const Consistency c = monteCarlo(scene, method, draws, 17);
    print(label, method, c);
    const int n = (int)c.nees.size();
    for (int i = 0; i < n; i++)
    {
        const double tol = i == looser ? looserTolerance : tolerance;
        EXPECT_NEAR(8.0, c.nees[i], 8.0 * tol) << label << " " << methodName(method) << " plane "
                                               << i;
        EXPECT_EQ(8, c.rank[i]) << methodName(method) << " plane " << i;
        EXPECT_LT(c.outside[i], 1e-6) << methodName(method) << " plane " << i;
    }
    // RANK4: 4 of 9 dimensions per plane, less the n scales, plus the subspace's 4 x 5.
    const int jointRank = method == REFINE_HOMOGRAPHIES_DLT     ? 8 * n
                          : method == REFINE_HOMOGRAPHIES_RANK4 ? 3 * n + 20
                                                                : 3 * n + 7;
    EXPECT_EQ(jointRank, c.jointRank) << methodName(method);
    if (looser < 0)
        EXPECT_NEAR(jointRank, c.jointNees, jointRank * tolerance) << methodName(method);
}

const int kMethods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                        REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};

// Every plane with exactly 4 points: no redundancy, so the noise is unknown (sigmas 0) and the
// covariances are zero, as the DLT's are; they came out NaN for the joint methods before
// (found by fuzz_subspace). One noise-free plane among noisy ones keeps them finite.
TEST(MultiHomography_Covariance, zero_or_finite_where_a_plane_is_fitted_exactly)
{
    SyntheticScene scene = distinctPlanes(1.0, 4, false, 3);
    RefineHomographiesParams params;
    params.jointCovariance = true;
    for (int m : kMethods)
    {
        params.method = m;
        std::vector<Mat> H;
        RefineHomographiesReport report;
        refineHomographies(scene.srcPoints, scene.dstPoints, H, report, params);
        ASSERT_EQ(3u, report.covariances.size()) << methodName(m);
        for (int i = 0; i < 3; i++)
        {
            EXPECT_EQ(0.0, report.sigmas[i]) << methodName(m);
            // (NORM_INF of a NaN matrix is 0: checkRange first.)
            EXPECT_TRUE(cv::checkRange(report.covariances[i])) << methodName(m) << " " << i;
            EXPECT_EQ(0.0, cv::norm(report.covariances[i], NORM_INF)) << methodName(m) << i;
        }
        EXPECT_TRUE(cv::checkRange(report.jointCovariance)) << methodName(m);
        EXPECT_EQ(0.0, cv::norm(report.jointCovariance, NORM_INF)) << methodName(m);
    }
    scene = distinctPlanes(1.0, 20, false, 3);
    scene.srcPoints[1] = Mat(scene.cleanSrc[1]).clone();
    scene.dstPoints[1] = Mat(scene.cleanDst[1]).clone();
    for (int m : kMethods)
    {
        params.method = m;
        std::vector<Mat> H;
        RefineHomographiesReport report;
        refineHomographies(scene.srcPoints, scene.dstPoints, H, report, params);
        for (int i = 0; i < 3; i++)
            EXPECT_TRUE(cv::checkRange(report.covariances[i])) << methodName(m) << " " << i;
        EXPECT_TRUE(cv::checkRange(report.jointCovariance)) << methodName(m);
    }
}

// sigma 1, 40 points per plane, 1000 draws: measured 8.15-8.36 per plane for every method
// (8 x 72 / 70 = 8.23 is expected from the estimated noise level's 72 degrees of freedom).
// Before the motion's uncertainty was included (rank 3, given the subspace) half the error
// lay outside the covariance's range.
TEST(MultiHomography_Covariance, matches_monte_carlo_on_distinct_planes)
{
    const SyntheticScene scene = distinctPlanes(1.0, 40, false, 5);
    for (int m : kMethods)
        expectConsistent("distinct planes, sigma 1", scene, m, 1000, 0.10);
}

// sigma 2.5: measured 8.30-8.61 per plane for the joint methods (1000 draws; 300 gave up to
// 8.80).
TEST(MultiHomography_Covariance, matches_monte_carlo_at_strong_noise)
{
    const SyntheticScene scene = distinctPlanes(2.5, 40, false, 5);
    for (int m : {REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_BUNDLE})
        expectConsistent("distinct planes, sigma 2.5", scene, m, 1000, 0.10);
}

// A small far plane (about 50 pixels across): its own DLT's covariance is far off (NEES 16 at
// sigma 1: the plane's perspective is nonlinear at that size); with the shared motion
// BUNDLE's and ML's are within 25 % (measured 9.51 and 9.37, 1000 draws), the large planes'
// within 10 %.
TEST(MultiHomography_Covariance, matches_monte_carlo_with_a_small_far_plane)
{
    const SyntheticScene scene = distinctPlanes(1.0, 40, true, 5);
    for (int m : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
        expectConsistent("with a small far plane, sigma 1", scene, m, 1000, 0.10, 3, 0.25);
}

// The small far plane's excess is of second order: it follows sigma over the plane's extent and
// vanishes with it. Measured for BUNDLE over 1000 draws (scratch harness, stop 40): 8.46, 8.81,
// 9.51 and 9.96 at sigma 0.25, 0.5, 1 and 2 px; at sigma 1 with the plane 25, 100 and 200 px
// across, 9.98, 8.80 and 8.45. SUBSPACE gives the same to 0.05 (ML: 0.14 less at 1 px). At
// sigma 0.25 every plane is within 10 %, which a covariance missing a first-order term (the
// motion's, as before issue 17) would not be.
TEST(MultiHomography_Covariance, small_far_plane_within_ten_percent_at_low_noise)
{
    const SyntheticScene scene = distinctPlanes(0.25, 40, true, 5);
    for (int m : {REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_BUNDLE})
        expectConsistent("with a small far plane, sigma 0.25", scene, m, 1000, 0.10);
}

// RANK4 on five distinct planes: its covariance, the DLTs' carried through the projection, is
// of rank 8 and matches (measured 8.06-8.78 over 1000 draws; 300 draws gave 9.03 on plane 0);
// BUNDLE's on the same scene too (8.26-8.44, 1000 draws).
TEST(MultiHomography_Covariance, matches_monte_carlo_on_five_planes)
{
    const SyntheticScene scene = distinctPlanes(1.0, 40, false, 5, true);
    expectConsistent("five distinct planes, sigma 1", scene, REFINE_HOMOGRAPHIES_RANK4, 1000,
                     0.10);
    expectConsistent("five distinct planes, sigma 1", scene, REFINE_HOMOGRAPHIES_BUNDLE, 1000,
                     0.10);
}

// Two planes: t from the epipole only (measured 8.43 and 8.38 for BUNDLE, 1000 draws; the
// stacked errors 13.68 against rank 13; 300 draws gave 9.12 on the second plane).
TEST(MultiHomography_Covariance, matches_monte_carlo_on_two_planes)
{
    SyntheticScene scene = distinctPlanes(1.0, 40, false, 5);
    for (std::vector<Mat>* v : {&scene.srcPoints, &scene.dstPoints, &scene.cleanSrc,
                                &scene.cleanDst, &scene.homographies})
        v->resize(2);
    scene.sigmas.resize(2);
    for (int m : {REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_BUNDLE})
        expectConsistent("two planes, sigma 1", scene, m, 1000, 0.10);
}

// Not run by default (--gtest_also_run_disabled_tests): the paper's protocol (Sect. 5.1.1,
// 3 planes of 20 points), 20 scenes, 200 draws each, where the translation is often
// weakly determined: prints each scene's NEES per plane and the median error of t.
TEST(MultiHomography_Covariance, DISABLED_paper_protocol_survey)
{
    const int draws = 200;
    for (double sigma : {1.0, 2.5})
        for (int seed = 0; seed < 20; seed++)
        {
            SyntheticSceneParams sp;
            sp.sigma = sigma;
            const SyntheticScene scene = sceneWithRetries(sp, seed);
            char label[64];
            std::snprintf(label, sizeof(label), "sigma %.1f, seed %2d", sigma, seed);
            for (int m : {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_BUNDLE})
                print(label, m, monteCarlo(scene, m, draws, 7));
        }
}

}} // namespace
