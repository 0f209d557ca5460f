// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// SUBSPACE, the paper's estimator (Chen & Suter 2009, Sect. 4.2), and RANK4 (Sect. 5.1.1's
// naive rank-4 projection): the steps of doc/method.md chained, each returning a value.

#ifndef OPENCV_MULTIHOMOGRAPHY_SUBSPACE_ESTIMATOR_HPP
#define OPENCV_MULTIHOMOGRAPHY_SUBSPACE_ESTIMATOR_HPP

#include "estimate.hpp"

namespace cv { namespace multihomography { namespace detail {

//! Step 1: the joint frame of all planes and the planes in it.
struct JointFrame
{
    Frame f;
    std::vector<PlanePoints> planes;  // in f
};
JointFrame jointFrame(const std::vector<PlanePoints>& pixelPlanes);

//! Steps 1 and 2a: the joint frame, and every plane's DLT moved there with its covariance at
//! the noise level nl.weightSigma (the weights of (8)).
struct JointProblem : JointFrame
{
    PlanePoints all;            // the planes' concatenation, in f
    NoiseLevels nl;             // sampsonNoiseLevels of the DLTs
    std::vector<Vector9d> h;    // in f, unit norm
    std::vector<Matrix9d> cov;
    std::vector<ColumnWeight> weight;  // the column weights of (8), from each plane's own frame
    std::vector<Matrix9d> toJoint, toOwn;  // frameChange from each plane's own frame to f, back
};
JointProblem jointProblem(const std::vector<PlanePoints>& pixelPlanes,
                          const std::vector<PlaneDlt>& dlts);

//! SUBSPACE's outcome, or one homography for all planes when step 3 keeps it.
struct JointEstimate
{
    MethodResult result;  // estimates empty when not asked for
    bool single = false;  // one homography for all planes (result.status does not say so)
    Vector9d singleH = Vector9d::Zero();  // that homography in the joint frame
};

//! What estimateJointly computes after (8): nothing more (BUNDLE and ML start from the
//! solutions of (8)), the homographies, or the homographies and their covariances (the report).
enum class JointOutput
{
    SUBSPACE,
    HOMOGRAPHIES,
    COVARIANCES
};

/** Steps 3 to 8 (doc/method.md) from the joint problem: the single-homography test, the Core
problem (8) from every initialization with the consistency reweighting, and, as `output` asks,
the subspace-constrained DLT (15)-(16) of every plane and its covariance (zero when not asked
for). `initialHomographies` (pixels) give the INIT_INITIAL start; empty when not used. */
JointEstimate estimateJointly(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                              const std::vector<Eigen::Matrix3d>& initialHomographies,
                              const RefineHomographiesParams& params, JointOutput output);

//! The SUBSPACE method: estimateJointly with the homographies (and, when `covariances`, their
//! covariances), SINGLE_HOMOGRAPHY in the status when one homography is returned for all planes.
MethodResult estimateSubspaceMethod(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                                   const std::vector<Eigen::Matrix3d>& initialHomographies,
                                   const RefineHomographiesParams& params, bool covariances);

//! RANK4: the homographies projected on the span of their 4 leading left singular vectors
//! (Shashua & Avidan), or one homography for all planes when step 3's first test keeps it;
//! with `covariances`, their first-order covariances through the projection.
MethodResult estimateRank4(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                           bool covariances);

}}} // namespace cv::multihomography::detail

#endif
