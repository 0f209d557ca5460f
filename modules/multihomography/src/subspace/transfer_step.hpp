// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The transfer step of SUBSPACE: the symmetric transfer error (18) of one plane as a quadratic
// form in its homography, the form of a column of (8).

#ifndef OPENCV_MULTIHOMOGRAPHY_TRANSFER_STEP_HPP
#define OPENCV_MULTIHOMOGRAPHY_TRANSFER_STEP_HPP

#include "types.hpp"

namespace cv { namespace multihomography { namespace detail {

/** The weighted symmetric transfer error (18) of one plane, linearized about its homography h
(in the plane's frame, where the points of `plane` are; unit norm after normalization): with
r(h) the stacked residuals of SymmetricTransferCost (weights 1 / (s sigma), 1 / (s' sigma))
and J = dr/dh at h,

  sum_j |r_j(h + delta)|^2 ~ |r + J delta|^2 = const + (h + delta - target)^T N (h + delta - target),
  N = J^T J,   target = h - N^+ J^T r.

The residuals do not change with the scale of h, so J h = 0: N (`information`) has rank 8 at
most, and N^+ is its inverse on the complement of h (the first-order covariance of the plane's
own minimum of (18)). `target` (unit norm) is that minimum to first order: a column of (8)
with this target and the weight N is (18) of the plane to second order about h. `ok` is false
when N is not of rank 8 or a residual is not finite (a point mapped to infinity). */
struct LinearizedTransfer
{
    Vector9d target;
    Matrix9d information;
    bool ok;
};
LinearizedTransfer linearizeTransfer(const PlanePoints& plane, const Vector9d& h, double sigma,
                                     double s, double sp);

}}} // namespace cv::multihomography::detail

#endif
