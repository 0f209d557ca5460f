// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The distribution functions the tests of the module need: chi-square quantiles, the F upper
// tail, the exponential integral.

#ifndef OPENCV_MULTIHOMOGRAPHY_DISTRIBUTIONS_HPP
#define OPENCV_MULTIHOMOGRAPHY_DISTRIBUTIONS_HPP

namespace cv { namespace multihomography { namespace detail {

//! Upper quantile of the chi-square distribution (Wilson-Hilferty approximation), z the
//! standard normal quantile (3.09 for 0.999).
double chiSquareQuantile(double dof, double z);

//! The standard normal's 0.999 quantile: the level of both single-homography tests and of
//! SUBSPACE's per-plane consistency check.
const double kTestLevelZ = 3.09;

//! The standard normal's 0.9 quantile: an objective above this quantile of its distribution at
//! the global minimum is improbable there, and more starts are tried (SUBSPACE's spread starts,
//! the DLT's starts of BUNDLE and ML).
const double kImprobableQuantileZ = 1.2816;

//! Upper tail probability P(X > x) of the F distribution with d1, d2 > 0 degrees of freedom:
//! the regularized incomplete beta function \f$I_{d_2/(d_2 + d_1 x)}(d_2/2, d_1/2)\f$ by its
//! continued fraction (tested against closed forms and tables). d2 is capped at 1e8 (infinity
//! allowed), where the tail is that of \f$\chi^2_{d_1}/d_1\f$ within about 1e-5 relative.
double fisherUpperTail(double x, double d1, double d2);

//! The exponential integral \f$E_1(x) = \int_x^\infty e^{-t} / t \, dt\f$, x > 0 (the truncated
//! moments of the model test's noise terms), to about 1e-15 relative.
double exponentialIntegral(double x);

}}} // namespace cv::multihomography::detail

#endif
