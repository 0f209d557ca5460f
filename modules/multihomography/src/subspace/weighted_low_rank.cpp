// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The covariance-weighted null space of M (Chen & Suter 2009, Appendix E), minimized on the
// Grassmann manifold.

#include "precomp.hpp"
#include "subspace/weighted_low_rank.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <limits>

namespace cv { namespace multihomography { namespace detail {

namespace {

// f(N) = r^T S^-1 r with r = vec((Y N)^T) and S = G_N C G_N^T (blocks S_ab = N^T C_ab N). It
// depends on span(N) only (N -> N Q changes r to (I kron Q^T) r and S to
// (I kron Q^T) S (I kron Q)), so N need not be orthonormal.
struct NullSpaceCost
{
    const Eigen::MatrixXd& Y;
    const Eigen::MatrixXd& C;  // regularized

    struct Value
    {
        double f;
        Eigen::VectorXd r;
        Eigen::LLT<Eigen::MatrixXd> S;
    };

    Value operator()(const Eigen::MatrixXd& N) const
    {
        const Eigen::Index m = Y.rows(), c = Y.cols(), k = N.cols();
        const Eigen::MatrixXd YN = Y * N;
        Value v;
        v.r.resize(m * k);
        for (Eigen::Index i = 0; i < m; i++)
            v.r.segment(i * k, k) = YN.row(i).transpose();
        Eigen::MatrixXd S(m * k, m * k);
        for (Eigen::Index a = 0; a < m; a++)
        {
            const Eigen::MatrixXd CN = C.block(a * c, 0, c, (a + 1) * c).transpose() * N;
            for (Eigen::Index b = 0; b <= a; b++)
            {
                const Eigen::MatrixXd blk = CN.middleRows(b * c, c).transpose() * N;
                S.block(a * k, b * k, k, k) = blk;
                S.block(b * k, a * k, k, k) = blk.transpose();
            }
        }
        v.S.compute(S);
        v.f = v.S.info() == Eigen::Success ? v.r.dot(v.S.solve(v.r))
                                           : std::numeric_limits<double>::infinity();
        return v;
    }

    // The gradient of f with respect to N at the value v of N: with z = S^-1 r (blocks z_a, the
    // rows of Z) and w = C G_N^T z (blocks w_a),
    //   df = 2 z^T dr - z^T dS z = 2 <dN, Y^T Z> - 2 <dN, sum_a w_a z_a^T>.
    Eigen::MatrixXd gradient(const Eigen::MatrixXd& N, const Value& v) const
    {
        const Eigen::Index m = Y.rows(), c = Y.cols(), k = N.cols();
        const Eigen::VectorXd z = v.S.solve(v.r);
        const Eigen::MatrixXd Z = Eigen::Map<const Eigen::MatrixXd>(z.data(), k, m).transpose();
        Eigen::VectorXd Gz(m * c);
        for (Eigen::Index a = 0; a < m; a++)
            Gz.segment(a * c, c) = N * Z.row(a).transpose();
        const Eigen::VectorXd w = C * Gz;
        Eigen::MatrixXd g = 2 * Y.transpose() * Z;
        for (Eigen::Index a = 0; a < m; a++)
            g.noalias() -= 2 * w.segment(a * c, c) * Z.row(a);
        return g;
    }
};

// An orthonormal basis of the complement of span(N) (N orthonormal).
Eigen::MatrixXd complementOf(const Eigen::MatrixXd& N)
{
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(N);
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(N.rows(), N.rows());
    return Q.rightCols(N.rows() - N.cols());
}

Eigen::MatrixXd orthonormalized(const Eigen::MatrixXd& N)
{
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(N);
    return qr.householderQ() * Eigen::MatrixXd::Identity(N.rows(), N.cols());
}

} // namespace

double nullSpaceObjective(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C,
                          const Eigen::MatrixXd& N, Eigen::MatrixXd* gradient)
{
    const NullSpaceCost cost{Y, C};
    const NullSpaceCost::Value v = cost(N);
    if (gradient)
        *gradient = cost.gradient(N, v);
    return v.f;
}

WeightedNullSpace weightedNullSpace(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C, int k,
                                    int maxIterations)
{
    const Eigen::Index m = Y.rows(), c = Y.cols(), q = c - k;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeFullV);
    Eigen::MatrixXd Creg = C;
    Creg.diagonal().array() += 1e-6 * std::max(C.trace(), 1e-300) / double(m * c);
    const NullSpaceCost cost{Y, Creg};

    // Levenberg-Marquardt on the Grassmannian, re-centred after every accepted step: N moves as
    // N + N_perp Delta (Delta q x k). The step uses the exact gradient and the Gauss-Newton
    // approximation J^T S^-1 J of the Hessian, J = dr/dDelta (it leaves out the change of S), so
    // that its fixed points are the stationary points of f.
    Eigen::MatrixXd N = svd.matrixV().rightCols(k);
    NullSpaceCost::Value v = cost(N);
    WeightedNullSpace out;
    out.svdCost = out.cost = v.f;
    out.iterations = 0;
    double lambda = 1e-3;
    for (int it = 0; it < maxIterations && std::isfinite(out.cost); it++)
    {
        const Eigen::MatrixXd Nperp = complementOf(N);
        const Eigen::MatrixXd g = Nperp.transpose() * cost.gradient(N, v);  // q x k
        // r_a = (Y_a N)^T, so d r_(a, j) / d Delta_(i, j) = (N_perp^T Y_a^T)_i.
        const Eigen::MatrixXd P = Y * Nperp;  // m x q
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m * k, q * k);
        for (Eigen::Index a = 0; a < m; a++)
            for (Eigen::Index j = 0; j < k; j++)
                J.block(a * k + j, j * q, 1, q) = P.row(a);
        const Eigen::MatrixXd W = v.S.matrixL().solve(J);
        const Eigen::MatrixXd H = 2 * W.transpose() * W;
        const Eigen::VectorXd gv = Eigen::Map<const Eigen::VectorXd>(g.data(), q * k);
        bool improved = false;
        while (!improved && lambda < 1e10)
        {
            Eigen::MatrixXd A = H;
            A.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
            const Eigen::VectorXd step = -A.ldlt().solve(gv);
            const Eigen::MatrixXd candidate =
                orthonormalized(N + Nperp * Eigen::Map<const Eigen::MatrixXd>(step.data(), q, k));
            NullSpaceCost::Value vc = cost(candidate);
            if (vc.f < out.cost)
            {
                const double change = out.cost - vc.f;
                N = candidate;
                v = std::move(vc);
                out.cost = v.f;
                lambda = std::max(lambda * 0.1, 1e-12);
                improved = true;
                if (change < 1e-10 * out.cost)
                    it = maxIterations;
            }
            else
                lambda *= 10;
        }
        out.iterations++;
        if (!improved)
            break;
    }
    out.N = N;
    return out;
}

}}} // namespace cv::multihomography::detail
