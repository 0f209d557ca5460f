// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The numerical pieces against independent references: Jacobians, covariances, solvers of (8).

#include "test_precomp.hpp"

// The building blocks of the estimator against independent references: finite differences,
// Monte-Carlo covariances, the algebraic identities of Appendices A-C and noise-free recovery.

#include <Eigen/Dense>
#include <opencv2/multihomography.hpp>
#include <opencv2/core/eigen.hpp>

#include "subspace/core_objective.hpp"
#include "subspace/degeneracy.hpp"
#include "subspace/dlt.hpp"
#include "subspace/normalization.hpp"
#include "subspace/subspace_dlt.hpp"
#include "subspace/transfer_step.hpp"
#include "subspace/translation.hpp"
#include "refinement/cost_transfer.hpp"
#include "refinement/cost_transfer_general.hpp"
#include "refinement/refinement_estimator.hpp"
#include "discovery/plane_proposals.hpp"
#include "distributions.hpp"
#include "estimate.hpp"
#include "../perf/perf_scene.hpp"  // makeScene, the benchmark's scenes

#include <random>

namespace opencv_test {
namespace {

using namespace cv::multihomography::detail;

PlanePoints toPlane(const cv::Mat& src, const cv::Mat& dst)
{
    PlanePoints p;
    p.src.resize(2, src.rows);
    p.dst.resize(2, src.rows);
    for (int j = 0; j < src.rows; j++)
    {
        p.src.col(j) << src.at<double>(j, 0), src.at<double>(j, 1);
        p.dst.col(j) << dst.at<double>(j, 0), dst.at<double>(j, 1);
    }
    return p;
}

// A noise-free 3-plane scene of the generator, in its joint frame: the true homographies
// (unit norm) and the true t.
struct CleanScene
{
    std::vector<PlanePoints> planes;  // joint frame
    std::vector<Vector9d> h;
    Eigen::Vector3d t;
    Frame frame;
};

CleanScene cleanScene(int seed, int numPlanes = 3)
{
    cv::multihomography::SyntheticSceneParams sp;
    sp.sigma = 0;
    sp.numPlanes = numPlanes;
    const cv::multihomography::SyntheticScene sc =
        cv::multihomography::generateSyntheticScene(sp, seed);
    std::vector<PlanePoints> pixel;
    for (int k = 0; k < numPlanes; k++)
        pixel.push_back(toPlane(sc.cleanSrc[k], sc.cleanDst[k]));
    CleanScene out;
    EXPECT_TRUE(jointNormalization(pixel, out.frame.T, out.frame.Tp));
    out.planes = normalizePlanes(pixel, out.frame.T, out.frame.Tp);
    for (int k = 0; k < numPlanes; k++)
    {
        Eigen::Matrix3d H;
        cv::cv2eigen(sc.homographies[k], H);
        out.h.push_back(vecRowMajor(out.frame.Tp * H * out.frame.T.inverse()).normalized());
    }
    Eigen::Vector3d t;
    cv::cv2eigen(sc.t, t);
    out.t = (out.frame.Tp * t).normalized();
    return out;
}

TEST(MultiHomography_Numerics, dlt_residual_jacobian_matches_finite_differences)
{
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 20; trial++)
    {
        Eigen::Matrix3d H;
        for (int k = 0; k < 9; k++)
            H.data()[k] = g(rng);
        Eigen::Vector4d e(g(rng), g(rng), g(rng), g(rng));
        const Eigen::Matrix<double, 2, 4> J = dltResidualJacobian(H, e.head<2>(), e.tail<2>());
        const double step = 1e-6;
        for (int c = 0; c < 4; c++)
        {
            Eigen::Vector4d ep = e, em = e;
            ep[c] += step;
            em[c] -= step;
            const Eigen::Vector2d fd =
                (dltRows(ep.head<2>(), ep.tail<2>()) * vecRowMajor(H) -
                 dltRows(em.head<2>(), em.tail<2>()) * vecRowMajor(H)) / (2 * step);
            EXPECT_LT((fd - J.col(c)).norm(), 1e-8 * (1 + fd.norm()));
        }
    }
}

// A plane of cleanScene(seed) with Gaussian noise of `sigma` pixels in both views.
PlanePoints noisyPlane(const CleanScene& sc, int plane, double sigma, std::mt19937& rng)
{
    std::normal_distribution<double> g(0, sigma);
    PlanePoints p = sc.planes[plane];
    for (int j = 0; j < p.size(); j++)
    {
        p.src(0, j) += sc.frame.s() * g(rng);
        p.src(1, j) += sc.frame.s() * g(rng);
        p.dst(0, j) += sc.frame.sp() * g(rng);
        p.dst(1, j) += sc.frame.sp() * g(rng);
    }
    return p;
}

// sampsonGradient against central differences of sampsonSum, at noisy planes' DLTs and at
// random homographies near them; and orthogonal to h (the error does not see the scale).
TEST(MultiHomography_Numerics, sampson_gradient_matches_finite_differences)
{
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 12; trial++)
    {
        const CleanScene sc = cleanScene(trial);
        const PlanePoints p = noisyPlane(sc, trial % 3, 2.0, rng);
        const double s = sc.frame.s(), sp = sc.frame.sp();
        Vector9d h = estimateDlt(p).h;
        if (trial % 2)
            for (int k = 0; k < 9; k++)
                h[k] += 0.01 * g(rng);
        Vector9d grad;
        sampsonGradient(p, h, s, sp, grad);
        Vector9d fd;
        const double step = 1e-6;
        for (int k = 0; k < 9; k++)
        {
            Vector9d hp = h, hm = h;
            hp[k] += step;
            hm[k] -= step;
            fd[k] = (sampsonSum(p, unvecRowMajor(hp), s, sp) -
                     sampsonSum(p, unvecRowMajor(hm), s, sp)) / (2 * step);
        }
        EXPECT_LT((grad - fd).norm(), 1e-6 * fd.norm()) << "trial " << trial;
        EXPECT_LT(std::abs(grad.dot(h)), 1e-8 * grad.norm() * h.norm()) << "trial " << trial;
    }
}

