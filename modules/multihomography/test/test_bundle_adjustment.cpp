// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Bundle adjustment (17)/(18): against finite differences, its minimum, gauge and noise levels.

#include "test_precomp.hpp"

#include "pixel_bundle_adjustment.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace cv::multihomography;
using mhtest::BundleAdjustmentResult;
using mhtest::bundleAdjustHomographies;
using mhtest::dltSigmas;

typedef std::vector<std::vector<Point2d> > PointSets;

std::vector<Point2d> toPoints(const Mat& m)
{
    std::vector<Point2d> pts(m.rows);
    for (int j = 0; j < m.rows; j++)
        pts[j] = Point2d(m.at<double>(j, 0), m.at<double>(j, 1));
    return pts;
}

PointSets toPointSets(const std::vector<Mat>& mats)
{
    PointSets sets;
    for (const Mat& m : mats)
        sets.push_back(toPoints(m));
    return sets;
}

struct Truth
{
    Matx33d A;
    Vec3d t;
    std::vector<Vec3d> v;
    std::vector<Matx33d> H;
};

Truth truthOf(const SyntheticScene& s)
{
    Truth g;
    g.A = Matx33d(s.A.ptr<double>());
    g.t = Vec3d(s.t.ptr<double>());
    for (size_t k = 0; k < s.v.size(); k++)
    {
        g.v.push_back(Vec3d(s.v[k].ptr<double>()));
        g.H.push_back(Matx33d(s.homographies[k].ptr<double>()));
    }
    return g;
}

//! Objective (18) (or (17) with empty sigmas) written out independently of the module.
double objective18(const PointSets& src, const PointSets& dst, const std::vector<Matx33d>& H,
                   const std::vector<double>& sigmas)
{
    double total = 0;
    for (size_t k = 0; k < src.size(); k++)
    {
        Mat Hm(H[k]), Hinv = Hm.inv(DECOMP_SVD);
        std::vector<Point2d> fwd, bwd;
        perspectiveTransform(src[k], fwd, Hm);
        perspectiveTransform(dst[k], bwd, Hinv);
        double sum = 0;
        for (size_t j = 0; j < src[k].size(); j++)
        {
            const Point2d a = dst[k][j] - fwd[j], b = src[k][j] - bwd[j];
            sum += a.dot(a) + b.dot(b);
        }
        total += sigmas.empty() ? sum : sum / (sigmas[k] * sigmas[k]);
    }
    return total;
}

double relativeDifference(const Matx33d& a, const Matx33d& b)
{
    const Matx33d an = a * (1 / a(2, 2)), bn = b * (1 / b(2, 2));
    return cv::norm(an - bn) / cv::norm(bn);
}

//! Largest symmetric transfer distance between the mappings of two homographies on the
//! correspondences (pixels).
double mappingDifference(const Matx33d& H, const Matx33d& G, const std::vector<Point2d>& x,
                         const std::vector<Point2d>& xp)
{
    std::vector<Point2d> a, b, c, d;
    perspectiveTransform(x, a, Mat(H));
    perspectiveTransform(x, b, Mat(G));
    perspectiveTransform(xp, c, Mat(H.inv()));
    perspectiveTransform(xp, d, Mat(G.inv()));
    double m = 0;
    for (size_t j = 0; j < x.size(); j++)
        m = std::max(m, std::max(cv::norm(a[j] - b[j]), cv::norm(c[j] - d[j])));
    return m;
}

std::vector<Matx33d> dltHomographies(const PointSets& src, const PointSets& dst)
{
    std::vector<Matx33d> H;
    for (size_t k = 0; k < src.size(); k++)
    {
        const Mat h = findHomography(src[k], dst[k], 0);
        CV_Assert(!h.empty());
        H.push_back(Matx33d(h.ptr<double>()));
    }
    return H;
}

SyntheticSceneParams sceneParams(double sigma, double ratio)
{
    SyntheticSceneParams p;
    p.sigma = sigma;
    p.ratio = ratio;
    return p;
}

