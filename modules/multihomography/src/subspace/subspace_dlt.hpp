// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The subspace-constrained DLT (Chen & Suter 2009, (15)-(16)) and the subspace basis.

#ifndef OPENCV_MULTIHOMOGRAPHY_SUBSPACE_DLT_HPP
#define OPENCV_MULTIHOMOGRAPHY_SUBSPACE_DLT_HPP

#include "subspace/core_objective.hpp"
#include "subspace/dlt.hpp"

namespace cv { namespace multihomography { namespace detail {

//! Orthonormal basis of the homography subspace span[u, U_t] of a Core solution.
Matrix94d subspaceBasis(const CoreModel& m);

//! Subspace-constrained DLT (15)-(16): x = least right singular vector of A U (A the 2p x 9
//! design matrix (12), two rows per correspondence), so that
//! h = U x; the NullVector of A U also feeds nullVectorCovariance with the same U.
NullVector subspaceConstrainedDlt(const PlanePoints& plane, const Eigen::MatrixXd& U);

}}} // namespace cv::multihomography::detail

#endif