// sampsonRefinedHomography ends at a minimum of the Sampson error: its gradient along the
// sphere is ~0, no small perturbation lowers the error, and it is below the fixed point of the
// reweighted DLT (h the least eigenvector of sampsonInformation at h, iterated here), which is
// not the minimum. The noise (5 px on a plane of a few hundred) makes the difference visible.
TEST(MultiHomography_Numerics, sampson_refinement_reaches_the_minimum)
{
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    std::vector<double> gaps;
    const int trials = 12;
    for (int trial = 0; trial < trials; trial++)
    {
        const CleanScene sc = cleanScene(100 + trial);
        const PlanePoints p = noisyPlane(sc, trial % 3, 5.0, rng);
        const double s = sc.frame.s(), sp = sc.frame.sp();
        const Vector9d h0 = estimateDlt(p).h;
        double sampson = 0;
        const Vector9d h = sampsonRefinedHomography(p, h0, s, sp, sampson);
        EXPECT_NEAR(sampson, sampsonSum(p, unvecRowMajor(h), s, sp), 1e-12 * sampson);
        // What a Gauss-Newton step would still gain (its decrement g^T (2N)^+ g / 2): far below
        // what the noise level or the model test could see (1e-4 sigma^2; the iteration stops
        // when a step gains less than 1e-8 of the error, about 1e-6 sigma^2 here).
        Vector9d grad;
        sampsonGradient(p, h, s, sp, grad);
        const Matrix9d N = sampsonInformation(p, h, s, sp);
        const double decrement =
            0.5 * grad.dot((2 * N + N.trace() * h * h.transpose()).ldlt().solve(grad));
        EXPECT_LT(decrement, 1e-4 * 25.0) << "trial " << trial;
        for (int k = 0; k < 20; k++)
        {
            Vector9d d;
            for (int c = 0; c < 9; c++)
                d[c] = g(rng);
            const Vector9d near = (h + 1e-4 * d.normalized()).normalized();
            EXPECT_GE(sampsonSum(p, unvecRowMajor(near), s, sp), sampson * (1 - 1e-12));
        }
        // The reweighted DLT while it lowers the error (the module's method before stop 37).
        Vector9d fixed = h0;
        double atFixed = sampsonSum(p, unvecRowMajor(fixed), s, sp);
        for (int it = 0; it < 200; it++)
        {
            const Eigen::SelfAdjointEigenSolver<Matrix9d> eig(
                sampsonInformation(p, fixed, s, sp));
            const Vector9d least = eig.eigenvectors().col(0);
            const double cost = sampsonSum(p, unvecRowMajor(least), s, sp);
            if (!(cost < atFixed))
                break;
            fixed = least;
            atFixed = cost;
        }
        EXPECT_LE(sampson, atFixed * (1 + 1e-12)) << "trial " << trial;
        gaps.push_back((atFixed - sampson) / 25.0);
    }
    // What the reweighting leaves above the minimum, in units of sigma^2 (5 px).
    std::sort(gaps.begin(), gaps.end());
    std::printf("reweighted DLT above the Sampson minimum: median %.3f sigma^2, max %.3f\n",
                gaps[trials / 2], gaps.back());
    EXPECT_GT(gaps[trials / 2], 0.0);
}

// The transfer step's linearization of (18) against finite differences of the residuals
// (SymmetricTransferCost), on noisy planes of the generator's scenes about a perturbed truth:
// the information J^T J, the Gauss-Newton target h - (J^T J)^+ J^T r, and J h = 0.
TEST(MultiHomography_Numerics, transfer_linearization_matches_finite_differences)
{
    std::mt19937 rng(11);
    std::normal_distribution<double> g;
    for (int seed = 0; seed < 5; seed++)
    {
        const CleanScene sc = cleanScene(seed);
        for (size_t k = 0; k < sc.planes.size(); k++)
        {
            PlanePoints plane = sc.planes[k];
            const double sigma = 1e-3;  // noise of the normalized coordinates
            for (int j = 0; j < plane.size(); j++)
            {
                plane.src.col(j) += sigma * Eigen::Vector2d(g(rng), g(rng));
                plane.dst.col(j) += sigma * Eigen::Vector2d(g(rng), g(rng));
            }
            Vector9d h = sc.h[k];
            for (int c = 0; c < 9; c++)
                h[c] += 1e-3 * g(rng);
            h.normalize();
            const double s = 0.01, sp = 0.02, pixelSigma = 0.5;
            const LinearizedTransfer lt = linearizeTransfer(plane, h, pixelSigma, s, sp);
            ASSERT_TRUE(lt.ok);
            auto residuals = [&](const Vector9d& x) {
                Eigen::VectorXd r(4 * plane.size());
                for (int j = 0; j < plane.size(); j++)
                {
                    const SymmetricTransferCost cost(plane.src.col(j), plane.dst.col(j),
                                                     1 / (s * pixelSigma), 1 / (sp * pixelSigma));
                    cost(x.data(), r.data() + 4 * j);
                }
                return r;
            };
            Eigen::MatrixXd J(4 * plane.size(), 9);
            const double step = 1e-7;
            for (int c = 0; c < 9; c++)
            {
                Vector9d hp = h, hm = h;
                hp[c] += step;
                hm[c] -= step;
                J.col(c) = (residuals(hp) - residuals(hm)) / (2 * step);
            }
            const Matrix9d N = J.transpose() * J;
            EXPECT_LT((lt.information - N).norm(), 1e-5 * N.norm());
            EXPECT_LT((J * h).norm(), 1e-5 * J.norm());
            const Eigen::JacobiSVD<Matrix9d> svd(N, Eigen::ComputeFullU | Eigen::ComputeFullV);
            Matrix9d Np = Matrix9d::Zero();
            for (int c = 0; c < 8; c++)
                Np += svd.matrixV().col(c) * svd.matrixU().col(c).transpose() /
                      svd.singularValues()[c];
            const Vector9d target = (h - Np * J.transpose() * residuals(h)).normalized();
            EXPECT_LT((lt.target - target).norm(), 1e-6);
        }
    }
}

