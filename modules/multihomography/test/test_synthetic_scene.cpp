// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The synthetic scene generator of Sect. 5.1.1.

#include "test_precomp.hpp"

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>

#include "test_common.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace mhtest;
using namespace cv::multihomography;

Vec3d toVec3(const Mat& m)
{
    CV_Assert(m.total() == 3 && m.type() == CV_64F);
    return Vec3d(m.ptr<double>()[0], m.ptr<double>()[1], m.ptr<double>()[2]);
}

Matx33d toMatx33(const Mat& m)
{
    CV_Assert(m.rows == 3 && m.cols == 3 && m.type() == CV_64F);
    return Matx33d(m.ptr<double>());
}

Vec2d row(const Mat& pts, int j)
{
    return Vec2d(pts.at<double>(j, 0), pts.at<double>(j, 1));
}

Vec2d apply(const Matx33d& H, const Vec2d& x)
{
    const Vec3d y = H * Vec3d(x[0], x[1], 1);
    return Vec2d(y[0] / y[2], y[1] / y[2]);
}

//! Camera center: the right null vector of P (3x4), inhomogeneous.
Vec3d cameraCenter(const Mat& P)
{
    Mat w, u, vt;
    SVD::compute(P, w, u, vt, SVD::FULL_UV);
    const Mat c = vt.row(3);
    return Vec3d(c.at<double>(0) / c.at<double>(3), c.at<double>(1) / c.at<double>(3),
                 c.at<double>(2) / c.at<double>(3));
}

bool sameScene(const SyntheticScene& a, const SyntheticScene& b)
{
    return bitIdentical(a.srcPoints, b.srcPoints) && bitIdentical(a.dstPoints, b.dstPoints) &&
           bitIdentical(a.cleanSrc, b.cleanSrc) && bitIdentical(a.cleanDst, b.cleanDst) &&
           bitIdentical(a.homographies, b.homographies) && bitIdentical(a.A, b.A) &&
           bitIdentical(a.t, b.t) && bitIdentical(a.v, b.v) && bitIdentical(a.P1, b.P1) &&
           bitIdentical(a.P2, b.P2) && a.sigmas == b.sigmas;
}

SyntheticSceneParams defaultParams()
{
    return SyntheticSceneParams();
}

TEST(MultiHomography_SyntheticScene, default_params)
{
    const SyntheticSceneParams p;
    EXPECT_EQ(3, p.numPlanes);
    EXPECT_EQ(20, p.pointsPerPlane);
    EXPECT_EQ(1.0, p.sigma);
    EXPECT_EQ(1.0, p.ratio);
    EXPECT_EQ(2, p.noisyPlane);
    EXPECT_EQ(256.0, p.imageHalfSize);
    EXPECT_TRUE(p.occlusion);
}

TEST(MultiHomography_SyntheticScene, layout)
{
    SyntheticSceneParams p;
    p.numPlanes = 4;
    p.pointsPerPlane = 13;
    p.noisyPlane = 3;
    p.ratio = 2;
    const SyntheticScene s = generateSyntheticScene(p, 7);
    ASSERT_EQ(4u, s.srcPoints.size());
    ASSERT_EQ(4u, s.dstPoints.size());
    ASSERT_EQ(4u, s.cleanSrc.size());
    ASSERT_EQ(4u, s.cleanDst.size());
    ASSERT_EQ(4u, s.homographies.size());
    ASSERT_EQ(4u, s.v.size());
    ASSERT_EQ(4u, s.sigmas.size());
    for (int k = 0; k < 4; k++)
    {
        for (const Mat* m : {&s.srcPoints[k], &s.dstPoints[k], &s.cleanSrc[k], &s.cleanDst[k]})
        {
            EXPECT_EQ(13, m->rows);
            EXPECT_EQ(2, m->cols);
            EXPECT_EQ(CV_64F, m->type());
        }
        EXPECT_EQ(Size(3, 3), s.homographies[k].size());
        EXPECT_EQ(CV_64F, s.homographies[k].type());
        EXPECT_EQ(Size(1, 3), s.v[k].size());
        EXPECT_DOUBLE_EQ(k == 3 ? 2.0 : 1.0, s.sigmas[k]);
    }
    EXPECT_EQ(Size(3, 3), s.A.size());
    EXPECT_EQ(Size(1, 3), s.t.size());
    EXPECT_EQ(Size(4, 3), s.P1.size());
    EXPECT_EQ(Size(4, 3), s.P2.size());
}

