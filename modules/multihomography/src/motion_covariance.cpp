// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The first-order covariance of the homographies of planes that share one motion, with the
// uncertainty of the motion itself.

#include "precomp.hpp"
#include "estimate.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace cv { namespace multihomography { namespace detail {

namespace {

// [a, t kron I_3]: h_i = Ua (c_i, w_i).
Matrix94d motionSpan(const SharedMotion& m)
{
    Matrix94d Ua;
    Ua.col(0) = m.a;
    Ua.rightCols<3>() = translationBasis(m.t);
    return Ua;
}

// The orthonormal complement of the columns of X (k of them, full rank) in R^rows.
Eigen::MatrixXd complementOf(const Eigen::MatrixXd& X)
{
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
    const Eigen::MatrixXd Q = qr.householderQ();
    return Q.rightCols(X.rows() - X.cols());
}

// The pseudo-inverse square root R (R R^T = S^+) of a symmetric positive semidefinite S,
// eigenvalues below 1e-12 of the largest treated as zero.
Eigen::MatrixXd inverseSquareRoot(const Eigen::MatrixXd& S)
{
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
    const Eigen::VectorXd& l = eig.eigenvalues();
    const double largest = l.size() ? l.maxCoeff() : 0.0;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(l.size());
    for (Eigen::Index k = 0; k < l.size(); k++)
        if (l[k] > 1e-12 * largest)
            d[k] = 1 / std::sqrt(l[k]);
    return eig.eigenvectors() * d.asDiagonal();
}

// One sharing plane linearized: its homography moves by G (9 x g) dtheta_g + L dtheta_i, with
// dtheta_g the motion's unknowns and dtheta_i the plane's 3; F is its information.
struct PlaneBlocks
{
    Eigen::MatrixXd G;
    Eigen::Matrix<double, 9, 3> L;
    Matrix9d F;
    Eigen::MatrixXd Mgl;         // G^T F L
    Eigen::Matrix3d Dinv;        // (L^T F L)^-1
    Eigen::MatrixXd B;           // G - L D^-1 Mgl^T
    Eigen::MatrixXd S;           // B^T F B: the plane's information about the motion
};

// The motion linearized (see sharedMotionCovariances): its span, the directions of t, and the
// factorization that gives each plane's coefficients in the span.
struct MotionLinearization
{
    SharedMotion m;
    Matrix94d Ua;
    Eigen::Matrix<double, 3, 2> tPerp;
    Eigen::ColPivHouseholderQR<Matrix94d> spanQr;
    int k = 0, g = 0;

    explicit MotionLinearization(const SharedMotion& motion) : m(motion)
    {
        m.t.normalize();
        Ua = motionSpan(m);
        tPerp = complementOf(m.t);
        k = (int)m.aTangent.cols();
        g = k + 2;
        spanQr.compute(Ua);
    }

    // Plane i at its homography h (unit norm, joint frame f) with noise level sigma.
    PlaneBlocks blocks(const PlaneDlt& d, const Frame& f, const Vector9d& h, double sigma) const
    {
        const Eigen::Vector4d x = spanQr.solve(h);
        PlaneBlocks b;
        b.G.resize(9, g);
        b.G.leftCols(k) = x[0] * m.aTangent;
        b.G.rightCols(2) = planeBasis(x.tail<3>()) * tPerp;
        b.L = Ua * complementOf(x.normalized());
        // The plane's information in the joint frame: h_own = K h, so F = K^T F_own K.
        const Matrix9d K = frameChange(f, d.frame);
        const Matrix9d Fown = sampsonInformation(d.points, K * h, d.frame.s(), d.frame.sp());
        const Matrix9d P = Matrix9d::Identity() - h * h.transpose();
        b.F = P * (K.transpose() * Fown * K) * P / (sigma * sigma);
        b.Mgl = b.G.transpose() * b.F * b.L;
        const Eigen::Matrix3d D = b.L.transpose() * b.F * b.L;
        b.Dinv = inverseSquareRoot(D);
        b.Dinv = b.Dinv * b.Dinv.transpose();
        b.B = b.G - b.L * b.Dinv * b.Mgl.transpose();
        b.S = b.B.transpose() * b.F * b.B;
        return b;
    }
};

// The pseudo-inverse of a symmetric positive semidefinite S (eigenvalues as inverseSquareRoot).
Eigen::MatrixXd pseudoInverse(const Eigen::MatrixXd& S)
{
    const Eigen::MatrixXd R = inverseSquareRoot(0.5 * (S + S.transpose()));
    return R * R.transpose();
}

} // namespace

