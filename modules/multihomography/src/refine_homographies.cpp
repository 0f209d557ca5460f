// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "subspace/core_objective.hpp"
#include "subspace/degeneracy.hpp"
#include "refinement/bundle_adjustment.hpp"
#include "subspace/dlt.hpp"
#include "input_validation.hpp"
#include "subspace/normalization.hpp"
#include "subspace/subspace_dlt.hpp"
#include "subspace/translation.hpp"

#include <opencv2/core/eigen.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace cv {

RefineHomographiesParams::RefineHomographiesParams()
    : method(REFINE_HOMOGRAPHIES_SUBSPACE),
      criteria(TermCriteria::COUNT + TermCriteria::EPS, 10000, 1e-10),
      weighted(true),
      initialization(REFINE_HOMOGRAPHIES_INIT_BOTH | REFINE_HOMOGRAPHIES_INIT_SPREAD),
      solver(REFINE_HOMOGRAPHIES_SOLVER_LM),
      inlierThreshold(3.0),
      bundleObjective(REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED),
      refinementStart(REFINE_HOMOGRAPHIES_START_SUBSPACE),
      refinementCriteria(TermCriteria::COUNT + TermCriteria::EPS, 500, 1e-10),
      modelSignificance(1e-3),
      independentIfRejected(false)
{
}

RefineHomographiesReport::RefineHomographiesReport()
    : objective(0), iterations(0), initialization(0), objectiveFromHomographies(-1),
      objectiveFromEpipole(-1), objectiveFromInitial(-1), status(REFINE_HOMOGRAPHIES_OK),
      refinementInitialCost(-1), refinementCost(-1), refinementIterations(0), modelTest(-1),
      modelTestDof(0), modelTestPValue(-1)
{
}