TEST(MultiHomography_SyntheticScene, points_within_half_size)
{
    for (double half : {256.0, 100.0, 1000.0})
    {
        SyntheticSceneParams p;
        p.imageHalfSize = half;
        for (int seed = 0; seed < 50; seed++)
        {
            const SyntheticScene s = generateSyntheticScene(p, seed);
            double maxAbs = 0;
            for (int k = 0; k < p.numPlanes; k++)
                for (const Mat* m : {&s.cleanSrc[k], &s.cleanDst[k]})
                {
                    double mn, mx;
                    minMaxLoc(*m, &mn, &mx);
                    EXPECT_GT(mn, -half) << "seed " << seed;
                    EXPECT_LT(mx, half) << "seed " << seed;
                    maxAbs = std::max(maxAbs, std::max(-mn, mx));
                }
            // The common scale fills the square.
            EXPECT_NEAR(half, maxAbs, 1e-9 * half) << "seed " << seed;
        }
    }
}

TEST(MultiHomography_SyntheticScene, true_homographies_map_clean_points)
{
    SyntheticSceneParams p;
    p.numPlanes = 4;
    p.noisyPlane = -1;
    for (int seed = 0; seed < 50; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(p, seed);
        for (int k = 0; k < p.numPlanes; k++)
        {
            const Matx33d H = toMatx33(s.homographies[k]);
            EXPECT_EQ(1.0, H(2, 2));
            const Matx33d Hinv = H.inv();
            for (int j = 0; j < p.pointsPerPlane; j++)
            {
                const Vec2d x = row(s.cleanSrc[k], j), xp = row(s.cleanDst[k], j);
                EXPECT_LE(cv::norm(apply(H, x) - xp), 1e-9 * std::max(1.0, cv::norm(xp)))
                    << "seed " << seed << " plane " << k << " point " << j;
                EXPECT_LE(cv::norm(apply(Hinv, xp) - x), 1e-9 * std::max(1.0, cv::norm(x)))
                    << "seed " << seed << " plane " << k << " point " << j;
            }
            EXPECT_LT(homographyErrorIndex(s.homographies[k], s.cleanSrc[k], s.cleanDst[k]),
                      1e-9 * p.imageHalfSize);
        }
    }
}

TEST(MultiHomography_SyntheticScene, homographies_have_canonical_form)
{
    for (int seed = 0; seed < 50; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(defaultParams(), seed);
        const Matx33d A = toMatx33(s.A);
        const Vec3d t = toVec3(s.t);
        EXPECT_NEAR(1.0, cv::norm(t), 1e-12);
        for (size_t k = 0; k < s.homographies.size(); k++)
        {
            const Matx33d M = A + t * toVec3(s.v[k]).t();
            const Matx33d H = toMatx33(s.homographies[k]);
            // H = (A + t v^T) / h33, exactly up to round-off.
            EXPECT_LE(cv::norm(M * (1 / M(2, 2)) - H), 1e-12 * cv::norm(H)) << "seed " << seed;
        }
        // A = K R2 R1^T K^-1 is similar to a rotation: det 1.
        EXPECT_NEAR(1.0, determinant(A), 1e-9);
    }
}