// The closed-form Jacobian of the general motion's transfer cost (BUNDLE's residual) against
// central differences of SymmetricTransferCost at H = A + t v^T, for random motions and
// correspondences, with and without some Jacobian blocks requested.
TEST(MultiHomography_Numerics, general_transfer_jacobian_matches_finite_differences)
{
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 50; trial++)
    {
        double a[9], t[3], v[3];
        for (int i = 0; i < 9; i++)
            a[i] = (i % 4 == 0 ? 1.0 : 0.0) + 0.2 * g(rng);
        for (int i = 0; i < 3; i++)
        {
            t[i] = g(rng);
            v[i] = 0.3 * g(rng);
        }
        const Eigen::Vector2d x(u(rng), u(rng));
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> H;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                H(i, j) = a[3 * i + j] + t[i] * v[j];
        const Eigen::Vector2d xp =
            (H * x.homogeneous()).hnormalized() + 0.01 * Eigen::Vector2d(g(rng), g(rng));
        const double w = 2.0, wp = 3.0;
        const GeneralTransferResidual cost(x, xp, w, wp);
        // Reference: the residuals of SymmetricTransferCost at the motion's homography.
        auto residuals = [&](const double* A, const double* T, const double* V) {
            double h[9];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    h[3 * i + j] = A[3 * i + j] + T[i] * V[j];
            Eigen::Vector4d r;
            SymmetricTransferCost(x, xp, w, wp)(h, r.data());
            return r;
        };
        double* blocks[3] = {a, t, v};
        const int sizes[3] = {9, 3, 3};
        double r[4], JA[36], Jt[12], Jv[12];
        double* jac[3] = {JA, Jt, Jv};
        ASSERT_TRUE(cost.Evaluate(blocks, r, jac));
        const Eigen::Vector4d r0 = residuals(a, t, v);
        EXPECT_LT((Eigen::Map<Eigen::Vector4d>(r) - r0).norm(), 1e-12 * (1 + r0.norm()));
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < sizes[b]; c++)
            {
                const double step = 1e-6, keep = blocks[b][c];
                blocks[b][c] = keep + step;
                const Eigen::Vector4d rp = residuals(a, t, v);
                blocks[b][c] = keep - step;
                const Eigen::Vector4d rm = residuals(a, t, v);
                blocks[b][c] = keep;
                const Eigen::Vector4d fd = (rp - rm) / (2 * step);
                for (int i = 0; i < 4; i++)
                    EXPECT_NEAR(jac[b][sizes[b] * i + c], fd[i], 1e-6 * (1 + fd.norm()))
                        << "trial " << trial << ", block " << b << ", parameter " << c;
            }
        // Only some blocks requested: the same values where asked.
        double JtOnly[12];
        double* some[3] = {nullptr, JtOnly, nullptr};
        ASSERT_TRUE(cost.Evaluate(blocks, r, some));
        for (int i = 0; i < 12; i++)
            EXPECT_EQ(JtOnly[i], Jt[i]);
    }
}

// The 4-point solver of the discovery proposals: noise-free recovery of random homographies of
// pixel-sized scenes (to 1e-9 relative), and no homography from a collinear triple.
TEST(MultiHomography_Numerics, four_point_homography_is_exact)
{
    std::mt19937 rng(8);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, 1000);
    int solved = 0;
    for (int trial = 0; trial < 200; trial++)
    {
        Eigen::Matrix3d Htrue;
        Htrue << 1 + 0.2 * g(rng), 0.2 * g(rng), 100 * g(rng), 0.2 * g(rng), 1 + 0.2 * g(rng),
            100 * g(rng), 1e-4 * g(rng), 1e-4 * g(rng), 1;
        PlanePoints all;
        all.src.resize(2, 4);
        all.dst.resize(2, 4);
        for (int m = 0; m < 4; m++)
        {
            all.src.col(m) << u(rng), u(rng);
            all.dst.col(m) = (Htrue * all.src.col(m).homogeneous()).hnormalized();
        }
        const int idx[4] = {0, 1, 2, 3};
        if (!minimalSampleValid(all, idx, 1.0, 1.0))
            continue;
        Eigen::Matrix3d H;
        ASSERT_TRUE(homographyFromFourPoints(all, idx, H)) << "trial " << trial;
        solved++;
        const Eigen::Matrix3d T = Htrue / Htrue.norm();
        EXPECT_NEAR(H.norm(), 1.0, 1e-12);
        EXPECT_LT(std::min((H - T).norm(), (H + T).norm()), 1e-9) << "trial " << trial;
    }
    EXPECT_GT(solved, 100);
    // Three collinear points in the first view: no homography.
    PlanePoints line;
    line.src.resize(2, 4);
    line.dst.resize(2, 4);
    line.src << 0, 100, 200, 50, 0, 100, 200, 300;
    line.dst << 10, 120, 190, 40, 5, 90, 210, 280;
    const int idx[4] = {0, 1, 2, 3};
    Eigen::Matrix3d H;
    EXPECT_FALSE(homographyFromFourPoints(line, idx, H));
}

