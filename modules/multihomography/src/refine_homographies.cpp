// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The public entry cv::refineHomographies: read and validate the input, run the method, write
// the report once, and return the homographies scaled like findHomography's.

#include "precomp.hpp"
#include "estimate.hpp"
#include "input_validation.hpp"
#include "refinement/refinement_estimator.hpp"
#include "subspace/subspace_estimator.hpp"

#include <opencv2/core/eigen.hpp>
#include <Eigen/Eigenvalues>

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
      independentIfRejected(false),
      jointCovariance(false)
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

// Scaled like findHomography (h33 = 1 unless h33 is tiny, then unit Frobenius norm), with the
// Jacobian of the scaling applied to the covariance and to `shared` when C is given.
void scaleLikeFindHomography(HomographyEstimate& e, Mat& H, Mat* C)
{
    const double scale = findHomographyScale(e.h);
    const Vector9d out = e.h / scale;
    const Eigen::Matrix3d Hout = unvecRowMajor(out);
    eigen2cv(Hout, H);
    if (!C)
        return;
    Matrix9d J = Matrix9d::Identity();
    if (scale != 1.0)
        J = (Matrix9d::Identity() - out * Vector9d::Unit(8).transpose()) / scale;
    const Matrix9d Cout = J * e.covariance * J.transpose();
    eigen2cv(Cout, *C);
    e.shared = J * e.shared;
}

// RefineHomographiesReport::jointCovariance from the returned covariances and the correlations
// through the motion (HomographyEstimate::shared, scaled as returned).
Mat jointCovariance(const Estimates& estimates, const std::vector<Mat>& covariances)
{
    const int n = (int)estimates.size();
    Mat C = Mat::zeros(9 * n, 9 * n, CV_64F);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
        {
            Mat block = C(Rect(9 * j, 9 * i, 9, 9));
            if (i == j)
                covariances[i].copyTo(block);
            else if (estimates[i].shared.cols() > 0 &&
                     estimates[i].shared.cols() == estimates[j].shared.cols())
            {
                const Matrix9d Cij = estimates[i].shared * estimates[j].shared.transpose();
                Mat m;
                eigen2cv(Cij, m);
                m.copyTo(block);
            }
        }
    return C;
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
        sum = addSymmetricTransfer(H, Hi, planes[i], sum);
        count += 2 * planes[i].size();
    }
    return std::sqrt(sum / (double)count);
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


// `covariances`: SUBSPACE, RANK4, BUNDLE and ML compute their covariances only for the report.
MethodResult runMethod(const std::vector<PlanePoints>& planes, const std::vector<PlaneDlt>& dlts,
                       const std::vector<Eigen::Matrix3d>& initial,
                       const RefineHomographiesParams& params, bool covariances)
{
    switch (params.method)
    {
    case REFINE_HOMOGRAPHIES_DLT:
        return estimateDltMethod(dlts);
    case REFINE_HOMOGRAPHIES_RANK4:
        return estimateRank4(jointProblem(planes, dlts), dlts, covariances);
    case REFINE_HOMOGRAPHIES_BUNDLE:
    case REFINE_HOMOGRAPHIES_ML:
        return estimateByRefinement(planes, dlts, initial, params, covariances);
    default:  // REFINE_HOMOGRAPHIES_SUBSPACE (validateParams checked the method)
        return estimateSubspaceMethod(jointProblem(planes, dlts), dlts, initial, params,
                                      covariances);
    }
}

