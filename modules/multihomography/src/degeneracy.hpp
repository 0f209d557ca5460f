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

/** Whether all planes are explained by one homography within the noise (pure rotation, or one
physical plane): a likelihood-ratio test on the Sampson errors. With \f$S_1\f$ the Sampson error
of the single DLT homography of all points, \f$S_n = \sum_i S_i\f$ that of the per-plane DLT
homographies and \f$\hat\sigma^2 = S_n / (2N - 8n)\f$, under the single-homography hypothesis
\f$(S_1 - S_n)/\hat\sigma^2\f$ is approximately \f$\chi^2_{8(n-1)}\f$; the hypothesis is kept
when it is below the 0.999 quantile. Noise-free data (\f$S_n = 0\f$) are single when \f$S_1\f$
vanishes to rounding. `all` holds every plane's points (concatenatePlanes); `joint` receives
the DLT of all of them. */
bool singleHomographyExplains(const PlanePoints& all, int numPlanes, double separateSampson,
                              double s, double sp, DltResult& joint);

}}} // namespace cv::multihomography::detail

#endif