// The module's own refinement without the report's covariances (discovery's) against the
// public report overload: the same homographies, consistencies and t, and no covariances.
TEST(MultiHomography_Numerics, refinement_without_covariances_matches_the_report)
{
    for (int method : {cv::REFINE_HOMOGRAPHIES_SUBSPACE, cv::REFINE_HOMOGRAPHIES_BUNDLE})
        for (int seed = 0; seed < 3; seed++)
        {
            cv::multihomography::SyntheticSceneParams sp;
            sp.sigma = 1;
            const cv::multihomography::SyntheticScene sc =
                cv::multihomography::generateSyntheticScene(sp, seed);
            cv::RefineHomographiesParams params;
            params.method = method;
            std::vector<cv::Mat> full, lean;
            cv::RefineHomographiesReport withCov, without;
            cv::refineHomographies(sc.srcPoints, sc.dstPoints, full, withCov, params);
            refineWithoutCovariances(sc.srcPoints, sc.dstPoints, lean, without, params);
            ASSERT_EQ(full.size(), lean.size());
            for (size_t k = 0; k < full.size(); k++)
                EXPECT_EQ(cv::norm(full[k], lean[k], cv::NORM_INF), 0) << "plane " << k;
            EXPECT_EQ(withCov.planeConsistency, without.planeConsistency);
            EXPECT_EQ(cv::norm(withCov.t, without.t, cv::NORM_INF), 0);
            EXPECT_EQ(withCov.status, without.status);
            EXPECT_EQ(withCov.covariances.size(), full.size());
            EXPECT_TRUE(without.covariances.empty());
            EXPECT_TRUE(without.jointCovariance.empty());
        }
}

// At noise-free points and the true homography the residuals vanish: the target is the truth.
TEST(MultiHomography_Numerics, transfer_linearization_is_exact_without_noise)
{
    const CleanScene sc = cleanScene(3);
    for (size_t k = 0; k < sc.planes.size(); k++)
    {
        const LinearizedTransfer lt = linearizeTransfer(sc.planes[k], sc.h[k], 1.0, 0.01, 0.01);
        ASSERT_TRUE(lt.ok);
        EXPECT_LT(std::min((lt.target - sc.h[k]).norm(), (lt.target + sc.h[k]).norm()), 1e-10);
    }
}

// Appendix D: the first-order covariance of the DLT against Monte-Carlo at small noise.
TEST(MultiHomography_Numerics, dlt_covariance_matches_monte_carlo)
{
    const CleanScene sc = cleanScene(3);
    const PlanePoints& clean = sc.planes[0];
    const double sigma = 0.01;  // pixels; the frame's scales turn it into normalized noise
    const DltResult r0 = estimateDlt(clean);
    const Eigen::MatrixXd C = nullVectorCovariance(clean, Eigen::MatrixXd::Identity(9, 9), r0.null,
                                                   sigma, sc.frame.s(), sc.frame.sp());
    std::mt19937 rng(11);
    Matrix9d mc = Matrix9d::Zero();
    const int trials = 20000;
    for (int k = 0; k < trials; k++)
    {
        Vector9d h = estimateDlt(noisyPlane(sc, 0, sigma, rng)).h;
        if (h.dot(r0.h) < 0)
            h = -h;
        mc += (h - r0.h) * (h - r0.h).transpose() / trials;
    }
    const double rel = (mc - C).norm() / C.norm();
    std::printf("DLT covariance vs Monte-Carlo (%d trials): relative Frobenius error %.4f\n",
                trials, rel);
    EXPECT_LT(rel, 0.05);
    // Rank 8, null vector h.
    EXPECT_LT((C * r0.h).norm(), 1e-10 * C.norm());
}

// Appendix A-C on noise-free homographies: M_ij L = 0 for l orthogonal to t, rank M = 3,
// t^T S = 0, rank S = 2; M_ij entries equal the closed form of Appendix A.
TEST(MultiHomography_Numerics, appendix_identities)
{
    const CleanScene sc = cleanScene(5);
    const std::vector<Eigen::Matrix3d> H = {unvecRowMajor(sc.h[0]), unvecRowMajor(sc.h[1]),
                                            unvecRowMajor(sc.h[2])};
    // Closed form of Appendix A, h1..h9 row-major.
    const Vector9d& a = sc.h[0];
    const Vector9d& b = sc.h[1];
    auto x = [&](int p, int q) { return a[p - 1] * b[q - 1] - b[p - 1] * a[q - 1]; };
    Eigen::Matrix<double, 3, 6> M12;
    M12 << x(1, 2), x(4, 5), x(7, 8), x(1, 5) + x(4, 2), x(1, 8) + x(7, 2), x(4, 8) + x(7, 5),
           x(1, 3), x(4, 6), x(7, 9), x(1, 6) + x(4, 3), x(1, 9) + x(7, 3), x(4, 9) + x(7, 6),
           x(2, 3), x(5, 6), x(8, 9), x(2, 6) + x(5, 3), x(2, 9) + x(8, 3), x(5, 9) + x(8, 6);
    EXPECT_LT((pairMatrix(H[0], H[1]) - M12).norm(), 1e-14);

    // Any l orthogonal to t gives M_ij L = 0 (22).
    const Eigen::Vector3d l = sc.t.unitOrthogonal() + 0.3 * sc.t.cross(sc.t.unitOrthogonal());
    Eigen::Matrix<double, 6, 1> L;
    L << l[0] * l[0], l[1] * l[1], l[2] * l[2], l[0] * l[1], l[0] * l[2], l[1] * l[2];
    std::vector<Matrix9d> unit(3, Matrix9d::Identity());
    const Eigen::MatrixXd M = buildM(sc.h, selectPairs(unit, 5));
    EXPECT_LT((M * L).norm(), 1e-12 * M.norm());
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
    const Eigen::VectorXd s = svd.singularValues();
    EXPECT_GT(s[2], 1e-6 * s[0]);   // rank 3 (Appendix B)
    EXPECT_LT(s[3], 1e-12 * s[0]);
    const Eigen::Matrix<double, 3, 9> S = buildS(svd.matrixV().rightCols<3>());
    EXPECT_LT((sc.t.transpose() * S).norm(), 1e-12 * S.norm());  // Appendix C
    const Eigen::Vector3d sS = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 9> >(S).singularValues();
    EXPECT_GT(sS[1], 1e-6 * sS[0]);
    // translationFromHomographies recovers t exactly.
    std::vector<Matrix9d> cov(3);
    for (int i = 0; i < 3; i++)
        cov[i] = 1e-6 * (Matrix9d::Identity() - sc.h[i] * sc.h[i].transpose());
    const TranslationEstimate fromM = translationFromHomographies(sc.h, cov);
    EXPECT_NEAR(std::abs(fromM.t.dot(sc.t)), 1.0, 1e-10);
    EXPECT_TRUE(fromM.wellConditioned);
    // The epipole of F is t as well.
    Eigen::Vector3d te;
    ASSERT_TRUE(epipoleFromFundamental(concatenatePlanes(sc.planes), te));
    EXPECT_NEAR(std::abs(te.dot(sc.t)), 1.0, 1e-10);
}

