// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Degenerate scenes: collinear, coincident, edge-on, through a camera centre, huge and minimal
// planes.

#include "test_precomp.hpp"

// Degenerate geometry (issue 6), every method: what cv::refineHomographies returns, as
// documented in doc/api.md ("Degenerate geometry"). Scenes come from scene_builder.hpp; the
// degenerate point sets (collinear, coincident, 4 points, extreme coordinates) are in
// test_bad_input.cpp. Also: one huge plane beside minimal ones, determinism of every method, and
// concurrent calls.

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "scene_builder.hpp"
#include "test_common.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace mhtest;
using cv::multihomography::SyntheticSceneParams;

const int kMethods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                        REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};
const char* const kNames[] = {"DLT", "RANK4", "SUBSPACE", "BUNDLE", "ML"};

struct Outcome
{
    std::vector<Mat> H;
    RefineHomographiesReport report;
    double rms = 0;
    bool threw = false;
    std::string message;
};

Outcome run(const SyntheticScene& sc, int method)
{
    RefineHomographiesParams p;
    p.method = method;
    Outcome r;
    try
    {
        r.rms = refineHomographies(sc.srcPoints, sc.dstPoints, r.H, r.report, p, noArray(),
                                   noArray());
    }
    catch (const cv::Exception& e)
    {
        r.threw = true;
        r.message = e.err;
    }
    return r;
}

double meanError(const std::vector<Mat>& H, const SyntheticScene& sc)
{
    double s = 0;
    for (size_t k = 0; k < H.size(); k++)
        s += multihomography::homographyErrorIndex(H[k], sc.cleanSrc[k], sc.cleanDst[k]);
    return s / H.size();
}

bool allFinite(const Outcome& r, size_t n)
{
    if (r.H.size() != n || !std::isfinite(r.rms))
        return false;
    for (const Mat& H : r.H)
        if (!checkRange(H))
            return false;
    return true;
}

//! Mean error index of every method over `scenes` scenes of `make(seed)`, printed; every call
//! must return finite homographies (or throw, counted).
struct Summary
{
    double error[5] = {0, 0, 0, 0, 0};
    int threw[5] = {0, 0, 0, 0, 0}, flagged[5][10] = {};
};

template <class Make>
Summary summarize(const char* name, int scenes, Make make)
{
    Summary s;
    for (int seed = 0; seed < scenes; seed++)
    {
        const SyntheticScene sc = make(seed);
        for (int m : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << name << " seed " << seed << " " << kNames[m]);
            const Outcome r = run(sc, m);
            if (r.threw)
            {
                s.threw[m]++;
                continue;
            }
            EXPECT_TRUE(allFinite(r, sc.srcPoints.size()));
            s.error[m] += meanError(r.H, sc) / scenes;
            for (int b = 0; b < 10; b++)
                s.flagged[m][b] += (r.report.status >> b) & 1;
        }
    }
    for (int m : kMethods)
    {
        std::printf("[degenerate] %s, %-8s: mean error index %.4f, threw %d of %d, status bits "
                    "set (1..512):", name, kNames[m], s.error[m], s.threw[m], scenes);
        for (int b = 0; b < 10; b++)
            std::printf(" %d", s.flagged[m][b]);
        std::printf("\n");
    }
    return s;
}

} // namespace

// No translation: one homography K R K^-1 explains every plane. SUBSPACE says so
// (SINGLE_HOMOGRAPHY) and returns it for every plane, the most accurate answer; BUNDLE and ML
// refine a motion whose t is undetermined and land between it and the DLT.
TEST(MultiHomography_Degenerate, pure_rotation)
{
    const Summary s = summarize("pure rotation", 10, [](int seed) {
        std::mt19937_64 rng(700 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.25, rng);
        std::vector<PlaneSpec> planes;
        for (int k = 0; k < 3; k++)
            planes.push_back({tilted(1.0, rng), Vec3d(-1.5 + 1.5 * k, 0.3 * k, 8 + k)});
        return buildScene(K, R, Vec3d(0, 0, 0), planes, 20, 1.5, 1.0, rng);
    });
    EXPECT_GE(s.flagged[REFINE_HOMOGRAPHIES_SUBSPACE][0], 8);
    EXPECT_LT(s.error[REFINE_HOMOGRAPHIES_SUBSPACE], s.error[REFINE_HOMOGRAPHIES_BUNDLE]);
    for (int m : kMethods)
        EXPECT_EQ(0, s.threw[m]) << kNames[m];
    EXPECT_LT(s.error[REFINE_HOMOGRAPHIES_BUNDLE], s.error[REFINE_HOMOGRAPHIES_DLT]);
    EXPECT_LT(s.error[REFINE_HOMOGRAPHIES_ML], s.error[REFINE_HOMOGRAPHIES_DLT]);
}

