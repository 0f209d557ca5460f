// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "bundle_adjustment.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>

namespace cv { namespace multihomography { namespace detail {

namespace {

// Hartley normalization x_n = scale (x - center): centroid 0, mean distance sqrt(2).
struct Similarity
{
    double scale;
    Point2d center;

    Matx33d matrix() const
    {
        return Matx33d(scale, 0, -scale * center.x, 0, scale, -scale * center.y, 0, 0, 1);
    }
    Matx33d inverseMatrix() const
    {
        return Matx33d(1 / scale, 0, center.x, 0, 1 / scale, center.y, 0, 0, 1);
    }
    Point2d apply(const Point2d& p) const { return scale * (p - center); }
};

Similarity jointHartleyNormalization(const std::vector<std::vector<Point2d> >& planes,
                                     const char* view)
{
    Point2d c(0, 0);
    size_t n = 0;
    for (const auto& plane : planes)
        for (const auto& p : plane)
        {
            c += p;
            n++;
        }
    c *= 1.0 / (double)n;
    double meanDist = 0;
    for (const auto& plane : planes)
        for (const auto& p : plane)
            meanDist += norm(p - c);
    meanDist /= (double)n;
    if (!(meanDist > 0))
        CV_Error(Error::StsBadArg, cv::format("bundleAdjustHomographies: all %s points coincide",
                                              view));
    Similarity T;
    T.scale = std::sqrt(2.0) / meanDist;
    T.center = c;
    return T;
}

// The four residuals of one correspondence x -> x' for H = A + t v^T (A row-major), in jointly
// normalized coordinates, weighted so that their squares sum to the pixel terms of (17)/(18):
// the transfer error in view 2 is divided by s' sigma (pixels = normalized / s'), the one in
// view 1 by s sigma. H^-1 x' is computed as adj(H) x' (same point, and polynomial in H).
struct SymmetricTransferResidual
{
    SymmetricTransferResidual(const Point2d& x, const Point2d& xp, double weight1, double weight2)
        : x_(x), xp_(xp), w1_(weight1), w2_(weight2)
    {
    }