// A random model with h = model + noise, weights from random covariances of rank 8.
struct CoreProblem
{
    std::vector<Vector9d> h;
    std::vector<ColumnWeight> w;
    CoreModel model;
};

CoreProblem randomCoreProblem(int seed, int n, double noise)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    CoreProblem pb;
    pb.model.u = Vector9d::NullaryExpr([&](Eigen::Index) { return g(rng); });
    pb.model.t = Eigen::Vector3d(g(rng), g(rng), g(rng));
    pb.model.d.resize(n);
    for (int i = 0; i < n; i++)
    {
        pb.model.d[i] = 1 + 0.2 * g(rng);
        pb.model.v.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)));
        Vector9d hi = modelColumn(pb.model, i);
        for (int k = 0; k < 9; k++)
            hi[k] += noise * g(rng);
        hi.normalize();
        Matrix9d X;
        for (int k = 0; k < 81; k++)
            X.data()[k] = g(rng);
        const Matrix9d P = Matrix9d::Identity() - hi * hi.transpose();
        pb.h.push_back(hi);
        pb.w.push_back(columnWeight(hi, 1e-4 * P * (X * X.transpose() + Matrix9d::Identity()) * P));
    }
    return pb;
}

TEST(MultiHomography_Numerics, core_gradient_matches_finite_differences)
{
    const CoreProblem pb = randomCoreProblem(1, 4, 0.05);
    const Eigen::VectorXd grad = coreGradient(pb.h, pb.w, pb.model);
    auto perturbed = [&](int k, double dx) {
        CoreModel m = pb.model;
        if (k < 9)
            m.u[k] += dx;
        else if (k < 12)
            m.t[k - 9] += dx;
        else if ((k - 12) % 4 == 0)
            m.d[(k - 12) / 4] += dx;
        else
            m.v[(k - 12) / 4][(k - 12) % 4 - 1] += dx;
        return coreObjective(pb.h, pb.w, m);
    };
    for (int k = 0; k < grad.size(); k++)
    {
        const double step = 1e-6;
        const double fd = (perturbed(k, step) - perturbed(k, -step)) / (2 * step);
        EXPECT_NEAR(grad[k], fd, 1e-6 * (1 + std::abs(fd))) << "parameter " << k;
    }
}

TEST(MultiHomography_Numerics, column_weight_pins_the_scale)
{
    const CoreProblem pb = randomCoreProblem(2, 1, 0.0);
    const Vector9d& h = pb.h[0];
    const Matrix9d& W = pb.w[0].W;
    // h is an eigenvector of W (the pinned scale), and W is positive definite.
    const Vector9d Wh = W * h;
    EXPECT_LT((Wh - h.dot(Wh) * h).norm(), 1e-9 * Wh.norm());
    EXPECT_GT(h.dot(Wh), 0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix9d>(W).eigenvalues()[0], 0);
    // The trivial model costs something: u = 0, v = 0 leaves the residual h.
    EXPECT_GT(h.dot(Wh), 1e-3 * W.trace());
}

TEST(MultiHomography_Numerics, gauge_normalization_keeps_the_homographies)
{
    CoreProblem pb = randomCoreProblem(4, 5, 0.0);
    CoreModel m = pb.model;
    normalizeGauge(m);
    EXPECT_NEAR(m.t.norm(), 1.0, 1e-12);
    EXPECT_NEAR(m.u.norm(), 1.0, 1e-12);
    EXPECT_LT((translationBasis(m.t).transpose() * m.u).norm(), 1e-12);
    for (int i = 0; i < 5; i++)
        EXPECT_LT((modelColumn(m, i) - modelColumn(pb.model, i)).norm(),
                  1e-12 * modelColumn(pb.model, i).norm());
}

