// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#ifndef OPENCV_MULTIHOMOGRAPHY_BUNDLE_ADJUSTMENT_HPP
#define OPENCV_MULTIHOMOGRAPHY_BUNDLE_ADJUSTMENT_HPP

#include <opencv2/core.hpp>
#include <vector>

namespace cv { namespace multihomography { namespace detail {

//! Result of bundleAdjustHomographies. Costs are the objective (17) (or (18) when sigmas were
//! given) itself, i.e. the plain sum of the (weighted) squared distances in pixels, not Ceres'
//! half of it. When the objective cannot be evaluated at the start (a point mapped to infinity),
//! both costs are +inf, the homographies are the initial ones and converged is false.
struct BundleAdjustmentResult
{
    //! One homography per plane, pixel coordinates, x' ~ H x, scaled so that h33 = 1 (unit
    //! Frobenius norm instead when |h33| is tiny).
    std::vector<Matx33d> homographies;
    double initialCost;
    double finalCost;
    //! Levenberg-Marquardt iterations (successful or not) performed by Ceres.
    int iterations;
    //! True when the solver stopped on a convergence criterion (see the .cpp), false when it hit
    //! the iteration limit (500) or failed.
    bool converged;
};

/** The bundle adjustment variant (17)/(18) of Chen & Suter (2009), Sect. 5: minimizes over A
(general 3x3), t and the v_k

  sum_k sum_j [ d(x'_j, (A + t v_k^T) x_j)^2 + d(x_j, (A + t v_k^T)^-1 x'_j)^2 ] / sigma_k^2

(sigma_k = 1 when `sigmas` is empty: objective (17)), starting from (A, t, v) given in pixel
coordinates, with Ceres' Levenberg-Marquardt. src[k] and dst[k] are the correspondences of plane
k (at least one per plane, all finite); v.size() and, when not empty, sigmas.size() must equal
the number of planes, sigmas finite and > 0. Invalid input raises cv::Exception. */
BundleAdjustmentResult bundleAdjustHomographies(const std::vector<std::vector<Point2d> >& src,
                                                const std::vector<std::vector<Point2d> >& dst,
                                                const Matx33d& A, const Vec3d& t,
                                                const std::vector<Vec3d>& v,
                                                const std::vector<double>& sigmas);

/** Per-plane noise level sigma_k as defined under (18):

  sigma_k = sqrt( sum_j (d(x'_j, H_k x_j)^2 + d(x_j, H_k^-1 x'_j)^2) / (2 (p_k - 4)) )

for the given homographies (callers pass the per-plane normalized-DLT homographies).
Each plane needs p_k > 4 points; H_k must be invertible. */
std::vector<double> dltSigmas(const std::vector<std::vector<Point2d> >& src,
                              const std::vector<std::vector<Point2d> >& dst,
                              const std::vector<Matx33d>& homographies);

//! The sum over the planes of the symmetric transfer errors
//! sum_j d(x'_j, H_k x_j)^2 + d(x_j, H_k^-1 x'_j)^2, each plane divided by sigmas[k]^2 (by 1
//! when sigmas is empty): objective (17)/(18) evaluated at given homographies, in pixels^2.
double symmetricTransferCost(const std::vector<std::vector<Point2d> >& src,
                             const std::vector<std::vector<Point2d> >& dst,
                             const std::vector<Matx33d>& homographies,
                             const std::vector<double>& sigmas);

}}} // namespace cv::multihomography::detail

#endif
