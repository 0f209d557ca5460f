// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#ifndef OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP
#define OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP

#include "dlt.hpp"

namespace cv { namespace multihomography { namespace detail {

//! Upper quantile of the chi-square distribution (Wilson-Hilferty approximation), z the
//! standard normal quantile (3.09 for 0.999).
double chiSquareQuantile(double dof, double z);

//! Upper tail probability P(X > x) of the chi-square distribution with `dof` degrees of freedom,
//! by the same Wilson-Hilferty approximation: from 3 dof on, absolute error below 2e-3 and
//! relative error below 15 % down to P = 0.001 (tested against tables).
double chiSquareUpperTail(double x, double dof);

/** Whether all planes are explained by one homography within the noise (pure rotation, or one
physical plane): a likelihood-ratio test on the Sampson errors. With \f$S_{1,i}\f$ the Sampson
error on plane i of the single DLT homography of all points, \f$S_i\f$ that of plane i's own
DLT homography and \f$\hat\sigma_i^2\f$ its noise level, under the single-homography hypothesis
\f$\sum_i (S_{1,i} - S_i)/\hat\sigma_i^2\f$ is approximately \f$\chi^2_{8(n-1)}\f$; the
hypothesis is kept when it is below the 0.999 quantile. Per-plane noise levels keep one noisy
plane from hiding the disagreement of the others. Noise-free data (all \f$S_i = 0\f$) are single
when \f$S_{1,i}\f$ vanishes to rounding. `planes` are in the joint frame (scales s, s'),
`all` is their concatenation; `joint` receives the DLT of all points and `jointSampson` its
Sampson error over all of them. */
bool singleHomographyExplains(const std::vector<PlanePoints>& planes, const PlanePoints& all,
                              const std::vector<double>& separateSampson,
                              const std::vector<double>& sigmas, double s, double sp,
                              DltResult& joint, double& jointSampson);

}}} // namespace cv::multihomography::detail

#endif
