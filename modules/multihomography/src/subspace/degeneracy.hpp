// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The single-homography test of step 3 (doc/method.md).

#ifndef OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP
#define OPENCV_MULTIHOMOGRAPHY_DEGENERACY_HPP

#include "distributions.hpp"
#include "subspace/dlt.hpp"

namespace cv { namespace multihomography { namespace detail {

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
