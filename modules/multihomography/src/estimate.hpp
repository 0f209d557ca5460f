// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// One homography estimate with its covariance in any frame, each plane's own DLT and noise
// level, and MethodResult: what every method of refineHomographies returns.

#ifndef OPENCV_MULTIHOMOGRAPHY_ESTIMATE_HPP
#define OPENCV_MULTIHOMOGRAPHY_ESTIMATE_HPP

#include "types.hpp"
#include "subspace/core_objective.hpp"
#include "subspace/dlt.hpp"
#include "subspace/normalization.hpp"

#include <opencv2/multihomography.hpp>

namespace cv { namespace multihomography { namespace detail {

//! A unit-norm homography and its first-order covariance, in some frame. Estimates of several
//! planes that share a motion are correlated through it: cov(h_i, h_j) = shared_i shared_j^T for
//! i != j (`shared` has as many columns for every plane of one result, or none: uncorrelated).
struct HomographyEstimate
{
    Vector9d h;
    Matrix9d covariance;
    Eigen::Matrix<double, 9, Eigen::Dynamic> shared;
};

//! One estimate per plane.
typedef std::vector<HomographyEstimate> Estimates;

//! The same homography in another frame, renormalized to unit norm, covariance carried along.
HomographyEstimate inFrame(const HomographyEstimate& e, const Frame& from, const Frame& to);

//! inFrame with the frame change K = frameChange(from, to) already made.
HomographyEstimate inFrame(const HomographyEstimate& e, const Matrix9d& K);

//! One plane's normalized DLT in the plane's own frame, where it is well conditioned (in the
//! joint frame a small plane occupies a corner and its DLT degrades), with its Sampson error.
struct PlaneDlt
{
    Frame frame;
    PlanePoints points;  // in `frame`
    DltResult dlt;
    double sampson;      // pixels^2, the minimum over homographies (sampsonRefinedHomography)
    int dof() const { return 2 * points.size() - 8; }
};

//! The DLT of every plane in its own frame; throws when a plane is not determined.
std::vector<PlaneDlt> perPlaneDlt(const std::vector<PlanePoints>& pixelPlanes);

//! REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED for one plane: in either view, the spread of its
//! points across their principal line (the square root of the smaller eigenvalue of their
//! covariance) is below 3 times the noise of their coordinates (`sigma` in the first view,
//! `sigmaDst` in the second), so the noise alone could put them there.
bool planeUndetermined(const PlanePoints& plane, double sigma, double sigmaDst);

//! planeUndetermined for each plane of `planes` (pixels), at its noise level `sigmas[i]` in both
//! views (false where `sigmas` has no entry).
std::vector<bool> undeterminedPlanes(const std::vector<PlanePoints>& planes,
                                     const std::vector<double>& sigmas);

//! Whether undeterminedPlanes holds for some plane.
bool somePlaneUndetermined(const std::vector<PlanePoints>& planes,
                           const std::vector<double>& sigmas);

//! The plain DLT of a plane with its covariance (Appendix D), in the plane's frame.
HomographyEstimate dltEstimate(const PlanePoints& points, const DltResult& dlt, const Frame& f,
                               double sigma);

/** The shared motion at a solution, in the joint frame: each plane that shares it has
h_i = c_i a + (t kron I_3) w_i (t of unit norm), and A may move along the columns of `aTangent`.
For a general motion these are the five directions off span[a, t kron I_3] (tangentOffSubspace);
for a calibrated one, A ~ post R pre moves by the three rotations of R. */
struct SharedMotion
{
    Vector9d a;
    Eigen::Vector3d t;
    Eigen::MatrixXd aTangent;
};

//! The orthonormal complement (9 x 5) of span[a, t kron I_3]: how a general A moves.
Eigen::MatrixXd tangentOffSubspace(const Vector9d& a, const Eigen::Vector3d& t);

/** The first-order covariance of the homographies of the planes that share one motion
(`shares[i]`): the inverse of the information of their points, each plane's Sampson information
(sampsonInformation) at its estimate estimates[i].h (unit norm, in the joint frame `f`) at the
noise level sigmas[i], on the manifold of the model, with 3n + 7 unknowns (general) or 3n + 5
(calibrated). Sets each sharing plane's `covariance` (rank 8) and `shared` (its correlation with
the others through the motion, HomographyEstimate); other planes keep their covariance and get
zero `shared` columns. */
void sharedMotionCovariances(const std::vector<PlaneDlt>& dlts, const Frame& f,
                             const std::vector<double>& sigmas, const SharedMotion& motion,
                             const std::vector<bool>& shares, Estimates& estimates);

//! The distribution of a plane's planeConsistency under the model, g chi^2_h: chi^2_5 (g = 1,
//! h = 5) when the motion is known.
struct ConsistencyReference
{
    double scale = 1.0;
    double dof = 5.0;
};

/** The reference of each plane's consistency when the motion was fitted from all planes, plane
j's information divided by inflation[j] (SUBSPACE's step 8): the plane's own noise and the
motion's error at its homography h[j] (unit norm, joint frame `f`), to first order and matched in
mean and variance (Satterthwaite). sigmas never 0. */
std::vector<ConsistencyReference> consistencyReferences(const std::vector<PlaneDlt>& dlts,
                                                        const Frame& f,
                                                        const std::vector<double>& sigmas,
                                                        const SharedMotion& motion,
                                                        const std::vector<Vector9d>& h,
                                                        const std::vector<double>& inflation);

//! Noise-free planes (sigma_i = 0) are weighted as if sigma_i were this fraction of the others'
//! noise, so that weights and information stay finite.
const double kRelativeSigmaFloor = 1e-6;

struct NoiseLevels
{
    std::vector<double> sigma;        // reported: sqrt(Sampson / (2p - 8)), pooled when p = 4
    std::vector<double> weightSigma;  // for the relative weights of (8): never 0
    std::vector<int> dof;             // degrees of freedom of sigma (the pooled ones' when
                                      // p = 4); 0 when no plane has more than 4 points
};

//! The noise levels of report.sigmas: from each plane's minimal Sampson error.
NoiseLevels sampsonNoiseLevels(const std::vector<PlaneDlt>& planes);

//! The paper's sigma_i under (18): each plane's symmetric transfer error at its own DLT, over
//! 2 (p_i - 4) degrees of freedom.
NoiseLevels transferNoiseLevels(const std::vector<PlanePoints>& pixelPlanes,
                                const std::vector<PlaneDlt>& dlts);

//! How much a homography h (in the plane's own frame) costs the plane: the increase of its
//! Sampson error from its own minimum, over sigma^2 (RefineHomographiesReport::planeConsistency).
double planeConsistency(const PlaneDlt& p, const Vector9d& h, double sigma);

//! A plane restricted to the shared motion loses 5 of its 8 degrees of freedom: its excess
//! Sampson error over its own minimum is about sigma^2 chi^2_5 when it shares the motion.
//! The 0.999 quantile of chi^2_5, sigma taken as known: above it, SUBSPACE's reweighting
//! (step 8) down-weights the plane.
double consistencyThreshold();

//! planeConsistency divides that excess by the plane's estimated sigma^2, itself
//! sigma^2 chi^2_dof / dof and independent of it. With the excess g chi^2_h (`reference`), it is
//! then g h F(h, dof) (g chi^2_h when dof is 0). True when it lies above both
//! consistencyThreshold and the 0.999 quantile of that distribution: the plane does not share
//! the motion found and keeps its own DLT.
bool inconsistentPlane(double consistency, int dof,
                       const ConsistencyReference& reference = ConsistencyReference());

//! What the solver of (8) reports (RefineHomographiesReport::objective and the four fields after
//! it), with the solution and, for the refinements, the solution from each initialization.
struct CoreOutcome
{
    CoreModel model;
    double objective = 0;
    int iterations = 0;
    int initialization = 0;
    double objectiveFromHomographies = -1, objectiveFromEpipole = -1, objectiveFromInitial = -1;
    std::vector<CoreModel> solutions;
};

//! What a method returns: each plane's homography in pixels with its first-order covariance,
//! and what the report shows of the method. refineHomographies writes the report from it, once.
struct MethodResult
{
    Estimates estimates;
    int status = REFINE_HOMOGRAPHIES_OK;
    std::vector<double> sigmas;
    std::vector<double> planeConsistency;  // empty for DLT, RANK4 and one homography for all
    bool hasFrame = false;                 // the joint frame (report.normalization) was used
    Frame frame;
    Eigen::MatrixXd subspace;              // 9 x 4 in `frame`, empty when none
    bool hasTranslation = false;           // t in pixels of view 2, unit norm (report.t)
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    CoreOutcome core;
    double refinementInitialCost = -1, refinementCost = -1;
    int refinementIterations = 0;
    bool hasMotion = false;                // calibrated R and t (report.rotation, .translation)
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

//! The DLT method: every plane's own DLT, in pixels.
MethodResult estimateDltMethod(const std::vector<PlaneDlt>& dlts);

//! The translation in pixels of view 2, t_pixel ~ Tp^-1 t, unit norm, sign fixed by its largest
//! entry.
Eigen::Vector3d reportedTranslation(const Eigen::Vector3d& tPixel);

//! refineHomographies with its report but not the report's covariances (report.covariances
//! and jointCovariance stay empty, and are not computed): for callers inside the module that
//! need the homographies, the consistencies and t.
double refineWithoutCovariances(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                                OutputArrayOfArrays homographies,
                                RefineHomographiesReport& report,
                                const RefineHomographiesParams& params);

//! The error when 2 planes give no translation: neither the fundamental matrix of the points
//! (if it was tried) nor the homology of the caller's homographies (if it was tried).
[[noreturn]] void raiseNoTranslationForTwoPlanes(bool epipoleTried, bool initialTried);

}}} // namespace cv::multihomography::detail

#endif