// Noise-free columns: both solvers reach objective ~0 from the SVD initialization at the true t.
TEST(MultiHomography_Numerics, core_solvers_recover_noise_free_model)
{
    const CleanScene sc = cleanScene(9, 4);
    std::vector<ColumnWeight> w(sc.h.size(), identityWeight());
    const CoreModel start = initialModel(sc.h, sc.t);
    for (int solver = 0; solver < 2; solver++)
    {
        const CoreSolution s = solver == 0 ? solveCoreLM(sc.h, w, start, 1000, 1e-30)
                                           : solveCoreAlternation(sc.h, w, start, 1000, 1e-30);
        EXPECT_LT(s.objective, 1e-20) << "solver " << solver;
        EXPECT_NEAR(std::abs(s.model.t.dot(sc.t)), 1.0, 1e-10);
    }
}

// The paper's alternation and the LM solver minimize the same objective (8): from the same
// start they reach the same value (the alternation slowly: it gets many sweeps here).
TEST(MultiHomography_Numerics, lm_and_alternation_reach_the_same_objective)
{
    int same = 0, lmLower = 0;
    const int trials = 20;
    for (int seed = 0; seed < trials; seed++)
    {
        const CoreProblem pb = randomCoreProblem(100 + seed, 3, 0.01);
        CoreModel start = pb.model;
        start.t += Eigen::Vector3d(0.05, -0.03, 0.02);
        const CoreSolution lm = solveCoreLM(pb.h, pb.w, start, 500, 1e-12);
        const CoreSolution alt = solveCoreAlternation(pb.h, pb.w, start, 200000, 1e-13);
        EXPECT_TRUE(lm.converged);
        if (std::abs(lm.objective - alt.objective) <= 1e-6 * (1 + lm.objective))
            same++;
        else if (lm.objective < alt.objective)
            lmLower++;
        EXPECT_LE(lm.iterations, 100);
    }
    std::printf("LM vs alternation: same objective in %d of %d, LM lower in %d\n", same, trials,
                lmLower);
    EXPECT_GE(same + lmLower, trials);
    EXPECT_GE(same, trials * 8 / 10);
}

// The solver of (8) on the benchmark's scenes (perf/perf_scene.hpp, as perf_refine draws them):
// with the joint step alone and the damping multiplied by 0.1 or 10, scene 8 at 3 planes took
// 3929 and 4181 evaluations from its two starts (33 ms, the median scene 8 evaluations and
// 0.4 ms). With the per-plane unknowns at their optimum after each step and the damping by the
// gain ratio it takes 29 (doc/method.md, step 6).
TEST(MultiHomography_Numerics, core_solver_has_no_slow_tail)
{
    int worst = 0, worstPlanes = 0, worstSeed = -1;
    for (int n : {3, 5})
        for (int seed = 0; seed < 40; seed++)
        {
            const multihomography_perf::Scene sc = multihomography_perf::makeScene(n, 20, seed);
            std::vector<cv::Mat> H;
            cv::RefineHomographiesReport report;
            cv::refineHomographies(sc.src, sc.dst, H, report);
            if (report.iterations > worst)
            {
                worst = report.iterations;
                worstPlanes = n;
                worstSeed = seed;
            }
        }
    std::printf("most evaluations of (8) in 80 benchmark scenes: %d (%d planes, seed %d)\n",
                worst, worstPlanes, worstSeed);
    EXPECT_LE(worst, 100);
}

// The chi-square quantile (Wilson-Hilferty) of the consistency threshold and the single-homography
// tests against standard tables (NIST/SEMATECH e-Handbook 1.3.6.7.4): within 2 % from 3 degrees of
// freedom on, down to p = 0.001; and the exact tail there (an F tail with d2 -> infinity) within
// 15 % of p.
TEST(MultiHomography_Numerics, chi_square_quantile_matches_tables)
{
    struct Row { double dof, x, z, p; };
    const Row rows[] = {{3, 7.815, 1.645, 0.05},  {3, 11.345, 2.326, 0.01},
                        {3, 16.266, 3.090, 0.001}, {8, 15.507, 1.645, 0.05},
                        {8, 20.090, 2.326, 0.01},  {8, 26.124, 3.090, 0.001},
                        {23, 35.172, 1.645, 0.05}, {23, 41.638, 2.326, 0.01},
                        {23, 49.728, 3.090, 0.001}};
    for (const Row& r : rows)
    {
        const double q = chiSquareQuantile(r.dof, r.z);
        EXPECT_LT(std::abs(q - r.x) / r.x, 0.02) << r.dof << " " << r.p;
        const double p = fisherUpperTail(q / r.dof, r.dof, 1e9);
        EXPECT_LT(std::abs(p - r.p) / r.p, 0.15) << r.dof << " " << r.p;
        EXPECT_NEAR(r.p, fisherUpperTail(r.x / r.dof, r.dof, 1e9), 2e-3 * r.p) << r.dof;
    }
}

// E1 on both sides of its switch from the series to the continued fraction (x = 1): against
// tabulated values (Abramowitz & Stegun, Table 5.1; SciPy's exp1 for 5 and 10) and against
// the integral itself by Simpson's rule on t = x + s^2 / (1 - s) (s in [0, 1)).
TEST(MultiHomography_Numerics, exponential_integral_matches_tables_and_quadrature)
{
    struct Row { double x, e1; };
    const Row rows[] = {{0.1, 1.8229239584193906}, {0.5, 0.55977359477616081},
                        {1.0, 0.21938393439552029}, {2.0, 0.048900510708061020},
                        {5.0, 1.1482955912753257e-3}, {10.0, 4.1569689296853243e-6}};
    for (const Row& r : rows)
        EXPECT_NEAR(r.e1, exponentialIntegral(r.x), 1e-13 * r.e1) << r.x;
    for (double x : {1e-3, 0.02, 0.3, 0.999, 1.001, 1.7, 3.0, 7.5, 20.0, 45.0})
    {
        const int m = 20000;  // even
        double sum = 0;
        for (int k = 0; k <= m; k++)
        {
            const double s = (double)k / (m + 1), t = x + s * s / (1 - s);
            const double dt = (2 * s - s * s) / ((1 - s) * (1 - s));
            const double w = (k == 0 || k == m) ? 1 : (k % 2 ? 4 : 2);
            sum += w * std::exp(-t) / t * dt;
        }
        // The tail beyond s = m / (m + 1) (t > x + m) is below e^-(x + m).
        const double quadrature = sum / (3.0 * (m + 1));
        EXPECT_NEAR(quadrature, exponentialIntegral(x), 1e-8 * quadrature) << x;
    }
}

