// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "weighted_low_rank.hpp"

#include <Eigen/SVD>
#include <Eigen/Cholesky>

namespace cv { namespace multihomography { namespace detail {

// Row-major vectorization of an m x c matrix.
static Eigen::VectorXd vecRows(const Eigen::MatrixXd& X)
{
    Eigen::VectorXd y(X.size());
    for (Eigen::Index r = 0; r < X.rows(); r++)
        y.segment(r * X.cols(), X.cols()) = X.row(r).transpose();
    return y;
}

static double weightedCost(const Eigen::VectorXd& y, const Eigen::MatrixXd& W,
                           const Eigen::MatrixXd& A, const Eigen::MatrixXd& B)
{
    const Eigen::VectorXd e = y - vecRows(A * B.transpose());
    return e.dot(W * e);
}

// Solves min_z (y - K z)^T W (y - K z).
static Eigen::VectorXd weightedLeastSquares(const Eigen::MatrixXd& K, const Eigen::MatrixXd& W,
                                            const Eigen::VectorXd& y)
{
    const Eigen::MatrixXd KtW = K.transpose() * W;
    Eigen::MatrixXd N = KtW * K;
    N.diagonal().array() += 1e-14 * std::max(N.diagonal().maxCoeff(), 1e-300);
    return N.ldlt().solve(KtW * y);
}

LowRankResult weightedLowRankApproximation(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C,
                                           int rank, int maxIterations)
{
    const Eigen::Index m = Y.rows(), c = Y.cols(), r = rank;
    const Eigen::VectorXd y = vecRows(Y);

    Eigen::MatrixXd Creg = C;
    const double eps = 1e-6 * std::max(C.trace(), 1e-300) / double(m * c);
    Creg.diagonal().array() += eps;
    const Eigen::MatrixXd W = Creg.ldlt().solve(Eigen::MatrixXd::Identity(m * c, m * c));

    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinU | Eigen::ComputeFullV);
    LowRankResult out;
    out.B = svd.matrixV().leftCols(r);
    out.A = Y * out.B;
    out.cost = weightedCost(y, W, out.A, out.B);
    out.iterations = 0;

    Eigen::MatrixXd K;
    for (int it = 0; it < maxIterations; it++)
    {
        // A-step: vec(A B^T) = (I_m kron B) vec(A^T)
        K = Eigen::MatrixXd::Zero(m * c, m * r);
        for (Eigen::Index i = 0; i < m; i++)
            K.block(i * c, i * r, c, r) = out.B;
        const Eigen::VectorXd a = weightedLeastSquares(K, W, y);
        for (Eigen::Index i = 0; i < m; i++)
            out.A.row(i) = a.segment(i * r, r).transpose();

        // B-step: vec(A B^T)[i c + j] = sum_k A(i, k) B(j, k), unknowns ordered k c + j
        K = Eigen::MatrixXd::Zero(m * c, c * r);
        for (Eigen::Index i = 0; i < m; i++)
            for (Eigen::Index j = 0; j < c; j++)
                for (Eigen::Index k = 0; k < r; k++)
                    K(i * c + j, k * c + j) = out.A(i, k);
        const Eigen::VectorXd b = weightedLeastSquares(K, W, y);
        for (Eigen::Index k = 0; k < r; k++)
            out.B.col(k) = b.segment(k * c, c);

        // Keep the factors balanced: B orthonormal, the scale in A.
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(out.B);
        const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(c, r);
        out.A = out.A * (out.B.transpose() * Q);
        out.B = Q;

        const double cost = weightedCost(y, W, out.A, out.B);
        out.iterations = it + 1;
        const double change = out.cost - cost;
        out.cost = cost;
        if (std::abs(change) <= 1e-12 * std::max(cost, 1e-300))
            break;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svdB(out.B, Eigen::ComputeFullU);
    out.nullSpace = svdB.matrixU().rightCols(c - r);
    return out;
}

}}} // namespace cv::multihomography::detail
