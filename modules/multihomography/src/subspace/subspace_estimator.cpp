// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// SUBSPACE (Chen & Suter 2009, Sect. 4.2) chained from its steps: joint frame, per-plane DLTs,
// the single-homography test, t from M and from the epipole, the Core problem (8) with the
// consistency reweighting, the subspace-constrained DLT (15)-(16) and the transfer step.

#include "precomp.hpp"
#include "subspace/subspace_estimator.hpp"
#include "input_validation.hpp"
#include "subspace/degeneracy.hpp"
#include "subspace/subspace_dlt.hpp"
#include "subspace/transfer_step.hpp"
#include "subspace/translation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace cv { namespace multihomography { namespace detail {

JointFrame jointFrame(const std::vector<PlanePoints>& pixelPlanes)
{
    JointFrame j;
    if (!jointNormalization(pixelPlanes, j.f.T, j.f.Tp))
        checkPlaneDetermined(0, 0);
    j.planes = normalizePlanes(pixelPlanes, j.f.T, j.f.Tp);
    return j;
}

JointProblem jointProblem(const std::vector<PlanePoints>& pixelPlanes,
                          const std::vector<PlaneDlt>& dlts)
{
    JointProblem p;
    static_cast<JointFrame&>(p) = jointFrame(pixelPlanes);
    const int n = (int)pixelPlanes.size();
    p.nl = sampsonNoiseLevels(dlts);
    p.h.resize(n);
    p.cov.resize(n);
    p.weight.resize(n);
    for (int i = 0; i < n; i++)
    {
        p.toJoint.push_back(frameChange(dlts[i].frame, p.f));
        p.toOwn.push_back(frameChange(p.f, dlts[i].frame));
        const HomographyEstimate own =
            dltEstimate(dlts[i].points, dlts[i].dlt, dlts[i].frame, p.nl.weightSigma[i]);
        const HomographyEstimate e = inFrame(own, p.toJoint[i]);
        p.h[i] = e.h;
        p.cov[i] = e.covariance;
        // The weight of (8) is made where the plane's DLT is, then carried exactly: with
        // h = K h_own / |K h_own|, the residual r of a column is K r_own / |K h_own|, so the
        // weight is |K h_own|^2 K^-T W_own K^-1 and each plane's term is what it is in its own
        // frame. The weight of the mapped covariance agrees with it across h but pins the
        // column's scale along h instead of K^-T h_own. For a plane whose DLT is poorly
        // determined the two differ wildly: a 10-point plane of Merton College I whose own-frame
        // term at the truth is 8 had 17 000 in the joint frame (its DLT 80 degrees from the truth
        // there), and dragged (8) 20 degrees off the true translation (doc/method.md, Step 6).
        const Matrix9d& K = p.toJoint[i];
        const Matrix9d& Kinv = p.toOwn[i];
        const double scale = (K * own.h).norm();
        const Matrix9d Wown = columnWeight(own.h, own.covariance).W;
        p.weight[i].W = (scale * scale) * Kinv.transpose() * Wown * Kinv;
    }
    p.all = concatenatePlanes(p.planes);
    return p;
}

