// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The normalized DLT of one plane, its first-order covariance (Chen & Suter 2009, Appendix
// D) and its Sampson error.

#include "precomp.hpp"
#include "subspace/dlt.hpp"
#include "subspace/cost_sampson.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace cv { namespace multihomography { namespace detail {

Eigen::Matrix<double, 2, 9> dltRows(const Eigen::Vector2d& x, const Eigen::Vector2d& xp)
{
    const Eigen::RowVector3d X(x.x(), x.y(), 1.0);
    Eigen::Matrix<double, 2, 9> A = Eigen::Matrix<double, 2, 9>::Zero();
    // (11): [0, -x^T, x2' x^T; x^T, 0, -x1' x^T; -x2' x^T, x1' x^T, 0], first two rows only.
    // The third row is -x1' (row 1) - x2' (row 2) (x3' = 1): stacking it adds no constraint but
    // re-weights each correspondence by its own coordinates, which biases the algebraic fit.
    // Rows 1 and 2 are independent whenever x3' != 0, always true after normalization.
    A.block<1, 3>(0, 3) = -X;
    A.block<1, 3>(0, 6) = xp.y() * X;
    A.block<1, 3>(1, 0) = X;
    A.block<1, 3>(1, 6) = -xp.x() * X;
    return A;
}

Eigen::MatrixXd dltDesignMatrix(const PlanePoints& plane)
{
    const int p = plane.size();
    Eigen::MatrixXd A(2 * p, 9);
    for (int j = 0; j < p; j++)
        A.block<2, 9>(2 * j, 0) = dltRows(plane.src.col(j), plane.dst.col(j));
    return A;
}

Eigen::Matrix<double, 2, 4> dltResidualJacobian(const Eigen::Matrix3d& H,
                                                const Eigen::Vector2d& x,
                                                const Eigen::Vector2d& xp)
{
    // r = (-a2 + x2' a3, a1 - x1' a3) with a = H (x1, x2, 1)^T (the two rows of dltRows)
    const Eigen::Vector3d a = H * Eigen::Vector3d(x.x(), x.y(), 1.0);
    Eigen::Matrix<double, 2, 4> G;
    for (int k = 0; k < 2; k++)
    {
        const Eigen::Vector3d da = H.col(k);
        G.col(k) << -da[1] + xp.y() * da[2], da[0] - xp.x() * da[2];
    }
    G.col(2) << 0, -a[2];
    G.col(3) << a[2], 0;
    return G;
}

namespace {

// The null vector, the pseudo-inverse of B^T B on its complement and the conditioning from the
// singular values s (descending, min(rows, k) of them) and right singular vectors V of B.
template <typename Values, typename Vectors>
NullVector nullVectorFrom(const Values& s, const Vectors& V, Eigen::Index ns, Eigen::Index k)
{
    NullVector out;
    // B has min(rows, k) singular values: 4 points (two rows each) give an 8 x 9 matrix and
    // 8 values, none for the null vector (V's last column, singular value 0). With fewer than
    // k - 1 rows the null space is not one-dimensional: conditioning 0.
    out.x = V.col(k - 1);
    out.normalPinv = Eigen::MatrixXd::Zero(k, k);
    out.conditioning = (k >= 2 && ns >= k - 1 && s[0] > 0) ? s[k - 2] / s[0] : 0.0;
    for (Eigen::Index i = 0; i + 1 < k && i < ns; i++)
        if (s[i] > 0)
            out.normalPinv += V.col(i) * V.col(i).transpose() / (s[i] * s[i]);
    return out;
}

// Through the eigen-decomposition of the k x k normal matrix B^T B, far cheaper than the SVD of
// B. Its rounding error in the null vector is that of the SVD times (s_0 / s_(k-2))^2, and it
// resolves singular values only down to about 1e-8 s_0: so the SVD decides whenever B is nearly
// degenerate (conditioning below 1e-4, where checkPlaneDetermined needs 1e-10) or nearly
// noise-free (s_(k-1) below 1e-6 s_0, where exact recovery needs the full precision).
template <int K>
NullVector leastRightSingularVectorFixed(const Eigen::MatrixXd& B)
{
    typedef Eigen::Matrix<double, K, K> MatrixK;
    const Eigen::SelfAdjointEigenSolver<MatrixK> eig(MatrixK(B.transpose().lazyProduct(B)));
    const Eigen::Matrix<double, K, 1> s =
        eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
    const MatrixK V = eig.eigenvectors().rowwise().reverse();
    if (B.rows() >= K && s[K - 2] > 1e-4 * s[0] && s[K - 1] > 1e-6 * s[0])
        return nullVectorFrom(s, V, K, K);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullV);
    return nullVectorFrom(svd.singularValues(), svd.matrixV(), svd.singularValues().size(), K);
}