namespace multihomography { namespace detail {
namespace {

// One plane's normalized DLT in the plane's own frame, where it is well conditioned (in the
// joint frame a small plane occupies a corner and its DLT degrades), with its Sampson error.
struct PlaneDlt
{
    Frame frame;
    PlanePoints points;  // in `frame`
    DltResult dlt;
    double sampson;      // pixels^2, the minimum over homographies (sampsonRefinedHomography)
    int dof() const { return 2 * points.size() - 8; }
};

std::vector<PlaneDlt> perPlaneDlt(const std::vector<PlanePoints>& pixelPlanes)
{
    std::vector<PlaneDlt> out(pixelPlanes.size());
    for (size_t i = 0; i < out.size(); i++)
    {
        PlaneDlt& p = out[i];
        const std::vector<PlanePoints> one(1, pixelPlanes[i]);
        if (!jointNormalization(one, p.frame.T, p.frame.Tp))
            checkPlaneDetermined(0, (int)i);
        p.points = normalizePlanes(one, p.frame.T, p.frame.Tp)[0];
        p.dlt = estimateDlt(p.points);
        checkPlaneDetermined(p.dlt.null.conditioning, (int)i);
        sampsonRefinedHomography(p.points, p.dlt.h, p.frame.s(), p.frame.sp(), p.sampson);
    }
    return out;
}

struct NoiseLevels
{
    std::vector<double> sigma;        // reported: sqrt(Sampson / (2p - 8)), pooled when p = 4
    std::vector<double> weightSigma;  // for the relative weights of (8): never 0
};

// Per-plane noise from a per-plane sum of squared errors (pixels^2) over `dofs` degrees of
// freedom (2p - 8 for both the Sampson and the transfer sums).
NoiseLevels noiseLevels(const std::vector<double>& sums, const std::vector<int>& dofs)
{
    double pooledSum = 0;
    int pooledDof = 0;
    for (size_t i = 0; i < sums.size(); i++)
    {
        pooledSum += sums[i];
        pooledDof += dofs[i];
    }
    // A plane with exactly 4 points has no redundancy: it gets the pooled estimate of the
    // others. Without any redundancy the noise is unknown (reported 0, equal weights).
    const double pooled = pooledDof > 0 ? std::sqrt(pooledSum / pooledDof) : 0.0;
    NoiseLevels nl;
    for (size_t i = 0; i < sums.size(); i++)
    {
        const double sigma = dofs[i] > 0 ? std::sqrt(sums[i] / dofs[i]) : pooled;
        nl.sigma.push_back(sigma);
        // Noise-free data give sigma = 0; the minimizers of (8) depend only on the relative
        // weights, so a floor (and 1 when everything is exact) keeps the weights finite.
        nl.weightSigma.push_back(pooled > 0 ? std::max(sigma, 1e-6 * pooled) : 1.0);
    }
    return nl;
}

//! The noise levels of report.sigmas: from each plane's minimal Sampson error.
NoiseLevels sampsonNoiseLevels(const std::vector<PlaneDlt>& planes)
{
    std::vector<double> sums;
    std::vector<int> dofs;
    for (const PlaneDlt& p : planes)
    {
        sums.push_back(p.sampson);
        dofs.push_back(p.dof());
    }
    return noiseLevels(sums, dofs);
}

// A unit-norm homography and its first-order covariance, in some frame.
struct HomographyEstimate
{
    Vector9d h;
    Matrix9d covariance;
};

// The same homography in another frame, renormalized to unit norm, covariance carried along.
HomographyEstimate inFrame(const HomographyEstimate& e, const Frame& from, const Frame& to)
{
    const Matrix9d K = frameChange(from, to);
    const Vector9d g = K * e.h;
    const double n = g.norm();
    HomographyEstimate out;
    out.h = g / n;
    const Matrix9d J = (Matrix9d::Identity() - out.h * out.h.transpose()) / n;
    out.covariance = J * K * e.covariance * K.transpose() * J.transpose();
    return out;
}

// The plain DLT of a plane with its covariance (Appendix D), in the plane's frame.
HomographyEstimate dltEstimate(const PlanePoints& points, const DltResult& dlt, const Frame& f,
                               double sigma)
{
    HomographyEstimate e;
    e.h = dlt.h;
    e.covariance = nullVectorCovariance(points, Eigen::MatrixXd::Identity(9, 9), dlt.null, sigma,
                                        f.s(), f.sp());
    return e;
}

// Scaled like findHomography (h33 = 1 unless h33 is tiny, then unit Frobenius norm), with the
// Jacobian of the scaling applied to the covariance.
void scaleLikeFindHomography(const HomographyEstimate& e, Mat& H, Mat& C)
{
    const double scale = findHomographyScale(e.h);
    const Vector9d out = e.h / scale;
    Matrix9d J = Matrix9d::Identity();
    if (scale != 1.0)
        J = (Matrix9d::Identity() - out * Vector9d::Unit(8).transpose()) / scale;
    const Eigen::Matrix3d Hout = unvecRowMajor(out);
    eigen2cv(Hout, H);
    const Matrix9d Cout = J * e.covariance * J.transpose();
    eigen2cv(Cout, C);
}

double rmsSymmetricTransferError(const std::vector<PlanePoints>& planes,
                                 const std::vector<Mat>& homographies)
{
    double sum = 0;
    long count = 0;
    for (size_t i = 0; i < planes.size(); i++)
    {
        Eigen::Matrix3d H;
        cv2eigen(homographies[i], H);
        // Only an exactly singular H has no inverse; badly scaled (huge or tiny coordinates) but
        // invertible ones are fine.
        const Eigen::Matrix3d Hi = H.inverse();
        if (H.determinant() == 0 || !Hi.allFinite())
            return std::numeric_limits<double>::infinity();
        for (int j = 0; j < planes[i].size(); j++)
            sum += symmetricTransfer2(H, Hi, planes[i].src.col(j), planes[i].dst.col(j));
        count += 2 * planes[i].size();
    }
    return std::sqrt(sum / (double)count);
}

// Every estimator returns its homographies in pixel coordinates.
typedef std::vector<HomographyEstimate> Estimates;

Estimates estimateDltMethod(const std::vector<PlaneDlt>& dlts, RefineHomographiesReport& report)
{
    const NoiseLevels nl = sampsonNoiseLevels(dlts);
    report.sigmas = nl.sigma;
    Estimates out;
    for (size_t i = 0; i < dlts.size(); i++)
        out.push_back(inFrame(dltEstimate(dlts[i].points, dlts[i].dlt, dlts[i].frame,
                                          nl.sigma[i]),
                              dlts[i].frame, Frame::pixels()));
    return out;
}

const char* statusMessage(int status)
{
    if (status & REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED)
        return "some plane's points lie on a line in one view up to the noise (seen edge-on?): "
               "its homography is not determined by the data";
    if (status & REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED)
        return "the model test rejected one shared motion (see modelTestPValue): every plane "
               "received its own DLT homography (independentIfRejected)";
    if (status & REFINE_HOMOGRAPHIES_MODEL_REJECTED)
        return "the model test rejected one shared motion (see modelTestPValue): the joint "
               "estimate may predict new points worse than independent homographies";
    if (status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY)
        return "all planes are consistent with one homography (pure rotation or a single "
               "plane): the translation is undefined and every plane received the joint "
               "homography";
    if (status & REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M)
        return "the translation from the homographies was ill-conditioned (nearly parallel "
               "planes?)";
    if (status & REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE)
        return "some plane does not fit the joint subspace (see planeConsistency): it received "
               "its own DLT homography";
    if (status & REFINE_HOMOGRAPHIES_PLANES_REWEIGHTED)
        return "some planes were inconsistent with the joint subspace and were down-weighted "
               "(see planeConsistency)";
    if (status & REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED)
        return "the BUNDLE/ML refinement stopped at refinementCriteria.maxCount, or could not "
               "evaluate its start";
    if (status & REFINE_HOMOGRAPHIES_MAX_ITERATIONS)
        return "the solver of (8) reached criteria.maxCount before criteria.epsilon";
    if (status & REFINE_HOMOGRAPHIES_NO_EPIPOLE)
        return "the fundamental matrix could not be estimated";
    return "ok";
}

const char* const kNoEpipoleForTwoPlanes =
    "srcPoints, dstPoints: with 2 planes the translation comes from the fundamental matrix, "
    "which these points do not determine (expected at least 8 points not all on one plane)";

// The spread starts of REFINE_HOMOGRAPHIES_INIT_SPREAD: kSpreadStarts directions of t on a
// Fibonacci lattice of the hemisphere t_z > 0 of the joint frame (t and -t are one start), tried
// when the best objective (8) of the other starts is above the 0.9 quantile of chi^2_{5n-7}, its
// distribution at the global minimum.
const int kSpreadStarts = 3;
const double kSpreadQuantileZ = 1.2816;

Eigen::Vector3d spreadDirection(int k)
{
    const double z = (k + 0.5) / kSpreadStarts, r = std::sqrt(1 - z * z);
    const double phi = k * CV_PI * (3 - std::sqrt(5.0));  // the golden angle
    return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
}

// Core problem (8) from every available initialization; the lower objective wins. `epipole` is
// null when that initialization is not wanted or not available; it does not depend on the
// weights, so the caller computes it once for all reweighting rounds.
CoreSolution solveCore(const std::vector<Vector9d>& h, const std::vector<Matrix9d>& cov,
                       const Eigen::Vector3d* epipole, const Eigen::Vector3d* initialT,
                       const RefineHomographiesParams& params, RefineHomographiesReport& report,
                       std::vector<CoreModel>* solutions = nullptr)
{
    const int n = (int)h.size();
    std::vector<ColumnWeight> w(n);
    for (int i = 0; i < n; i++)
        w[i] = params.weighted ? columnWeight(h[i], cov[i]) : identityWeight();

    // Steps 2b-2d, and the second initialization.
    std::vector<std::pair<int, Eigen::Vector3d> > starts;
    if ((params.initialization & REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES) && n >= 3)
    {
        const TranslationEstimate te = translationFromHomographies(h, cov, params.weighted);
        if (!te.wellConditioned)
            report.status |= REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M;
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES, te.t));
    }
    if (epipole)
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_EPIPOLE, *epipole));
    if (initialT)
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_INITIAL, *initialT));
    if (starts.empty())
        CV_Error(Error::StsBadArg, kNoEpipoleForTwoPlanes);

    const TermCriteria& c = params.criteria;
    const int maxIt = (c.type & TermCriteria::COUNT) ? c.maxCount : 10000;
    const double eps = (c.type & TermCriteria::EPS) ? c.epsilon : 0.0;
    auto solveFrom = [&](const Eigen::Vector3d& t0) {
        const CoreModel m0 = initialModel(h, t0);
        return params.solver == REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION
                   ? solveCoreAlternation(h, w, m0, maxIt, eps)
                   : solveCoreLM(h, w, m0, maxIt, eps);
    };
    CoreSolution best;
    best.objective = std::numeric_limits<double>::infinity();
    for (const std::pair<int, Eigen::Vector3d>& start : starts)
    {
        const CoreSolution sol = solveFrom(start.second);
        if (solutions)
            solutions->push_back(sol.model);
        if (start.first == REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES)
            report.objectiveFromHomographies = sol.objective;
        else if (start.first == REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
            report.objectiveFromEpipole = sol.objective;
        else
            report.objectiveFromInitial = sol.objective;
        if (sol.objective < best.objective || !std::isfinite(best.objective))
        {
            best = sol;
            report.initialization = start.first;
        }
    }
    // Both starts can fall in the basin of a poor minimum (nearly lateral motion, where M and
    // the fundamental matrix give poor directions): an improbably high objective calls for more.
    if ((params.initialization & REFINE_HOMOGRAPHIES_INIT_SPREAD) &&
        !(best.objective <= chiSquareQuantile(5.0 * n - 7, kSpreadQuantileZ)))
        for (int k = 0; k < kSpreadStarts; k++)
        {
            const CoreSolution sol = solveFrom(spreadDirection(k));
            // Only a distinctly lower minimum: the same one, reached again, leaves the winner.
            if (!(sol.objective < best.objective * (1 - 1e-6)))
                continue;
            best = sol;
            report.initialization = REFINE_HOMOGRAPHIES_INIT_SPREAD;
            if (solutions)
                solutions->push_back(sol.model);
        }
    if (!best.converged)
        report.status |= REFINE_HOMOGRAPHIES_MAX_ITERATIONS;
    report.objective = best.objective;
    report.iterations = best.iterations;
    return best;
}