namespace {

// The spread starts of REFINE_HOMOGRAPHIES_INIT_SPREAD: kSpreadStarts directions of t on a
// Fibonacci lattice of the hemisphere t_z > 0 of the joint frame (t and -t are one start), tried
// when the best objective (8) of the other starts is above the 0.9 quantile of chi^2_{5n-7}, its
// distribution at the global minimum.
const int kSpreadStarts = 3;

Eigen::Vector3d spreadDirection(int k)
{
    const double z = (k + 0.5) / kSpreadStarts, r = std::sqrt(1 - z * z);
    const double phi = k * CV_PI * (3 - std::sqrt(5.0));  // the golden angle
    return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
}

// Core problem (8) from every available initialization; the lower objective wins. `w` are the
// column weights of (8); `cov` (from which they come) chooses the planes of M. `epipole` is
// null when that initialization is not wanted or not available; it does not depend on the
// weights, so the caller computes it once for all reweighting rounds. `previous` is the outcome
// of the previous reweighting round (null in the first). Status bits go to `status`.
CoreOutcome solveCore(const std::vector<Vector9d>& h, const std::vector<Matrix9d>& cov,
                      const std::vector<ColumnWeight>& w, const Eigen::Vector3d* epipole,
                      const Eigen::Vector3d* initialT, const CoreOutcome* previous,
                      const RefineHomographiesParams& params, int& status)
{
    const int n = (int)h.size();

    // Steps 2b-2d, and the second initialization.
    std::vector<std::pair<int, Eigen::Vector3d> > starts;
    if ((params.initialization & REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES) && n >= 3)
    {
        const TranslationEstimate te = translationFromHomographies(h, cov);
        if (!te.wellConditioned)
            status |= REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M;
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES, te.t));
    }
    if (epipole)
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_EPIPOLE, *epipole));
    if (initialT)
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_INITIAL, *initialT));
    if (starts.empty())
        raiseNoTranslationForTwoPlanes(
            (params.initialization & REFINE_HOMOGRAPHIES_INIT_EPIPOLE) != 0,
            (params.initialization & REFINE_HOMOGRAPHIES_INIT_INITIAL) != 0);

    const TermCriteria& c = params.criteria;
    const int maxIt = (c.type & TermCriteria::COUNT) ? c.maxCount : 10000;
    const double eps = (c.type & TermCriteria::EPS) ? c.epsilon : 0.0;
    auto solveFromModel = [&](const CoreModel& m0) {
        return params.solver == REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION
                   ? solveCoreAlternation(h, w, m0, maxIt, eps)
                   : solveCoreLM(h, w, m0, maxIt, eps);
    };
    auto solveFrom = [&](const Eigen::Vector3d& t0) { return solveFromModel(initialModel(h, t0)); };
    CoreOutcome out;
    CoreSolution best;
    best.objective = std::numeric_limits<double>::infinity();
    for (const std::pair<int, Eigen::Vector3d>& start : starts)
    {
        const CoreSolution sol = solveFrom(start.second);
        out.solutions.push_back(sol.model);
        if (start.first == REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES)
            out.objectiveFromHomographies = sol.objective;
        else if (start.first == REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
            out.objectiveFromEpipole = sol.objective;
        else
            out.objectiveFromInitial = sol.objective;
        if (sol.objective < best.objective || !std::isfinite(best.objective))
        {
            best = sol;
            out.initialization = start.first;
        }
    }
    // The previous round's minimum, under the new weights. The weights only went down, so (8)
    // is no higher there than the previous objective: without this start a round could end in
    // a far worse basin than the one it left (Merton College I, sigma = 1, seed 64: the objective
    // went from 346 to 3863 after one plane's covariance was inflated, and the translation 21
    // degrees off). It keeps the label of the start it descends from.
    if (previous)
    {
        const CoreSolution sol = solveFromModel(previous->model);
        out.solutions.push_back(sol.model);
        if (sol.objective < best.objective || !std::isfinite(best.objective))
        {
            best = sol;
            out.initialization = previous->initialization;
        }
    }
    // Both starts can fall in the basin of a poor minimum (nearly lateral motion, where M and
    // the fundamental matrix give poor directions): an improbably high objective calls for more.
    if ((params.initialization & REFINE_HOMOGRAPHIES_INIT_SPREAD) &&
        !(best.objective <= chiSquareQuantile(5.0 * n - 7, kImprobableQuantileZ)))
        for (int k = 0; k < kSpreadStarts; k++)
        {
            const CoreSolution sol = solveFrom(spreadDirection(k));
            // Only a distinctly lower minimum: the same one, reached again, leaves the winner.
            if (!(sol.objective < best.objective * (1 - 1e-6)))
                continue;
            best = sol;
            out.initialization = REFINE_HOMOGRAPHIES_INIT_SPREAD;
            out.solutions.push_back(sol.model);
        }
    if (!best.converged)
        status |= REFINE_HOMOGRAPHIES_MAX_ITERATIONS;
    out.model = best.model;
    out.objective = best.objective;
    out.iterations = best.iterations;
    return out;
}