TEST(MultiHomography_SyntheticScene, t_is_the_epipole)
{
    for (int seed = 0; seed < 50; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(defaultParams(), seed);
        const Vec3d t = toVec3(s.t);
        const Vec3d C1 = cameraCenter(s.P1), C2 = cameraCenter(s.P2);
        Mat C1h = Mat(Vec4d(C1[0], C1[1], C1[2], 1));
        const Vec3d e2 = toVec3(Mat(s.P2 * C1h));
        // Same direction and sign.
        EXPECT_NEAR(1.0, e2.dot(t) / cv::norm(e2), 1e-12) << "seed " << seed;

        // t^T F = 0 for the fundamental matrix F = [e2]_x P2 P1^+ of the cameras.
        Mat P1pinv;
        invert(s.P1, P1pinv, DECOMP_SVD);
        const Matx33d ex(0, -e2[2], e2[1], e2[2], 0, -e2[0], -e2[1], e2[0], 0);
        const Matx33d F = ex * toMatx33(Mat(s.P2 * P1pinv));
        const Matx33d Fn = F * (1 / cv::norm(F));
        EXPECT_LT(cv::norm(Fn.t() * t), 1e-12) << "seed " << seed;
        // The clean correspondences satisfy the epipolar constraint, and H^T F is skew.
        for (size_t k = 0; k < s.homographies.size(); k++)
        {
            const Matx33d H = toMatx33(s.homographies[k]);
            const Matx33d HF = H.t() * Fn;
            EXPECT_LT(cv::norm(HF + HF.t()), 1e-9 * cv::norm(H)) << "seed " << seed;
            for (int j = 0; j < s.cleanSrc[k].rows; j++)
            {
                const Vec2d x = row(s.cleanSrc[k], j), xp = row(s.cleanDst[k], j);
                const Vec3d l = Fn * Vec3d(x[0], x[1], 1);
                const double d = Vec3d(xp[0], xp[1], 1).dot(l) / std::hypot(l[0], l[1]);
                EXPECT_LT(std::abs(d), 1e-8) << "seed " << seed;
            }
        }
    }
}