// sum_j A_j^T C_j A_j over the plane's correspondences (the two rows of (11)), with
// C_j = G_j Pi^0_j G_j^T at H the covariance of A_j h per unit pixel noise.
Matrix9d rowCovarianceSum(const PlanePoints& plane, const Eigen::Matrix3d& H, double s, double sp)
{
    const Eigen::Vector4d pi(s * s, s * s, sp * sp, sp * sp);
    Matrix9d sum = Matrix9d::Zero();
    for (int j = 0; j < plane.size(); j++)
    {
        const Eigen::Matrix<double, 2, 9> A = dltRows(plane.src.col(j), plane.dst.col(j));
        const Eigen::Matrix<double, 2, 4> G =
            dltResidualJacobian(H, plane.src.col(j), plane.dst.col(j));
        const Eigen::Matrix2d C = G * pi.asDiagonal() * G.transpose();
        sum.noalias() += A.transpose().lazyProduct(C.lazyProduct(A));
    }
    return sum;
}

// The Gauss-Newton matrix N of the plane's Sampson error S(h) = sum_j e_j^T C_j^-1 e_j (as in
// sampsonInformation) and its exact gradient, in one pass. With e_j = A_j h, C_j = G_j Pi G_j^T,
// eta_j = C_j^-1 e_j and w_j = Pi G_j^T eta_j (the first-order correction of the four
// coordinates), and since G_j is linear in h,
//
//   grad S = 2 sum_j (A_j - dA_j[w_j])^T eta_j,
//
// dA_j[w] the derivative of A_j along w in (x1, x2, x1', x2'). The second term, how the weights
// move with h, is what the reweighted DLT (h the least eigenvector of N) leaves out: its fixed
// point is not the minimum.
void sampsonLinearization(const PlanePoints& plane, const Vector9d& h, double s, double sp,
                          Matrix9d& N, Vector9d& gradient)
{
    const Eigen::Vector4d pi(s * s, s * s, sp * sp, sp * sp);
    const Eigen::Matrix3d H = unvecRowMajor(h);
    N.setZero();
    gradient.setZero();
    for (int j = 0; j < plane.size(); j++)
    {
        const Eigen::Vector2d x = plane.src.col(j), xp = plane.dst.col(j);
        const Eigen::Matrix<double, 2, 9> A = dltRows(x, xp);
        const Eigen::Matrix<double, 2, 4> G = dltResidualJacobian(H, x, xp);
        const Eigen::Matrix2d C = G * pi.asDiagonal() * G.transpose();
        if (!(C.determinant() > 0))
            continue;
        const Eigen::Matrix2d Ci = C.inverse();
        const Eigen::Vector2d eta = Ci * (A * h);
        const Eigen::Vector4d w = pi.asDiagonal() * (G.transpose() * eta);
        // dA[w]: dltRows with X -> (w1, w2, 0), plus the terms of x1' and x2' (w3, w4).
        const Eigen::RowVector3d X(x.x(), x.y(), 1.0), dX(w[0], w[1], 0.0);
        Eigen::Matrix<double, 2, 9> dA = Eigen::Matrix<double, 2, 9>::Zero();
        dA.block<1, 3>(0, 3) = -dX;
        dA.block<1, 3>(0, 6) = xp.y() * dX + w[3] * X;
        dA.block<1, 3>(1, 0) = dX;
        dA.block<1, 3>(1, 6) = -xp.x() * dX - w[2] * X;
        N.noalias() += A.transpose().lazyProduct(Ci.lazyProduct(A));
        gradient.noalias() += 2.0 * (A - dA).transpose() * eta;
    }
}

} // namespace