// Steps 4 to 8: (8) from the DLTs, each plane's constrained homography and its consistency; the
// covariances of inconsistent planes inflated and (8) solved again; then the transfer step.
struct SubspaceFit
{
    CoreOutcome core;
    Matrix94d U;
    std::vector<Eigen::MatrixXd> Uown;  // U in each plane's own frame
    std::vector<Eigen::VectorXd> x;     // each plane's homography in the subspace: h = U x
    std::vector<NullVector> sub;        // the constrained DLT of each plane (no transfer step)
    std::vector<Vector9d> hOwn;         // the constrained homographies in the planes' frames
    std::vector<double> consistency;
    std::vector<double> inflation;      // each plane's covariance scaled by step 8
    bool transferred = false;           // x from the transfer step, not the constrained DLT
    int status = REFINE_HOMOGRAPHIES_OK;
};

// Step 7 for the model of fit.core: the subspace, and each plane's homography in it, with its
// consistency. Before the transfer step that homography is the constrained DLT (15)-(16) in
// the plane's own frame; after it, the model's column (the minimum of (18) to first order).
void constrainPlanes(SubspaceFit& fit, const JointProblem& p, const std::vector<PlaneDlt>& dlts)
{
    fit.U = subspaceBasis(fit.core.model);
    for (size_t i = 0; i < dlts.size(); i++)
    {
        const PlaneDlt& d = dlts[i];
        fit.Uown[i] = Matrix94d(p.toOwn[i].lazyProduct(fit.U));
        if (fit.transferred)
        {
            fit.x[i] = (fit.U.transpose() * modelColumn(fit.core.model, (int)i)).normalized();
        }
        else
        {
            fit.sub[i] = subspaceConstrainedDlt(d.points, fit.Uown[i]);
            fit.x[i] = fit.sub[i].x;
        }
        fit.hOwn[i] = fit.Uown[i] * fit.x[i];
        fit.consistency[i] = planeConsistency(d, fit.hOwn[i], p.nl.weightSigma[i]);
    }
}

// planeUndetermined for some plane, each in its own frame at its noise level sigma[i] (pixels).
bool someDltUndetermined(const std::vector<PlaneDlt>& dlts, const std::vector<double>& sigma)
{
    for (size_t i = 0; i < dlts.size(); i++)
        if (planeUndetermined(dlts[i].points, sigma[i] * dlts[i].frame.s(),
                              sigma[i] * dlts[i].frame.sp()))
            return true;
    return false;
}

// The transfer step (ours, doc/method.md "Step 8b"): (8) again, each column now the symmetric
// transfer error (18) of its plane to second order about its homography in the subspace
// (linearizeTransfer), weighted down as step 8 left it, and minimized from the model found.
// Each pass is one Gauss-Newton step of (18) in the unknowns of (8). A plane that cannot be
// linearized ends the step with the last model.
const int kTransferPasses = 2;
const double kPassTolerance = 1e-6;