// Recomputes the scene geometry from the cameras and the noise-free points alone.
TEST(MultiHomography_SyntheticScene, geometry_follows_the_protocol)
{
    SyntheticSceneParams p;
    p.pointsPerPlane = 30;
    int n = 0;
    for (int seed = 0; seed < 100; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(p, seed);
        // Cameras on z = 0, the first in [0, 3]^2, the second at minus it within 0.3.
        const Vec3d C1 = cameraCenter(s.P1), C2 = cameraCenter(s.P2);
        EXPECT_NEAR(0, C1[2], 1e-9);
        EXPECT_NEAR(0, C2[2], 1e-9);
        EXPECT_GE(C1[0], -1e-9);
        EXPECT_LE(C1[0], 3 + 1e-9);
        EXPECT_GE(C1[1], -1e-9);
        EXPECT_LE(C1[1], 3 + 1e-9);
        EXPECT_LE(std::abs(C2[0] + C1[0]), 0.3 + 1e-9);
        EXPECT_LE(std::abs(C2[1] + C1[1]), 0.3 + 1e-9);
        // Both optical axes pass through (0, 0, 40): it projects on the principal point, in
        // front of both cameras.
        for (const Mat* P : {&s.P1, &s.P2})
        {
            const Vec3d y = toVec3(Mat(*P * Mat(Vec4d(0, 0, 40, 1))));
            EXPECT_GT(y[2], 0);
            EXPECT_LT(std::hypot(y[0], y[1]) / y[2], 1e-9);
            // K = diag(s, s, 1) and R orthonormal: the left 3x3 is s R up to the last row.
            const Matx33d M = toMatx33(Mat((*P)(Rect(0, 0, 3, 3)).clone()));
            const double sc = cv::norm(Vec3d(M(0, 0), M(0, 1), M(0, 2)));
            const Matx33d R(M(0, 0) / sc, M(0, 1) / sc, M(0, 2) / sc, M(1, 0) / sc,
                            M(1, 1) / sc, M(1, 2) / sc, M(2, 0), M(2, 1), M(2, 2));
            EXPECT_LT(cv::norm(R * R.t() - Matx33d::eye()), 1e-12);
            EXPECT_NEAR(1.0, determinant(R), 1e-12);
        }

        // Triangulate every plane and fit its plane.
        std::vector<Vec4d> planes;
        std::vector<Mat> X(p.numPlanes);
        for (int k = 0; k < p.numPlanes; k++)
        {
            Mat Xh;
            triangulatePoints(s.P1, s.P2, s.cleanSrc[k].t(), s.cleanDst[k].t(), Xh);
            X[k] = Mat(p.pointsPerPlane, 3, CV_64F);
            for (int j = 0; j < p.pointsPerPlane; j++)
                for (int c = 0; c < 3; c++)
                    X[k].at<double>(j, c) = Xh.at<double>(c, j) / Xh.at<double>(3, j);
            Mat centroid;
            reduce(X[k], centroid, 0, REDUCE_AVG);
            Mat centered = X[k] - repeat(centroid, p.pointsPerPlane, 1);
            Mat w, u, vt;
            SVD::compute(centered, w, u, vt);
            EXPECT_LT(w.at<double>(2), 1e-7 * w.at<double>(0)) << "points not coplanar";
            Vec3d nrm(vt.at<double>(2, 0), vt.at<double>(2, 1), vt.at<double>(2, 2));
            if (nrm[2] < 0)
                nrm = -nrm;
            const double c = nrm.dot(Vec3d(centroid.at<double>(0), centroid.at<double>(1),
                                           centroid.at<double>(2)));
            planes.push_back(Vec4d(nrm[0], nrm[1], nrm[2], c));
            // Angle between the z-axis and the plane, and where the plane meets the z-axis.
            const double angle = std::asin(std::min(1.0, nrm[2])) * 180 / CV_PI;
            EXPECT_GE(angle, 45 - 1e-6) << "seed " << seed << " plane " << k;
            EXPECT_LE(angle, 80 + 1e-6) << "seed " << seed << " plane " << k;
            const double delta = c / nrm[2];
            EXPECT_GE(delta, 35 - 1e-6) << "seed " << seed << " plane " << k;
            EXPECT_LE(delta, 45 + 1e-6) << "seed " << seed << " plane " << k;
            for (int j = 0; j < p.pointsPerPlane; j++)
            {
                EXPECT_LE(std::abs(X[k].at<double>(j, 0)), 10 + 1e-6);
                EXPECT_LE(std::abs(X[k].at<double>(j, 1)), 10 + 1e-6);
            }
        }
        // No point is hidden from either camera by another plane's segment.
        for (int k = 0; k < p.numPlanes; k++)
            for (int j = 0; j < p.pointsPerPlane; j++)
            {
                const Vec3d Xj(X[k].at<double>(j, 0), X[k].at<double>(j, 1),
                               X[k].at<double>(j, 2));
                for (const Vec3d& C : {C1, C2})
                    for (int m = 0; m < p.numPlanes; m++)
                    {
                        if (m == k)
                            continue;
                        const Vec3d nm(planes[m][0], planes[m][1], planes[m][2]);
                        const double sRay = (planes[m][3] - nm.dot(C)) / nm.dot(Xj - C);
                        if (sRay <= 1e-6 || sRay >= 1 - 1e-6)
                            continue;
                        const Vec3d P = C + sRay * (Xj - C);
                        EXPECT_FALSE(std::abs(P[0]) < 10 - 1e-6 && std::abs(P[1]) < 10 - 1e-6)
                            << "seed " << seed << ": point " << j << " of plane " << k
                            << " hidden by plane " << m;
                    }
                n++;
            }
    }
    EXPECT_EQ(100 * 3 * 30, n);
}