// How much a homography h (in the plane's own frame) costs the plane: the increase of its
// Sampson error from its own minimum, over sigma^2 (RefineHomographiesReport::planeConsistency).
double planeConsistency(const PlaneDlt& p, const Vector9d& h, double sigma)
{
    const double excess = sampsonSum(p.points, unvecRowMajor(h), p.frame.s(), p.frame.sp()) -
                          p.sampson;
    return excess / (sigma * sigma);
}

// A plane restricted to the shared motion loses 5 of its 8 degrees of freedom: planeConsistency
// is about chi^2_5 when it shares the motion; above this 0.999 quantile, it does not.
double consistencyThreshold()
{
    return chiSquareQuantile(5.0, 3.09);
}

// The translation in pixels of view 2, t_pixel ~ Tp^-1 t, unit norm, sign fixed by its largest
// entry.
void reportTranslation(const Eigen::Vector3d& tPixel, RefineHomographiesReport& report)
{
    Eigen::Vector3d t = tPixel.normalized();
    Eigen::Index big;
    t.cwiseAbs().maxCoeff(&big);
    if (t[big] < 0)
        t = -t;
    eigen2cv(t, report.t);
}

// What the BUNDLE and ML refinements take over from the SUBSPACE estimate.
struct JointState
{
    Frame f;
    std::vector<PlanePoints> planes;  // in f
    bool single = false;              // one homography for all planes: `h` has one entry
    std::vector<Vector9d> h;          // the joint homography when `single`
    std::vector<CoreModel> solutions; // (8) from each initialization, in f
};