void transferStep(SubspaceFit& fit, const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                  const RefineHomographiesParams& params)
{
    const int n = (int)dlts.size();
    // An undetermined plane's (18) is flat across its points' line: its Gauss-Newton target
    // is then arbitrary (1700 px off on one scene of the paper's protocol), where the
    // constrained DLT stays near its DLT.
    if (someDltUndetermined(dlts, p.nl.sigma))
        return;
    const TermCriteria& c = params.criteria;
    const int maxIt = (c.type & TermCriteria::COUNT) ? c.maxCount : 10000;
    const double eps = (c.type & TermCriteria::EPS) ? c.epsilon : 0.0;
    for (int pass = 0; pass < kTransferPasses; pass++)
    {
        std::vector<Vector9d> h(n);
        std::vector<ColumnWeight> w(n);
        for (int i = 0; i < n; i++)
        {
            const PlaneDlt& d = dlts[i];
            const LinearizedTransfer lt = linearizeTransfer(d.points, fit.hOwn[i],
                                                            p.nl.weightSigma[i], d.frame.s(),
                                                            d.frame.sp());
            if (!lt.ok)
                return;
            // To the joint frame: h = K h_own / |K h_own| moves by (I - h h^T) K / |K h_own|,
            // so the information there is |K h_own|^2 K^-T N K^-1 (N h_own = 0).
            const Matrix9d& K = p.toJoint[i];
            const Matrix9d& Kinv = p.toOwn[i];
            const double scale = (K * fit.hOwn[i].normalized()).norm();
            h[i] = (K * lt.target).normalized();
            // The sign of the model's column, from which the minimization starts.
            if (h[i].dot(modelColumn(fit.core.model, i)) < 0)
                h[i] = -h[i];
            const Matrix9d NKinv = lt.information.lazyProduct(Kinv);
            w[i] = informationWeight(h[i], (scale * scale / fit.inflation[i]) *
                                               Kinv.transpose().lazyProduct(NKinv));
        }
        // A pass is itself one step of an iteration: (8) to 1e-6 of its value is enough.
        const double passEps = std::max(eps, kPassTolerance * coreObjective(h, w, fit.core.model));
        fit.core.model = solveCoreLM(h, w, fit.core.model, maxIt, passEps).model;
        fit.transferred = true;
        constrainPlanes(fit, p, dlts);
    }
}

