// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "core_objective.hpp"
#include "degeneracy.hpp"
#include "dlt.hpp"
#include "input_validation.hpp"
#include "normalization.hpp"
#include "subspace_dlt.hpp"
#include "translation.hpp"

#include <opencv2/core/eigen.hpp>
#include <Eigen/SVD>

namespace cv {

RefineHomographiesParams::RefineHomographiesParams()
    : method(REFINE_HOMOGRAPHIES_SUBSPACE),
      criteria(TermCriteria::COUNT + TermCriteria::EPS, 10000, 1e-10),
      weighted(true),
      initialization(REFINE_HOMOGRAPHIES_INIT_BOTH),
      solver(REFINE_HOMOGRAPHIES_SOLVER_LM),
      inlierThreshold(3.0)
{
}

RefineHomographiesReport::RefineHomographiesReport()
    : objective(0), iterations(0), initialization(0), objectiveFromHomographies(-1),
      objectiveFromEpipole(-1), status(REFINE_HOMOGRAPHIES_OK)
{
}

namespace multihomography { namespace detail {
namespace {

// The coordinates a plane is estimated in: x_n = T x, x'_n = T' x'.
struct Frame
{
    Eigen::Matrix3d T, Tp;
    double s() const { return T(0, 0); }
    double sp() const { return Tp(0, 0); }
};

// A homography and its 9x9 covariance in a plane's frame, unit norm.
struct NormalizedEstimate
{
    Vector9d h;
    Matrix9d covariance;
};

// Per-plane DLT in the planes' frames, with the Sampson errors giving the noise levels.
struct DltStage
{
    std::vector<DltResult> dlt;
    std::vector<double> sampson;
    std::vector<double> sigma;        // reported: sqrt(Sampson / (2p - 8)), pooled when p = 4
    std::vector<double> weightSigma;  // for the relative weights: never 0
};

DltStage runDlts(const std::vector<PlanePoints>& planes, const std::vector<Frame>& frames)
{
    const size_t n = planes.size();
    DltStage st;
    st.dlt.resize(n);
    st.sampson.resize(n);
    double pooledSum = 0;
    int pooledDof = 0;
    for (size_t i = 0; i < n; i++)
    {
        st.dlt[i] = estimateDlt(planes[i]);
        checkPlaneDetermined(st.dlt[i].null.conditioning, (int)i);
        st.sampson[i] = sampsonSum(planes[i], unvecRowMajor(st.dlt[i].h), frames[i].s(),
                                   frames[i].sp());
        pooledSum += st.sampson[i];
        pooledDof += 2 * planes[i].size() - 8;
    }
    // A plane with exactly 4 points has no redundancy: it gets the pooled estimate of the
    // others. Without any redundancy the noise is unknown (reported 0, equal weights).
    const double pooled = pooledDof > 0 ? std::sqrt(pooledSum / pooledDof) : 0.0;
    st.sigma.resize(n);
    st.weightSigma.resize(n);
    for (size_t i = 0; i < n; i++)
    {
        const int dof = 2 * planes[i].size() - 8;
        st.sigma[i] = dof > 0 ? std::sqrt(st.sampson[i] / dof) : pooled;
        // Noise-free data give sigma = 0; the minimizers of (8) depend only on the relative
        // weights, so a floor (and 1 when everything is exact) keeps the weights finite.
        st.weightSigma[i] = pooled > 0 ? std::max(st.sigma[i], 1e-6 * pooled) : 1.0;
    }
    return st;
}

Matrix9d dltCovariance(const PlanePoints& plane, const DltResult& dlt, const Frame& f,
                       double sigma)
{
    return nullVectorCovariance(plane, Eigen::MatrixXd::Identity(9, 9), dlt.null, sigma, f.s(),
                                f.sp());
}

// Denormalization (14), scaled like findHomography (h33 = 1 unless h33 is tiny, then unit
// Frobenius norm), with the first-order covariance carried along: vec(T'^-1 Hn T) =
// (T'^-1 kron T^T) vec(Hn), then the Jacobian of the scaling.
void denormalize(const NormalizedEstimate& e, const Frame& f, Mat& H, Mat& C)
{
    const Eigen::Matrix3d Tpi = f.Tp.inverse();
    Matrix9d K;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            K.block<3, 3>(3 * a, 3 * b) = Tpi(a, b) * f.T.transpose();
    const Vector9d hp = K * e.h;
    Vector9d out;
    Matrix9d J;
    if (std::abs(hp[8]) > 1e-8 * hp.norm())
    {
        out = hp / hp[8];
        J = (Matrix9d::Identity() - out * Vector9d::Unit(8).transpose()) / hp[8];
    }
    else
    {
        const double nrm = hp.norm();
        out = hp / nrm;
        J = (Matrix9d::Identity() - out * out.transpose()) / nrm;
    }
    const Eigen::Matrix3d Hout = unvecRowMajor(out);
    eigen2cv(Hout, H);
    const Matrix9d Cout = J * K * e.covariance * K.transpose() * J.transpose();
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
        Eigen::FullPivLU<Eigen::Matrix3d> lu(H);
        if (!lu.isInvertible())
            return std::numeric_limits<double>::infinity();
        const Eigen::Matrix3d Hi = lu.inverse();
        for (int j = 0; j < planes[i].size(); j++)
        {
            const Eigen::Vector2d x = planes[i].src.col(j), y = planes[i].dst.col(j);
            sum += ((H * x.homogeneous()).hnormalized() - y).squaredNorm() +
                   ((Hi * y.homogeneous()).hnormalized() - x).squaredNorm();
        }
        count += 2 * planes[i].size();
    }
    return std::sqrt(sum / (double)count);
}

struct Estimate
{
    std::vector<NormalizedEstimate> planes;
    std::vector<Frame> frames;
};

Estimate estimateDltMethod(const std::vector<PlanePoints>& pixelPlanes,
                           RefineHomographiesReport& report)
{
    const size_t n = pixelPlanes.size();
    Estimate est;
    std::vector<PlanePoints> planes(n);
    est.frames.resize(n);
    for (size_t i = 0; i < n; i++)
    {
        std::vector<PlanePoints> one(1, pixelPlanes[i]);
        if (!jointNormalization(one, est.frames[i].T, est.frames[i].Tp))
            checkPlaneDetermined(0, (int)i);
        planes[i] = normalizePlanes(one, est.frames[i].T, est.frames[i].Tp)[0];
    }
    const DltStage st = runDlts(planes, est.frames);
    est.planes.resize(n);
    for (size_t i = 0; i < n; i++)
    {
        est.planes[i].h = st.dlt[i].h;
        est.planes[i].covariance = dltCovariance(planes[i], st.dlt[i], est.frames[i],
                                                 st.sigma[i]);
    }
    report.sigmas = st.sigma;
    return est;
}

const char* statusMessage(int status)
{
    if (status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY)
        return "all planes are consistent with one homography (pure rotation or a single "
               "plane): the translation is undefined and every plane received the joint "
               "homography";
    if (status & REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M)
        return "the translation from the homographies was ill-conditioned (nearly parallel "
               "planes?)";
    if (status & REFINE_HOMOGRAPHIES_MAX_ITERATIONS)
        return "the solver of (8) reached criteria.maxCount before criteria.epsilon";
    if (status & REFINE_HOMOGRAPHIES_NO_EPIPOLE)
        return "the fundamental matrix could not be estimated";
    return "ok";
}

Estimate estimateJointly(const std::vector<PlanePoints>& pixelPlanes,
                         const RefineHomographiesParams& params,
                         RefineHomographiesReport& report)
{
    const int n = (int)pixelPlanes.size();
    Estimate est;
    Frame f;
    if (!jointNormalization(pixelPlanes, f.T, f.Tp))
        checkPlaneDetermined(0, 0);
    est.frames.assign(n, f);
    report.normalization.resize(2);
    eigen2cv(f.T, report.normalization[0]);
    eigen2cv(f.Tp, report.normalization[1]);
    const std::vector<PlanePoints> planes = normalizePlanes(pixelPlanes, f.T, f.Tp);

    // Step 2a: per-plane DLT in the joint frame, covariances and noise levels.
    const DltStage st = runDlts(planes, est.frames);
    report.sigmas = st.sigma;
    std::vector<Vector9d> h(n);
    std::vector<Matrix9d> cov(n);
    double separateSampson = 0;
    for (int i = 0; i < n; i++)
    {
        h[i] = st.dlt[i].h;
        cov[i] = dltCovariance(planes[i], st.dlt[i], f, st.weightSigma[i]);
        separateSampson += st.sampson[i];
    }

    const PlanePoints all = concatenatePlanes(planes);
    DltResult joint;
    if (singleHomographyExplains(all, n, separateSampson, f.s(), f.sp(), joint))
    {
        report.status |= REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY;
        const double sigma = std::sqrt(sampsonSum(all, unvecRowMajor(joint.h), f.s(), f.sp()) /
                                       std::max(1, 2 * all.size() - 8));
        est.planes.assign(n, NormalizedEstimate{joint.h, dltCovariance(all, joint, f, sigma)});
        return est;
    }

    if (params.method == REFINE_HOMOGRAPHIES_RANK4)
    {
        // Naive rank-4 projection (Shashua & Avidan): SVD of the 9 x n matrix of homographies.
        Eigen::MatrixXd H(9, n);
        for (int i = 0; i < n; i++)
            H.col(i) = h[i];
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeThinU);
        const Matrix94d U = svd.matrixU().leftCols<4>();
        const Matrix9d P = U * U.transpose();
        est.planes.resize(n);
        for (int i = 0; i < n; i++)
        {
            const Vector9d hp = P * h[i];
            est.planes[i].h = hp.normalized();
            est.planes[i].covariance = P * dltCovariance(planes[i], st.dlt[i], f, st.sigma[i])
                                       * P / hp.squaredNorm();
        }
        eigen2cv(Eigen::MatrixXd(U), report.subspace);
        return est;
    }