TEST(MultiHomography_SyntheticScene, deterministic_for_a_seed)
{
    SyntheticSceneParams p;
    p.ratio = 3;
    for (int seed : {0, 1, 42, -5, 123456789})
    {
        const SyntheticScene a = generateSyntheticScene(p, seed);
        const SyntheticScene b = generateSyntheticScene(p, seed);
        EXPECT_TRUE(sameScene(a, b)) << "seed " << seed;
        const SyntheticScene c = generateSyntheticScene(p, seed + 1);
        EXPECT_FALSE(bitIdentical(a.cleanSrc, c.cleanSrc)) << "seed " << seed;
        EXPECT_FALSE(bitIdentical(a.A, c.A)) << "seed " << seed;
        EXPECT_FALSE(bitIdentical(a.srcPoints, c.srcPoints)) << "seed " << seed;
    }
}

TEST(MultiHomography_SyntheticScene, noise_level_changes_only_the_noise_magnitude)
{
    SyntheticSceneParams p1, p2;
    p1.sigma = 1;
    p1.ratio = 1;
    p2.sigma = 2;
    p2.ratio = 3;
    const SyntheticScene a = generateSyntheticScene(p1, 11), b = generateSyntheticScene(p2, 11);
    EXPECT_TRUE(bitIdentical(a.cleanSrc, b.cleanSrc));
    EXPECT_TRUE(bitIdentical(a.cleanDst, b.cleanDst));
    EXPECT_TRUE(bitIdentical(a.homographies, b.homographies));
    for (int k = 0; k < 3; k++)
    {
        const double f = k == 2 ? 6 : 2;
        EXPECT_LT(cv::norm(Mat(b.srcPoints[k] - b.cleanSrc[k]) -
                           f * (a.srcPoints[k] - a.cleanSrc[k])),
                  1e-9);
        EXPECT_LT(cv::norm(Mat(b.dstPoints[k] - b.cleanDst[k]) -
                           f * (a.dstPoints[k] - a.cleanDst[k])),
                  1e-9);
    }
    // sigma = 0: the noisy points are the clean ones.
    SyntheticSceneParams p0;
    p0.sigma = 0;
    const SyntheticScene z = generateSyntheticScene(p0, 11);
    EXPECT_TRUE(bitIdentical(z.srcPoints, z.cleanSrc));
    EXPECT_TRUE(bitIdentical(z.dstPoints, z.cleanDst));
}

TEST(MultiHomography_SyntheticScene, noise_statistics)
{
    SyntheticSceneParams p;
    p.sigma = 1.5;
    p.ratio = 4;
    p.noisyPlane = 1;
    // Per plane kind (ordinary / noisy): sum, sum of squares and count of the noise samples.
    double sum[2] = {0, 0}, sumSq[2] = {0, 0}, cnt[2] = {0, 0};
    double cross = 0; // correlation of x and y noise
    for (int seed = 0; seed < 200; seed++)
    {
        const SyntheticScene s = generateSyntheticScene(p, 1000 + seed);
        for (int k = 0; k < p.numPlanes; k++)
        {
            const int kind = k == p.noisyPlane ? 1 : 0;
            for (int view = 0; view < 2; view++)
            {
                const Mat e = view == 0 ? Mat(s.srcPoints[k] - s.cleanSrc[k])
                                        : Mat(s.dstPoints[k] - s.cleanDst[k]);
                for (int j = 0; j < e.rows; j++)
                {
                    for (int c = 0; c < 2; c++)
                    {
                        const double d = e.at<double>(j, c);
                        sum[kind] += d;
                        sumSq[kind] += d * d;
                        cnt[kind] += 1;
                    }
                    if (kind == 0)
                        cross += e.at<double>(j, 0) * e.at<double>(j, 1);
                }
            }
        }
    }
    ASSERT_EQ(200 * 2 * 20 * 2 * 2, cnt[0]);
    ASSERT_EQ(200 * 20 * 2 * 2, cnt[1]);
    const double expected[2] = {p.sigma, p.ratio * p.sigma};
    for (int kind = 0; kind < 2; kind++)
    {
        const double mean = sum[kind] / cnt[kind];
        const double sd = std::sqrt((sumSq[kind] - cnt[kind] * mean * mean) / (cnt[kind] - 1));
        std::printf("[ INFO ] noise %s planes: mean %.4f, std %.4f (expected %.4f), %d samples\n",
                    kind ? "noisy" : "ordinary", mean, sd, expected[kind], (int)cnt[kind]);
        EXPECT_NEAR(expected[kind], sd, 0.03 * expected[kind]);
        EXPECT_NEAR(0.0, mean, 5 * expected[kind] / std::sqrt(cnt[kind]));
    }
    // x and y noises are uncorrelated.
    const double rho = cross / (cnt[0] / 2) / (p.sigma * p.sigma);
    EXPECT_NEAR(0.0, rho, 5 / std::sqrt(cnt[0] / 2));
}