SubspaceFit fitSubspace(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                        const std::vector<Eigen::Matrix3d>& initialHomographies,
                        const RefineHomographiesParams& params, bool withTransferStep)
{
    const int n = (int)p.h.size();
    std::vector<Matrix9d> cov = p.cov;
    // The constrained DLT of every plane is solved in the plane's own frame (the basis mapped
    // there) to give h = U x in the joint frame. The first-order covariance of a small plane far
    // from the joint centroid can be far too optimistic (its coefficients in the joint frame are
    // barely determined), and such a plane then drags the subspace. The check: restricted to
    // the subspace, a plane loses 5 of its 8 degrees of freedom, so its Sampson error should
    // grow by about sigma_i^2 chi^2_5. A plane above its 0.999 quantile has its covariance
    // inflated by the excess, and (8) is solved again (at most kRounds times). Down-weighting is
    // soft, so it takes sigma_i as known; the DLT fallback after it (estimateJointly) discards
    // the joint estimate and uses the calibrated level (inconsistentPlane).
    const int kRounds = 10;
    const double kExpected = 5.0, kReweight = consistencyThreshold();
    SubspaceFit fit;
    Eigen::Vector3d epipole;
    bool haveEpipole = false;
    if (params.initialization & REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
    {
        haveEpipole = epipoleFromFundamental(p.all, epipole);
        if (!haveEpipole)
            fit.status |= REFINE_HOMOGRAPHIES_NO_EPIPOLE;
    }
    // The caller's t (REFINE_HOMOGRAPHIES_INIT_INITIAL): the plain null space of their M in
    // the joint frame, or for two planes their homology.
    Eigen::Vector3d initialT;
    bool haveInitialT = false;
    if (!initialHomographies.empty())
    {
        std::vector<Vector9d> hInit(n);
        for (int i = 0; i < n; i++)
            hInit[i] =
                vecRowMajor(p.f.Tp * initialHomographies[i] * p.f.T.inverse()).normalized();
        haveInitialT = translationFromInitial(hInit, cov, initialT);
    }
    fit.Uown.resize(n);
    fit.sub.resize(n);
    fit.x.resize(n);
    fit.hOwn.resize(n);
    fit.consistency.assign(n, 0.0);
    std::vector<ColumnWeight> w(n);
    std::vector<double>& inflation = fit.inflation;
    inflation.assign(n, 1.0);
    for (int i = 0; i < n; i++)
        w[i] = params.weighted ? p.weight[i] : identityWeight();
    for (int round = 0;; round++)
    {
        fit.core = solveCore(p.h, cov, w, haveEpipole ? &epipole : nullptr,
                             haveInitialT ? &initialT : nullptr,
                             round > 0 ? &fit.core : nullptr, params, fit.status);
        constrainPlanes(fit, p, dlts);
        const double worst = *std::max_element(fit.consistency.begin(), fit.consistency.end());
        if (worst < kReweight || round == kRounds)
            break;
        fit.status |= REFINE_HOMOGRAPHIES_PLANES_REWEIGHTED;
        for (int i = 0; i < n; i++)
            if (fit.consistency[i] > kReweight)
            {
                // The weight of a covariance scaled by f is the weight scaled by 1 / f.
                const double f = fit.consistency[i] / kExpected;
                cov[i] *= f;
                inflation[i] *= f;
                if (params.weighted)
                    w[i].W /= f;
            }
    }
    if (withTransferStep && params.weighted)
        transferStep(fit, p, dlts, params);
    return fit;
}

// The mean misfit g h (consistencyReferences) at which a plane's constrained homography is
// expected to be as far off as its DLT (see subspaceResult).
const double kDltEquivalentMisfit = 10.0;

// Step 8 and what the report shows of SUBSPACE: each plane's constrained homography with its
// covariance, or its own DLT when it does not share the motion found.
MethodResult subspaceResult(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                            const SubspaceFit& fit, JointOutput output, bool weighted)
{
    const int n = (int)p.h.size();
    MethodResult r;
    r.status = fit.status;
    r.sigmas = p.nl.sigma;
    r.planeConsistency = fit.consistency;
    r.hasFrame = true;
    r.frame = p.f;
    r.subspace = fit.U;
    r.hasTranslation = true;
    r.t = reportedTranslation(p.f.Tp.inverse() * fit.core.model.t);
    r.core = fit.core;
    if (output == JointOutput::SUBSPACE)
        return r;
    r.estimates.resize(n);
    std::vector<bool> shares(n);
    // After a reweighting each plane is tested against its misfit's distribution given how (8)
    // weighed it (consistencyReferences, g chi^2_h). Once a plane is weighted down the motion
    // comes from the others, and their error adds to its misfit. Its constrained homography
    // is then off by its own noise in the subspace's 3 directions plus that error: about
    // g h - 2 in the metric of its information, against the DLT's 8. So it keeps the joint
    // estimate only while g h < kDltEquivalentMisfit = 10. Unweighted (8) keeps chi^2_5.
    std::vector<ConsistencyReference> refs(n);
    const double worst = *std::max_element(fit.consistency.begin(), fit.consistency.end());
    // A plane that its points do not determine is far outside the first order, and so is the
    // motion it took part in: then every plane keeps chi^2_5.
    const bool referenced =
        weighted && worst > consistencyThreshold() && !someDltUndetermined(dlts, p.nl.sigma);
    SharedMotion m;
    if (referenced || output == JointOutput::COVARIANCES)
    {
        m.a = fit.U.col(0);
        m.t = fit.core.model.t;
        m.aTangent = tangentOffSubspace(m.a, m.t);
    }
    if (referenced)
    {
        std::vector<Vector9d> h(n);
        for (int i = 0; i < n; i++)
            h[i] = (fit.U * fit.x[i]).normalized();
        refs = consistencyReferences(dlts, p.f, p.nl.weightSigma, m, h, fit.inflation);
    }
    for (int i = 0; i < n; i++)
    {
        const PlaneDlt& d = dlts[i];
        // A plane that still fits the subspace far worse than its noise allows after the
        // reweighting (or whose constrained homography is singular) does not share the motion
        // found: it keeps its own DLT, and the status says so.
        const Eigen::Vector3d sv =
            Eigen::JacobiSVD<Eigen::Matrix3d>(unvecRowMajor(fit.hOwn[i])).singularValues();
        shares[i] = sv[2] > 1e-3 * sv[0] &&
                    !inconsistentPlane(fit.consistency[i], p.nl.dof[i], refs[i]) &&
                    refs[i].scale * refs[i].dof < kDltEquivalentMisfit;
        if (!shares[i])
        {
            r.status |= REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE;
            r.estimates[i] =
                inFrame(dltEstimate(d.points, d.dlt, d.frame, p.nl.sigma[i]), p.toJoint[i]);
            continue;
        }
        r.estimates[i].h = (fit.U * fit.x[i]).normalized();
        r.estimates[i].covariance.setZero();
    }
    if (output == JointOutput::COVARIANCES)
    {
        sharedMotionCovariances(dlts, p.f, p.nl.sigma, m, shares, r.estimates);
    }
    for (HomographyEstimate& e : r.estimates)
        e = inFrame(e, p.f, Frame::pixels());
    return r;
}

SingleHomographyTest singleTest(const JointProblem& p, const std::vector<PlaneDlt>& dlts)
{
    std::vector<double> separateSampson;
    for (const PlaneDlt& d : dlts)
        separateSampson.push_back(d.sampson);
    return singleHomographyTest(p.planes, p.all, separateSampson, p.nl.sigma, p.f.s(),
                                p.f.sp());
}

// R with R R^T = C for a covariance C (negative rounding in its eigenvalues taken as 0).
Matrix9d squareRoot(const Matrix9d& C)
{
    const Eigen::SelfAdjointEigenSolver<Matrix9d> eig(C);
    return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

// One homography for all planes: the DLT of all points, its covariance at the pooled noise.
JointEstimate singleResult(const JointProblem& p, const SingleHomographyTest& single)
{
    JointEstimate j;
    j.single = true;
    j.singleH = single.joint.h;
    j.result.sigmas = p.nl.sigma;
    j.result.hasFrame = true;
    j.result.frame = p.f;
    const double sigma = std::sqrt(single.jointSampson / std::max(1, 2 * p.all.size() - 8));
    HomographyEstimate e = dltEstimate(p.all, single.joint, p.f, sigma);
    e.shared = squareRoot(e.covariance);  // every plane receives this estimate: fully correlated
    j.result.estimates.assign(p.h.size(), inFrame(e, p.f, Frame::pixels()));
    return j;
}

} // namespace

JointEstimate estimateJointly(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                              const std::vector<Eigen::Matrix3d>& initialHomographies,
                              const RefineHomographiesParams& params, JointOutput output)
{
    // Step 3 (ours): one homography for every plane? Kept against separate homographies, it is
    // tested again against the shared motion found by (8), a nested alternative with far fewer
    // degrees of freedom (doc/method.md, "Step 3").
    const SingleHomographyTest single = singleTest(p, dlts);
    const bool singleCandidate = single.keptAgainstSeparate();
    if (singleCandidate && single.noiseFree)
        return singleResult(p, single);
    // BUNDLE and ML minimize (18) from the solutions of (8) themselves: no transfer step.
    const SubspaceFit fit =
        fitSubspace(p, dlts, initialHomographies, params, output != JointOutput::SUBSPACE);
    if (singleCandidate && single.keptAgainstSharedMotion(fit.consistency))
        return singleResult(p, single);
    JointEstimate j;
    j.result = subspaceResult(p, dlts, fit, output, params.weighted);
    return j;
}

MethodResult estimateSubspaceMethod(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                                   const std::vector<Eigen::Matrix3d>& initialHomographies,
                                   const RefineHomographiesParams& params, bool covariances)
{
    JointEstimate j =
        estimateJointly(p, dlts, initialHomographies, params,
                        covariances ? JointOutput::COVARIANCES : JointOutput::HOMOGRAPHIES);
    if (j.single)
        j.result.status |= REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY;
    return j.result;
}

namespace {

// RANK4's first-order covariances. With H = [h_1 ... h_n] = sum_k s_k u_k v_k^T (9 x n) and
// P = sum_{k <= 4} u_k u_k^T, a perturbation dH moves u_k (k <= 4) towards each u_l (l > 4) by
//   c_kl = (s_k u_l^T dH v_k + s_l u_k^T dH v_l) / (s_k^2 - s_l^2)
// (the first-order perturbation of singular vectors; s_l = 0 and no v_l beyond n), so that
// dP = sum_{k <= 4 < l} c_kl (u_l u_k^T + u_k u_l^T), and h'_i = P h_i moves by
// sum_j T_ij dh_j with
//   T_ij = sum_{k <= 4 < l} (u_l (u_k^T h_i) + u_k (u_l^T h_i))
//                           (s_k V_jk u_l^T + s_l V_jl u_k^T) / (s_k^2 - s_l^2) + [i = j] P.
// The dh_j are independent with the DLTs' covariances C_j: cov(h'_i, h'_k) = sum_j T_ij C_j T_kj^T,
// all of it carried by `shared` = [T_i1 C_1^1/2, ..., T_in C_n^1/2].
void rank4Covariances(const std::vector<Vector9d>& h, const std::vector<Matrix9d>& C,
                      const Eigen::JacobiSVD<Eigen::MatrixXd>& svd, Estimates& estimates)
{
    const int n = (int)h.size();
    const Matrix9d U = svd.matrixU();
    const Eigen::MatrixXd& V = svd.matrixV();
    const Eigen::VectorXd& sv = svd.singularValues();
    const int m = (int)sv.size();  // min(9, n)
    const Matrix9d P = U.leftCols<4>() * U.leftCols<4>().transpose();
    std::vector<Matrix9d> roots(n);
    for (int j = 0; j < n; j++)
        roots[j] = squareRoot(C[j]);
    for (int i = 0; i < n; i++)
    {
        const Vector9d c = U.transpose() * h[i];  // u_k^T h_i
        HomographyEstimate& e = estimates[i];
        e.shared.resize(9, 9 * n);
        for (int j = 0; j < n; j++)
        {
            Matrix9d T = i == j ? P : Matrix9d::Zero();
            for (int k = 0; k < 4; k++)
                for (int l = 4; l < 9; l++)
                {
                    const double sl = l < m ? sv[l] : 0.0, vjl = l < m ? V(j, l) : 0.0;
                    const double d = sv[k] * sv[k] - sl * sl;
                    if (!(d > 0))
                        continue;
                    const Vector9d left = U.col(l) * c[k] + U.col(k) * c[l];
                    const Vector9d right = (sv[k] * V(j, k) * U.col(l) + sl * vjl * U.col(k)) / d;
                    T.noalias() += left * right.transpose();
                }
            e.shared.middleCols<9>(9 * j) = T * roots[j];
        }
        e.covariance = e.shared * e.shared.transpose();
    }
}

} // namespace

MethodResult estimateRank4(const JointProblem& p, const std::vector<PlaneDlt>& dlts,
                           bool covariances)
{
    const SingleHomographyTest single = singleTest(p, dlts);
    if (single.keptAgainstSeparate())
    {
        MethodResult r = singleResult(p, single).result;
        r.status |= REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY;
        return r;
    }
    const int n = (int)p.h.size();
    MethodResult r;
    r.sigmas = p.nl.sigma;
    r.hasFrame = true;
    r.frame = p.f;
    // Naive rank-4 projection (Shashua & Avidan): SVD of the 9 x n matrix of homographies.
    Eigen::MatrixXd H(9, n);
    for (int i = 0; i < n; i++)
        H.col(i) = p.h[i];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeFullU | Eigen::ComputeThinV);
    const Matrix94d U = svd.matrixU().leftCols<4>();
    const Matrix9d P = U * U.transpose();
    r.subspace = U;
    r.estimates.resize(n);
    for (int i = 0; i < n; i++)
    {
        r.estimates[i].h = P * p.h[i];
        r.estimates[i].covariance.setZero();
    }
    if (covariances)
    {
        // The DLTs' covariances at the reported noise levels (p.cov is at the weights' levels).
        std::vector<Matrix9d> C(n);
        for (int i = 0; i < n; i++)
            C[i] = p.cov[i] * (p.nl.sigma[i] * p.nl.sigma[i] /
                               (p.nl.weightSigma[i] * p.nl.weightSigma[i]));
        rank4Covariances(p.h, C, svd, r.estimates);
    }
    for (HomographyEstimate& e : r.estimates)
        e = inFrame(e, p.f, Frame::pixels());
    return r;
}

}}} // namespace cv::multihomography::detail
