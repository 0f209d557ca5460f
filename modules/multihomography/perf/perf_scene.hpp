// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The benchmark scenes: n random planes over two views, shared by the perf tests
// (perf_refine_homographies.cpp) and the samples/cpp/perf_refine benchmark.

#ifndef OPENCV_MULTIHOMOGRAPHY_PERF_SCENE_HPP
#define OPENCV_MULTIHOMOGRAPHY_PERF_SCENE_HPP

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

// generateSyntheticScene (Sect. 5.1.1 of Chen & Suter 2009) redraws all planes while one hides
// another and gives up beyond about 5 planes, so the benchmarks draw their own scenes.
namespace multihomography_perf {

using namespace cv;

const double kSigma = 1.0;        // noise, pixels
const double kFocal = 500.0;      // pixels
const double kHalfImage = 256.0;  // the first image spans (-256, 256)^2 pixels
const double kMaxPatch = 96.0;    // largest half-size of a plane's patch in it, pixels

struct Scene
{
    std::vector<Mat> src, dst;  // per plane, Nx2 CV_64F
};

// A seeded scene of n planes. Camera 1 is K[I|0], K = diag(f, f, 1); camera 2 maps a point to
// R(X - C), with R a rotation of up to ~5 degrees and C a baseline of 2-5 units, mostly lateral.
// Plane k passes at depth U(30, 50) through the centre of a square patch of the first image
// (centre U(-160, 160)^2, half-size U(64, 96) px, inside the image), its normal tilted by
// U(0, 50) degrees from the optical axis. Its points are drawn uniformly in the patch (redrawn
// where their depth is not within 0.5-2 times the centre's) and projected into camera 2 (not
// clipped). Gaussian noise of kSigma on both coordinates in both views, `ratio` times that on
// plane min(2, n - 1) (the same scene otherwise). The planes are transparent: none hides another.
inline Scene makeScene(int n, int points, int seed, double ratio = 1)
{
    std::seed_seq seq{seed, n, points};
    std::mt19937_64 rng(seq);
    auto uniform = [&rng](double a, double b) {
        return std::uniform_real_distribution<double>(a, b)(rng);
    };
    std::normal_distribution<double> noise(0.0, kSigma);

    Matx33d R;
    Rodrigues(Vec3d(uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05)), R);
    const Vec3d C = normalize(Vec3d(uniform(-1, 1), uniform(-1, 1), uniform(-0.3, 0.3))) *
                    uniform(2, 5);
    Scene sc;
    for (int k = 0; k < n; k++)
    {
        const double c = kHalfImage - kMaxPatch;
        const double cx = uniform(-c, c), cy = uniform(-c, c), half = uniform(64, kMaxPatch);
        const double depth0 = uniform(30, 50), tilt = uniform(0, 50) * CV_PI / 180,
                     azimuth = uniform(0, 2 * CV_PI);
        const Vec3d normal(std::sin(tilt) * std::cos(azimuth),
                           std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
        const double offset = normal.dot(Vec3d(cx / kFocal, cy / kFocal, 1) * depth0);
        Mat src(points, 2, CV_64F), dst(points, 2, CV_64F);
        const double r = k == std::min(2, n - 1) ? ratio : 1.0;
        for (int j = 0; j < points;)
        {
            const Vec3d ray((cx + uniform(-half, half)) / kFocal,
                            (cy + uniform(-half, half)) / kFocal, 1);
            const double depth = offset / normal.dot(ray);
            if (!(depth > 0.5 * depth0 && depth < 2 * depth0))
                continue;
            const Vec3d x2 = R * (ray * depth - C);
            src.at<double>(j, 0) = kFocal * ray[0] + r * noise(rng);
            src.at<double>(j, 1) = kFocal * ray[1] + r * noise(rng);
            dst.at<double>(j, 0) = kFocal * x2[0] / x2[2] + r * noise(rng);
            dst.at<double>(j, 1) = kFocal * x2[1] / x2[2] + r * noise(rng);
            j++;
        }
        sc.src.push_back(src);
        sc.dst.push_back(dst);
    }
    return sc;
}

} // namespace multihomography_perf

#endif
