// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Test-only: bundle adjustment (17)/(18) of Chen & Suter 2009 at the pixel level, from a given
// motion (A, t, v_i), over the library's refineMotion; and the transfer noise levels under (18).

#ifndef OPENCV_MULTIHOMOGRAPHY_TEST_PIXEL_BUNDLE_ADJUSTMENT_HPP
#define OPENCV_MULTIHOMOGRAPHY_TEST_PIXEL_BUNDLE_ADJUSTMENT_HPP

#include <opencv2/core.hpp>
#include <vector>

namespace mhtest {

//! Result of bundleAdjustHomographies, in pixels. Costs as the library's RefinementResult.
struct BundleAdjustmentResult
{
    //! One homography per plane, pixel coordinates, x' ~ H x, scaled like findHomography's.
    std::vector<cv::Matx33d> homographies;
    double initialCost;
    double finalCost;
    int iterations;
    bool converged;
};

/** refineMotion with the symmetric transfer cost: (17) when `sigmas` is empty, else (18);
(A, t, v) given in pixel coordinates, the points normalized jointly inside. src[k] and dst[k] are
the correspondences of plane k (at least one per plane, all finite); v.size() and, when not
empty, sigmas.size() equal the number of planes. Misuse fails a CV_Assert. */
BundleAdjustmentResult bundleAdjustHomographies(
    const std::vector<std::vector<cv::Point2d> >& src,
    const std::vector<std::vector<cv::Point2d> >& dst, const cv::Matx33d& A, const cv::Vec3d& t,
    const std::vector<cv::Vec3d>& v, const std::vector<double>& sigmas);

/** Per-plane noise level sigma_k as defined under (18),
sigma_k = sqrt(sum_j (d(x'_j, H_k x_j)^2 + d(x_j, H_k^-1 x'_j)^2) / (2 (p_k - 4))),
for the given homographies (the per-plane DLTs); p_k > 4. */
std::vector<double> dltSigmas(const std::vector<std::vector<cv::Point2d> >& src,
                              const std::vector<std::vector<cv::Point2d> >& dst,
                              const std::vector<cv::Matx33d>& homographies);

//! Objective (17)/(18) at given homographies, in pixels^2: each plane's symmetric transfer
//! error divided by sigmas[k]^2 (by 1 when sigmas is empty).
double symmetricTransferCost(const std::vector<std::vector<cv::Point2d> >& src,
                             const std::vector<std::vector<cv::Point2d> >& dst,
                             const std::vector<cv::Matx33d>& homographies,
                             const std::vector<double>& sigmas);

} // namespace mhtest

#endif