TEST(MultiHomography_BundleAdjustment, noise_free_start_at_truth_stays)
{
    for (int seed = 0; seed < 20; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(sceneParams(0, 1), seed);
        const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
        const Truth g = truthOf(s);
        for (bool weighted : {false, true})
        {
            const std::vector<double> sigmas =
                weighted ? std::vector<double>{0.5, 1.0, 2.0} : std::vector<double>();
            const BundleAdjustmentResult r =
                bundleAdjustHomographies(src, dst, g.A, g.t, g.v, sigmas);
            EXPECT_TRUE(r.converged) << "seed " << seed;
            EXPECT_LT(r.initialCost, 1e-16) << "seed " << seed;
            EXPECT_LT(r.finalCost, 1e-16) << "seed " << seed;
            ASSERT_EQ(3u, r.homographies.size());
            for (int k = 0; k < 3; k++)
            {
                EXPECT_EQ(1.0, r.homographies[k](2, 2));
                EXPECT_LT(relativeDifference(r.homographies[k], g.H[k]), 1e-9)
                    << "seed " << seed << " plane " << k;
            }
        }
    }
}

TEST(MultiHomography_BundleAdjustment, noise_free_recovers_truth_from_perturbed_start)
{
    RNG rng(12345);
    int iterations = 0;
    double minRms = std::numeric_limits<double>::infinity(), maxRms = 0;
    for (int seed = 0; seed < 20; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(sceneParams(0, 1), seed);
        const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
        const Truth g = truthOf(s);
        // 0.3% relative perturbation of every parameter (pixel coordinates): an initial RMS
        // transfer error of several to tens of pixels.
        Matx33d A = g.A;
        for (int i = 0; i < 9; i++)
            A.val[i] *= 1 + 3e-3 * rng.gaussian(1.0);
        Vec3d t = g.t;
        for (int i = 0; i < 3; i++)
            t[i] += 3e-3 * rng.gaussian(1.0);
        std::vector<Vec3d> v = g.v;
        for (auto& vk : v)
            for (int i = 0; i < 3; i++)
                vk[i] *= 1 + 3e-3 * rng.gaussian(1.0);
        std::vector<Matx33d> H0;
        for (int k = 0; k < 3; k++)
            H0.push_back(A + t * v[k].t());
        const BundleAdjustmentResult r = bundleAdjustHomographies(src, dst, A, t, v, {});
        EXPECT_TRUE(r.converged) << "seed " << seed;
        EXPECT_NEAR(objective18(src, dst, H0, {}), r.initialCost, 1e-9 * r.initialCost);
        const double rms = std::sqrt(r.initialCost / (2 * 60));
        minRms = std::min(minRms, rms);
        maxRms = std::max(maxRms, rms);
        // The paper's termination (objective change < 1e-10) leaves the residuals at the 1e-8
        // pixel level at worst, hence the tolerances.
        EXPECT_LT(r.finalCost, 1e-12) << "seed " << seed;
        for (int k = 0; k < 3; k++)
            EXPECT_LT(relativeDifference(r.homographies[k], g.H[k]), 1e-7)
                << "seed " << seed << " plane " << k;
        iterations += r.iterations;
    }
    std::printf("[ INFO ] perturbed noise-free starts (initial RMS transfer error %.2f to %.2f "
                "pixels): %.1f iterations on average\n", minRms, maxRms, iterations / 20.0);
    EXPECT_GT(minRms, 1.0) << "the perturbation is too small to test anything";
}

struct Comparison
{
    std::vector<double> dlt, ba0, ba1; // mean error index (20) per plane
    int notConverged;
};

