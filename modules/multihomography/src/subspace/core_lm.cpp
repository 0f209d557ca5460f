// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The Core problem (8) of Chen & Suter 2009 solved by Levenberg-Marquardt on its normal
// equations, the per-plane unknowns eliminated.

#include "precomp.hpp"
#include "subspace/core_objective.hpp"

#include <Eigen/Cholesky>

namespace cv { namespace multihomography { namespace detail {

typedef Eigen::Matrix<double, 12, 12> Matrix12d;
typedef Eigen::Matrix<double, 12, 1> Vector12d;
typedef Eigen::Matrix<double, 12, 4> Matrix124d;
typedef Eigen::Matrix<double, 9, 12> Matrix912d;

namespace {

// Normal equations of (8) linearized at a model, split into the global unknowns g = (u, t)
// and the per-plane unknowns p_i = (d_i, v_i). Column i of the model moves by
// E_g,i dg + E_p,i dp_i with E_g,i = [d_i I_9, I_3 kron v_i] and E_p,i = [u, U_t].
struct NormalEquations
{
    Matrix12d Agg;
    Vector12d bg;
    std::vector<Matrix124d> Agp;
    std::vector<Eigen::Matrix4d> App;
    std::vector<Eigen::Vector4d> bp;
    std::vector<Eigen::Matrix<double, 4, 13> > local;  // dampedStep's A_i^-1 [Agp_i^T, bp_i]
};

// Into `ne`, whose storage is reused from one iteration to the next.
void linearize(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
               const CoreModel& m, NormalEquations& ne)
{
    const size_t n = h.size();
    const Eigen::Vector3d& t = m.t;
    ne.Agg.setZero();
    ne.bg.setZero();
    ne.Agp.resize(n);
    ne.App.resize(n);
    ne.bp.resize(n);
    ne.local.resize(n);
    for (size_t i = 0; i < n; i++)
    {
        // With K = I_3 kron v_i (planeBasis) and U_t = t kron I_3 (translationBasis), the
        // products with E_g,i = [d_i I_9, K] and E_p,i = [u, U_t] reduce to sums of 3-blocks:
        // (K^T y)_r = v_i . y_(3r..3r+2) and U_t^T y = sum_r t_r y_(3r..3r+2).
        const Matrix9d& W = w[i].W;
        const Eigen::Vector3d& v = m.v[i];
        const double d = m.d[i];
        auto Kt = [&](const Vector9d& y) {
            return Eigen::Vector3d(v.dot(y.segment<3>(0)), v.dot(y.segment<3>(3)),
                                   v.dot(y.segment<3>(6)));
        };
        auto Utt = [&](const Vector9d& y) -> Eigen::Vector3d {
            return t[0] * y.segment<3>(0) + t[1] * y.segment<3>(3) + t[2] * y.segment<3>(6);
        };
        Matrix93d WK, WUt;
        for (int r = 0; r < 3; r++)
        {
            WK.col(r) = W.middleCols<3>(3 * r) * v;
            WUt.col(r) = t[0] * W.col(r) + t[1] * W.col(3 + r) + t[2] * W.col(6 + r);
        }
        const Vector9d res = h[i] - modelColumn(m, (int)i);
        const Vector9d Wu = W.lazyProduct(m.u), Wr = W.lazyProduct(res);
        ne.Agg.topLeftCorner<9, 9>() += d * d * W;
        ne.Agg.block<9, 3>(0, 9) += d * WK;
        ne.Agg.block<3, 9>(9, 0) += d * WK.transpose();
        for (int r = 0; r < 3; r++)
            ne.Agg.block<3, 1>(9, 9 + r) += Kt(WK.col(r));
        ne.bg.head<9>() += d * Wr;
        ne.bg.tail<3>() += Kt(Wr);
        Matrix124d& Agp = ne.Agp[i];
        Agp.block<9, 1>(0, 0) = d * Wu;
        Agp.block<9, 3>(0, 1) = d * WUt;
        Agp.block<3, 1>(9, 0) = Kt(Wu);
        Eigen::Matrix4d& App = ne.App[i];
        App(0, 0) = m.u.dot(Wu);
        const Eigen::Vector3d UtWu = Utt(Wu);
        App.block<3, 1>(1, 0) = UtWu;
        App.block<1, 3>(0, 1) = UtWu.transpose();
        for (int c = 0; c < 3; c++)
        {
            Agp.block<3, 1>(9, 1 + c) = Kt(WUt.col(c));
            App.block<3, 1>(1, 1 + c) = Utt(WUt.col(c));
        }
        ne.bp[i] << m.u.dot(Wr), Utt(Wr);
    }
}

// Rows of the gauge constraints on dg: u^T du = 0, t^T dt = 0, U_t^T du = 0.
Eigen::Matrix<double, 5, 12> gaugeRows(const CoreModel& m)
{
    Eigen::Matrix<double, 5, 12> G = Eigen::Matrix<double, 5, 12>::Zero();
    G.block<1, 9>(0, 0) = m.u.transpose();
    G.block<1, 3>(1, 9) = m.t.transpose();
    G.block<3, 9>(2, 0) = translationBasis(m.t).transpose();
    return G;
}

// Solves A X = B in place by Cholesky, A symmetric; false, with B untouched, when a pivot is not
// positive (the callers then solve B by LDLT). At these sizes (4 and 12) the plain loops are
// several times cheaper than Eigen's blocked LLT.
template <int K, int C>
bool choleskySolve(Eigen::Matrix<double, K, K> A, Eigen::Matrix<double, K, C>& B)
{
    for (int j = 0; j < K; j++)
    {
        double d = A(j, j);
        for (int k = 0; k < j; k++)
            d -= A(j, k) * A(j, k);
        if (!(d > 0))
            return false;
        d = std::sqrt(d);
        A(j, j) = d;
        for (int i = j + 1; i < K; i++)
        {
            double v = A(i, j);
            for (int k = 0; k < j; k++)
                v -= A(i, k) * A(j, k);
            A(i, j) = v / d;
        }
    }
    for (int c = 0; c < C; c++)
    {
        for (int i = 0; i < K; i++)
        {
            double v = B(i, c);
            for (int k = 0; k < i; k++)
                v -= A(i, k) * B(k, c);
            B(i, c) = v / A(i, i);
        }
        for (int i = K - 1; i >= 0; i--)
        {
            double v = B(i, c);
            for (int k = i + 1; k < K; k++)
                v -= A(k, i) * B(k, c);
            B(i, c) = v / A(i, i);
        }
    }
    return true;
}

// The damped step, with the per-plane unknowns eliminated (Schur complement on g), into `next`
// (storage reused). Returns the decrease of (8) that its Gauss-Newton model predicts,
// delta^T b + lambda delta^T diag(A) delta for (A + lambda diag(A)) delta = b.
double dampedStep(NormalEquations& ne, const CoreModel& m, double lambda, CoreModel& next)
{
    const size_t n = ne.App.size();
    const Eigen::Matrix<double, 5, 12> G = gaugeRows(m);
    Matrix12d S = ne.Agg;
    S.diagonal() += lambda * ne.Agg.diagonal();
    // Adding rho G^T G leaves the solution in the directions the objective sees unchanged and
    // selects the step with G dg = 0 among those that differ by a gauge motion.
    const double rho = std::max(ne.Agg.trace() / 12.0, 1e-300);
    S += rho * G.transpose().lazyProduct(G);
    Vector12d rhs = ne.bg;
    // Each damped block is positive definite, by 1e-12 of its trace at least (a plane whose d_i
    // or v_i the objective does not see): far above rounding. S is positive definite too (a
    // Schur complement of the damped normal equations): LDLT only when rounding makes its
    // Cholesky fail.
    for (size_t i = 0; i < n; i++)
    {
        Eigen::Matrix4d A = ne.App[i];
        A.diagonal() += lambda * ne.App[i].diagonal();
        A.diagonal().array() += 1e-12 * std::max(ne.App[i].trace(), 1e-300);
        Eigen::Matrix<double, 4, 13>& X = ne.local[i];
        X << ne.Agp[i].transpose(), ne.bp[i];
        if (!choleskySolve(A, X))
            X = A.ldlt().solve(X);
        S.noalias() -= ne.Agp[i].lazyProduct(X.leftCols<12>());
        rhs.noalias() -= ne.Agp[i].lazyProduct(X.col(12));
    }
    Vector12d dg = rhs;
    if (!choleskySolve(S, dg))
        dg = S.ldlt().solve(dg);
    next = m;
    next.u += dg.head<9>();
    next.t += dg.tail<3>();
    double predicted = dg.dot(ne.bg) + lambda * dg.dot(ne.Agg.diagonal().cwiseProduct(dg));
    for (size_t i = 0; i < n; i++)
    {
        const Eigen::Vector4d dp = ne.local[i].col(12) - ne.local[i].leftCols<12>() * dg;
        next.d[i] += dp[0];
        next.v[i] += dp.tail<3>();
        predicted += dp.dot(ne.bp[i]) + lambda * dp.dot(ne.App[i].diagonal().cwiseProduct(dp));
    }
    normalizeGauge(next);
    return predicted;
}

// Each plane's (d_i, v_i) at its weighted least-squares optimum given (u, t): the columns are
// linear in them, r_i = h_i - E_p,i p_i, so p_i = (E_p,i^T W_i E_p,i)^-1 E_p,i^T W_i h_i.
void optimalPlaneUnknowns(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                          CoreModel& m)
{
    Eigen::Matrix<double, 9, 4> E;
    E.col(0) = m.u;
    E.rightCols<3>() = translationBasis(m.t);
    for (size_t i = 0; i < h.size(); i++)
    {
        const Eigen::Matrix<double, 9, 4> WE = w[i].W.lazyProduct(E);
        Eigen::Matrix4d A = E.transpose().lazyProduct(WE);
        Eigen::Matrix<double, 4, 1> p = WE.transpose() * h[i];
        A.diagonal().array() += 1e-12 * std::max(A.trace(), 1e-300);
        if (!choleskySolve(A, p))
            p = A.ldlt().solve(p);
        m.d[i] = p[0];
        m.v[i] = p.tail<3>();
    }
}

} // namespace

Eigen::VectorXd coreGradient(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                             const CoreModel& m)
{
    NormalEquations ne;
    linearize(h, w, m, ne);
    const size_t n = h.size();
    Eigen::VectorXd g(12 + 4 * n);
    g.head<12>() = -2 * ne.bg;
    for (size_t i = 0; i < n; i++)
        g.segment<4>(12 + 4 * i) = -2 * ne.bp[i];
    return g;
}

CoreSolution solveCoreLM(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                         const CoreModel& start, int maxIterations, double epsilon)
{
    CoreSolution s = startingSolution(h, w, start);
    // The damping follows the gain ratio of each step, the decrease of (8) over the decrease of
    // its Gauss-Newton model (Nielsen's update, as in Ceres and in Madsen, Nielsen & Tingleff's
    // notes): a step that does what the model predicts lowers lambda by up to 3, a rejected one
    // raises it by 2, 4, 8, ... The fixed factors 0.1 and 10 made lambda oscillate on scenes
    // where full steps overshoot, thousands of evaluations to converge (doc/method.md, step 6).
    double lambda = 1e-4, nu = 2;
    NormalEquations ne;
    linearize(h, w, s.model, ne);
    CoreModel next;
    while (s.iterations < maxIterations)
    {
        const double predicted = dampedStep(ne, s.model, lambda, next);
        // Variable projection: (d_i, v_i) at their optimum given the step's (u, t). (8) is then
        // no higher than after the joint step, and the iteration follows the objective reduced
        // to (u, t), whose Gauss-Newton model is the joint one with (d_i, v_i) eliminated at
        // that optimum.
        optimalPlaneUnknowns(h, w, next);
        const double objective = coreObjective(h, w, next);
        s.iterations++;
        if (std::isfinite(objective) && objective <= s.objective)
        {
            const double change = s.objective - objective;
            const double f = 2 * (predicted > 0 ? change / predicted : 1) - 1;
            s.model = next;
            s.objective = objective;
            lambda = std::max(lambda * std::max(1.0 / 3, 1 - f * f * f), 1e-15);
            nu = 2;
            if (change < epsilon)
            {
                s.converged = true;
                break;
            }
            linearize(h, w, s.model, ne);
        }
        else
        {
            lambda *= nu;
            nu *= 2;
            // No decrease even with a vanishing step: a minimum to machine precision.
            if (lambda > 1e12)
            {
                s.converged = true;
                break;
            }
        }
    }
    return s;
}

}}} // namespace cv::multihomography::detail
