// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// t from M: the bounded number of pairs, and SUBSPACE near BA-GT-0 with many planes; t from the
// homology of two homographies.

#include "test_precomp.hpp"

// Issue 6: M of Appendix A has 3 C(n, 2) rows (and the covariance C_M of its weighted null
// space, since dropped, was 18 C(n, 2) square), so translationFromHomographies builds M from the
// pairs of the kMaxPlanesInM best-determined planes only. These tests measure what that bound costs: t from the bounded M against t from
// all pairs on many-plane scenes, and the joint estimate against the DLT when the bound is
// active. Scenes come from scene_builder.hpp (seeded).

#include "opencv2/multihomography.hpp"

#include <Eigen/Dense>
#include <opencv2/core/eigen.hpp>

#include "subspace/dlt.hpp"
#include "subspace/normalization.hpp"
#include "subspace/translation.hpp"
#include "scene_builder.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace mhtest;
using namespace cv::multihomography::detail;

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

//! n planes spread over the view at depths 8-12, tilted up to 1 rad, with a general motion.
SyntheticScene manyPlaneScene(int n, std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> u(-1, 1);
    const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
    const Vec3d t(2 * u(rng), u(rng), 0.5 * u(rng));
    std::vector<PlaneSpec> planes;
    for (int k = 0; k < n; k++)
        planes.push_back({tilted(1.0, rng), Vec3d(3 * u(rng), 2 * u(rng), 10 + 2 * u(rng))});
    return buildScene(K, R, t, planes, 20, 1.0, 1.0, rng);
}

PlanePoints toPlanePoints(const Mat& src, const Mat& dst)
{
    PlanePoints p;
    Eigen::MatrixXd s, d;
    cv2eigen(src, s);
    cv2eigen(dst, d);
    p.src = s.transpose();
    p.dst = d.transpose();
    return p;
}

//! Angle (rad) between t from the per-plane DLTs, with M from the pairs of maxPlanes planes, and
//! the true translation direction, both in the jointly normalized frame of the algorithm.
void translationErrors(const SyntheticScene& sc, const std::vector<int>& bounds,
                       std::vector<std::vector<double> >& errors)
{
    std::vector<PlanePoints> planes;
    for (size_t k = 0; k < sc.srcPoints.size(); k++)
        planes.push_back(toPlanePoints(sc.srcPoints[k], sc.dstPoints[k]));
    Eigen::Matrix3d T, Tp;
    ASSERT_TRUE(jointNormalization(planes, T, Tp));
    const std::vector<PlanePoints> normalized = normalizePlanes(planes, T, Tp);
    std::vector<Vector9d> h;
    std::vector<Matrix9d> cov;
    for (const PlanePoints& p : normalized)
    {
        const DltResult dlt = estimateDlt(p);
        h.push_back(dlt.h);
        cov.push_back(nullVectorCovariance(p, Matrix9d::Identity(), dlt.null, sc.sigmas[0],
                                           T(0, 0), Tp(0, 0)));
    }
    Eigen::Vector3d tTrue;
    cv2eigen(sc.t, tTrue);
    tTrue = (Tp * tTrue).normalized();
    for (size_t b = 0; b < bounds.size(); b++)
    {
        const TranslationEstimate te = translationFromHomographies(h, cov, bounds[b]);
        errors[b].push_back(std::acos(std::min(1.0, std::abs(te.t.dot(tTrue)))));
    }
}

// 8 planes: M from the kMaxPlanesInM (3) best planes (3 pairs, the default) and from the 5 best
// (10 pairs) against all 28 pairs. This t only starts the minimization of (8). From 5 planes it
// is as good as from all pairs; from 3 it is a worse start, but SUBSPACE's final homographies are
// not worse: its mean error index over 100 seeded scenes per cell, against BA-GT-0, was 1.029x
// against 1.033x (the bound of 5) at 4 planes, 1.039x against 1.050x at 5, 1.109x against
// 1.183x at 5 planes with the third 3 times noisier, and unchanged at 12 planes (next test),
// while (8) at 5 planes cost a quarter of the time (perf_refine; measured with the weighted
// null space of M, since dropped).
TEST(MultiHomography_TranslationPairs, bounded_m_costs_little_against_all_pairs)
{
    const int scenes = 60, n = 8;
    const std::vector<int> bounds = {kMaxPlanesInM, 5, n};
    std::mt19937_64 rng(606);
    std::vector<std::vector<double> > errors(bounds.size());
    for (int s = 0; s < scenes; s++)
        translationErrors(manyPlaneScene(n, rng), bounds, errors);
    const double byDefault = median(errors[0]), bounded = median(errors[1]);
    const double all = median(errors[2]);
    int worse = 0, better = 0;
    for (int s = 0; s < scenes; s++)
    {
        worse += errors[1][s] > 2 * errors[2][s];
        better += errors[2][s] > 2 * errors[1][s];
    }
    std::printf("  t error, %d planes, median over %d scenes: M of %d planes %.4f rad, of 5 "
                "planes %.4f rad, of all %d planes %.4f rad; 5 planes > 2x worse than all in %d "
                "scenes, > 2x better in %d\n", n, scenes, kMaxPlanesInM, byDefault, bounded, n,
                all, worse, better);
    // The bound of 5 may lose a little: fewer pairs, fewer equations. It must not lose much.
    EXPECT_LT(bounded, 1.25 * all);
    EXPECT_LE(worse, better + scenes / 10);
    // The default bound's t is a start: worse, but within 2x and far better than a random
    // direction (~1 rad), which is what the test can tell.
    EXPECT_LT(byDefault, 2.0 * all);
    EXPECT_LT(byDefault, 0.3);
}