NullVector leastRightSingularVector(const Eigen::MatrixXd& B)
{
    if (B.cols() == 9)
        return leastRightSingularVectorFixed<9>(B);
    if (B.cols() == 4)
        return leastRightSingularVectorFixed<4>(B);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullV);
    return nullVectorFrom(svd.singularValues(), svd.matrixV(), svd.singularValues().size(),
                          B.cols());
}

DltResult estimateDlt(const PlanePoints& plane)
{
    DltResult r;
    r.null = leastRightSingularVector(dltDesignMatrix(plane));
    r.h = r.null.x;
    return r;
}

Eigen::MatrixXd nullVectorCovariance(const PlanePoints& plane, const Eigen::MatrixXd& U,
                                     const NullVector& null, double sigma, double s, double sp)
{
    const Vector9d h = U * null.x;
    // sum_j B_j^T M_j B_j with B_j = A_j U: the sum over the 9 x 9 A_j^T M_j A_j, then U^T . U.
    const Matrix9d middle9 = rowCovarianceSum(plane, unvecRowMajor(h), s, sp);
    const Eigen::MatrixXd middle = U.transpose() * middle9 * U;
    return sigma * sigma * null.normalPinv * middle * null.normalPinv;
}

double sampsonSum(const PlanePoints& plane, const Eigen::Matrix3d& H, double s, double sp)
{
    const Vector9d h = vecRowMajor(H);
    double sum = 0;
    for (int j = 0; j < plane.size(); j++)
    {
        double r[SampsonCost::kResiduals];
        if (SampsonCost(plane.src.col(j), plane.dst.col(j), s, sp, 1.0)(h.data(), r))
            sum += r[0] * r[0] + r[1] * r[1];
    }
    return sum;
}

Matrix9d sampsonInformation(const PlanePoints& plane, const Vector9d& h, double s, double sp)
{
    Matrix9d N;
    Vector9d gradient;
    sampsonLinearization(plane, h, s, sp, N, gradient);
    return N;
}

void sampsonGradient(const PlanePoints& plane, const Vector9d& h, double s, double sp,
                     Vector9d& gradient)
{
    Matrix9d N;
    sampsonLinearization(plane, h, s, sp, N, gradient);
}

Vector9d sampsonRefinedHomography(const PlanePoints& plane, const Vector9d& h0, double s,
                                  double sp, double& sampson, int iterations)
{
    Vector9d h = h0.normalized();
    sampson = sampsonSum(plane, unvecRowMajor(h), s, sp);
    for (int it = 0; it < iterations; it++)
    {
        // Gauss-Newton on the unit sphere: 2N approximates the Hessian (exact up to the terms
        // of the weights' curvature), the trace times h h^T pins the scale; the gradient is
        // orthogonal to h (S is homogeneous of degree 0). Linear convergence, by a factor of
        // about 0.01-0.1 per step on ordinary planes: 3 steps from the DLT.
        Matrix9d N;
        Vector9d g;
        sampsonLinearization(plane, h, s, sp, N, g);
        const Matrix9d hessian = 2.0 * N + 2.0 * N.trace() * h * h.transpose();
        const Vector9d step = -hessian.ldlt().solve(g);
        if (!step.allFinite())
            break;
        // Halve the step while the error does not go down (far from the minimum only).
        Vector9d next;
        double cost = sampson;
        bool lower = false;
        for (double f = 1.0; f > 0.05 && !lower; f *= 0.5)
        {
            next = (h + f * step).normalized();
            cost = sampsonSum(plane, unvecRowMajor(next), s, sp);
            lower = cost < sampson;
        }
        if (!lower)
            break;
        // The minimum only sets noise levels and consistencies: 1e-8 of it is far below their
        // sampling error.
        const bool done = sampson - cost < 1e-8 * sampson;
        h = next;
        sampson = cost;
        if (done)
            break;
    }
    return h;
}

}}} // namespace cv::multihomography::detail
