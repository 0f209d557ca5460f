// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Plane proposals for findMultipleHomographies: k nearest neighbours and 4-point homographies.

#ifndef OPENCV_MULTIHOMOGRAPHY_PLANE_PROPOSALS_HPP
#define OPENCV_MULTIHOMOGRAPHY_PLANE_PROPOSALS_HPP

#include "types.hpp"
#include <Eigen/Core>
#include <cstdint>

namespace cv { namespace multihomography { namespace detail {

//! The k nearest neighbours (excluding the point itself) of every column of `x`, nearest first,
//! by a uniform grid search: neighbours[j * k + m]. Fewer than k + 1 points give all the others.
std::vector<int> nearestNeighbours(const Eigen::Matrix2Xd& x, int k);

//! The matches `idx` of `all`, in that order.
PlanePoints selectMatches(const PlanePoints& all, const std::vector<int>& idx);

//! The homography (pixels, x' ~ H x) of the matches `idx` of `all`: the normalized DLT, exact
//! for 4; for more, one Gauss-Newton step towards the Sampson minimum (sampsonRefinedHomography),
//! which the algebraic DLT of a large, strongly perspective plane misses by enough to split it
//! in two. Returns false when the points do not determine it.
bool fitHomography(const PlanePoints& all, const std::vector<int>& idx, Eigen::Matrix3d& H);

/** The homography (pixels, x' ~ H x, unit Frobenius norm) of 4 matches, exactly: in each view,
after moving the 4 points' centroid to the origin and their mean distance from it to sqrt(2),
the projective basis B = [l_1 x_1, l_2 x_2, l_3 x_3] with l solving [x_1 x_2 x_3] l = x_4
(homogeneous), which maps e_1, e_2, e_3 and (1, 1, 1) to the four points; then H = B' B^-1.
Returns false when three points of a view are collinear (a basis not invertible to 1e-12 of
its scale) or H is not finite. */
bool homographyFromFourPoints(const PlanePoints& all, const int idx[4], Eigen::Matrix3d& H);

/** True when 4 matches can come from a plane seen by two cameras in front of it: no three
collinear in either view (a triangle area below `minArea` in the first, `minAreaDst` in the
second) and every triple keeps or every triple flips its orientation (the sign of
det[x_a, x_b, x_c] times that of its image). */
bool minimalSampleValid(const PlanePoints& all, const int idx[4], double minArea,
                        double minAreaDst);

/** `count` proposals from 4-point samples (homographyFromFourPoints): a random match and 3 of
its k nearest neighbours in the first view (`neighbours`, as nearestNeighbours returns them),
drawn by a xorshift generator seeded by `seed`, so the result is deterministic. Invalid samples
(minimalSampleValid) are redrawn, at most 10 times per proposal; so fewer may be returned. */
std::vector<Eigen::Matrix3d> proposeHomographies(const PlanePoints& all,
                                                 const std::vector<int>& neighbours, int k,
                                                 int count, uint64_t seed);

}}} // namespace cv::multihomography::detail

#endif