// The report, written once from what the method returned and the model test.
void writeReport(const MethodResult& r, const ModelTest& test, RefineHomographiesReport& report)
{
    report = RefineHomographiesReport();
    report.status = r.status;
    report.message = statusMessage(r.status);
    report.sigmas = r.sigmas;
    report.planeConsistency = r.planeConsistency;
    if (r.hasFrame)
    {
        report.normalization.resize(2);
        eigen2cv(r.frame.T, report.normalization[0]);
        eigen2cv(r.frame.Tp, report.normalization[1]);
    }
    if (r.subspace.size() > 0)
        eigen2cv(r.subspace, report.subspace);
    if (r.hasTranslation)
        eigen2cv(r.t, report.t);
    report.objective = r.core.objective;
    report.iterations = r.core.iterations;
    report.initialization = r.core.initialization;
    report.objectiveFromHomographies = r.core.objectiveFromHomographies;
    report.objectiveFromEpipole = r.core.objectiveFromEpipole;
    report.objectiveFromInitial = r.core.objectiveFromInitial;
    report.refinementInitialCost = r.refinementInitialCost;
    report.refinementCost = r.refinementCost;
    report.refinementIterations = r.refinementIterations;
    if (r.hasMotion)
    {
        eigen2cv(r.rotation, report.rotation);
        eigen2cv(r.translation, report.translation);
    }
    report.modelTest = test.statistic;
    report.modelTestDof = test.dof;
    report.modelTestPValue = test.pValue;
}

// Both overloads; without a report (null), neither the report nor the covariances are made;
// with one, the covariances only when `covariances` is set.
double refineWithReport(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                        OutputArrayOfArrays homographies, RefineHomographiesReport* report,
                        const RefineHomographiesParams& params, InputArrayOfArrays masks,
                        InputArrayOfArrays initialHomographies, bool covariances = true)
{
    covariances = covariances && report != nullptr;
    const RefineInput input =
        readRefineInput(srcPoints, dstPoints, masks, initialHomographies, params);
    const std::vector<PlanePoints>& planes = input.planes;
    const int n = (int)planes.size();
    const std::vector<PlaneDlt> dlts = perPlaneDlt(planes);
    MethodResult result = runMethod(planes, dlts, input.initial, params, covariances);
    const std::vector<bool> undetermined = undeterminedPlanes(planes, result.sigmas);
    if (std::find(undetermined.begin(), undetermined.end(), true) != undetermined.end())
        result.status |= REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED;
    const ModelTest test = testModel(params, result.planeConsistency,
                                     sampsonNoiseLevels(dlts).dof, undetermined);
    if (test.rejected)
    {
        result.status |= REFINE_HOMOGRAPHIES_MODEL_REJECTED;
        if (params.independentIfRejected)
        {
            result.status |= REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED;
            result.estimates = estimateDltMethod(dlts).estimates;
        }
    }
    if (report)
        writeReport(result, test, *report);
    std::vector<Mat> H(n);
    if (covariances)
        report->covariances.resize(n);
    for (int i = 0; i < n; i++)
        scaleLikeFindHomography(result.estimates[i], H[i],
                                covariances ? &report->covariances[i] : nullptr);
    if (covariances && params.jointCovariance)
        report->jointCovariance = jointCovariance(result.estimates, report->covariances);

    homographies.create(n, 1, CV_64F);
    for (int i = 0; i < n; i++)
    {
        homographies.create(3, 3, CV_64F, i, true);
        H[i].copyTo(homographies.getMat(i));
    }
    return rmsSymmetricTransferError(planes, H);
}

} // namespace

double refineWithoutCovariances(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                                OutputArrayOfArrays homographies,
                                RefineHomographiesReport& report,
                                const RefineHomographiesParams& params)
{
    return refineWithReport(srcPoints, dstPoints, homographies, &report, params, noArray(),
                            noArray(), false);
}

}} // namespace multihomography::detail

double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                          OutputArrayOfArrays homographies, RefineHomographiesReport& report,
                          const RefineHomographiesParams& params, InputArrayOfArrays masks,
                          InputArrayOfArrays initialHomographies)
{
    return multihomography::detail::refineWithReport(srcPoints, dstPoints, homographies, &report,
                                                     params, masks, initialHomographies);
}

double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                          OutputArrayOfArrays homographies,
                          const RefineHomographiesParams& params)
{
    return multihomography::detail::refineWithReport(srcPoints, dstPoints, homographies, nullptr,
                                                     params, noArray(), noArray());
}

} // namespace cv
