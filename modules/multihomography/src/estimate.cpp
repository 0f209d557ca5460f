// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// One homography estimate with its covariance in any frame, each plane's own DLT (Chen & Suter
// 2009, Sect. 4.2 step 2 and Appendix D) and its noise level; the DLT method.

#include "precomp.hpp"
#include "estimate.hpp"
#include "input_validation.hpp"
#include "distributions.hpp"

namespace cv { namespace multihomography { namespace detail {

HomographyEstimate inFrame(const HomographyEstimate& e, const Frame& from, const Frame& to)
{
    return inFrame(e, frameChange(from, to));
}

HomographyEstimate inFrame(const HomographyEstimate& e, const Matrix9d& K)
{
    const Vector9d g = K * e.h;
    const double n = g.norm();
    HomographyEstimate out;
    out.h = g / n;
    const Matrix9d J = (Matrix9d::Identity() - out.h * out.h.transpose()) / n;
    const Matrix9d JK = J.lazyProduct(K);
    const Matrix9d JKC = JK.lazyProduct(e.covariance);
    out.covariance = JKC.lazyProduct(JK.transpose());
    out.shared = JK * e.shared;
    return out;
}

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

bool planeUndetermined(const PlanePoints& plane, double sigma, double sigmaDst)
{
    const Eigen::Matrix2Xd* views[] = {&plane.src, &plane.dst};
    const double noise[] = {sigma, sigmaDst};
    for (int v = 0; v < 2; v++)
    {
        const Eigen::Matrix2Xd c = views[v]->colwise() - views[v]->rowwise().mean();
        const Eigen::Matrix2d cov = c * c.transpose() / double(views[v]->cols());
        const double across = std::sqrt(std::max(
            0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()[0]));
        if (across < 3 * noise[v])
            return true;
    }
    return false;
}

std::vector<bool> undeterminedPlanes(const std::vector<PlanePoints>& planes,
                                     const std::vector<double>& sigmas)
{
    std::vector<bool> out(planes.size(), false);
    for (size_t i = 0; i < planes.size() && i < sigmas.size(); i++)
        out[i] = planeUndetermined(planes[i], sigmas[i], sigmas[i]);
    return out;
}

bool somePlaneUndetermined(const std::vector<PlanePoints>& planes,
                           const std::vector<double>& sigmas)
{
    const std::vector<bool> u = undeterminedPlanes(planes, sigmas);
    return std::find(u.begin(), u.end(), true) != u.end();
}

HomographyEstimate dltEstimate(const PlanePoints& points, const DltResult& dlt, const Frame& f,
                               double sigma)
{
    HomographyEstimate e;
    e.h = dlt.h;
    e.covariance = nullVectorCovariance(points, Eigen::MatrixXd::Identity(9, 9), dlt.null, sigma,
                                        f.s(), f.sp());
    return e;
}

namespace {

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
        nl.dof.push_back(dofs[i] > 0 ? dofs[i] : pooledDof);
        // Noise-free data give sigma = 0; the minimizers of (8) depend only on the relative
        // weights, so a floor (and 1 when everything is exact) keeps the weights finite.
        nl.weightSigma.push_back(pooled > 0 ? std::max(sigma, kRelativeSigmaFloor * pooled) : 1.0);
    }
    return nl;
}

} // namespace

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

NoiseLevels transferNoiseLevels(const std::vector<PlanePoints>& pixelPlanes,
                                const std::vector<PlaneDlt>& dlts)
{
    std::vector<double> sums;
    std::vector<int> dofs;
    for (size_t i = 0; i < dlts.size(); i++)
    {
        const Eigen::Matrix3d H =
            unvecRowMajor(frameChange(dlts[i].frame, Frame::pixels()) * dlts[i].dlt.h);
        sums.push_back(addSymmetricTransfer(H, H.inverse(), pixelPlanes[i]));
        dofs.push_back(dlts[i].dof());
    }
    return noiseLevels(sums, dofs);
}

double planeConsistency(const PlaneDlt& p, const Vector9d& h, double sigma)
{
    const double excess = sampsonSum(p.points, unvecRowMajor(h), p.frame.s(), p.frame.sp()) -
                          p.sampson;
    return excess / (sigma * sigma);
}

double consistencyThreshold()
{
    return chiSquareQuantile(5.0, kTestLevelZ);
}

bool inconsistentPlane(double consistency, int dof, const ConsistencyReference& reference)
{
    // Only a plane above chi^2_5's quantile is tested (with g h <= 5, as without reweighting,
    // the F quantile lies above it anyway).
    if (!(consistency > consistencyThreshold()))
        return false;
    const double level = 0.5 * std::erfc(kTestLevelZ / std::sqrt(2.0));  // 0.001
    const double h = reference.dof;
    return fisherUpperTail(consistency / (reference.scale * h), h,
                           dof > 0 ? dof : std::numeric_limits<double>::infinity()) < level;
}

MethodResult estimateDltMethod(const std::vector<PlaneDlt>& dlts)
{
    MethodResult r;
    r.sigmas = sampsonNoiseLevels(dlts).sigma;
    for (size_t i = 0; i < dlts.size(); i++)
        r.estimates.push_back(inFrame(dltEstimate(dlts[i].points, dlts[i].dlt, dlts[i].frame,
                                                  r.sigmas[i]),
                                      dlts[i].frame, Frame::pixels()));
    return r;
}

void raiseNoTranslationForTwoPlanes(bool epipoleTried, bool initialTried)
{
    if (epipoleTried && initialTried)
        CV_Error(Error::StsBadArg,
                 "srcPoints, dstPoints, initialHomographies: with 2 planes the translation comes "
                 "from the fundamental matrix or from the homology H2 H1^-1 of the initial "
                 "homographies, and neither is determined (expected at least 8 points not all on "
                 "one plane, or two distinct initial homographies)");
    if (initialTried)
        CV_Error(Error::StsBadArg,
                 "initialHomographies: with 2 planes and REFINE_HOMOGRAPHIES_INIT_INITIAL alone "
                 "the translation comes from the homology H2 H1^-1 of the initial homographies, "
                 "which these do not determine (expected two distinct homographies)");
    CV_Error(Error::StsBadArg,
             "srcPoints, dstPoints: with 2 planes the translation comes from the fundamental "
             "matrix, which these points do not determine (expected at least 8 points not all on "
             "one plane)");
}

Eigen::Vector3d reportedTranslation(const Eigen::Vector3d& tPixel)
{
    Eigen::Vector3d t = tPixel.normalized();
    Eigen::Index big;
    t.cwiseAbs().maxCoeff(&big);
    if (t[big] < 0)
        t = -t;
    return t;
}

}}} // namespace cv::multihomography::detail
