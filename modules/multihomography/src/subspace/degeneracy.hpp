// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Chi-square quantiles, the F tail, and the single-homography test of step 3 (doc/method.md).

#ifndef OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP
#define OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP

#include "subspace/dlt.hpp"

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

/** Whether all planes are explained by one homography within the noise (pure rotation, or one
physical plane): likelihood-ratio tests on the Sampson errors. With \f$S_{1,i}\f$ the Sampson
error on plane i of the single DLT homography of all points, \f$S_i\f$ that of plane i's own
DLT homography and \f$\hat\sigma_i^2\f$ its noise level, under the single-homography hypothesis
\f$\Lambda = \sum_i (S_{1,i} - S_i)/\hat\sigma_i^2\f$ is approximately \f$\chi^2_{8(n-1)}\f$.
Per-plane noise levels keep one noisy plane from hiding the disagreement of the others.
`planes` are in the joint frame (scales s, s'), `all` is their concatenation. */
struct SingleHomographyTest
{
    DltResult joint;      //!< the DLT of all points
    double jointSampson;  //!< its Sampson error over all points, pixels^2
    double statistic;     //!< Lambda, over the planes with a noise level above 0
    bool noiseFree;       //!< every noise level is 0
    bool exactFit;        //!< noise-free, and the joint homography fits to rounding
    int planes;

    /** Against separate homographies: Lambda below the 0.999 quantile of chi^2_{8(n-1)}
    (noise-free data: the joint homography fits to rounding). */
    bool keptAgainstSeparate() const;
    /** Against one shared motion (the nested alternative: 7 + 3n parameters against 8), whose
    planes' Sampson errors exceed their minima by `consistencies` (in units of sigma_i^2,
    RefineHomographiesReport::planeConsistency): \f$\Lambda - \sum_i c_i\f$ below the 0.999
    quantile of \f$\chi^2_{3n-1}\f$. Far fewer degrees of freedom than against separate
    homographies, hence far more power when the planes share a motion with weak parallax. */
    bool keptAgainstSharedMotion(const std::vector<double>& consistencies) const;
};
SingleHomographyTest singleHomographyTest(const std::vector<PlanePoints>& planes,
                                          const PlanePoints& all,
                                          const std::vector<double>& separateSampson,
                                          const std::vector<double>& sigmas, double s, double sp);

}}} // namespace cv::multihomography::detail

#endif
