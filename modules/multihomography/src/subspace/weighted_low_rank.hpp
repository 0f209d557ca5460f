// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The covariance-weighted null space of M (Chen & Suter 2009, Appendix E).

#ifndef OPENCV_MULTIHOMOGRAPHY_WEIGHTED_LOW_RANK_HPP
#define OPENCV_MULTIHOMOGRAPHY_WEIGHTED_LOW_RANK_HPP

#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

struct WeightedNullSpace
{
    Eigen::MatrixXd N;  //!< c x k, orthonormal
    double cost;        //!< the weighted distance of Y to the nearest X with X N = 0
    double svdCost;     //!< the same distance for the plain SVD null space (the start)
    int iterations;
};

/** Right null space (dimension k) of the C-weighted rank-(c - k) approximation of an m x c
matrix Y, by the approach of Manton, Mahony and Hua (2003) on the Grassmann manifold. With
y = vec(Y^T) of covariance C and \f$G_N = I_m \otimes N^T\f$ (so that X N = 0 is G_N x = 0),
\f[ \min_{X:\, X N = 0} (y - x)^T C^{-1} (y - x) = r^T (G_N C G_N^T)^{-1} r,
    \qquad r = vec((Y N)^T), \f]
a function of N alone, minimized by Levenberg-Marquardt over N = orth(N_0 + N_0^\perp \Delta)
(k (c - k) parameters, re-centred after every step; analytic gradient, Gauss-Newton Hessian
without the change of the weights), starting from the SVD null space. A singular C is
regularized as \f$C + 10^{-6}\, tr(C)/(mc)\, I\f$: directions in which y carries no noise stay
pinned to their measured values instead of becoming free. */
WeightedNullSpace weightedNullSpace(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C, int k,
                                    int maxIterations = 50);

//! The objective f(N) = r^T (G_N C G_N^T)^-1 r of weightedNullSpace for any full-rank c x k N
//! (C as given, no regularization) and, when `gradient` is not null, its gradient with respect
//! to N (c x k), as the solver computes it: exposed to check it against finite differences.
double nullSpaceObjective(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C,
                          const Eigen::MatrixXd& N, Eigen::MatrixXd* gradient = nullptr);

}}} // namespace cv::multihomography::detail

#endif
