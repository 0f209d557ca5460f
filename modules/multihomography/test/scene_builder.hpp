// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Scenes built from explicit geometry: cameras K [I | 0] and K [R | t], planes n^T X = d with
// points on a square patch around a centre, Gaussian noise sigma on both views.

#ifndef MULTIHOMOGRAPHY_TEST_SCENE_BUILDER_HPP
#define MULTIHOMOGRAPHY_TEST_SCENE_BUILDER_HPP

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>
#include <opencv2/multihomography/synthetic.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace mhtest {

using namespace cv;
using cv::multihomography::SyntheticScene;

struct PlaneSpec
{
    Vec3d normal;  //!< unit
    Vec3d center;  //!< a point of the plane, in front of the first camera
};

//! Points on the planes seen by both cameras, within the half width w of the plane patches,
//! with Gaussian noise sigma in both views; the true H_k = K (R + t n_k^T / d_k) K^-1.
inline SyntheticScene buildScene(const Matx33d& K, const Matx33d& R, const Vec3d& t,
                                 const std::vector<PlaneSpec>& planes, int points,
                                 double halfWidth, double sigma, std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> uni(-halfWidth, halfWidth);
    std::normal_distribution<double> gauss(0.0, 1.0);
    SyntheticScene sc;
    for (const PlaneSpec& pl : planes)
    {
        const Vec3d n = pl.normal;
        const double d = n.dot(pl.center);
        Vec3d e1 = n.cross(std::abs(n[0]) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0));
        e1 /= norm(e1);
        const Vec3d e2 = n.cross(e1);
        Mat src(points, 2, CV_64F), dst(points, 2, CV_64F);
        for (int j = 0; j < points;)
        {
            const double a = uni(rng), b = uni(rng);
            const Vec3d X = pl.center + a * e1 + b * e2;
            const Vec3d x = K * X, xp = K * (R * X + t);
            if (x[2] <= 0 || xp[2] <= 0)
                continue;
            src.at<double>(j, 0) = x[0] / x[2];
            src.at<double>(j, 1) = x[1] / x[2];
            dst.at<double>(j, 0) = xp[0] / xp[2];
            dst.at<double>(j, 1) = xp[1] / xp[2];
            j++;
        }
        sc.cleanSrc.push_back(src.clone());
        sc.cleanDst.push_back(dst.clone());
        for (int j = 0; j < points; j++)
            for (int c = 0; c < 2; c++)
            {
                src.at<double>(j, c) += sigma * gauss(rng);
                dst.at<double>(j, c) += sigma * gauss(rng);
            }
        sc.srcPoints.push_back(src);
        sc.dstPoints.push_back(dst);
        const Matx33d H = K * (R + Matx31d(t) * Matx13d(n[0], n[1], n[2]) * (1.0 / d)) * K.inv();
        sc.homographies.push_back(Mat(H * (1.0 / H(2, 2))));
        sc.sigmas.push_back(sigma);
    }
    const Vec3d e = K * t;
    sc.t = norm(e) > 0 ? Mat(e / norm(e)) : Mat(Mat::zeros(3, 1, CV_64F));
    return sc;
}

inline Matx33d randomRotation(double maxAngle, std::mt19937_64& rng)
{
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> angle(0.3 * maxAngle, maxAngle);
    const double x = gauss(rng), y = gauss(rng), z = gauss(rng);
    Vec3d axis(x, y, z);
    axis *= angle(rng) / norm(axis);
    Matx33d R;
    Rodrigues(axis, R);
    return R;
}

inline Vec3d tilted(double maxTilt, std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> tilt(0, maxTilt), azimuth(0, 2 * CV_PI);
    const double a = tilt(rng), b = azimuth(rng);
    // Facing the camera: normal towards -z, tilted by a.
    return Vec3d(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), -std::cos(a));
}

inline Matx33d randomK(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> f(600, 1000), c(-20, 20);
    const double fx = f(rng), cx = c(rng), fy = f(rng), cy = c(rng);
    return Matx33d(fx, 0, cx, 0, fy, cy, 0, 0, 1);
}

} // namespace mhtest

#endif
