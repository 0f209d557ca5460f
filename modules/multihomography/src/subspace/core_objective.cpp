// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Objective (8) of Chen & Suter 2009: its column weights, model and value.

#include "precomp.hpp"
#include "subspace/core_objective.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace cv { namespace multihomography { namespace detail {

ColumnWeight columnWeight(const Vector9d& h, const Matrix9d& covariance)
{
    // C^+ on the complement of h. P C P has the null vector h, so for c > 0
    // (P C P + c h h^T)^-1 = (P C P)^+ + h h^T / c: a Cholesky when its pivots are not
    // negligible. Otherwise the eigenvectors of P C P orthogonal to h (the smallest eigenvalue
    // belongs to h), eigenvalues floored at 1e-12 of the largest.
    const Vector9d hn = h.normalized();
    const Matrix9d P = Matrix9d::Identity() - hn * hn.transpose();
    const Matrix9d CP = covariance.lazyProduct(P);
    const Matrix9d PCP = P.lazyProduct(CP);
    const double c = PCP.trace() / 8;
    const Eigen::LLT<Matrix9d> llt(PCP + c * hn * hn.transpose());
    const Vector9d pivots = llt.matrixLLT().diagonal().cwiseAbs2();
    if (c > 0 && llt.info() == Eigen::Success && pivots.minCoeff() > 1e-12 * pivots.maxCoeff())
    {
        const Matrix9d inverse = llt.solve(Matrix9d::Identity());
        return informationWeight(hn, inverse - hn * hn.transpose() / c);
    }
    Eigen::SelfAdjointEigenSolver<Matrix9d> eig(PCP);
    const Eigen::Matrix<double, 9, 1> lambda = eig.eigenvalues();
    const Matrix9d& E = eig.eigenvectors();
    const double lmax = std::max(lambda[8], 1e-300);
    Matrix9d information = Matrix9d::Zero();
    int used = 0;
    for (int k = 0; k < 9 && used < 8; k++)
    {
        const Vector9d e = E.col(k);
        if (k == 0 && std::abs(e.dot(hn)) > 0.5)
            continue;
        information.noalias() += e * e.transpose() / std::max(lambda[k], 1e-12 * lmax);
        used++;
    }
    return informationWeight(hn, information);
}

ColumnWeight informationWeight(const Vector9d& h, const Matrix9d& information)
{
    const Vector9d hn = h.normalized();
    ColumnWeight out;
    out.W = information + (information.trace() / 8.0) * hn * hn.transpose();
    return out;
}

ColumnWeight identityWeight()
{
    ColumnWeight out;
    out.W.setIdentity();
    return out;
}

Matrix93d translationBasis(const Eigen::Vector3d& t)
{
    Matrix93d U = Matrix93d::Zero();
    for (int r = 0; r < 3; r++)
        U.block<3, 3>(3 * r, 0) = t[r] * Eigen::Matrix3d::Identity();
    return U;
}

Matrix93d planeBasis(const Eigen::Vector3d& v)
{
    Matrix93d K = Matrix93d::Zero();
    for (int r = 0; r < 3; r++)
        K.block<3, 1>(3 * r, r) = v;
    return K;
}

Vector9d modelColumn(const CoreModel& m, int i)
{
    // U_t v_i = t kron v_i.
    Vector9d c = m.u * m.d[i];
    for (int r = 0; r < 3; r++)
        c.segment<3>(3 * r) += m.t[r] * m.v[i];
    return c;
}

double coreObjective(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                     const CoreModel& m)
{
    double sum = 0;
    for (size_t i = 0; i < h.size(); i++)
    {
        const Vector9d r = h[i] - modelColumn(m, (int)i);
        sum += r.dot(w[i].W.lazyProduct(r));
    }
    return sum;
}

void normalizeGauge(CoreModel& m)
{
    const double tn = m.t.norm();
    if (tn > 0)
    {
        m.t /= tn;
        for (Eigen::Vector3d& v : m.v)
            v *= tn;
    }
    const Matrix93d Ut = translationBasis(m.t);
    const Eigen::Vector3d w = Ut.transpose() * m.u;
    const Vector9d uPerp = m.u - Ut * w;
    const double un = uPerp.norm();
    if (un > 0)
    {
        m.u = uPerp / un;
        for (size_t i = 0; i < m.v.size(); i++)
            m.v[i] += m.d[i] * w;
        m.d *= un;
    }
}

CoreModel initialModel(const std::vector<Vector9d>& h, const Eigen::Vector3d& t0)
{
    const int n = (int)h.size();
    CoreModel m;
    m.t = t0.normalized();
    const Matrix93d Ut = translationBasis(m.t);
    const Matrix9d P = Matrix9d::Identity() - Ut * Ut.transpose();
    Eigen::Matrix<double, 9, Eigen::Dynamic> H(9, n);
    for (int i = 0; i < n; i++)
        H.col(i) = h[i];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(P * H, Eigen::ComputeThinU | Eigen::ComputeThinV);
    m.u = svd.matrixU().col(0);
    m.d = svd.singularValues()[0] * svd.matrixV().col(0);
    m.v.resize(n);
    for (int i = 0; i < n; i++)
        m.v[i] = Ut.transpose() * (h[i] - m.u * m.d[i]);
    return m;
}

CoreSolution startingSolution(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                              const CoreModel& start)
{
    CoreSolution s;
    s.model = start;
    normalizeGauge(s.model);
    s.objective = coreObjective(h, w, s.model);
    s.iterations = 0;
    s.converged = false;
    return s;
}

}}} // namespace cv::multihomography::detail