Eigen::MatrixXd tangentOffSubspace(const Vector9d& a, const Eigen::Vector3d& t)
{
    SharedMotion m;
    m.a = a;
    m.t = t.normalized();
    return complementOf(motionSpan(m));
}

/* The model H_i = c_i A + t w_i^T at the solution. Its unknowns: the motion (A along aTangent,
t along the two directions b_1, b_2 orthogonal to it; t's own direction and A's components in
span[a, t kron I_3] only rescale or re-parametrize the planes) and, per plane, (c_i, w_i) off
their current value x_i (the direction x_i only rescales h_i). Linearized,

  dh_i = G_i dtheta_g + L_i dtheta_i,  G_i = [c_i aTangent, (I_3 kron w_i) b_1, (I_3 kron w_i) b_2],
                                       L_i = [a, t kron I_3] (complement of x_i in R^4),

and the information of the points about theta is sum_i J_i^T F_i J_i with F_i the plane's Sampson
information projected off h_i (its scale carries none). Eliminating the per-plane unknowns (Schur
complement): S = sum_i G_i^T F_i G_i - M_i D_i^-1 M_i^T with M_i = G_i^T F_i L_i,
D_i = L_i^T F_i L_i, and dtheta_g ~ N(0, S^-1); given dtheta_g,
dtheta_i ~ N(-D_i^-1 M_i^T dtheta_g, D_i^-1), independently across planes. So
dh_i = B_i dtheta_g + L_i e_i with B_i = G_i - L_i D_i^-1 M_i^T:

  cov(h_i) = B_i S^-1 B_i^T + L_i D_i^-1 L_i^T,   cov(h_i, h_j) = B_i S^-1 B_j^T,

all projected off h_i (unit norm). `shared` = P_i B_i R with R R^T = S^-1. */
void sharedMotionCovariances(const std::vector<PlaneDlt>& dlts, const Frame& f,
                             const std::vector<double>& sigmas, const SharedMotion& motion,
                             const std::vector<bool>& shares, Estimates& estimates)
{
    const int n = (int)estimates.size();
    const MotionLinearization lin(motion);
    const int g = lin.g;
    // sigma_i = 0: the plane's points are fitted exactly (noise-free, or no redundancy in any
    // plane). All zero: the covariances are zero, as the DLT's are at sigma = 0. Otherwise the
    // floor of the weights (NoiseLevels::weightSigma) keeps the information finite.
    double largest = 0;
    for (int i = 0; i < n; i++)
        if (shares[i])
            largest = std::max(largest, sigmas[i]);
    if (!(largest > 0))
    {
        for (int i = 0; i < n; i++)
        {
            estimates[i].shared = Eigen::MatrixXd::Zero(9, g);
            if (shares[i])
                estimates[i].covariance = Matrix9d::Zero();
        }
        return;
    }

    std::vector<PlaneBlocks> blocks(n);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(g, g);
    for (int i = 0; i < n; i++)
    {
        if (!shares[i])
            continue;
        blocks[i] = lin.blocks(dlts[i], f, estimates[i].h,
                               std::max(sigmas[i], kRelativeSigmaFloor * largest));
        S += blocks[i].S;
    }
    const Eigen::MatrixXd R = inverseSquareRoot(0.5 * (S + S.transpose()));
    for (int i = 0; i < n; i++)
    {
        HomographyEstimate& e = estimates[i];
        if (!shares[i])
        {
            e.shared = Eigen::MatrixXd::Zero(9, g);
            continue;
        }
        const PlaneBlocks& b = blocks[i];
        const Matrix9d P = Matrix9d::Identity() - e.h * e.h.transpose();
        e.shared = P * b.B * R;
        const Eigen::Matrix<double, 9, 3> PL = P * b.L;
        e.covariance = e.shared * e.shared.transpose() + PL * b.Dinv * PL.transpose();
    }
}

