// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The normalized DLT of one plane, its first-order covariance (Chen & Suter 2009, Appendix
// D) and its Sampson error.

#ifndef OPENCV_MULTIHOMOGRAPHY_DLT_HPP
#define OPENCV_MULTIHOMOGRAPHY_DLT_HPP

#include "types.hpp"
#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

//! The two independent rows of the block (11) of one correspondence x -> x':
//! A_j h = the first two components of x' x (H x), x = (x1, x2, 1), x' = (x1', x2', 1). The
//! third component is -x1' (first) - x2' (second): a combination weighted by the point's own
//! coordinates, left out as in cv::findHomography (stacking it biases the algebraic fit).
Eigen::Matrix<double, 2, 9> dltRows(const Eigen::Vector2d& x, const Eigen::Vector2d& xp);

//! The stacked 2p x 9 design matrix (12), two rows (11) per correspondence.
Eigen::MatrixXd dltDesignMatrix(const PlanePoints& plane);

//! Jacobian (2x4) of the algebraic residual A_j h (the two rows of dltRows) with respect to
//! (x1, x2, x1', x2') at fixed h.
Eigen::Matrix<double, 2, 4> dltResidualJacobian(const Eigen::Matrix3d& H,
                                                const Eigen::Vector2d& x,
                                                const Eigen::Vector2d& xp);

//! The unit null vector of a design matrix B (least right singular vector) and the
//! pseudo-inverse of B^T B restricted to the complement of that vector.
struct NullVector
{
    Eigen::VectorXd x;
    Eigen::MatrixXd normalPinv;
    //! Ratio of the second-smallest to the largest singular value of B: 0 when the null space
    //! is not one-dimensional (collinear or repeated points).
    double conditioning;
};
NullVector leastRightSingularVector(const Eigen::MatrixXd& B);

//! Normalized-DLT estimate of one plane, in the coordinates of `plane` (already normalized).
struct DltResult
{
    Vector9d h; //!< unit norm, row-major
    NullVector null;
};
DltResult estimateDlt(const PlanePoints& plane);

/** First-order covariance of the null vector x of B = A U (Appendix D, Chen & Suter 2008):
\f[ \delta x = -(B^T B)^+ B^T \frac{\partial (A h)}{\partial e} \delta e , \quad h = U x, \f]
so that \f$C_x = (B^T B)^+ \left(\sum_j B_j^T G_j \Pi_j G_j^T B_j\right) (B^T B)^+\f$, where
\f$G_j\f$ is dltResidualJacobian and \f$\Pi_j = \sigma^2 diag(s^2, s^2, s'^2, s'^2)\f$ the noise of
the normalized point coordinates: pixel noise sigma times the normalization scales s (view 1)
and s' (view 2). U is 9 x k (the identity for the plain DLT). Returns the k x k covariance. */
Eigen::MatrixXd nullVectorCovariance(const PlanePoints& plane, const Eigen::MatrixXd& U,
                                     const NullVector& null, double sigma, double s, double sp);

/** Sum of the Sampson errors of H over the plane, in pixels^2: each correspondence contributes
\f$r_j^T (G_j \Pi^0_j G_j^T)^{-1} r_j\f$ with \f$r_j = A_j h\f$ (the two rows of (11)) and
\f$\Pi^0_j = diag(s^2, s^2, s'^2, s'^2)\f$. Its expectation is \f$\sigma^2 (2p - 8)\f$ at the
DLT estimate (first order), which gives the noise estimate of planeSigma. */
double sampsonSum(const PlanePoints& plane, const Eigen::Matrix3d& H, double s, double sp);

/** The Gauss-Newton matrix of the plane's Sampson error at h, in the coordinates of `plane`:
\f$N = \sum_j A_j^T (G_j \Pi^0_j G_j^T)^{-1} A_j\f$ (the two rows of (11), \f$\Pi^0_j\f$ as in
sampsonSum), each \f$G_j\f$ at h. Divided by \f$\sigma^2\f$ it is the first-order (Fisher)
information of the plane's points about h when both views carry i.i.d. noise of \f$\sigma\f$
pixels. A correspondence whose \f$G_j \Pi^0_j G_j^T\f$ is singular adds nothing. */
Matrix9d sampsonInformation(const PlanePoints& plane, const Vector9d& h, double s, double sp);

/** The exact gradient of sampsonSum with respect to h (row-major, in the coordinates of
`plane`). It is orthogonal to h, since the Sampson error does not change with the scale of h. */
void sampsonGradient(const PlanePoints& plane, const Vector9d& h, double s, double sp,
                     Vector9d& gradient);

/** The homography minimizing the Sampson error of the plane, by up to `iterations` Gauss-Newton
steps on the unit sphere from h: the exact gradient (sampsonGradient) and 2 sampsonInformation for
the Hessian, each step halved while the error does not decrease, stopped when it decreases by less
than 1e-8 of itself. The algebraic DLT of a small or strongly perspective plane can be far from
the Sampson minimum; the noise level and the consistency tests must be measured from the
minimum. (The reweighted DLT, h the least eigenvector of sampsonInformation at the previous h,
stops at a fixed point that is not the minimum.) Returns the homography (unit norm) and, in
`sampson`, its Sampson error. */
Vector9d sampsonRefinedHomography(const PlanePoints& plane, const Vector9d& h, double s,
                                  double sp, double& sampson, int iterations = 10);

}}} // namespace cv::multihomography::detail

#endif