Comparison compareOnNoisyScenes(double sigma, double ratio, int seeds)
{
    Comparison c;
    c.dlt.assign(3, 0);
    c.ba0.assign(3, 0);
    c.ba1.assign(3, 0);
    c.notConverged = 0;
    for (int seed = 0; seed < seeds; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(sceneParams(sigma, ratio), 5000 + seed);
        const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
        const Truth g = truthOf(s);
        const std::vector<Matx33d> Hdlt = dltHomographies(src, dst);
        const std::vector<double> sig = dltSigmas(src, dst, Hdlt);
        const BundleAdjustmentResult r0 = bundleAdjustHomographies(src, dst, g.A, g.t, g.v, sig);
        const BundleAdjustmentResult r1 = bundleAdjustHomographies(src, dst, g.A, g.t, g.v, {});
        c.notConverged += !r0.converged + !r1.converged;
        for (int k = 0; k < 3; k++)
        {
            c.dlt[k] += homographyErrorIndex(Mat(Hdlt[k]), s.cleanSrc[k], s.cleanDst[k]);
            c.ba0[k] += homographyErrorIndex(Mat(r0.homographies[k]), s.cleanSrc[k],
                                             s.cleanDst[k]);
            c.ba1[k] += homographyErrorIndex(Mat(r1.homographies[k]), s.cleanSrc[k],
                                             s.cleanDst[k]);
        }
    }
    for (int k = 0; k < 3; k++)
    {
        c.dlt[k] /= seeds;
        c.ba0[k] /= seeds;
        c.ba1[k] /= seeds;
    }
    return c;
}

// Sect. 5.1.1 of the paper with sigma = 1: BA-GT-0 (start at the ground truth, objective (18)
// with the sigmas of the DLT) beats the normalized DLT on every plane.
TEST(MultiHomography_BundleAdjustment, ba_gt_0_beats_dlt_on_noisy_scenes)
{
    const int seeds = 200;
    for (double ratio : {1.0, 5.0})
    {
        const Comparison c = compareOnNoisyScenes(1.0, ratio, seeds);
        std::printf("[ INFO ] sigma = 1, r = %g, %d scenes: mean error index (20), pixels\n",
                    ratio, seeds);
        std::printf("[ INFO ]   plane   DLT (findHomography 0)   BA-GT-0   BA-GT-1\n");
        for (int k = 0; k < 3; k++)
            std::printf("[ INFO ]   %d       %.4f                   %.4f    %.4f\n", k,
                        c.dlt[k], c.ba0[k], c.ba1[k]);
        EXPECT_EQ(0, c.notConverged) << "r = " << ratio;
        for (int k = 0; k < 3; k++)
            EXPECT_LT(c.ba0[k], c.dlt[k]) << "r = " << ratio << ", plane " << k;
        if (ratio > 1)
        {
            // The weighting of (18) protects the less noisy planes (Fig. 2 of the paper).
            EXPECT_LT(c.ba0[0], c.ba1[0]);
            EXPECT_LT(c.ba0[1], c.ba1[1]);
        }
    }
}

TEST(MultiHomography_BundleAdjustment, cost_matches_independent_evaluation)
{
    for (int seed = 0; seed < 30; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(sceneParams(1.0, 3.0), 700 + seed);
        const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
        const Truth g = truthOf(s);
        const std::vector<double> sig = dltSigmas(src, dst, dltHomographies(src, dst));
        for (bool weighted : {false, true})
        {
            const std::vector<double> sigmas = weighted ? sig : std::vector<double>();
            const BundleAdjustmentResult r =
                bundleAdjustHomographies(src, dst, g.A, g.t, g.v, sigmas);
            EXPECT_TRUE(r.converged);
            const double init = objective18(src, dst, g.H, sigmas);
            const double fin = objective18(src, dst, r.homographies, sigmas);
            EXPECT_NEAR(init, r.initialCost, 1e-9 * init) << "seed " << seed;
            EXPECT_NEAR(fin, r.finalCost, 1e-9 * fin) << "seed " << seed;
            EXPECT_LE(r.finalCost, r.initialCost);
            // The module's own evaluation agrees too.
            EXPECT_NEAR(fin,
                        mhtest::symmetricTransferCost(src, dst, r.homographies,
                                                                       sigmas),
                        1e-9 * fin);
        }
    }
}