/* The same linearization, the planes' information weighted by w_j = 1 / inflation_j as (8) was.
Plane i's DLT is off its truth by e_i ~ N(0, F_i^+); its misfit to the fitted model is, to first
order, r_i = Q_i e_i - B_i dtheta_g with Q_i = I - L_i D_i^-1 L_i^T F_i (the plane's own
unknowns eliminated; Q_i G_i = B_i) and the motion dtheta_g = S_w^-1 sum_j w_j B_j^T F_j e_j,
S_w = sum_j w_j S_j. So

  cov(r_i) = Q_i F_i^+ Q_i^T - w_i (Q_i P_i B_i S_w^-1 B_i^T + its transpose)
             + B_i S_w^-1 (sum_j w_j^2 S_j) S_w^-1 B_i^T,   P_i = F_i^+ F_i,

and r_i^T F_i r_i (planeConsistency to first order) is sum_k lambda_k chi^2_1 with lambda the
eigenvalues of R_i^T cov(r_i) R_i, F_i = R_i R_i^T. With equal weights its 5 nonzero lambda
are at most 1 (the plane pulls the motion towards itself); a plane weighted down is predicted
by the others, and the motion's own error adds to its misfit. Satterthwaite's match of the first
two moments: g chi^2_h, g = sum lambda^2 / sum lambda, h = (sum lambda)^2 / sum lambda^2. */
std::vector<ConsistencyReference> consistencyReferences(const std::vector<PlaneDlt>& dlts,
                                                        const Frame& f,
                                                        const std::vector<double>& sigmas,
                                                        const SharedMotion& motion,
                                                        const std::vector<Vector9d>& h,
                                                        const std::vector<double>& inflation)
{
    const int n = (int)dlts.size();
    const MotionLinearization lin(motion);
    std::vector<PlaneBlocks> blocks(n);
    Eigen::MatrixXd Sw = Eigen::MatrixXd::Zero(lin.g, lin.g), T = Sw;
    for (int i = 0; i < n; i++)
    {
        blocks[i] = lin.blocks(dlts[i], f, h[i], sigmas[i]);
        Sw += blocks[i].S / inflation[i];
        T += blocks[i].S / (inflation[i] * inflation[i]);
    }
    const Eigen::MatrixXd SwInv = pseudoInverse(Sw);
    const Eigen::MatrixXd motionError = SwInv * T * SwInv;
    std::vector<ConsistencyReference> refs(n);
    for (int i = 0; i < n; i++)
    {
        const PlaneBlocks& b = blocks[i];
        const Matrix9d Finv = pseudoInverse(b.F);
        const Matrix9d Q = Matrix9d::Identity() - b.L * b.Dinv * b.L.transpose() * b.F;
        const Eigen::MatrixXd cross = Q * (Finv * b.F) * b.B * SwInv * b.B.transpose();
        const Matrix9d C = Q * Finv * Q.transpose() - (cross + cross.transpose()) / inflation[i] +
                           b.B * motionError * b.B.transpose();
        // F_i = R R^T from its eigen-decomposition; the quadratic form's eigenvalues are those
        // of R^T C R.
        const Eigen::SelfAdjointEigenSolver<Matrix9d> eigF(0.5 * (b.F + b.F.transpose()));
        const Matrix9d R = eigF.eigenvectors() *
                           eigF.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
        const Matrix9d W = R.transpose() * C * R;
        const Vector9d l =
            Eigen::SelfAdjointEigenSolver<Matrix9d>(0.5 * (W + W.transpose())).eigenvalues()
                .cwiseMax(0.0);
        const double s1 = l.sum(), s2 = l.squaredNorm();
        if (s1 > 0 && s2 > 0)
        {
            refs[i].scale = s2 / s1;
            refs[i].dof = s1 * s1 / s2;
        }
    }
    return refs;
}

}}} // namespace cv::multihomography::detail
