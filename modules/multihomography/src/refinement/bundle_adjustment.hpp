// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Bundle adjustment over one motion (Chen & Suter 2009, (17)/(18)) and the Gold Standard.

#ifndef OPENCV_MULTIHOMOGRAPHY_BUNDLE_ADJUSTMENT_HPP
#define OPENCV_MULTIHOMOGRAPHY_BUNDLE_ADJUSTMENT_HPP

#include "subspace/normalization.hpp"
#include "types.hpp"

#include <opencv2/core.hpp>
#include <Eigen/Core>
#include <vector>

namespace cv { namespace multihomography { namespace detail {

//! The shared two-view motion: H_i ~ A + t v_i^T.
struct MotionModel
{
    Eigen::Matrix3d A;
    Eigen::Vector3d t;
    std::vector<Eigen::Vector3d> v;
    Eigen::Matrix3d homography(int i) const { return A + t * v[i].transpose(); }
};

//! What the refinement minimizes, per correspondence.
enum class RefinementCost
{
    SymmetricTransfer, //!< (17), or (18) with sigmas
    GoldStandard       //!< the reprojection error with latent corrected points (exact ML)
};

//! A calibrated motion: A = R is a rotation, and the homography in the frame of the points is
//! post (R + t v^T) pre, with post = T' K' and pre = K^-1 T^-1.
struct Calibration
{
    Eigen::Matrix3d post, pre;
};

struct RefinementOptions
{
    RefinementCost cost = RefinementCost::SymmetricTransfer;
    //! Per-plane noise levels sigma_i (pixels) dividing each plane's terms; empty: all 1.
    std::vector<double> sigmas;
    //! Stop when an accepted step changes the objective by less than `epsilon` (absolute), or
    //! after `maxIterations` Levenberg-Marquardt iterations.
    int maxIterations = 500;
    double epsilon = 1e-10;
    //! Null for a general A.
    const Calibration* calibration = nullptr;
};

struct RefinementResult
{
    //! The refined motion, in the frame of the points (or camera coordinates when calibrated:
    //! A = R, |t| = 1).
    MotionModel model;
    //! The objective: sum over planes and points of the squared residuals (pixels^2, divided by
    //! sigma_i^2), at the start and at the end. +inf (and the start returned) when the start
    //! cannot be evaluated.
    double initialCost;
    double finalCost;
    int iterations;
    //! False when the solver hit maxIterations or failed.
    bool converged;
};

/** Levenberg-Marquardt (Ceres) over the motion (A, t, v_i) for points `planes` given in the
frame `f` (whose scales turn normalized distances into pixels), starting from `start`:

  min  sum_i sum_j  rho_ij(A + t v_i^T) / sigma_i^2,

rho the symmetric transfer error (17)/(18) (SymmetricTransferCost) or the reprojection error
with a latent corrected point per correspondence (GoldStandardCost; the points start at the measured
ones). Gauge: with a general A, (A, t, v_i) and (a A, b t, (a/b) v_i) or
(A + t w^T, t, v_i - w) give the same homographies; A and t are kept on unit spheres
(ceres::SphereManifold) and v_0 = 0, which leaves the 3n + 7 essential unknowns. Calibrated, R is
a unit quaternion (ceres::QuaternionManifold), t on the unit sphere, v_i free: 3n + 5 unknowns.
The latent points, and in large problems without them the per-plane blocks v_i, are eliminated
by a Schur complement, so an iteration costs O(points) (plus O(n^3) with latent points); small
problems without latent points are solved by dense QR. */
RefinementResult refineMotion(const std::vector<PlanePoints>& planes, const Frame& f,
                              const MotionModel& start, const RefinementOptions& options);

/** The rotation of a calibrated motion from a general A ~ mu R + t c^T (t unit): with
a = A^T t and B = A^T (I - t t^T) A = mu^2 (I - e e^T) for exact data (e a unit vector),
c = a + w with w = +-mu e. The sign + is taken (the other gives the twisted pair, which induces the
same homographies, see frontFacingMotion): R = (A - t c^T) / mu, the sign of mu making det R = 1,
projected onto the rotations (SVD). */
Eigen::Matrix3d rotationFromMotion(const Eigen::Matrix3d& A, const Eigen::Vector3d& t);

/** The v_i of a calibrated homography G_i ~ R + t v_i^T (least squares over the scale of G_i
and v_i, R and t given). */
Eigen::Vector3d planeVectorFor(const Eigen::Matrix3d& G, const Eigen::Matrix3d& R,
                               const Eigen::Vector3d& t);

/** Among the calibrated motions that induce the same homographies as `m` (A = R, |t| = 1):
(R, t, v_i), (R, -t, -v_i) and the twisted pair R' = (2 t t^T - I) R with v'_i = -2 R^T t - v_i
(and -t, -v'_i), the one that puts the most points in front of both cameras: a point x of plane
i has depth z = 1 / (v_i^T K^-1 x) in the first camera and z (R K^-1 x)_3 + t_3 in the second.
`pixelPlanes` are the planes of m.v, in pixels; K1 the first camera matrix. */
MotionModel frontFacingMotion(const std::vector<PlanePoints>& pixelPlanes,
                              const Eigen::Matrix3d& K1, const MotionModel& m);

}}} // namespace cv::multihomography::detail

#endif