    // Steps 2b-2d and the second initialization: the candidate translations.
    std::vector<ColumnWeight> w(n);
    for (int i = 0; i < n; i++)
        w[i] = params.weighted ? columnWeight(h[i], cov[i]) : identityWeight();
    std::vector<std::pair<int, Eigen::Vector3d> > starts;
    if ((params.initialization & REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES) && n >= 3)
    {
        const TranslationEstimate te = translationFromHomographies(h, cov, params.weighted);
        if (!te.wellConditioned)
            report.status |= REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M;
        starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES, te.t));
    }
    if (params.initialization & REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
    {
        Eigen::Vector3d te;
        if (epipoleFromFundamental(planes, te))
            starts.push_back(std::make_pair((int)REFINE_HOMOGRAPHIES_INIT_EPIPOLE, te));
        else
            report.status |= REFINE_HOMOGRAPHIES_NO_EPIPOLE;
    }
    if (starts.empty())
        CV_Error(Error::StsBadArg, "srcPoints, dstPoints: with 2 planes the translation comes "
                                   "from the fundamental matrix, which these points do not "
                                   "determine (expected at least 8 points not all on one "
                                   "plane)");

    // Step 3: the Core problem (8) from each start; the lower objective wins.
    const TermCriteria& c = params.criteria;
    const int maxIt = (c.type & TermCriteria::COUNT) ? c.maxCount : 10000;
    const double eps = (c.type & TermCriteria::EPS) ? c.epsilon : 0.0;
    CoreSolution best;
    best.objective = std::numeric_limits<double>::infinity();
    for (const std::pair<int, Eigen::Vector3d>& start : starts)
    {
        const CoreModel m0 = initialModel(h, start.second);
        const CoreSolution sol = params.solver == REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION
                                     ? solveCoreAlternation(h, w, m0, maxIt, eps)
                                     : solveCoreLM(h, w, m0, maxIt, eps);
        if (start.first == REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES)
            report.objectiveFromHomographies = sol.objective;
        else
            report.objectiveFromEpipole = sol.objective;
        if (sol.objective < best.objective || !report.initialization)
        {
            best = sol;
            report.initialization = start.first;
        }
    }
    if (!best.converged)
        report.status |= REFINE_HOMOGRAPHIES_MAX_ITERATIONS;
    report.objective = best.objective;
    report.iterations = best.iterations;

    // Step 4: subspace-constrained DLT (15)-(16) of every plane.
    const Matrix94d U = subspaceBasis(best.model);
    eigen2cv(Eigen::MatrixXd(U), report.subspace);
    est.planes.resize(n);
    for (int i = 0; i < n; i++)
    {
        const SubspaceDltResult r = subspaceConstrainedDlt(planes[i], U);
        const Eigen::MatrixXd Cx =
            nullVectorCovariance(planes[i], U, r.null, st.sigma[i], f.s(), f.sp());
        est.planes[i].h = r.h;
        est.planes[i].covariance = U * Cx * U.transpose();
    }
    // The translation in pixels of view 2: t_pixel ~ T'^-1 t, sign fixed by its largest entry.
    Eigen::Vector3d t = (f.Tp.inverse() * best.model.t).normalized();
    Eigen::Index big;
    t.cwiseAbs().maxCoeff(&big);
    if (t[big] < 0)
        t = -t;
    eigen2cv(t, report.t);
    return est;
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
    const Estimate est = params.method == REFINE_HOMOGRAPHIES_DLT
                             ? estimateDltMethod(planes, report)
                             : estimateJointly(planes, params, report);
    report.message = statusMessage(report.status);

    std::vector<Mat> H(n);
    report.covariances.resize(n);
    for (int i = 0; i < n; i++)
        denormalize(est.planes[i], est.frames[i], H[i], report.covariances[i]);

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
