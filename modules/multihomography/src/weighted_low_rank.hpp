// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#ifndef OPENCV_MULTIHOMOGRAPHY_WEIGHTED_LOW_RANK_HPP
#define OPENCV_MULTIHOMOGRAPHY_WEIGHTED_LOW_RANK_HPP

#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

struct LowRankResult
{
    Eigen::MatrixXd A;          //!< m x r
    Eigen::MatrixXd B;          //!< c x r, X = A B^T
    Eigen::MatrixXd nullSpace;  //!< c x (c - r) orthonormal basis of the right null space of X
    double cost;                //!< weighted residual at the solution
    int iterations;
};

/** Covariance-weighted rank-r approximation of an m x c matrix Y by the bilinear approach
(alternating least squares over the factors of X = A B^T, Chen & Suter 2007):
\f[ \min_{A, B} (y - vec(A B^T))^T W (y - vec(A B^T)), \quad y = vec(Y^T) , \f]
with \f$W = (C + \epsilon I)^{-1}\f$, C the (possibly singular) covariance of y. The
regularization \f$\epsilon = 10^{-6} tr(C) / (m c)\f$ keeps the directions in which y carries no
noise (singular directions of C) pinned to their measured values instead of leaving them free.
Starts from the truncated SVD; each half-step decreases the cost, stopping when its relative
change is below 1e-12 or after maxIterations. */
LowRankResult weightedLowRankApproximation(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C,
                                           int rank, int maxIterations = 200);

}}} // namespace cv::multihomography::detail

#endif