TEST(MultiHomography_BundleAdjustment, invariant_to_plane_permutation)
{
    SyntheticSceneParams p = sceneParams(1.0, 2.0);
    p.numPlanes = 4;
    p.noisyPlane = 1;
    const std::vector<int> perm = {2, 0, 3, 1}; // new plane i is old plane perm[i]
    for (int seed = 0; seed < 20; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(p, 900 + seed);
        const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
        const Truth g = truthOf(s);
        const std::vector<double> sig = dltSigmas(src, dst, dltHomographies(src, dst));
        // Start away from the truth, so that the solver has some way to go.
        std::vector<Vec3d> v0 = g.v;
        for (auto& vk : v0)
            vk *= 1.02;
        const BundleAdjustmentResult r = bundleAdjustHomographies(src, dst, g.A, g.t, v0, sig);

        PointSets psrc, pdst;
        std::vector<Vec3d> pv;
        std::vector<double> psig;
        for (int i : perm)
        {
            psrc.push_back(src[i]);
            pdst.push_back(dst[i]);
            pv.push_back(v0[i]);
            psig.push_back(sig[i]);
        }
        const BundleAdjustmentResult q = bundleAdjustHomographies(psrc, pdst, g.A, g.t, pv, psig);
        EXPECT_TRUE(r.converged);
        EXPECT_TRUE(q.converged);
        EXPECT_NEAR(r.initialCost, q.initialCost, 1e-12 * r.initialCost);
        // Same minimum; the two runs take different paths (the gauge v_0 = 0 falls on another
        // plane) and stop at the paper's tolerance (objective change < 1e-10), so the
        // homographies agree only to about 1e-5 pixels along the flat directions of (18).
        EXPECT_NEAR(r.finalCost, q.finalCost, 1e-9 * r.finalCost);
        for (size_t i = 0; i < perm.size(); i++)
        {
            const int k = perm[i];
            EXPECT_LT(mappingDifference(q.homographies[i], r.homographies[k],
                                        toPoints(s.cleanSrc[k]), toPoints(s.cleanDst[k])),
                      1e-4)
                << "seed " << seed << " plane " << k;
        }
    }
}

TEST(MultiHomography_BundleAdjustment, single_plane_and_degenerate_planes)
{
    const SyntheticScene s = generateSyntheticScene(sceneParams(0.5, 1.0), 31);
    const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
    const Truth g = truthOf(s);
    // One plane: the symmetric-transfer estimate of its homography; t plays no role.
    const BundleAdjustmentResult one =
        bundleAdjustHomographies({src[0]}, {dst[0]}, g.A, g.t, {g.v[0]}, {});
    EXPECT_TRUE(one.converged);
    ASSERT_EQ(1u, one.homographies.size());
    const std::vector<Matx33d> dlt0 = dltHomographies({src[0]}, {dst[0]});
    EXPECT_LE(one.finalCost, objective18({src[0]}, {dst[0]}, dlt0, {}));
    const BundleAdjustmentResult oneZeroT =
        bundleAdjustHomographies({src[0]}, {dst[0]}, g.A, Vec3d(0, 0, 0), {g.v[0]}, {});
    EXPECT_TRUE(oneZeroT.converged);
    EXPECT_NEAR(one.finalCost, oneZeroT.finalCost, 1e-9 * one.finalCost);

    // Three copies of the same plane: all v_k equal, t is undetermined (a singular system).
    const PointSets src3 = {src[0], src[0], src[0]}, dst3 = {dst[0], dst[0], dst[0]};
    const std::vector<Vec3d> v3 = {g.v[0], g.v[0], g.v[0]};
    const BundleAdjustmentResult same = bundleAdjustHomographies(src3, dst3, g.A, g.t, v3, {});
    EXPECT_TRUE(same.converged);
    EXPECT_NEAR(3 * one.finalCost, same.finalCost, 1e-6 * same.finalCost);
    for (int k = 0; k < 3; k++)
        EXPECT_LT(mappingDifference(same.homographies[k], one.homographies[0], src[0], dst[0]),
                  1e-4);

    // Noise-free copies started exactly at the solution: zero residuals and a rank-deficient
    // Jacobian at once.
    const SyntheticScene c = generateSyntheticScene(sceneParams(0, 1.0), 31);
    const PointSets csrc = toPointSets(c.srcPoints), cdst = toPointSets(c.dstPoints);
    const BundleAdjustmentResult exact = bundleAdjustHomographies(
        {csrc[1], csrc[1]}, {cdst[1], cdst[1]}, g.A, g.t, {g.v[1], g.v[1]}, {});
    EXPECT_TRUE(exact.converged);
    EXPECT_LT(exact.finalCost, 1e-16);
    EXPECT_LT(relativeDifference(exact.homographies[0], g.H[1]), 1e-9);
}

