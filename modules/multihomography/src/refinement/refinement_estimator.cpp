// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// BUNDLE and ML (Chen & Suter 2009, (17)/(18); the Gold Standard): their starts, refineMotion
// from each, and each plane's homography with its covariance under the refined motion.

#include "precomp.hpp"
#include "refinement/refinement_estimator.hpp"
#include "refinement/bundle_adjustment.hpp"
#include "distributions.hpp"
#include "subspace/subspace_dlt.hpp"
#include "subspace/subspace_estimator.hpp"
#include "subspace/translation.hpp"

#include <opencv2/core/eigen.hpp>

namespace cv { namespace multihomography { namespace detail {
namespace {

// [w]_x: [w]_x y = w x y.
Eigen::Matrix3d crossMatrix(const Eigen::Vector3d& w)
{
    Eigen::Matrix3d W;
    W << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
    return W;
}

// A Core solution as a motion: column i is u d_i + U_t v_i, i.e. H_i ~ A + t (v_i / d_i)^T with
// A = unvec(u).
MotionModel motionFromCore(const CoreModel& c)
{
    MotionModel m;
    m.A = unvecRowMajor(c.u);
    m.t = c.t;
    const double dMax = c.d.cwiseAbs().maxCoeff();
    for (size_t i = 0; i < c.v.size(); i++)
    {
        if (!(std::abs(c.d[i]) > 1e-12 * dMax))
            CV_Error_(Error::StsBadArg, ("srcPoints[%d]: the starting homography of this plane "
                                         "is of the form t v^T (rank one) for the translation "
                                         "found; no motion can start from it", (int)i));
        m.v.push_back(c.v[i] / c.d[i]);
    }
    return m;
}

// The calibrated motion (R, |t| = 1, v_i) closest to a general one in the frame of the points:
// in camera coordinates A_c = post^-1 A pre^-1, t_c = post^-1 t, v_c = pre^-T v; R from
// rotationFromMotion (one of the twisted pair, which induce the same homographies), then
// each v_i for that R.
MotionModel calibratedFromGeneral(const MotionModel& m, const Calibration& c)
{
    const Eigen::Matrix3d postInv = c.post.inverse(), preInv = c.pre.inverse();
    const Eigen::Matrix3d Ac = postInv * m.A * preInv;
    const Eigen::Vector3d tc = (postInv * m.t).normalized();
    MotionModel out;
    out.A = rotationFromMotion(Ac, tc);
    out.t = tc;
    for (const Eigen::Vector3d& v : m.v)
    {
        const Eigen::Matrix3d G = postInv * (m.A + m.t * v.transpose()) * preInv;
        out.v.push_back(planeVectorFor(G, out.A, out.t));
    }
    return out;
}

struct CameraMatrices
{
    bool given = false;
    Eigen::Matrix3d K1, K2;
};

CameraMatrices readCameraMatrices(const RefineHomographiesParams& params)
{
    CameraMatrices k;
    if (params.cameraMatrix1.empty())
        return k; // validateParams checked that both are given or neither
    k.given = true;
    cv2eigen(params.cameraMatrix1, k.K1);
    cv2eigen(params.cameraMatrix2, k.K2);
    return k;
}

// The motion closest to the DLT estimates of `dlt` (START_DLT and the fallback of an improbable
// refinement) or to the caller's homographies (START_INITIAL, with the DLT's covariances, which
// only rank the planes for M), in the joint frame. The caller's homographies: t from their M,
// or for two planes from their homology (exact for the truth). The DLT: t from their M and from
// the epipole, both refined (nearly parallel planes make M unreliable, and a start from it
// alone then often ends in a poor minimum). Empty when n < 3, the caller's homology fails and
// the epipole is undetermined.
std::vector<MotionModel> homographyStarts(const JointFrame& joint, const MethodResult& dlt,
                                          const std::vector<Eigen::Matrix3d>& initialHomographies,
                                          const RefineHomographiesParams& params)
{
    const int n = (int)dlt.estimates.size();
    const bool fromInitial = params.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL;
    std::vector<Vector9d> h(n);
    std::vector<Matrix9d> cov(n);
    for (int i = 0; i < n; i++)
    {
        HomographyEstimate e = dlt.estimates[i];
        if (fromInitial)
            e.h = vecRowMajor(initialHomographies[i]).normalized();
        e = inFrame(e, Frame::pixels(), joint.f);
        h[i] = e.h;
        cov[i] = e.covariance;
    }
    std::vector<MotionModel> motions;
    Eigen::Vector3d t;
    if ((n >= 3 || fromInitial) && translationFromInitial(h, cov, t))
        motions.push_back(motionFromCore(initialModel(h, t)));
    if ((motions.empty() || !fromInitial) &&
        epipoleFromFundamental(concatenatePlanes(joint.planes), t))
        motions.push_back(motionFromCore(initialModel(h, t)));
    return motions;
}

// The starts of the refinement, in the joint frame: the solutions of (8) from each
// initialization (SUBSPACE), or the motion closest to the DLT or caller's homographies with t
// from them (M for n >= 3, else the epipole). `base` receives what the report shows of the
// start (the joint frame, the noise levels, and for SUBSPACE its solver's outcome).
struct Starts
{
    JointFrame joint;
    std::vector<MotionModel> motions;
    MethodResult base;
};

Starts refinementStarts(const std::vector<PlanePoints>& pixelPlanes,
                        const std::vector<PlaneDlt>& dlts,
                        const std::vector<Eigen::Matrix3d>& initialHomographies,
                        const RefineHomographiesParams& params)
{
    const int n = (int)pixelPlanes.size();
    Starts s;
    if (params.refinementStart == REFINE_HOMOGRAPHIES_START_SUBSPACE)
    {
        const JointProblem p = jointProblem(pixelPlanes, dlts);
        s.joint = p;
        const JointEstimate j =
            estimateJointly(p, dlts, initialHomographies, params, JointOutput::SUBSPACE);
        s.base = j.result;
        if (!j.single)
        {
            for (const CoreModel& c : j.result.core.solutions)
                s.motions.push_back(motionFromCore(c));
            return s;
        }
        // One homography explains all planes (weak parallax): the refinement still estimates
        // the motion, from that homography for every plane (v_i = 0) and t the epipole (any
        // direction when F is undetermined).
        MotionModel m;
        m.A = unvecRowMajor(j.singleH);
        if (!epipoleFromFundamental(p.all, m.t))
            m.t = Eigen::Vector3d(0, 0, 1);
        m.v.assign(n, Eigen::Vector3d::Zero());
        s.motions.push_back(m);
        return s;
    }
    s.joint = jointFrame(pixelPlanes);
    s.base = estimateDltMethod(dlts);
    s.base.hasFrame = true;
    s.base.frame = s.joint.f;
    s.motions = homographyStarts(s.joint, s.base, initialHomographies, params);
    if (s.motions.empty())
        raiseNoTranslationForTwoPlanes(
            true, params.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL);
    return s;
}

// A refined motion is improbable when its objective (18) exceeds that of the separate DLTs
// (sum_i 2p_i - 8, each plane's sigma_i coming from its own DLT's transfer error) by more than
// the 0.9 quantile of chi^2 with the model's 5n - 7 degrees of freedom (5n - 5 calibrated), its
// distribution at the global minimum: the starts of (8) then all ended in a poor minimum of (18),
// and the DLT's starts are tried as well. Only for the weighted objective (18), whose value is
// in units of the noise.
bool improbableRefinement(const RefinementResult& r, const std::vector<PlaneDlt>& dlts,
                          bool calibrated)
{
    const int n = (int)dlts.size();
    double separate = 0;
    for (const PlaneDlt& d : dlts)
        separate += std::max(0, d.dof());
    const double dof = 5.0 * n - (calibrated ? 5 : 7);
    return !(r.finalCost - separate <= chiSquareQuantile(dof, kImprobableQuantileZ));
}

} // namespace

MethodResult estimateByRefinement(const std::vector<PlanePoints>& pixelPlanes,
                                  const std::vector<PlaneDlt>& dlts,
                                  const std::vector<Eigen::Matrix3d>& initialHomographies,
                                  const RefineHomographiesParams& params, bool covariances)
{
    const int n = (int)pixelPlanes.size();
    Starts s = refinementStarts(pixelPlanes, dlts, initialHomographies, params);
    const Frame& f = s.joint.f;
    MethodResult out = s.base;

    const NoiseLevels nl = sampsonNoiseLevels(dlts);
    RefinementOptions options;
    options.cost = params.method == REFINE_HOMOGRAPHIES_ML ? RefinementCost::GoldStandard
                                                           : RefinementCost::SymmetricTransfer;
    if (params.method == REFINE_HOMOGRAPHIES_ML)
        options.sigmas = nl.weightSigma;
    if (params.method == REFINE_HOMOGRAPHIES_BUNDLE &&
        params.bundleObjective == REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED)
        options.sigmas = transferNoiseLevels(pixelPlanes, dlts).weightSigma;
    const TermCriteria& c = params.refinementCriteria;
    options.maxIterations = (c.type & TermCriteria::COUNT) ? c.maxCount : 500;
    options.epsilon = (c.type & TermCriteria::EPS) ? c.epsilon : 0.0;
    const CameraMatrices K = readCameraMatrices(params);
    Calibration cal;
    if (K.given)
    {
        cal.post = f.Tp * K.K2;
        cal.pre = K.K1.inverse() * f.T.inverse();
        options.calibration = &cal;
    }
    const Eigen::Matrix3d post = K.given ? cal.post : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d pre = K.given ? cal.pre : Eigen::Matrix3d::Identity();

    // BUNDLE from every start, the lowest objective kept; from SUBSPACE's, when the lowest is
    // improbable, from the DLT's as well (improbableRefinement). ML continues from there: started
    // directly from the SUBSPACE solution, the Gold Standard falls into poor local minima of the
    // noisy plane now and then.
    RefinementOptions bundle = options;
    if (params.method == REFINE_HOMOGRAPHIES_ML)
    {
        bundle.cost = RefinementCost::SymmetricTransfer;
        bundle.sigmas = transferNoiseLevels(pixelPlanes, dlts).weightSigma;
    }
    // The refinement from each start (a general motion, made calibrated when K is given), the
    // lowest objective kept in r.
    RefinementResult r;
    bool refined = false;
    auto refineFrom = [&](const std::vector<MotionModel>& starts) {
        for (const MotionModel& m : starts)
        {
            const RefinementResult rk = refineMotion(
                s.joint.planes, f, K.given ? calibratedFromGeneral(m, cal) : m, bundle);
            if (!refined || rk.finalCost < r.finalCost)
                r = rk;
            refined = true;
        }
    };
    refineFrom(s.motions);
    if (params.refinementStart == REFINE_HOMOGRAPHIES_START_SUBSPACE && !bundle.sigmas.empty() &&
        improbableRefinement(r, dlts, K.given))
        refineFrom(homographyStarts(s.joint, estimateDltMethod(dlts), {}, params));
    // ML continues from BUNDLE's solution unless some plane is undetermined (PLANE_UNDETERMINED):
    // its points then lie on a line up to the noise, and the Gold Standard slides their
    // corrected points along it, and the plane's homography with them, arbitrarily far (5 planes,
    // sigma 2, r 5, seed 25: 807 px against BUNDLE's 4.8 px). ML then returns BUNDLE's solution.
    if (params.method == REFINE_HOMOGRAPHIES_ML && !somePlaneUndetermined(pixelPlanes, nl.sigma))
    {
        RefinementResult ml = refineMotion(s.joint.planes, f, r.model, options);
        ml.iterations += r.iterations;
        // ... and keeps it unless the Gold Standard left BUNDLE's basin: (18) at its solution
        // above BUNDLE's minimum by more than the 0.999 quantile of chi^2 over the 3n + 7
        // unknowns of the motion, far more than two estimators of one motion differ by noise.
        RefinementOptions evaluate = bundle;
        evaluate.maxIterations = 0;
        const double transferAtMl = refineMotion(s.joint.planes, f, ml.model, evaluate).initialCost;
        if (!(transferAtMl - r.finalCost > chiSquareQuantile(3.0 * n + 7, kTestLevelZ)))
            r = ml;
    }
    // How much the refined motion costs each plane (reported only: the Sampson minimum of a
    // strongly perspective plane is approximate, and planes are not excluded on this basis).
    out.planeConsistency.resize(n);
    for (int i = 0; i < n; i++)
    {
        const Vector9d h = vecRowMajor(post * r.model.homography(i) * pre);
        out.planeConsistency[i] =
            planeConsistency(dlts[i], (frameChange(f, dlts[i].frame) * h).normalized(),
                             nl.weightSigma[i]);
    }
    out.refinementInitialCost = r.initialCost;
    out.refinementCost = r.finalCost;
    out.refinementIterations = r.iterations;
    if (!r.converged)
        out.status |= REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED;

    // Each plane's homography (the sign of its DLT) and, for the report, its first-order
    // covariance under the refined motion, in the joint frame.
    SharedMotion motion;
    motion.a = vecRowMajor(post * r.model.A * pre).normalized();
    motion.t = post * r.model.t;
    if (K.given)
    {
        motion.aTangent.resize(9, 3);
        for (int k = 0; k < 3; k++)
            motion.aTangent.col(k) = vecRowMajor(
                post * crossMatrix(Eigen::Vector3d::Unit(k)) * r.model.A * pre);
    }
    else
        motion.aTangent = tangentOffSubspace(motion.a, motion.t);
    out.estimates.resize(n);
    for (int i = 0; i < n; i++)
    {
        const Vector9d h = vecRowMajor(post * r.model.homography(i) * pre).normalized();
        const Vector9d own = frameChange(f, dlts[i].frame) * h;
        out.estimates[i].h = own.dot(dlts[i].dlt.h) < 0 ? Vector9d(-h) : h;
        out.estimates[i].covariance.setZero();
    }
    if (covariances)
        sharedMotionCovariances(dlts, f, nl.sigma, motion, std::vector<bool>(n, true),
                                out.estimates);
    for (HomographyEstimate& e : out.estimates)
        e = inFrame(e, f, Frame::pixels());
    CoreModel core;
    core.u = motion.a;
    core.t = motion.t;
    const Matrix94d U = subspaceBasis(core);
    out.subspace = U;
    out.hasTranslation = true;
    out.t = reportedTranslation(f.Tp.inverse() * motion.t);
    if (K.given)
    {
        const MotionModel m = frontFacingMotion(pixelPlanes, K.K1, r.model);
        out.hasMotion = true;
        out.rotation = m.A;
        out.translation = m.t;
    }
    return out;
}

}}} // namespace cv::multihomography::detail