TEST(MultiHomography_SyntheticScene, other_plane_counts)
{
    for (int planes : {1, 2, 4, 5})
    {
        SyntheticSceneParams p;
        p.numPlanes = planes;
        p.noisyPlane = planes - 1;
        for (int seed = 0; seed < 10; seed++)
        {
            const SyntheticScene s = generateSyntheticScene(p, seed);
            ASSERT_EQ((size_t)planes, s.homographies.size());
            for (int k = 0; k < planes; k++)
                EXPECT_LT(homographyErrorIndex(s.homographies[k], s.cleanSrc[k], s.cleanDst[k]),
                          1e-9 * p.imageHalfSize);
        }
    }
}

// Transparent segments (occlusion = false): 8 and 12 planes can be drawn (with occlusion the
// redraws give up), the true homographies stay exact, and some kept points lie behind another
// plane's segment as seen from a camera, which the default never keeps
// (geometry_follows_the_protocol).
TEST(MultiHomography_SyntheticScene, transparent_planes)
{
    int hidden = 0;
    for (int planes : {8, 12})
    {
        SyntheticSceneParams p;
        p.numPlanes = planes;
        p.occlusion = false;
        for (int seed = 0; seed < 5; seed++)
        {
            const SyntheticScene s = generateSyntheticScene(p, seed);
            ASSERT_EQ((size_t)planes, s.homographies.size());
            // Each plane's triangulated points (homogeneous rows) and the plane through them.
            std::vector<Mat> X(planes);
            std::vector<Vec4d> plane(planes);
            for (int k = 0; k < planes; k++)
            {
                EXPECT_LT(homographyErrorIndex(s.homographies[k], s.cleanSrc[k], s.cleanDst[k]),
                          1e-9 * p.imageHalfSize);
                Mat Xh;
                triangulatePoints(s.P1, s.P2, s.cleanSrc[k].t(), s.cleanDst[k].t(), Xh);
                X[k] = Xh.t();
                for (int j = 0; j < p.pointsPerPlane; j++)
                    X[k].row(j) /= X[k].at<double>(j, 3);
                Mat w, u, vt;
                SVD::compute(X[k], w, u, vt, SVD::FULL_UV);
                plane[k] = Vec4d(vt.at<double>(3, 0), vt.at<double>(3, 1), vt.at<double>(3, 2),
                                 vt.at<double>(3, 3));
            }
            const Vec3d C1 = cameraCenter(s.P1), C2 = cameraCenter(s.P2);
            for (int k = 0; k < planes; k++)
                for (int j = 0; j < p.pointsPerPlane; j++)
                {
                    const Vec3d Xj(X[k].at<double>(j, 0), X[k].at<double>(j, 1),
                                   X[k].at<double>(j, 2));
                    bool behind = false;
                    for (const Vec3d& C : {C1, C2})
                        for (int m = 0; m < planes; m++)
                        {
                            const Vec3d nm(plane[m][0], plane[m][1], plane[m][2]);
                            const double sRay = -(nm.dot(C) + plane[m][3]) / nm.dot(Xj - C);
                            if (m == k || sRay <= 1e-6 || sRay >= 1 - 1e-6)
                                continue;
                            const Vec3d P = C + sRay * (Xj - C);
                            behind |= std::abs(P[0]) < 10 - 1e-6 && std::abs(P[1]) < 10 - 1e-6;
                        }
                    hidden += behind;
                }
        }
    }
    std::printf("transparent planes: %d of %d kept points lie behind another plane's segment\n",
                hidden, 5 * 20 * (8 + 12));
    EXPECT_GT(hidden, 0);
}