// The F upper tail of the model test: exact where it has a closed form (d1 = 2:
// P(F > x) = (1 + 2x / d2)^(-d2 / 2), and exp(-x) as d2 grows), and against quantiles of F(5, 10)
// elsewhere (0.05 and 0.01: NIST/SEMATECH e-Handbook 1.3.6.7.3; 0.001: SciPy's f.isf).
TEST(MultiHomography_Numerics, fisher_upper_tail_matches_closed_forms_and_tables)
{
    for (double d2 : {1.0, 2.0, 3.5, 10.0, 47.0, 800.0})
        for (double x : {0.01, 0.3, 1.0, 4.0, 30.0, 1e3})
        {
            const double exact = std::pow(1 + 2 * x / d2, -d2 / 2);
            EXPECT_NEAR(exact, fisherUpperTail(x, 2, d2), 1e-10 * exact) << d2 << " " << x;
        }
    for (double x : {0.1, 1.0, 5.0, 12.0})
        EXPECT_NEAR(std::exp(-x), fisherUpperTail(x, 2, 1e9), 1e-5 * std::exp(-x)) << x;
    struct Row { double x, p; };
    for (const Row& r : {Row{3.326, 0.05}, Row{5.636, 0.01}, Row{10.48, 0.001}})
        EXPECT_NEAR(r.p, fisherUpperTail(r.x, 5, 10), 1e-3 * r.p) << r.x;
    EXPECT_EQ(1.0, fisherUpperTail(0.0, 5, 10));
    EXPECT_LT(fisherUpperTail(1e6, 5, 10), 1e-20);
    // Symmetry: P(F(d1, d2) > x) = 1 - P(F(d2, d1) > 1 / x).
    EXPECT_NEAR(1 - fisherUpperTail(1 / 1.7, 9, 4), fisherUpperTail(1.7, 4, 9), 1e-12);
}

// The model test's p-value (testModel) against draws of its own model: T = sum of m terms
// k nu_i Q_i / Y_i, Q_i ~ chi^2(k), Y_i ~ chi^2(nu_i), k = (5m - 7) / m. Noise levels on few
// degrees of freedom (nu 2: planes of 5 points; 4: of 6 points) give T a power-law tail that a
// moment-matched F alone misses.
TEST(MultiHomography_Numerics, model_test_p_value_matches_monte_carlo)
{
    struct Setting { int m; std::vector<int> nu; };
    RefineHomographiesParams params;
    params.method = REFINE_HOMOGRAPHIES_BUNDLE;
    const int draws = 20000;
    for (const Setting& s : {Setting{2, {4}}, Setting{3, {12}}, Setting{5, {2}}, Setting{10, {3}},
                             Setting{30, {4}}, Setting{30, {2, 4, 6, 8, 12}},
                             Setting{100, {4, 40}}, Setting{100, {2}}, Setting{100, {2, 40}}})
    {
        std::mt19937_64 rng(77 + s.m);
        const double k = (5.0 * s.m - 7) / s.m;
        std::chi_squared_distribution<double> q(k);
        std::vector<std::chi_squared_distribution<double>> y;
        std::vector<int> nu;
        for (int i = 0; i < s.m; i++)
        {
            nu.push_back(s.nu[i % s.nu.size()]);
            y.emplace_back(nu.back());
        }
        int at3 = 0, at2 = 0;
        double sumP = 0;
        std::vector<double> c(s.m);
        for (int j = 0; j < draws; j++)
        {
            for (int i = 0; i < s.m; i++)
                c[i] = q(rng) * nu[i] / y[i](rng);
            const ModelTest t = testModel(params, c, nu, std::vector<bool>(s.m, false));
            at3 += t.pValue < 0.001;
            at2 += t.pValue < 0.01;
            sumP += t.pValue;
        }
        std::printf("[numerics] model test, m %d, nu %d..%d: rejected at 0.001 %.2f %%, at 0.01 "
                    "%.2f %%, mean p %.3f\n", s.m, s.nu.front(), s.nu.back(),
                    100.0 * at3 / draws, 100.0 * at2 / draws, sumP / draws);
        // Within 2x of the level (0.001 by its sampling error too: 20 expected).
        EXPECT_GE(at3, 8) << s.m;
        EXPECT_LE(at3, 45) << s.m;
        EXPECT_GE(at2, 100) << s.m;
        EXPECT_LE(at2, 400) << s.m;
        EXPECT_NEAR(0.5, sumP / draws, 0.15) << s.m;
    }
}