// Steps 4 to 8 of SUBSPACE (doc/method.md) in the joint frame f: the Core problem (8) from the
// DLTs h (with their covariances, inflated here for inconsistent planes), then the
// subspace-constrained DLT (15)-(16) of every plane and its consistency.
Estimates estimateSubspace(const Frame& f, const PlanePoints& all,
                           const std::vector<PlaneDlt>& dlts, const NoiseLevels& nl,
                           const std::vector<Vector9d>& h, std::vector<Matrix9d> cov,
                           const std::vector<Eigen::Matrix3d>& initialHomographies,
                           const RefineHomographiesParams& params,
                           RefineHomographiesReport& report, JointState* state)
{
    const int n = (int)h.size();
    Estimates out(n);
    // The constrained DLT of every plane is solved in the plane's own frame (the basis mapped
    // there) to give h = U x in the joint frame. The first-order covariance of a small plane far
    // from the joint centroid can be far too optimistic (its coefficients in the joint frame are
    // barely determined), and such a plane then drags the subspace. The check: restricted to
    // the subspace, a plane loses 5 of its 8 degrees of freedom, so its Sampson error should
    // grow by about sigma_i^2 chi^2_5. A plane above the 0.999 quantile has its covariance
    // inflated by the excess, and (8) is solved again (at most kRounds times).
    const int kRounds = 10;
    const double kExpected = 5.0, kThreshold = consistencyThreshold();
    Eigen::Vector3d epipole;
    bool haveEpipole = false;
    if (params.initialization & REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
    {
        haveEpipole = epipoleFromFundamental(all, epipole);
        if (!haveEpipole)
            report.status |= REFINE_HOMOGRAPHIES_NO_EPIPOLE;
    }
    // The caller's t (REFINE_HOMOGRAPHIES_INIT_INITIAL): the plain null space of their M in
    // the joint frame.
    Eigen::Vector3d initialT;
    if (!initialHomographies.empty())
    {
        std::vector<Vector9d> hInit(n);
        for (int i = 0; i < n; i++)
            hInit[i] = vecRowMajor(f.Tp * initialHomographies[i] * f.T.inverse()).normalized();
        initialT = translationFromHomographies(hInit, cov, false).t;
    }
    CoreSolution best;
    Matrix94d U;
    std::vector<Eigen::MatrixXd> Uown(n);
    std::vector<NullVector> sub(n);
    std::vector<Vector9d> hOwn(n);  // the constrained homographies in the planes' frames
    report.planeConsistency.assign(n, 0.0);
    for (int round = 0;; round++)
    {
        if (state)
            state->solutions.clear();
        best = solveCore(h, cov, haveEpipole ? &epipole : nullptr,
                         initialHomographies.empty() ? nullptr : &initialT, params, report,
                         state ? &state->solutions : nullptr);
        U = subspaceBasis(best.model);
        double worst = 0;
        for (int i = 0; i < n; i++)
        {
            const PlaneDlt& p = dlts[i];
            Uown[i] = frameChange(f, p.frame) * U;
            sub[i] = subspaceConstrainedDlt(p.points, Uown[i]);
            hOwn[i] = Uown[i] * sub[i].x;
            report.planeConsistency[i] = planeConsistency(p, hOwn[i], nl.weightSigma[i]);
            worst = std::max(worst, report.planeConsistency[i]);
        }
        if (worst < kThreshold || round == kRounds)
            break;
        report.status |= REFINE_HOMOGRAPHIES_PLANES_REWEIGHTED;
        for (int i = 0; i < n; i++)
            if (report.planeConsistency[i] > kThreshold)
                cov[i] *= report.planeConsistency[i] / kExpected;
    }
    eigen2cv(Eigen::MatrixXd(U), report.subspace);
    for (int i = 0; i < n; i++)
    {
        const PlaneDlt& p = dlts[i];
        // A plane that still fits the subspace far worse than its noise allows after the
        // reweighting (or whose constrained homography is singular) does not share the motion
        // found: it keeps its own DLT, and the status says so.
        const Eigen::Vector3d sv =
            Eigen::JacobiSVD<Eigen::Matrix3d>(unvecRowMajor(hOwn[i])).singularValues();
        if (!(sv[2] > 1e-3 * sv[0]) || report.planeConsistency[i] > kThreshold)
        {
            report.status |= REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE;
            out[i] = inFrame(dltEstimate(p.points, p.dlt, p.frame, nl.sigma[i]), p.frame,
                             Frame::pixels());
            continue;
        }
        const Eigen::MatrixXd Cx = nullVectorCovariance(p.points, Uown[i], sub[i],
                                                        nl.sigma[i], p.frame.s(), p.frame.sp());
        HomographyEstimate e;
        e.h = U * sub[i].x;
        e.covariance = U * Cx * U.transpose();
        out[i] = inFrame(e, f, Frame::pixels());
    }
    reportTranslation(f.Tp.inverse() * best.model.t, report);
    return out;
}

Estimates estimateJointly(const std::vector<PlanePoints>& pixelPlanes,
                          const std::vector<PlaneDlt>& dlts,
                          const std::vector<Eigen::Matrix3d>& initialHomographies,
                          const RefineHomographiesParams& params,
                          RefineHomographiesReport& report, JointState* state = nullptr)
{
    const int n = (int)pixelPlanes.size();
    // Step 1: the joint frame.
    Frame f;
    if (!jointNormalization(pixelPlanes, f.T, f.Tp))
        checkPlaneDetermined(0, 0);
    report.normalization.resize(2);
    eigen2cv(f.T, report.normalization[0]);
    eigen2cv(f.Tp, report.normalization[1]);
    const std::vector<PlanePoints> planes = normalizePlanes(pixelPlanes, f.T, f.Tp);

    if (state)
    {
        state->f = f;
        state->planes = planes;
    }

    // Step 2a: normalized DLT of every plane with its covariance, in the joint frame.
    const NoiseLevels nl = sampsonNoiseLevels(dlts);
    report.sigmas = nl.sigma;
    std::vector<Vector9d> h(n);
    std::vector<Matrix9d> cov(n);
    std::vector<double> separateSampson(n);
    for (int i = 0; i < n; i++)
    {
        const HomographyEstimate e = inFrame(dltEstimate(dlts[i].points, dlts[i].dlt,
                                                         dlts[i].frame, nl.weightSigma[i]),
                                             dlts[i].frame, f);
        h[i] = e.h;
        cov[i] = e.covariance;
        separateSampson[i] = dlts[i].sampson;
    }

    // Step 3 (ours): one homography for every plane? Kept against separate homographies, it is
    // tested again against the shared motion found by (8), a nested alternative with far fewer
    // degrees of freedom (doc/method.md, "Step 3").
    const PlanePoints all = concatenatePlanes(planes);
    const SingleHomographyTest single =
        singleHomographyTest(planes, all, separateSampson, nl.sigma, f.s(), f.sp());
    auto singleEstimates = [&]() {
        report.status |= REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY;
        const double sigma = std::sqrt(single.jointSampson / std::max(1, 2 * all.size() - 8));
        if (state)
        {
            state->single = true;
            state->h.assign(1, single.joint.h);
        }
        return Estimates(n, inFrame(dltEstimate(all, single.joint, f, sigma), f,
                                    Frame::pixels()));
    };
    const bool singleCandidate = single.keptAgainstSeparate();
    if (singleCandidate && (single.noiseFree || params.method == REFINE_HOMOGRAPHIES_RANK4))
        return singleEstimates();

    if (params.method == REFINE_HOMOGRAPHIES_RANK4)
    {
        Estimates out(n);
        // Naive rank-4 projection (Shashua & Avidan): SVD of the 9 x n matrix of homographies.
        Eigen::MatrixXd H(9, n);
        for (int i = 0; i < n; i++)
            H.col(i) = h[i];
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeThinU);
        const Matrix94d U = svd.matrixU().leftCols<4>();
        const Matrix9d P = U * U.transpose();
        eigen2cv(Eigen::MatrixXd(U), report.subspace);
        for (int i = 0; i < n; i++)
        {
            HomographyEstimate e;
            e.h = P * h[i];
            e.covariance = P * (cov[i] * (nl.sigma[i] * nl.sigma[i] /
                                          (nl.weightSigma[i] * nl.weightSigma[i]))) * P;
            out[i] = inFrame(e, f, Frame::pixels());
        }
        return out;
    }

    if (!singleCandidate)
        return estimateSubspace(f, all, dlts, nl, h, cov, initialHomographies, params, report,
                                state);
    RefineHomographiesReport trial = report;
    const Estimates joint = estimateSubspace(f, all, dlts, nl, h, cov, initialHomographies, params,
                                           trial, state);
    if (single.keptAgainstSharedMotion(trial.planeConsistency))
        return singleEstimates();
    report = trial;
    return joint;
}


