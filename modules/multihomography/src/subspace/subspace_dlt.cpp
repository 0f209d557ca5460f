// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The subspace-constrained DLT (Chen & Suter 2009, (15)-(16)) and the subspace basis.

#include "precomp.hpp"
#include "subspace/subspace_dlt.hpp"

#include <Eigen/QR>

namespace cv { namespace multihomography { namespace detail {

Matrix94d subspaceBasis(const CoreModel& m)
{
    Matrix94d B;
    B.col(0) = m.u;
    B.rightCols<3>() = translationBasis(m.t.normalized());
    Eigen::HouseholderQR<Matrix94d> qr(B);
    return qr.householderQ() * Matrix94d::Identity();
}

NullVector subspaceConstrainedDlt(const PlanePoints& plane, const Eigen::MatrixXd& U)
{
    return leastRightSingularVector(dltDesignMatrix(plane) * U);
}

}}} // namespace cv::multihomography::detail
