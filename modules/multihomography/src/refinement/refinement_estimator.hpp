// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// BUNDLE and ML: bundle adjustment over one motion (Chen & Suter 2009, (17)/(18)) or the Gold
// Standard, from SUBSPACE's solutions, the DLTs or the caller's homographies.

#ifndef OPENCV_MULTIHOMOGRAPHY_REFINEMENT_ESTIMATOR_HPP
#define OPENCV_MULTIHOMOGRAPHY_REFINEMENT_ESTIMATOR_HPP

#include "estimate.hpp"

namespace cv { namespace multihomography { namespace detail {

/** The refinement (params.method BUNDLE or ML) over all planes from every start
(params.refinementStart), the lowest objective kept; each plane's homography, with its covariance
under the refined motion (sharedMotionCovariances) when `covariances`. `initialHomographies`
(pixels) are the START_INITIAL start or give SUBSPACE's INIT_INITIAL t; empty when not used. */
MethodResult estimateByRefinement(const std::vector<PlanePoints>& pixelPlanes,
                                  const std::vector<PlaneDlt>& dlts,
                                  const std::vector<Eigen::Matrix3d>& initialHomographies,
                                  const RefineHomographiesParams& params, bool covariances);

//! The model test (RefineHomographiesReport::modelTest) from the planes' consistencies.
struct ModelTest
{
    double statistic = -1;
    int dof = 0;
    double pValue = -1;
    bool rejected = false;
};

/** Only for BUNDLE and ML with at least 2 determined planes (`undetermined` false) and some plane
of more than 4 points (otherwise not run: -1, 0, -1). The statistic sums the consistencies of the
m determined planes, on 5m - 7 (5m - 5) degrees of freedom; `noiseDof` holds the degrees of
freedom of each plane's noise level (NoiseLevels::dof), from which the p-value allows for the
noise levels being estimated. The statistic is a
likelihood ratio when the joint homographies minimize the Sampson error under the model, which
they nearly do; SUBSPACE's do not (its statistic runs high on data that satisfy the model), and
it protects its planes one by one instead (INCONSISTENT_PLANE). */
ModelTest testModel(const RefineHomographiesParams& params,
                    const std::vector<double>& planeConsistency, const std::vector<int>& noiseDof,
                    const std::vector<bool>& undetermined);

}}} // namespace cv::multihomography::detail

#endif