TEST(MultiHomography_SyntheticScene, error_index_zero_for_truth_and_positive_on_noise)
{
    const SyntheticScene s = generateSyntheticScene(defaultParams(), 3);
    for (int k = 0; k < 3; k++)
    {
        EXPECT_LT(homographyErrorIndex(s.homographies[k], s.cleanSrc[k], s.cleanDst[k]), 1e-9);
        const Mat H = findHomography(s.srcPoints[k], s.dstPoints[k], 0);
        const double e = homographyErrorIndex(H, s.cleanSrc[k], s.cleanDst[k]);
        EXPECT_GT(e, 0.01);
        EXPECT_LT(e, 10.0);
    }
}

TEST(MultiHomography_SyntheticScene, error_index_hand_computation)
{
    // H = diag(2, 2, 1) with one extra translation of (1, 0).
    const Matx33d H(2, 0, 1, 0, 2, 0, 0, 0, 1);
    // x = (1, 0) -> H x = (3, 0); x' = (3, 1): forward 1. H^-1 x' = ((3-1)/2, 1/2) = (1, 0.5):
    // backward 0.25. x = (0, 0) -> (1, 0); x' = (1, 0): 0 and 0.
    // x = (2, 2) -> (5, 4); x' = (7, 4): forward 4; H^-1 x' = (3, 2): backward 1.
    // Sum 6.25 over 2p = 6.
    std::vector<Point2d> src = {{1, 0}, {0, 0}, {2, 2}};
    std::vector<Point2d> dst = {{3, 1}, {1, 0}, {7, 4}};
    const double expected = std::sqrt(6.25 / 6);
    EXPECT_NEAR(expected, homographyErrorIndex(Mat(H), src, dst), 1e-15);
    // Invariant to the scale (and sign) of H, and accepts CV_32F and other layouts.
    EXPECT_NEAR(expected, homographyErrorIndex(Mat(H * -3.5), src, dst), 1e-14);
    Mat H32;
    Mat(H).convertTo(H32, CV_32F);
    std::vector<Point2f> src32(src.begin(), src.end()), dst32(dst.begin(), dst.end());
    EXPECT_NEAR(expected, homographyErrorIndex(H32, src32, dst32), 1e-6);
    const Mat srcNx2 = Mat(src).reshape(1, 3).clone(), dstNx2 = Mat(dst).reshape(1, 3).clone();
    ASSERT_EQ(2, srcNx2.cols);
    EXPECT_NEAR(expected, homographyErrorIndex(Mat(H), srcNx2, dstNx2), 1e-15);
    // A projective example: H = [1 0 0; 0 1 0; 1 0 1], x = (1, 0) -> (0.5, 0); x' = (0.5, 0)
    // fits; x = (0, 1) -> (0, 1); x' = (0, 2): forward 1; H^-1 = [1 0 0; 0 1 0; -1 0 1],
    // H^-1 x' = (0, 2): backward 1. Sum 2 over 4.
    const Matx33d G(1, 0, 0, 0, 1, 0, 1, 0, 1);
    std::vector<Point2d> s2 = {{1, 0}, {0, 1}}, d2 = {{0.5, 0}, {0, 2}};
    EXPECT_NEAR(std::sqrt(0.5), homographyErrorIndex(Mat(G), s2, d2), 1e-15);
}

