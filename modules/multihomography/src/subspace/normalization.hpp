// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Hartley's normalization (Chen & Suter 2009, (13)), frames and the change of a homography's
// frame.

#ifndef OPENCV_MULTIHOMOGRAPHY_NORMALIZATION_HPP
#define OPENCV_MULTIHOMOGRAPHY_NORMALIZATION_HPP

#include "types.hpp"
#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

//! Normalizing similarity (13) of Hartley: the centroid of `points` goes to the origin and
//! their mean distance from it becomes sqrt(2). Returns false when all points coincide.
bool normalizingTransform(const std::vector<const Eigen::Matrix2Xd*>& points, Eigen::Matrix3d& T);

//! The joint normalization of step 1 of Sect. 4.2: one T for all view-1 points, one T' for all
//! view-2 points. Returns false when either view's points all coincide.
bool jointNormalization(const std::vector<PlanePoints>& planes, Eigen::Matrix3d& T,
                        Eigen::Matrix3d& Tp);

//! Applies x <- T x (inhomogeneous) to both views of every plane.
std::vector<PlanePoints> normalizePlanes(const std::vector<PlanePoints>& planes,
                                         const Eigen::Matrix3d& T, const Eigen::Matrix3d& Tp);

//! The coordinates a homography is expressed in: x_n = T x in view 1, x'_n = T' x' in view 2.
struct Frame
{
    Eigen::Matrix3d T, Tp;
    double s() const { return T(0, 0); }   //!< scale of view 1 (pixel noise -> frame noise)
    double sp() const { return Tp(0, 0); } //!< scale of view 2
    static Frame pixels();
};

//! K with vec(H_to) = K vec(H_from) for one homography in two frames (denormalization (14) is
//! the change to Frame::pixels()):
//! H_to = T'_to T'_from^-1 H_from T_from T_to^-1.
Matrix9d frameChange(const Frame& from, const Frame& to);

}}} // namespace cv::multihomography::detail

#endif