// End to end with the bound active (12 planes > kMaxPlanesInM): SUBSPACE still improves on the
// DLT, measured on the noise-free points of every plane.
TEST(MultiHomography_TranslationPairs, subspace_beats_dlt_with_many_planes)
{
    std::mt19937_64 rng(607);
    const int scenes = 30, n = 12;
    std::vector<double> dltErr, subErr;
    for (int s = 0; s < scenes; s++)
    {
        const SyntheticScene sc = manyPlaneScene(n, rng);
        std::vector<Mat> dlt, sub;
        for (int k = 0; k < n; k++)
            dlt.push_back(findHomography(sc.srcPoints[k], sc.dstPoints[k], 0));
        RefineHomographiesParams params;
        params.method = REFINE_HOMOGRAPHIES_SUBSPACE;
        refineHomographies(sc.srcPoints, sc.dstPoints, sub, params);
        ASSERT_EQ((int)sub.size(), n);
        for (const std::vector<Mat>* H : {&dlt, &sub})
        {
            double sum = 0;
            int count = 0;
            for (int k = 0; k < n; k++)
            {
                Mat mapped;
                perspectiveTransform(sc.cleanSrc[k].reshape(2), mapped, (*H)[k]);
                const Mat diff = mapped.reshape(1) - sc.cleanDst[k];
                sum += diff.dot(diff);
                count += diff.rows;
            }
            (H == &dlt ? dltErr : subErr).push_back(std::sqrt(sum / count));
        }
    }
    const double d = median(dltErr), p = median(subErr);
    std::printf("  %d planes, median over %d scenes of the RMS error on noise-free points: DLT "
                "%.4f px, SUBSPACE %.4f px (%+.1f %%)\n", n, scenes, d, p, 100 * (p / d - 1));
    EXPECT_LT(p, 0.95 * d);
}

// Issue 14 at 8 and 12 planes (20 points each, sigma 1, equal noise): SUBSPACE's mean error index
// (20) over all planes is within 1 % of bundle adjustment (18) started from the true
// homographies (BA-GT-0, here the module's BUNDLE from START_INITIAL). Measured (30 scenes):
// 8 planes 1.0013x, 12 planes 1.0083x; the DLT is 1.48x and 1.55x.
TEST(MultiHomography_TranslationPairs, subspace_near_ba_gt0_with_many_planes)
{
    for (int n : {8, 12})
    {
        std::mt19937_64 rng(608);
        std::vector<double> sub, ba;
        for (int s = 0; s < 30; s++)
        {
            const SyntheticScene sc = manyPlaneScene(n, rng);
            std::vector<Mat> Hs, Hb;
            refineHomographies(sc.srcPoints, sc.dstPoints, Hs);
            RefineHomographiesParams pb;
            pb.method = REFINE_HOMOGRAPHIES_BUNDLE;
            pb.refinementStart = REFINE_HOMOGRAPHIES_START_INITIAL;
            pb.inlierThreshold = 1e9;  // every point is an inlier of the true homographies
            RefineHomographiesReport report;
            refineHomographies(sc.srcPoints, sc.dstPoints, Hb, report, pb, noArray(),
                               sc.homographies);
            for (int k = 0; k < n; k++)
            {
                using cv::multihomography::homographyErrorIndex;
                sub.push_back(homographyErrorIndex(Hs[k], sc.cleanSrc[k], sc.cleanDst[k]));
                ba.push_back(homographyErrorIndex(Hb[k], sc.cleanSrc[k], sc.cleanDst[k]));
            }
        }
        double ms = 0, mb = 0;
        for (size_t i = 0; i < sub.size(); i++)
        {
            ms += sub[i] / sub.size();
            mb += ba[i] / ba.size();
        }
        std::printf("  %d planes, 30 scenes: mean error index SUBSPACE %.4f, BA-GT-0 %.4f "
                    "(%.4fx)\n", n, ms, mb, ms / mb);
        EXPECT_LE(ms, 1.01 * mb) << n << " planes";
    }
}

// translationFromHomology (the caller's t for two planes, REFINE_HOMOGRAPHIES_START_INITIAL and
// INIT_INITIAL): from the two true homographies of a scene of Sect. 5.1.1 it recovers the true
// epipole t (up to sign) to rounding, in either order; two equal homographies have no t.
TEST(MultiHomography_TranslationPairs, homology_of_two_true_homographies_gives_t)
{
    const auto vec9 = [](const Mat& H) {
        Vector9d h;
        for (int k = 0; k < 9; k++)
            h[k] = H.at<double>(k / 3, k % 3);
        return h;
    };
    multihomography::SyntheticSceneParams sp;
    sp.numPlanes = 2;
    sp.noisyPlane = -1;
    double worst = 0;
    for (int seed = 0; seed < 20; seed++)
    {
        const multihomography::SyntheticScene sc =
            multihomography::generateSyntheticScene(sp, seed);
        const Eigen::Vector3d truth(sc.t.at<double>(0), sc.t.at<double>(1), sc.t.at<double>(2));
        for (int order = 0; order < 2; order++)
        {
            Eigen::Vector3d t;
            ASSERT_TRUE(translationFromHomology(vec9(sc.homographies[order]),
                                                vec9(sc.homographies[1 - order]), t));
            worst = std::max(worst, std::min((t - truth).norm(), (t + truth).norm()));
        }
    }
    std::printf("t from the homology of the true homographies: worst error %.3g\n", worst);
    EXPECT_LT(worst, 1e-8);
    Eigen::Vector3d t;
    multihomography::SyntheticScene sc = multihomography::generateSyntheticScene(sp, 0);
    EXPECT_FALSE(translationFromHomology(vec9(sc.homographies[0]), vec9(2 * sc.homographies[0]),
                                         t));
}

} // namespace

} // namespace opencv_test