TEST(MultiHomography_SyntheticScene, error_index_bad_input)
{
    std::vector<Point2d> src = {{1, 0}, {0, 0}}, dst = {{3, 1}, {1, 0}};
    const Mat I = Mat::eye(3, 3, CV_64F);
    EXPECT_THROW(homographyErrorIndex(Mat::eye(2, 3, CV_64F), src, dst), cv::Exception);
    EXPECT_THROW(homographyErrorIndex(Mat::eye(3, 3, CV_32S), src, dst), cv::Exception);
    EXPECT_THROW(homographyErrorIndex(Mat::zeros(3, 3, CV_64F), src, dst), cv::Exception);
    Mat singular = Mat(Matx33d(1, 2, 3, 2, 4, 6, 0, 0, 1));
    EXPECT_THROW(homographyErrorIndex(singular, src, dst), cv::Exception);
    Mat nanH = I.clone();
    nanH.at<double>(0, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(homographyErrorIndex(nanH, src, dst), cv::Exception);
    std::vector<Point2d> one = {{1, 0}};
    EXPECT_THROW(homographyErrorIndex(I, src, one), cv::Exception);
    std::vector<Point2d> none;
    EXPECT_THROW(homographyErrorIndex(I, none, none), cv::Exception);
    std::vector<Point2d> nanPts = {{1, 0}, {std::numeric_limits<double>::infinity(), 0}};
    EXPECT_THROW(homographyErrorIndex(I, nanPts, dst), cv::Exception);
    EXPECT_THROW(homographyErrorIndex(I, Mat::zeros(2, 3, CV_64F), Mat::zeros(2, 3, CV_64F)),
                 cv::Exception);
    EXPECT_NO_THROW(homographyErrorIndex(I, src, dst));
}

TEST(MultiHomography_SyntheticScene, bad_params)
{
    auto expectThrowWith = [](const SyntheticSceneParams& p, const char* field) {
        try
        {
            generateSyntheticScene(p, 0);
            ADD_FAILURE() << "no exception for " << field;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string::npos, e.err.find(field)) << e.err;
        }
    };
    SyntheticSceneParams p;
    p = SyntheticSceneParams();
    p.numPlanes = 0;
    expectThrowWith(p, "numPlanes");
    p = SyntheticSceneParams();
    p.pointsPerPlane = 3;
    expectThrowWith(p, "pointsPerPlane");
    p = SyntheticSceneParams();
    p.sigma = -1;
    expectThrowWith(p, "sigma");
    p = SyntheticSceneParams();
    p.sigma = std::numeric_limits<double>::quiet_NaN();
    expectThrowWith(p, "sigma");
    p = SyntheticSceneParams();
    p.ratio = -0.5;
    expectThrowWith(p, "ratio");
    p = SyntheticSceneParams();
    p.ratio = std::numeric_limits<double>::infinity();
    expectThrowWith(p, "ratio");
    p = SyntheticSceneParams();
    p.noisyPlane = 3;
    expectThrowWith(p, "noisyPlane");
    p = SyntheticSceneParams();
    p.noisyPlane = -2;
    expectThrowWith(p, "noisyPlane");
    p = SyntheticSceneParams();
    p.numPlanes = 2; // the default noisyPlane 2 does not exist
    expectThrowWith(p, "noisyPlane");
    p = SyntheticSceneParams();
    p.imageHalfSize = 0;
    expectThrowWith(p, "imageHalfSize");
    p = SyntheticSceneParams();
    p.noisyPlane = -1;
    EXPECT_NO_THROW(generateSyntheticScene(p, 0));
    // Far too many planes: they hide each other, no configuration is found.
    p = SyntheticSceneParams();
    p.numPlanes = 40;
    EXPECT_THROW(generateSyntheticScene(p, 0), cv::Exception);
}

} // namespace

} // namespace opencv_test
