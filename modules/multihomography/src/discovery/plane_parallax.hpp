// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Plane plus parallax: re-assigning outliers by the shared epipolar geometry.

#ifndef OPENCV_MULTIHOMOGRAPHY_PLANE_PARALLAX_HPP
#define OPENCV_MULTIHOMOGRAPHY_PLANE_PARALLAX_HPP

#include "discovery/plane_labelling.hpp"

namespace cv { namespace multihomography { namespace detail {

/** Plane plus parallax @cite HartleyZisserman2003 (Sect. 13.3): a match off the plane of H lies
on the line through H x and the epipole e' of the second view, so \f$F = [e']_\times H\f$.
Estimates e' by RANSAC over pairs of such lines (\f$l_j = x'_j \times H x_j\f$) of the matches
whose transfer distance under H is between `threshold` and 4 `threshold`, seeded; a match
supports e' when x'_j lies within threshold / 2 of the line through e' and H x_j. Returns false
when fewer than 8 matches support the best e'. */
bool epipoleFromParallax(const PlanePoints& all, const Eigen::Matrix3d& H, double threshold,
                         Eigen::Vector3d& epipole);

/** Matches labelled outliers that the shared epipolar geometry places on a plane: within
3 `threshold` of H_k x (symmetric transfer), within threshold / 2 of the epipolar line
\f$[e']_\times H_k x\f$, and with most of their nearest neighbours (first view) on
plane k. Such matches are on the plane up to relief or lens distortion, which moves them along
the epipolar line only; a false match rarely satisfies all three. Each goes to the nearest such
plane. Returns the number of matches re-assigned. */
int assignByEpipolarGeometry(const LabellingProblem& P, const Eigen::Vector3d& epipole,
                             PlaneLabelling& L);

}}} // namespace cv::multihomography::detail

#endif