// The paper's sigma_i under (18): each plane's symmetric transfer error at its own DLT, over
// 2 (p_i - 4) degrees of freedom.
NoiseLevels transferNoiseLevels(const std::vector<PlanePoints>& pixelPlanes,
                                const std::vector<PlaneDlt>& dlts)
{
    std::vector<double> sums;
    std::vector<int> dofs;
    for (size_t i = 0; i < dlts.size(); i++)
    {
        const Eigen::Matrix3d H =
            unvecRowMajor(frameChange(dlts[i].frame, Frame::pixels()) * dlts[i].dlt.h);
        const Eigen::Matrix3d Hinv = H.inverse();
        double sum = 0;
        for (int j = 0; j < pixelPlanes[i].size(); j++)
            sum += symmetricTransfer2(H, Hinv, pixelPlanes[i].src.col(j),
                                      pixelPlanes[i].dst.col(j));
        sums.push_back(sum);
        dofs.push_back(dlts[i].dof());
    }
    return noiseLevels(sums, dofs);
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

// The starts of the refinement, in the joint frame js.f: the solution of (8) from each
// initialization (SUBSPACE), or the motion closest to the DLT or caller's homographies with t
// from them (M for n >= 3, else the epipole).
std::vector<MotionModel> refinementStarts(const std::vector<PlanePoints>& pixelPlanes,
                                          const std::vector<PlaneDlt>& dlts,
                                          const std::vector<Eigen::Matrix3d>& initialHomographies,
                                          const RefineHomographiesParams& params,
                                          RefineHomographiesReport& report, JointState& js,
                                          Estimates& out)
{
    const int n = (int)pixelPlanes.size();
    std::vector<MotionModel> starts;
    if (params.refinementStart == REFINE_HOMOGRAPHIES_START_SUBSPACE)
    {
        out = estimateJointly(pixelPlanes, dlts, initialHomographies, params, report, &js);
        if (!js.single)
        {
            for (const CoreModel& c : js.solutions)
                starts.push_back(motionFromCore(c));
            return starts;
        }
        // One homography explains all planes (weak parallax): the refinement still estimates
        // the motion, from that homography for every plane (v_i = 0) and t the epipole (any
        // direction when F is undetermined).
        report.status &= ~REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY;
        MotionModel m;
        m.A = unvecRowMajor(js.h[0]);
        if (!epipoleFromFundamental(concatenatePlanes(js.planes), m.t))
            m.t = Eigen::Vector3d(0, 0, 1);
        m.v.assign(n, Eigen::Vector3d::Zero());
        starts.push_back(m);
        return starts;
    }
    if (!jointNormalization(pixelPlanes, js.f.T, js.f.Tp))
        checkPlaneDetermined(0, 0);
    report.normalization.resize(2);
    eigen2cv(js.f.T, report.normalization[0]);
    eigen2cv(js.f.Tp, report.normalization[1]);
    js.planes = normalizePlanes(pixelPlanes, js.f.T, js.f.Tp);
    // The DLT estimates (in pixels, with their covariances), or the caller's homographies with
    // the DLT's covariances (which only rank the planes for M), in the joint frame.
    out = estimateDltMethod(dlts, report);
    std::vector<Vector9d> h(n);
    std::vector<Matrix9d> cov(n);
    for (int i = 0; i < n; i++)
    {
        HomographyEstimate e = out[i];
        if (params.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL)
            e.h = vecRowMajor(initialHomographies[i]).normalized();
        e = inFrame(e, Frame::pixels(), js.f);
        h[i] = e.h;
        cov[i] = e.covariance;
    }
    // The caller's homographies: t from their M (exact for the truth). The DLT: t from the
    // covariance-weighted M and from the epipole, both refined (nearly parallel planes make M
    // unreliable, and a start from it alone then often ends in a poor minimum).
    const bool fromDlt = params.refinementStart == REFINE_HOMOGRAPHIES_START_DLT;
    Eigen::Vector3d t;
    if (n >= 3)
        starts.push_back(motionFromCore(
            initialModel(h, translationFromHomographies(h, cov, fromDlt).t)));
    if ((n < 3 || fromDlt) && epipoleFromFundamental(concatenatePlanes(js.planes), t))
        starts.push_back(motionFromCore(initialModel(h, t)));
    if (starts.empty())
        CV_Error(Error::StsBadArg, kNoEpipoleForTwoPlanes);
    return starts;
}

// BUNDLE and ML: refineMotion with the method's cost over all planes from every start, the
// lowest objective kept.
Estimates estimateByRefinement(const std::vector<PlanePoints>& pixelPlanes,
                               const std::vector<PlaneDlt>& dlts,
                               const std::vector<Eigen::Matrix3d>& initialHomographies,
                               const RefineHomographiesParams& params,
                               RefineHomographiesReport& report)
{
    const int n = (int)pixelPlanes.size();
    JointState js;
    Estimates out;
    std::vector<MotionModel> starts =
        refinementStarts(pixelPlanes, dlts, initialHomographies, params, report, js, out);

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
        cal.post = js.f.Tp * K.K2;
        cal.pre = K.K1.inverse() * js.f.T.inverse();
        options.calibration = &cal;
        for (MotionModel& m : starts)
            m = calibratedFromGeneral(m, cal);
    }
    const Eigen::Matrix3d post = K.given ? cal.post : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d pre = K.given ? cal.pre : Eigen::Matrix3d::Identity();

    // BUNDLE from every start, the lowest objective kept. ML continues from there: started
    // directly from the SUBSPACE solution, the Gold Standard falls into poor local minima of the
    // noisy plane now and then.
    RefinementOptions bundle = options;
    if (params.method == REFINE_HOMOGRAPHIES_ML)
    {
        bundle.cost = RefinementCost::SymmetricTransfer;
        bundle.sigmas = transferNoiseLevels(pixelPlanes, dlts).weightSigma;
    }
    RefinementResult r;
    for (size_t k = 0; k < starts.size(); k++)
    {
        const RefinementResult rk = refineMotion(js.planes, js.f, starts[k], bundle);
        if (k == 0 || rk.finalCost < r.finalCost)
            r = rk;
    }
    if (params.method == REFINE_HOMOGRAPHIES_ML)
    {
        const int bundleIterations = r.iterations;
        r = refineMotion(js.planes, js.f, r.model, options);
        r.iterations += bundleIterations;
    }
    // How much the refined motion costs each plane (reported only: the Sampson minimum of a
    // strongly perspective plane is approximate, and planes are not excluded on this basis).
    report.planeConsistency.resize(n);
    for (int i = 0; i < n; i++)
    {
        const Vector9d h = vecRowMajor(post * r.model.homography(i) * pre);
        report.planeConsistency[i] =
            planeConsistency(dlts[i], (frameChange(js.f, dlts[i].frame) * h).normalized(),
                             nl.weightSigma[i]);
    }
    // Every plane now has the refined motion's homography, whatever the SUBSPACE start did.
    report.status &= ~REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE;
    report.refinementInitialCost = r.initialCost;
    report.refinementCost = r.finalCost;
    report.refinementIterations = r.iterations;
    if (!r.converged)
        report.status |= REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED;

    // Each plane's homography with the first-order covariance of its DLT constrained to the
    // refined motion's subspace [A, t kron I_3] (in the joint frame).
    CoreModel motion;
    motion.u = vecRowMajor(post * r.model.A * pre).normalized();
    motion.t = post * r.model.t;
    const Matrix94d U = subspaceBasis(motion);
    for (int i = 0; i < n; i++)
    {
        const Vector9d h = vecRowMajor(post * r.model.homography(i) * pre).normalized();
        const PlaneDlt& p = dlts[i];
        const Eigen::MatrixXd Uown = frameChange(js.f, p.frame) * U;
        const NullVector sub = subspaceConstrainedDlt(p.points, Uown);
        HomographyEstimate e;
        e.h = h.dot(U * sub.x) < 0 ? Vector9d(-h) : h;
        e.covariance = U * nullVectorCovariance(p.points, Uown, sub, report.sigmas[i],
                                                p.frame.s(), p.frame.sp()) * U.transpose();
        out[i] = inFrame(e, js.f, Frame::pixels());
    }
    eigen2cv(Eigen::MatrixXd(U), report.subspace);
    reportTranslation(js.f.Tp.inverse() * motion.t, report);
    if (K.given)
    {
        const MotionModel m = frontFacingMotion(pixelPlanes, K.K1, r.model);
        eigen2cv(m.A, report.rotation);
        eigen2cv(m.t, report.translation);
    }
    return out;
}

// REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED: in either view, the spread of a plane's points across
// their principal line (the square root of the smaller eigenvalue of their covariance) is below
// 3 sigma_i, so the noise alone could put them there.
bool somePlaneUndetermined(const std::vector<PlanePoints>& planes,
                           const std::vector<double>& sigmas)
{
    for (size_t i = 0; i < planes.size() && i < sigmas.size(); i++)
        for (const Eigen::Matrix2Xd* x : {&planes[i].src, &planes[i].dst})
        {
            const Eigen::Matrix2Xd c = x->colwise() - x->rowwise().mean();
            const Eigen::Matrix2d cov = c * c.transpose() / double(x->cols());
            const double across = std::sqrt(std::max(
                0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()[0]));
            if (across < 3 * sigmas[i])
                return true;
        }
    return false;
}

// The model test (RefineHomographiesReport::modelTest) from the planes' consistencies; true when
// it rejects the shared motion. Only for BUNDLE and ML: the statistic is a likelihood ratio when
// the joint homographies minimize the Sampson error under the model, which they nearly do;
// SUBSPACE's do not (its statistic runs high on data that satisfy the model), and it protects
// its planes one by one instead (INCONSISTENT_PLANE).
bool testModel(const RefineHomographiesParams& params, RefineHomographiesReport& report)
{
    const int n = (int)report.planeConsistency.size();
    if ((params.method != REFINE_HOMOGRAPHIES_BUNDLE && params.method != REFINE_HOMOGRAPHIES_ML) ||
        n < 2)
        return false;
    const bool calibrated = !params.cameraMatrix1.empty();
    report.modelTest = 0;
    for (double c : report.planeConsistency)
        report.modelTest += c;
    report.modelTestDof = 5 * n - (calibrated ? 5 : 7);
    report.modelTestPValue = chiSquareUpperTail(report.modelTest, report.modelTestDof);
    if (!(report.modelTestPValue < params.modelSignificance))
        return false;
    report.status |= REFINE_HOMOGRAPHIES_MODEL_REJECTED;
    return true;
}

} // namespace
}} // namespace multihomography::detail