//! Every method runs, no plane is flagged undetermined, and the joint ones beat the DLT.
void expectJointBetter(const Summary& s)
{
    for (int m : kMethods)
    {
        EXPECT_EQ(0, s.threw[m]) << kNames[m];
        EXPECT_EQ(0, s.flagged[m][9]) << kNames[m];
    }
    for (int m : {REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
        EXPECT_LT(s.error[m], s.error[REFINE_HOMOGRAPHIES_DLT]) << kNames[m];
}

// Parallel planes (v_i all along one normal): M still has its null space, nothing is flagged,
// and the joint estimates gain as usual.
TEST(MultiHomography_Degenerate, all_planes_parallel)
{
    expectJointBetter(summarize("all planes parallel", 10, [](int seed) {
        std::mt19937_64 rng(800 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
        const Vec3d n = tilted(0.6, rng);
        std::vector<PlaneSpec> planes;
        for (int k = 0; k < 3; k++)
            planes.push_back({n, Vec3d(-2.0 + 2.0 * k, 0.5 * k, 8 + 1.5 * k)});
        return buildScene(K, R, Vec3d(2, 0.3, 0.2), planes, 20, 1.5, 1.0, rng);
    }));
}

// Two point sets of one plane (equal homographies, their pair adds nothing to M) and a third
// plane: nothing is flagged, and the joint estimates gain as usual.
TEST(MultiHomography_Degenerate, two_identical_planes)
{
    expectJointBetter(summarize("two identical planes", 10, [](int seed) {
        std::mt19937_64 rng(850 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
        const PlaneSpec same{tilted(0.8, rng), Vec3d(-1, 0, 9)};
        std::vector<PlaneSpec> planes = {same, same, {tilted(1.0, rng), Vec3d(1.5, 1, 10)}};
        return buildScene(K, R, Vec3d(2, 0.3, 0.2), planes, 20, 1.5, 1.0, rng);
    }));
}

// A plane through the first camera's centre is seen edge-on: its points lie on a line in view 1
// up to the noise, and its homography (singular in truth) is not determined; its DLT fits the
// noise (error index about 100 px). SUBSPACE flags it (INCONSISTENT_PLANE) and returns that DLT;
// BUNDLE forces the shared motion on it (about 5 px). Every method sets PLANE_UNDETERMINED (see
// doc/api.md), and the model test leaves that plane out: the motion is shared, and the two other
// planes pass (the plane's excess over a DLT that fits the noise made it reject all 10 scenes).
TEST(MultiHomography_Degenerate, plane_through_a_camera_centre)
{
    const Summary s = summarize("plane through camera 1's centre", 10, [](int seed) {
        std::mt19937_64 rng(870 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
        // Plane 1 contains the centre of camera 1 (the origin): its image there is a line.
        const Vec3d through(0, 0, 9);
        Vec3d n = through.cross(Vec3d(1, 0.2, 0));
        n /= cv::norm(n);
        std::vector<PlaneSpec> planes = {{tilted(0.8, rng), Vec3d(-1, 0, 9)},
                                         {n, through},
                                         {tilted(1.0, rng), Vec3d(1.5, 1, 10)}};
        return buildScene(K, R, Vec3d(2, 0.3, 0.2), planes, 20, 1.5, 1.0, rng);
    });
    for (int m : kMethods)
        EXPECT_EQ(0, s.threw[m]) << kNames[m];
    for (int m : kMethods)
        EXPECT_GE(s.flagged[m][9], 8) << kNames[m];  // PLANE_UNDETERMINED
    // INCONSISTENT_PLANE: 8 of 10 until stop 38; since (8) weighs each plane as in its own
    // frame, the subspace fits the line-image plane in one more scene (SUBSPACE's mean error
    // 261 -> 236, BUNDLE's 14.6 -> 5.5). PLANE_UNDETERMINED above still flags it in every run.
    EXPECT_GE(s.flagged[REFINE_HOMOGRAPHIES_SUBSPACE][5], 7);
    EXPECT_LE(s.flagged[REFINE_HOMOGRAPHIES_BUNDLE][7], 1);    // MODEL_REJECTED
    EXPECT_LT(s.error[REFINE_HOMOGRAPHIES_BUNDLE], 0.2 * s.error[REFINE_HOMOGRAPHIES_DLT]);
}

// A noisy plane barely determined by its points (Sect. 5.1.1, 4 planes, sigma 1.5, r 5, seed 27:
// its DLT is 16 820 px off) is weighted down by step 8. The first-order reference of its
// consistency (consistencyReferences) means nothing there and is not used: the plane keeps the
// constrained homography (80 px), as before that reference. With it, the motion seemed to predict
// the plane worse than its DLT, and the DLT came back.
TEST(MultiHomography_Degenerate, undetermined_plane_keeps_the_chi_square_fallback)
{
    cv::multihomography::SyntheticSceneParams sp;
    sp.numPlanes = 4;
    sp.sigma = 1.5;
    sp.ratio = 5;
    sp.noisyPlane = 2;
    const cv::multihomography::SyntheticScene sc =
        cv::multihomography::generateSyntheticScene(sp, 27);
    RefineHomographiesParams params;
    RefineHomographiesReport report;
    std::vector<Mat> dlt, sub;
    params.method = REFINE_HOMOGRAPHIES_DLT;
    refineHomographies(sc.srcPoints, sc.dstPoints, dlt, report, params);
    ASSERT_NE(0, report.status & REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED);
    params.method = REFINE_HOMOGRAPHIES_SUBSPACE;
    refineHomographies(sc.srcPoints, sc.dstPoints, sub, report, params);
    EXPECT_NE(0, report.status & REFINE_HOMOGRAPHIES_PLANES_REWEIGHTED);
    const double eDlt =
        cv::multihomography::homographyErrorIndex(dlt[2], sc.cleanSrc[2], sc.cleanDst[2]);
    const double eSub =
        cv::multihomography::homographyErrorIndex(sub[2], sc.cleanSrc[2], sc.cleanDst[2]);
    std::printf("undetermined noisy plane: DLT %.1f px, SUBSPACE %.1f px\n", eDlt, eSub);
    EXPECT_GT(eDlt, 1000.0);
    EXPECT_LT(eSub, 0.1 * eDlt);
}

// One plane of 10^5 points beside two of 4: every method runs, the big plane's homography is as
// accurate as its DLT or better, the small ones gain from it.
TEST(MultiHomography_Degenerate, one_huge_plane_and_minimal_ones)
{
    std::mt19937_64 rng(901);
    const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
    const std::vector<PlaneSpec> planes = {{tilted(0.6, rng), Vec3d(-1, 0, 9)},
                                           {tilted(1.0, rng), Vec3d(1.5, 1, 10)},
                                           {tilted(1.0, rng), Vec3d(0, -1.5, 8)}};
    SyntheticScene sc = buildScene(K, R, Vec3d(2, 0.3, 0.2), planes, 100000, 1.5, 1.0, rng);
    for (int k = 1; k < 3; k++)
        for (std::vector<Mat>* v : {&sc.srcPoints, &sc.dstPoints, &sc.cleanSrc, &sc.cleanDst})
            (*v)[k] = (*v)[k].rowRange(0, 4).clone();
    double dltError[3] = {0, 0, 0};
    for (int m : {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                  REFINE_HOMOGRAPHIES_BUNDLE})
    {
        SCOPED_TRACE(kNames[m]);
        const int64 t0 = getTickCount();
        const Outcome r = run(sc, m);
        const double seconds = (getTickCount() - t0) / getTickFrequency();
        ASSERT_FALSE(r.threw) << r.message;
        ASSERT_TRUE(allFinite(r, 3));
        std::printf("[degenerate] 1e5 + 4 + 4 points, %-8s: error index %.4f %.4f %.4f, status "
                    "%d, %.2f s\n", kNames[m],
                    multihomography::homographyErrorIndex(r.H[0], sc.cleanSrc[0], sc.cleanDst[0]),
                    multihomography::homographyErrorIndex(r.H[1], sc.cleanSrc[1], sc.cleanDst[1]),
                    multihomography::homographyErrorIndex(r.H[2], sc.cleanSrc[2], sc.cleanDst[2]),
                    r.report.status, seconds);
        double e[3];
        for (int k = 0; k < 3; k++)
            e[k] = multihomography::homographyErrorIndex(r.H[k], sc.cleanSrc[k], sc.cleanDst[k]);
        if (m == REFINE_HOMOGRAPHIES_DLT)
            std::copy(e, e + 3, dltError);
        EXPECT_LE(e[0], 1.1 * dltError[0]);
        EXPECT_LE(e[1] + e[2], dltError[1] + dltError[2]);
    }
}

//! Bit-identical homographies, error and report numbers.
bool sameOutcome(const Outcome& a, const Outcome& b)
{
    const RefineHomographiesReport &x = a.report, &y = b.report;
    return a.threw == b.threw && bitIdentical(a.H, b.H) &&
           std::memcmp(&a.rms, &b.rms, sizeof(double)) == 0 && bitIdentical(x.t, y.t) &&
           bitIdentical(x.covariances, y.covariances) && x.objective == y.objective &&
           x.planeConsistency == y.planeConsistency && x.status == y.status &&
           x.refinementCost == y.refinementCost && x.modelTest == y.modelTest;
}

// The same input gives bit-identical output, whatever the method.
TEST(MultiHomography_Degenerate, every_method_is_deterministic)
{
    SyntheticSceneParams sp;
    sp.numPlanes = 4;
    sp.ratio = 3;
    const SyntheticScene sc = sceneWithRetries(sp, 17);
    for (int m : kMethods)
        EXPECT_TRUE(sameOutcome(run(sc, m), run(sc, m))) << kNames[m];
}

// 8 threads calling refineHomographies at once, on different scenes and methods, get exactly
// what serial calls get: no global mutable state.
TEST(MultiHomography_Degenerate, concurrent_calls_match_serial_ones)
{
    const int threads = 8, rounds = 10;
    std::vector<SyntheticScene> scenes;
    SyntheticSceneParams sp;
    for (int i = 0; i < threads; i++)
    {
        sp.numPlanes = 3 + i % 3;
        scenes.push_back(sceneWithRetries(sp, 100 + i));
    }
    const auto method = [](int i) { return kMethods[i % 4]; };
    std::vector<Outcome> serial;
    for (int i = 0; i < threads; i++)
        serial.push_back(run(scenes[i], method(i)));
    std::vector<std::vector<Outcome> > parallel(threads);
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; i++)
        pool.emplace_back([&, i]() {
            for (int k = 0; k < rounds; k++)
                parallel[i].push_back(run(scenes[i], method(i)));
        });
    for (std::thread& t : pool)
        t.join();
    for (int i = 0; i < threads; i++)
        for (int k = 0; k < rounds; k++)
            EXPECT_TRUE(sameOutcome(serial[i], parallel[i][k])) << i << " " << k;
}

// Four planes of 60 points and a small far one of 10 (a tenth of their width, off to the side,
// like Merton College I's smallest plane) at 2 px: the small plane's DLT is poorly determined.
// Its weight in (8) is made in its own frame and carried exactly to the joint frame; taken from
// its covariance mapped there, it pinned the column's scale along a DLT that the frame change
// had turned far from the truth, and the small plane dragged the subspace of all planes.
TEST(MultiHomography_Degenerate, small_far_plane_does_not_drag_the_subspace)
{
    const Summary s = summarize("small far plane", 20, [](int seed) {
        std::mt19937_64 rng(950 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
        const Vec3d t(2, 0.3, 0.2);
        const std::vector<PlaneSpec> big = {{tilted(0.8, rng), Vec3d(-1.5, -1, 9)},
                                            {tilted(0.8, rng), Vec3d(1.5, -1, 10)},
                                            {tilted(0.8, rng), Vec3d(-1.5, 1.5, 11)},
                                            {tilted(0.8, rng), Vec3d(1.5, 1.5, 9)}};
        SyntheticScene sc = buildScene(K, R, t, big, 60, 1.2, 1.5, rng);
        const SyntheticScene small =
            buildScene(K, R, t, {{tilted(0.8, rng), Vec3d(4, 3, 10)}}, 10, 0.4, 1.5, rng);
        sc.srcPoints.push_back(small.srcPoints[0]);
        sc.dstPoints.push_back(small.dstPoints[0]);
        sc.cleanSrc.push_back(small.cleanSrc[0]);
        sc.cleanDst.push_back(small.cleanDst[0]);
        sc.homographies.push_back(small.homographies[0]);
        return sc;
    });
    for (int m : kMethods)
        EXPECT_EQ(0, s.threw[m]) << kNames[m];
    EXPECT_LE(s.flagged[REFINE_HOMOGRAPHIES_SUBSPACE][5], 2);  // INCONSISTENT_PLANE
    EXPECT_LT(s.error[REFINE_HOMOGRAPHIES_SUBSPACE], 1.03 * s.error[REFINE_HOMOGRAPHIES_BUNDLE]);
}

} // namespace opencv_test