TEST(MultiHomography_BundleAdjustment, start_that_cannot_be_evaluated)
{
    const SyntheticScene s = generateSyntheticScene(sceneParams(1.0, 1.0), 2);
    const PointSets src = toPointSets(s.srcPoints), dst = toPointSets(s.dstPoints);
    // Third row of every H zero: all points are mapped to infinity.
    const Matx33d A(1, 0, 0, 0, 1, 0, 0, 0, 0);
    const std::vector<Vec3d> v(3, Vec3d(0, 0, 0));
    BundleAdjustmentResult r;
    ASSERT_NO_THROW(r = bundleAdjustHomographies(src, dst, A, Vec3d(1, 0, 0), v, {}));
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(std::numeric_limits<double>::infinity(), r.initialCost);
    EXPECT_EQ(std::numeric_limits<double>::infinity(), r.finalCost);
    ASSERT_EQ(3u, r.homographies.size());
    EXPECT_LT(cv::norm(r.homographies[0] * (1 / cv::norm(r.homographies[0])) -
                       A * (1 / cv::norm(A))),
              1e-12);
}

TEST(MultiHomography_BundleAdjustment, dlt_sigmas)
{
    // Hand check on one plane.
    const Matx33d H(2, 0, 1, 0, 2, 0, 0, 0, 1);
    const std::vector<Point2d> src = {{1, 0}, {0, 0}, {2, 2}, {5, 1}, {-3, 4}};
    std::vector<Point2d> dst;
    perspectiveTransform(src, dst, Mat(H));
    dst[0].y += 1; // forward 1, backward 0.25
    dst[2].x += 2; // forward 4, backward 1
    const std::vector<double> s = dltSigmas({src}, {dst}, {H});
    ASSERT_EQ(1u, s.size());
    EXPECT_NEAR(std::sqrt(6.25 / (2 * (5 - 4))), s[0], 1e-12);

    // On scenes: each transfer distance carries the noise of both views, so for homographies
    // of about unit scale the estimate is about 2 sigma (E[sum] ~ 2 * 2 sigma^2 * (2p - 8)).
    // Only the ratios of the sigmas matter in (18).
    std::vector<double> est[3];
    const int seeds = 200;
    for (int seed = 0; seed < seeds; seed++)
    {
        const SyntheticScene sc = generateSyntheticScene(sceneParams(1.0, 3.0), 300 + seed);
        const PointSets ps = toPointSets(sc.srcPoints), pd = toPointSets(sc.dstPoints);
        const std::vector<double> sig = dltSigmas(ps, pd, dltHomographies(ps, pd));
        for (int k = 0; k < 3; k++)
            est[k].push_back(sig[k]);
    }
    double median[3];
    for (int k = 0; k < 3; k++)
    {
        std::sort(est[k].begin(), est[k].end());
        median[k] = est[k][seeds / 2];
    }
    std::printf("[ INFO ] median DLT sigma under (18) (true noise 1, 1, 3): %.3f %.3f %.3f\n",
                median[0], median[1], median[2]);
    EXPECT_NEAR(2.0, median[0], 0.3);
    EXPECT_NEAR(2.0, median[1], 0.3);
    EXPECT_NEAR(6.0, median[2], 0.9);
}

} // namespace

} // namespace opencv_test