    template <typename T>
    bool operator()(const T* A, const T* t, const T* v, T* r) const
    {
        T H[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                H[3 * i + j] = A[3 * i + j] + t[i] * v[j];
        const T fx = H[0] * x_.x + H[1] * x_.y + H[2];
        const T fy = H[3] * x_.x + H[4] * x_.y + H[5];
        const T fw = H[6] * x_.x + H[7] * x_.y + H[8];
        r[0] = (T(xp_.x) - fx / fw) * w2_;
        r[1] = (T(xp_.y) - fy / fw) * w2_;

        T adj[9];
        adj[0] = H[4] * H[8] - H[5] * H[7];
        adj[1] = H[2] * H[7] - H[1] * H[8];
        adj[2] = H[1] * H[5] - H[2] * H[4];
        adj[3] = H[5] * H[6] - H[3] * H[8];
        adj[4] = H[0] * H[8] - H[2] * H[6];
        adj[5] = H[2] * H[3] - H[0] * H[5];
        adj[6] = H[3] * H[7] - H[4] * H[6];
        adj[7] = H[1] * H[6] - H[0] * H[7];
        adj[8] = H[0] * H[4] - H[1] * H[3];
        const T bx = adj[0] * xp_.x + adj[1] * xp_.y + adj[2];
        const T by = adj[3] * xp_.x + adj[4] * xp_.y + adj[5];
        const T bw = adj[6] * xp_.x + adj[7] * xp_.y + adj[8];
        r[2] = (T(x_.x) - bx / bw) * w1_;
        r[3] = (T(x_.y) - by / bw) * w1_;
        return true;
    }

private:
    Point2d x_, xp_;
    double w1_, w2_;
};

// The paper's termination (Sect. 5.1.1): stop when an accepted step changes the objective by
// less than 1e-10 in absolute value. Ceres' own function_tolerance is relative, hence this
// callback. The objective (17)/(18) is twice Ceres' cost.
class AbsoluteObjectiveChange : public ceres::IterationCallback
{
public:
    explicit AbsoluteObjectiveChange(double objectiveTolerance)
        : costTolerance_(0.5 * objectiveTolerance)
    {
    }

    ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override
    {
        // Iteration 0 reports no change: it is the starting point.
        if (s.iteration > 0 && s.step_is_successful && std::abs(s.cost_change) < costTolerance_)
            return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
        return ceres::SOLVER_CONTINUE;
    }

private:
    double costTolerance_;
};

Matx33d scaleHomography(const Matx33d& H)
{
    const double f = norm(H);
    const double d = std::abs(H(2, 2)) > 1e-12 * f ? H(2, 2) : f;
    if (!(d != 0))
        return H;
    Matx33d G;
    for (int i = 0; i < 9; i++)
        G.val[i] = H.val[i] / d; // h33 / h33 is exactly 1
    return G;
}

bool isFinitePoint(const Point2d& p)
{
    return std::isfinite(p.x) && std::isfinite(p.y);
}

void checkCorrespondences(const std::vector<std::vector<Point2d> >& src,
                          const std::vector<std::vector<Point2d> >& dst, size_t minPoints,
                          const char* func)
{
    if (src.empty())
        CV_Error(Error::StsBadArg, cv::format("%s: no planes", func));
    if (src.size() != dst.size())
        CV_Error(Error::StsBadSize, cv::format("%s: src has %d planes, dst %d", func,
                                               (int)src.size(), (int)dst.size()));
    for (size_t k = 0; k < src.size(); k++)
    {
        if (src[k].size() != dst[k].size())
            CV_Error(Error::StsBadSize, cv::format("%s: plane %d has %d src and %d dst points",
                                                   func, (int)k, (int)src[k].size(),
                                                   (int)dst[k].size()));
        if (src[k].size() < minPoints)
            CV_Error(Error::StsBadSize, cv::format("%s: plane %d has %d points, needs at least %d",
                                                   func, (int)k, (int)src[k].size(),
                                                   (int)minPoints));
        for (size_t j = 0; j < src[k].size(); j++)
            if (!isFinitePoint(src[k][j]) || !isFinitePoint(dst[k][j]))
                CV_Error(Error::StsBadArg, cv::format("%s: plane %d, point %d is not finite",
                                                      func, (int)k, (int)j));
    }
}

void checkSigmas(const std::vector<double>& sigmas, size_t n, const char* func)
{
    if (sigmas.empty())
        return;
    if (sigmas.size() != n)
        CV_Error(Error::StsBadSize, cv::format("%s: %d sigmas for %d planes", func,
                                               (int)sigmas.size(), (int)n));
    for (size_t k = 0; k < n; k++)
        if (!(sigmas[k] > 0) || !std::isfinite(sigmas[k]))
            CV_Error(Error::StsBadArg, cv::format("%s: sigmas[%d] = %g must be finite and > 0",
                                                  func, (int)k, sigmas[k]));
}

//! Sum over the points of one plane of d(x', H x)^2 + d(x, H^-1 x')^2 (pixels^2).
double planeTransferSum(const std::vector<Point2d>& src, const std::vector<Point2d>& dst,
                        const Matx33d& H, const Matx33d& Hinv)
{
    double sum = 0;
    for (size_t j = 0; j < src.size(); j++)
    {
        const Vec3d a = H * Vec3d(src[j].x, src[j].y, 1);
        const Vec3d b = Hinv * Vec3d(dst[j].x, dst[j].y, 1);
        const double dx1 = dst[j].x - a[0] / a[2], dy1 = dst[j].y - a[1] / a[2];
        const double dx2 = src[j].x - b[0] / b[2], dy2 = src[j].y - b[1] / b[2];
        sum += dx1 * dx1 + dy1 * dy1 + dx2 * dx2 + dy2 * dy2;
    }
    return sum;
}

Matx33d checkedInverse(const Matx33d& H, size_t k, const char* func)
{
    if (!checkRange(H))
        CV_Error(Error::StsBadArg, cv::format("%s: homography %d is not finite", func, (int)k));
    const double f = norm(H);
    if (!(f > 0) || std::abs(determinant(H * (1 / f))) < 1e-14)
        CV_Error(Error::StsBadArg, cv::format("%s: homography %d is singular", func, (int)k));
    return H.inv();
}

} // namespace

double symmetricTransferCost(const std::vector<std::vector<Point2d> >& src,
                             const std::vector<std::vector<Point2d> >& dst,
                             const std::vector<Matx33d>& homographies,
                             const std::vector<double>& sigmas)
{
    const char* func = "symmetricTransferCost";
    checkCorrespondences(src, dst, 0, func);
    if (homographies.size() != src.size())
        CV_Error(Error::StsBadSize, cv::format("%s: %d homographies for %d planes", func,
                                               (int)homographies.size(), (int)src.size()));
    checkSigmas(sigmas, src.size(), func);
    double cost = 0;
    for (size_t k = 0; k < src.size(); k++)
    {
        const Matx33d Hinv = checkedInverse(homographies[k], k, func);
        const double w = sigmas.empty() ? 1.0 : 1.0 / (sigmas[k] * sigmas[k]);
        cost += w * planeTransferSum(src[k], dst[k], homographies[k], Hinv);
    }
    return cost;
}

std::vector<double> dltSigmas(const std::vector<std::vector<Point2d> >& src,
                              const std::vector<std::vector<Point2d> >& dst,
                              const std::vector<Matx33d>& homographies)
{
    const char* func = "dltSigmas";
    checkCorrespondences(src, dst, 5, func);
    if (homographies.size() != src.size())
        CV_Error(Error::StsBadSize, cv::format("%s: %d homographies for %d planes", func,
                                               (int)homographies.size(), (int)src.size()));
    std::vector<double> sigmas(src.size());
    for (size_t k = 0; k < src.size(); k++)
    {
        const Matx33d Hinv = checkedInverse(homographies[k], k, func);
        const double sum = planeTransferSum(src[k], dst[k], homographies[k], Hinv);
        sigmas[k] = std::sqrt(sum / (2.0 * ((double)src[k].size() - 4)));
    }
    return sigmas;
}

BundleAdjustmentResult bundleAdjustHomographies(const std::vector<std::vector<Point2d> >& src,
                                                const std::vector<std::vector<Point2d> >& dst,
                                                const Matx33d& A, const Vec3d& t,
                                                const std::vector<Vec3d>& v,
                                                const std::vector<double>& sigmas)
{
    const char* func = "bundleAdjustHomographies";
    checkCorrespondences(src, dst, 1, func);
    const size_t n = src.size();
    if (v.size() != n)
        CV_Error(Error::StsBadSize, cv::format("%s: %d vectors v for %d planes", func,
                                               (int)v.size(), (int)n));
    checkSigmas(sigmas, n, func);
    if (!checkRange(A) || !checkRange(t))
        CV_Error(Error::StsBadArg, cv::format("%s: A or t is not finite", func));
    for (size_t k = 0; k < n; k++)
        if (!checkRange(v[k]))
            CV_Error(Error::StsBadArg, cv::format("%s: v[%d] is not finite", func, (int)k));
    if (n > 1 && !(norm(t) > 0))
        CV_Error(Error::StsBadArg, cv::format("%s: t must not be zero", func));

    // Joint normalization of each view; in normalized coordinates H~ = T' H T^-1, i.e.
    // A~ = T' A T^-1, t~ = T' t, v~ = T^-T v.
    const Similarity T1 = jointHartleyNormalization(src, "src");
    const Similarity T2 = jointHartleyNormalization(dst, "dst");
    const Matx33d Tm = T1.matrix(), Tinv = T1.inverseMatrix();
    const Matx33d Tpm = T2.matrix(), Tpinv = T2.inverseMatrix();
    Matx33d An = Tpm * A * Tinv;
    Vec3d tn = Tpm * t;
    std::vector<Vec3d> vn(n);
    for (size_t k = 0; k < n; k++)
        vn[k] = Tinv.t() * v[k];

    // Gauge. The homographies are invariant to (A, t, v_k) -> (a A, b t, (a / b) v_k) (two
    // scales; the overall scale of each H is irrelevant to the transfer errors) and to the shift
    // A -> A + t dv^T, v_k -> v_k - dv (3 dof). The shift is fixed by v_0 = 0 (A absorbs the
    // first plane's homography: A <- A + t v_0^T, v_k <- v_k - v_0, which leaves every
    // A + t v_k^T unchanged), the scales by keeping ||A||_F = ||t|| = 1 with
    // ceres::SphereManifold. This leaves exactly the 7 + 3n essential degrees of freedom, so the
    // Jacobian is generically of full rank; Levenberg-Marquardt's damping covers the remaining
    // degenerate configurations (e.g. all v_k equal, where t is undetermined).
    An = An + tn * vn[0].t();
    for (size_t k = 1; k < n; k++)
        vn[k] -= vn[0];
    vn[0] = Vec3d(0, 0, 0);
    if (n == 1 && !(norm(tn) > 0))
        tn = Vec3d(0, 0, 1); // t plays no role with one plane (v_0 = 0 now)
    const double aNorm = norm(An), tNorm = norm(tn);
    if (!(aNorm > 0))
        CV_Error(Error::StsBadArg, cv::format("%s: the initial homography of plane 0 is zero",
                                              func));
    An *= 1 / aNorm;
    tn *= 1 / tNorm;
    for (size_t k = 0; k < n; k++)
        vn[k] *= tNorm / aNorm;

    double aParam[9], tParam[3];
    for (int i = 0; i < 9; i++)
        aParam[i] = An.val[i]; // row-major
    for (int i = 0; i < 3; i++)
        tParam[i] = tn[i];
    std::vector<Vec3d> vParam = vn;

    ceres::Problem problem;
    problem.AddParameterBlock(aParam, 9, new ceres::SphereManifold<9>());
    problem.AddParameterBlock(tParam, 3, new ceres::SphereManifold<3>());
    for (size_t k = 0; k < n; k++)
        problem.AddParameterBlock(vParam[k].val, 3);
    problem.SetParameterBlockConstant(vParam[0].val);
    if (n == 1)
        problem.SetParameterBlockConstant(tParam);
    double startObjective = 0;
    for (size_t k = 0; k < n; k++)
    {
        const double sigma = sigmas.empty() ? 1.0 : sigmas[k];
        const double w1 = 1 / (T1.scale * sigma), w2 = 1 / (T2.scale * sigma);
        for (size_t j = 0; j < src[k].size(); j++)
        {
            SymmetricTransferResidual* residual =
                new SymmetricTransferResidual(T1.apply(src[k][j]), T2.apply(dst[k][j]), w1, w2);
            double r[4];
            (*residual)(aParam, tParam, vParam[k].val, r);
            startObjective += r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
            problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<SymmetricTransferResidual, 4, 9, 3, 3>(residual),
                nullptr, aParam, tParam, vParam[k].val);
        }
    }