double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                          OutputArrayOfArrays homographies, RefineHomographiesReport& report,
                          const RefineHomographiesParams& params, InputArrayOfArrays masks,
                          InputArrayOfArrays initialHomographies)
{
    using namespace multihomography::detail;
    const std::vector<PlanePoints> planes =
        readPlanes(srcPoints, dstPoints, masks, initialHomographies, params.inlierThreshold);
    const int n = (int)planes.size();
    validateParams(params, n);

    report = RefineHomographiesReport();
    const bool refine = params.method == REFINE_HOMOGRAPHIES_BUNDLE ||
                        params.method == REFINE_HOMOGRAPHIES_ML;
    // The caller's homographies start BUNDLE/ML (START_INITIAL) or give one t for (8)
    // (INIT_INITIAL, n >= 3); either way `initial` is empty when they are not used.
    const bool subspaceRuns = params.method == REFINE_HOMOGRAPHIES_SUBSPACE ||
                              (refine && params.refinementStart ==
                                             REFINE_HOMOGRAPHIES_START_SUBSPACE);
    std::vector<Eigen::Matrix3d> initial;
    if ((refine && params.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL) ||
        (subspaceRuns && (params.initialization & REFINE_HOMOGRAPHIES_INIT_INITIAL) && n >= 3))
        initial = readInitialHomographies(initialHomographies, n);
    const std::vector<PlaneDlt> dlts = perPlaneDlt(planes);
    Estimates est = params.method == REFINE_HOMOGRAPHIES_DLT
                        ? estimateDltMethod(dlts, report)
                    : refine ? estimateByRefinement(planes, dlts, initial, params, report)
                             : estimateJointly(planes, dlts, initial, params, report);
    if (somePlaneUndetermined(planes, report.sigmas))
        report.status |= REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED;
    if (testModel(params, report) && params.independentIfRejected)
    {
        report.status |= REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED;
        RefineHomographiesReport unused;
        est = estimateDltMethod(dlts, unused);
    }
    report.message = statusMessage(report.status);

    std::vector<Mat> H(n);
    report.covariances.resize(n);
    for (int i = 0; i < n; i++)
        scaleLikeFindHomography(est[i], H[i], report.covariances[i]);

    homographies.create(n, 1, CV_64F);
    for (int i = 0; i < n; i++)
    {
        homographies.create(3, 3, CV_64F, i, true);
        H[i].copyTo(homographies.getMat(i));
    }
    return rmsSymmetricTransferError(planes, H);
}

double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                          OutputArrayOfArrays homographies,
                          const RefineHomographiesParams& params)
{
    RefineHomographiesReport report;
    return refineHomographies(srcPoints, dstPoints, homographies, report, params, noArray(),
                              noArray());
}

} // namespace cv