// The reference of planeConsistency (consistencyReferences) against Monte-Carlo, 4 planes at
// 1 px: with equal weights, each plane's consistency from SUBSPACE on all planes (it pulls the
// motion towards itself: the references' means add up to 5n - 7); with plane 0 weighted out,
// plane 0's consistency with the subspace that SUBSPACE finds from the other three (the motion's
// error then adds to its misfit: mean above 5).
TEST(MultiHomography_Numerics, consistency_reference_matches_monte_carlo)
{
    const int n = 4;
    const double sigma = 1.0;
    const CleanScene sc = cleanScene(5, n);
    std::vector<PlaneDlt> clean(n);
    for (int i = 0; i < n; i++)
    {
        clean[i].frame = sc.frame;
        clean[i].points = sc.planes[i];
    }
    SharedMotion m;
    m.a = sc.h[0];
    m.t = sc.t;
    m.aTangent = tangentOffSubspace(m.a, m.t);
    const std::vector<double> sigmas(n, sigma);
    const std::vector<ConsistencyReference> equal =
        consistencyReferences(clean, sc.frame, sigmas, m, sc.h, std::vector<double>(n, 1.0));
    std::vector<double> inflation(n, 1.0);
    inflation[0] = 1e12;
    const ConsistencyReference out =
        consistencyReferences(clean, sc.frame, sigmas, m, sc.h, inflation)[0];
    double sumMeans = 0;
    for (const ConsistencyReference& r : equal)
    {
        EXPECT_GT(r.scale * r.dof, 0.0);
        EXPECT_LE(r.scale * r.dof, 5.0 + 1e-9);
        sumMeans += r.scale * r.dof;
    }
    EXPECT_NEAR(5.0 * n - 7.0, sumMeans, 1e-6);  // the motion's 7 unknowns
    EXPECT_GT(out.scale * out.dof, 5.0);

    // Pixels of a plane in the joint frame.
    const Eigen::Matrix3d Tinv = sc.frame.T.inverse(), TpInv = sc.frame.Tp.inverse();
    auto toPixels = [&](const PlanePoints& p, cv::Mat& src, cv::Mat& dst) {
        src.create(p.size(), 2, CV_64F);
        dst.create(p.size(), 2, CV_64F);
        for (int j = 0; j < p.size(); j++)
        {
            const Eigen::Vector3d a = Tinv * p.src.col(j).homogeneous();
            const Eigen::Vector3d b = TpInv * p.dst.col(j).homogeneous();
            src.at<double>(j, 0) = a[0] / a[2];
            src.at<double>(j, 1) = a[1] / a[2];
            dst.at<double>(j, 0) = b[0] / b[2];
            dst.at<double>(j, 1) = b[1] / b[2];
        }
    };
    std::mt19937 rng(17);
    const int draws = 1000;
    std::vector<double> mean(n, 0.0), meanSq(n, 0.0);
    double outMean = 0, outSq = 0;
    int used = 0;
    for (int k = 0; k < draws; k++)
    {
        std::vector<cv::Mat> src(n), dst(n);
        std::vector<PlanePoints> noisy(n);
        for (int i = 0; i < n; i++)
        {
            noisy[i] = noisyPlane(sc, i, sigma, rng);
            toPixels(noisy[i], src[i], dst[i]);
        }
        cv::RefineHomographiesParams params;
        cv::RefineHomographiesReport all, others;
        std::vector<cv::Mat> H;
        cv::refineHomographies(src, dst, H, all, params);
        const std::vector<cv::Mat> src3(src.begin() + 1, src.end()), dst3(dst.begin() + 1,
                                                                          dst.end());
        cv::refineHomographies(src3, dst3, H, others, params);
        if (all.status != cv::REFINE_HOMOGRAPHIES_OK || others.status != cv::REFINE_HOMOGRAPHIES_OK)
            continue;  // reweighted or one homography: not the equal-weight fit
        used++;
        // Each plane's consistency at the true sigma (the report divides by its estimate).
        for (int i = 0; i < n; i++)
        {
            const double c = all.planeConsistency[i] * all.sigmas[i] * all.sigmas[i] /
                             (sigma * sigma);
            mean[i] += c;
            meanSq[i] += c * c;
        }
        // Plane 0 against the subspace of the others, as SUBSPACE constrains a plane (15)-(16).
        Frame rf;
        cv::cv2eigen(others.normalization[0], rf.T);
        cv::cv2eigen(others.normalization[1], rf.Tp);
        Eigen::MatrixXd U;
        cv::cv2eigen(others.subspace, U);
        const PlaneDlt d0 = perPlaneDlt({toPlane(src[0], dst[0])})[0];
        const Eigen::MatrixXd Uown = frameChange(rf, d0.frame) * U;
        const Vector9d h0 = Uown * subspaceConstrainedDlt(d0.points, Uown).x;
        const double c0 = planeConsistency(d0, h0, sigma);
        outMean += c0;
        outSq += c0 * c0;
    }
    ASSERT_GT(used, draws * 9 / 10);
    for (int i = 0; i < n; i++)
    {
        mean[i] /= used;
        const double var = meanSq[i] / used - mean[i] * mean[i];
        const double expected = equal[i].scale * equal[i].dof;
        std::printf("[numerics] plane %d, equal weights: consistency mean %.3f (reference %.3f), "
                    "variance %.2f (%.2f)\n", i, mean[i], expected, var,
                    2 * equal[i].scale * expected);
        EXPECT_NEAR(expected, mean[i], 0.1 * expected + 0.1) << i;
    }
    outMean /= used;
    const double outVar = outSq / used - outMean * outMean;
    std::printf("[numerics] plane 0 against the other planes' subspace: mean %.3f (reference "
                "%.3f), variance %.2f (%.2f), %d draws\n", outMean, out.scale * out.dof, outVar,
                2 * out.scale * out.scale * out.dof, used);
    EXPECT_NEAR(out.scale * out.dof, outMean, 0.1 * out.scale * out.dof);
    EXPECT_NEAR(2 * out.scale * out.scale * out.dof, outVar, 0.25 * outVar);
}

} // namespace

} // namespace opencv_test
