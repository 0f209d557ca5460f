// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "weighted_low_rank.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace cv { namespace multihomography { namespace detail {

namespace {

struct NullSpaceProblem
{
    const Eigen::MatrixXd& Y;
    Eigen::MatrixXd C;  // regularized
    Eigen::MatrixXd N0, N0perp;

    Eigen::MatrixXd basis(const Eigen::VectorXd& delta) const
    {
        const Eigen::Index k = N0.cols(), q = N0perp.cols();
        const Eigen::MatrixXd D = Eigen::Map<const Eigen::MatrixXd>(delta.data(), q, k);
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(N0 + N0perp * D);
        return qr.householderQ() * Eigen::MatrixXd::Identity(N0.rows(), k);
    }

    // Whitened residual L^-1 r with L L^T = G_N C G_N^T, so that |e|^2 is the cost.
    Eigen::VectorXd residual(const Eigen::MatrixXd& N) const
    {
        const Eigen::Index m = Y.rows(), c = Y.cols(), k = N.cols();
        const Eigen::MatrixXd YN = Y * N;
        Eigen::VectorXd r(m * k);
        for (Eigen::Index i = 0; i < m; i++)
            r.segment(i * k, k) = YN.row(i).transpose();
        Eigen::MatrixXd S(m * k, m * k);
        for (Eigen::Index a = 0; a < m; a++)
            for (Eigen::Index b = 0; b <= a; b++)
            {
                const Eigen::MatrixXd blk = N.transpose() * C.block(a * c, b * c, c, c) * N;
                S.block(a * k, b * k, k, k) = blk;
                S.block(b * k, a * k, k, k) = blk.transpose();
            }
        return S.llt().matrixL().solve(r);
    }
};

} // namespace

WeightedNullSpace weightedNullSpace(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& C, int k,
                                    int maxIterations)
{
    const Eigen::Index m = Y.rows(), c = Y.cols();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeFullV);
    NullSpaceProblem pb{Y, C, svd.matrixV().rightCols(k), svd.matrixV().leftCols(c - k)};
    pb.C.diagonal().array() += 1e-6 * std::max(C.trace(), 1e-300) / double(m * c);

    const Eigen::Index np = (c - k) * k;
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(np);
    Eigen::VectorXd e = pb.residual(pb.N0);
    WeightedNullSpace out;
    out.svdCost = out.cost = e.squaredNorm();
    out.iterations = 0;
    double lambda = 1e-3;
    Eigen::MatrixXd J(e.size(), np);
    for (int it = 0; it < maxIterations; it++)
    {
        for (Eigen::Index p = 0; p < np; p++)
        {
            Eigen::VectorXd d = delta;
            const double step = 1e-7 * std::max(1.0, std::abs(delta[p]));
            d[p] += step;
            J.col(p) = (pb.residual(pb.basis(d)) - e) / step;
        }
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * e;
        bool improved = false;
        while (!improved && lambda < 1e10)
        {
            Eigen::MatrixXd A = JtJ;
            A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-12).matrix();
            const Eigen::VectorXd candidate = delta - A.ldlt().solve(g);
            const Eigen::VectorXd ec = pb.residual(pb.basis(candidate));
            if (ec.squaredNorm() < out.cost)
            {
                const double change = out.cost - ec.squaredNorm();
                delta = candidate;
                e = ec;
                out.cost = e.squaredNorm();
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
    out.N = pb.basis(delta);
    return out;
}

}}} // namespace cv::multihomography::detail
