// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The symmetric transfer error (18) of one plane linearized about its homography.

#include "precomp.hpp"
#include "subspace/transfer_step.hpp"
#include "refinement/cost_transfer.hpp"

#include <Eigen/Cholesky>

namespace cv { namespace multihomography { namespace detail {

LinearizedTransfer linearizeTransfer(const PlanePoints& plane, const Vector9d& h, double sigma,
                                     double s, double sp)
{
    LinearizedTransfer out;
    out.ok = false;
    const Vector9d hu = h.normalized();
    const Eigen::Matrix3d H = unvecRowMajor(hu);
    const Eigen::Matrix3d Hinv = H.inverse();
    if (!Hinv.allFinite())
        return out;
    const double w = 1 / (s * sigma), wp = 1 / (sp * sigma);
    // Rows of J, four per correspondence: with a = H x and y = H^-1 x' (homogeneous),
    //   d r_fwd = -w' P(a) dH x,   d r_bwd = w P(y) H^-1 dH y,   P(a) = [I_2, -a_12 / a_3] / a_3,
    // and dH z = (I_3 kron z^T) dh for row-major h: J_j = [F kron x^T; B kron y^T] with the 2 x 3
    // F = -w' P(a) / a_3 and B = w P(y) H^-1 / y_3. So J_j^T J_j = F^T F kron x x^T +
    // B^T B kron y y^T and J_j^T r_j = F^T r_fwd kron x + B^T r_bwd kron y, accumulated per
    // correspondence. The residuals themselves are SymmetricTransferCost's.
    Matrix9d N = Matrix9d::Zero();
    Vector9d g = Vector9d::Zero();
    for (int j = 0; j < plane.size(); j++)
    {
        const Eigen::Vector3d x(plane.src(0, j), plane.src(1, j), 1.0);
        const Eigen::Vector3d xp(plane.dst(0, j), plane.dst(1, j), 1.0);
        const SymmetricTransferCost cost(plane.src.col(j), plane.dst.col(j), w, wp);
        Eigen::Vector4d r;
        cost(hu.data(), r.data());
        const Eigen::Vector3d a = H * x, y = Hinv * xp;
        Eigen::Matrix<double, 2, 3> Pa, Py;
        Pa << 1, 0, -a[0] / a[2], 0, 1, -a[1] / a[2];
        Py << 1, 0, -y[0] / y[2], 0, 1, -y[1] / y[2];
        const Eigen::Matrix<double, 2, 3> F = (-wp / a[2]) * Pa;
        const Eigen::Matrix<double, 2, 3> B = (w / y[2]) * (Py * Hinv);
        if (!r.allFinite() || !F.allFinite() || !B.allFinite())
            return out;
        const Eigen::Matrix3d FF = F.transpose() * F, BB = B.transpose() * B;
        const Eigen::Matrix3d xx = x * x.transpose(), yy = y * y.transpose();
        const Eigen::Vector3d Fr = F.transpose() * r.head<2>(), Br = B.transpose() * r.tail<2>();
        for (int k = 0; k < 3; k++)
        {
            for (int l = 0; l < 3; l++)
                N.block<3, 3>(3 * k, 3 * l) += FF(k, l) * xx + BB(k, l) * yy;
            g.segment<3>(3 * k) += Fr[k] * x + Br[k] * y;
        }
    }
    // N h = 0, so N + c h h^T (c > 0) is invertible exactly when N has rank 8, its inverse is
    // N^+ + h h^T / c, and (as h^T g = 0) N^+ g is its solution for g.
    const double c = N.trace() / 8;
    const Eigen::LLT<Matrix9d> llt(N + c * hu * hu.transpose());
    if (!(c > 0) || llt.info() != Eigen::Success)
        return out;
    // Rank 8 in practice: the Cholesky pivots (a lower bound of the conditioning) not negligible.
    const Vector9d pivots = llt.matrixLLT().diagonal().cwiseAbs2();
    if (!(pivots.minCoeff() > 1e-14 * pivots.maxCoeff()))
        return out;
    out.target = (hu - llt.solve(g)).normalized();
    out.information = N;
    out.ok = out.target.allFinite();
    return out;
}

}}} // namespace cv::multihomography::detail