    // Termination. The paper's criterion, |change of (17)/(18)| < 1e-10 on an accepted step, is
    // the AbsoluteObjectiveChange callback. Ceres' own criteria only back it up:
    // function_tolerance = 1e-15 (Ceres' relative test |cost change| <= 1e-15 cost on a
    // candidate step, which fires only when the objective no longer changes in double
    // precision), gradient_tolerance = 1e-12 (max norm of the tangent-space gradient),
    // parameter_tolerance = 1e-12 (step norm relative to the parameter norm), the default
    // min_trust_region_radius = 1e-32, max_num_iterations = 500. Near an exact (noise-free)
    // minimum, round-off can make the linearized decrease non-positive ("invalid" steps); they
    // shrink the trust region like rejected steps, and max_num_consecutive_invalid_steps = 100
    // lets the radius reach its minimum (a convergence) instead of reporting a failure.
    AbsoluteObjectiveChange absoluteTolerance(1e-10);
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 500;
    options.function_tolerance = 1e-15;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.max_num_consecutive_invalid_steps = 100;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.callbacks.push_back(&absoluteTolerance);

    BundleAdjustmentResult result;
    result.initialCost = result.finalCost = std::numeric_limits<double>::infinity();
    result.iterations = 0;
    result.converged = false;
    // A start that maps a point to infinity is returned as is (Ceres would fail on it, and log).
    if (std::isfinite(startObjective))
    {
        ceres::Solver::Summary summary;
        ceres::Solve(options, &problem, &summary);
        if (!summary.iterations.empty())
        {
            result.initialCost = 2 * summary.initial_cost;
            result.finalCost = 2 * summary.final_cost;
            result.iterations = (int)summary.iterations.size() - 1;
            result.converged = summary.termination_type == ceres::CONVERGENCE ||
                               summary.termination_type == ceres::USER_SUCCESS;
        }
    }

    // Ceres leaves the best parameters found in the blocks (the start when nothing could be
    // evaluated).
    Matx33d Aopt;
    for (int i = 0; i < 9; i++)
        Aopt.val[i] = aParam[i];
    const Vec3d topt(tParam[0], tParam[1], tParam[2]);
    result.homographies.resize(n);
    for (size_t k = 0; k < n; k++)
    {
        const Matx33d Hn = Aopt + topt * vParam[k].t();
        result.homographies[k] = scaleHomography(Tpinv * Hn * Tm);
    }
    return result;
}

}}} // namespace cv::multihomography::detail
