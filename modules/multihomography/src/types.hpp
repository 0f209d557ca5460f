// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The shared small types: a plane's points, vectorization, the symmetric transfer error and
// findHomography's scaling.

#ifndef OPENCV_MULTIHOMOGRAPHY_TYPES_HPP
#define OPENCV_MULTIHOMOGRAPHY_TYPES_HPP

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

namespace cv { namespace multihomography { namespace detail {

typedef Eigen::Matrix<double, 9, 1> Vector9d;
typedef Eigen::Matrix<double, 9, 9> Matrix9d;
typedef Eigen::Matrix<double, 9, 3> Matrix93d;
typedef Eigen::Matrix<double, 9, 4> Matrix94d;

//! The correspondences of one plane: column j of `src` maps to column j of `dst`.
struct PlanePoints
{
    Eigen::Matrix2Xd src;
    Eigen::Matrix2Xd dst;
    int size() const { return (int)src.cols(); }
};

//! All planes' correspondences as one set.
inline PlanePoints concatenatePlanes(const std::vector<PlanePoints>& planes)
{
    Eigen::Index total = 0;
    for (const PlanePoints& p : planes)
        total += p.size();
    PlanePoints all;
    all.src.resize(2, total);
    all.dst.resize(2, total);
    Eigen::Index k = 0;
    for (const PlanePoints& p : planes)
    {
        all.src.middleCols(k, p.size()) = p.src;
        all.dst.middleCols(k, p.size()) = p.dst;
        k += p.size();
    }
    return all;
}

//! Symmetric transfer error of one correspondence: d(x', H x)^2 + d(x, H^-1 x')^2; infinite
//! when H or H^-1 maps the point to infinity or to 0 (0/0), as a nearly singular H can.
inline double symmetricTransfer2(const Eigen::Matrix3d& H, const Eigen::Matrix3d& Hinv,
                                 const Eigen::Vector2d& x, const Eigen::Vector2d& xp)
{
    const double e2 = ((H * x.homogeneous()).hnormalized() - xp).squaredNorm() +
                      ((Hinv * xp.homogeneous()).hnormalized() - x).squaredNorm();
    return std::isnan(e2) ? std::numeric_limits<double>::infinity() : e2;
}

//! `sum` plus the symmetric transfer errors of all of a plane's correspondences, added in their
//! order (so that sums over several planes can be accumulated in one variable).
inline double addSymmetricTransfer(const Eigen::Matrix3d& H, const Eigen::Matrix3d& Hinv,
                                   const PlanePoints& plane, double sum = 0)
{
    for (int j = 0; j < plane.size(); j++)
        sum += symmetricTransfer2(H, Hinv, plane.src.col(j), plane.dst.col(j));
    return sum;
}

//! The scale findHomography leaves a homography at, for h of unit norm: h33 unless it is tiny
//! (|h33| <= 1e-8), then 1 (unit Frobenius norm).
inline double findHomographyScale(const Vector9d& unitH)
{
    return std::abs(unitH[8]) > 1e-8 ? unitH[8] : 1.0;
}

//! Row-major vectorization h = vec(H^T) of a 3x3 matrix, the paper's convention.
inline Vector9d vecRowMajor(const Eigen::Matrix3d& H)
{
    Vector9d h;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            h[3 * r + c] = H(r, c);
    return h;
}

inline Eigen::Matrix3d unvecRowMajor(const Vector9d& h)
{
    Eigen::Matrix3d H;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            H(r, c) = h[3 * r + c];
    return H;
}

}}} // namespace cv::multihomography::detail

#endif
