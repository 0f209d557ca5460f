// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The Core problem (8) of Chen & Suter 2009 solved by alternation (Sect. 4.1, (10)).

#include "precomp.hpp"
#include "subspace/core_objective.hpp"

#include <Eigen/Cholesky>

namespace cv { namespace multihomography { namespace detail {

// Each step below is the weighted least-squares problem (10) for one factor of (8).
static void stepT(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                  CoreModel& m)
{
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < h.size(); i++)
    {
        const Matrix93d K = planeBasis(m.v[i]);
        const Eigen::Matrix<double, 3, 9> KtW = K.transpose() * w[i].W;
        N += KtW * K;
        b += KtW * (h[i] - m.u * m.d[i]);
    }
    m.t = N.ldlt().solve(b);
}

static void stepV(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                  CoreModel& m)
{
    const Matrix93d Ut = translationBasis(m.t);
    for (size_t i = 0; i < h.size(); i++)
    {
        const Eigen::Matrix<double, 3, 9> UtW = Ut.transpose() * w[i].W;
        m.v[i] = (UtW * Ut).ldlt().solve(UtW * (h[i] - m.u * m.d[i]));
    }
}

static void stepU(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                  CoreModel& m)
{
    const Matrix93d Ut = translationBasis(m.t);
    Matrix9d N = Matrix9d::Zero();
    Vector9d b = Vector9d::Zero();
    for (size_t i = 0; i < h.size(); i++)
    {
        N += m.d[i] * m.d[i] * w[i].W;
        b += m.d[i] * (w[i].W * (h[i] - Ut * m.v[i]));
    }
    m.u = N.ldlt().solve(b);
}

static void stepD(const std::vector<Vector9d>& h, const std::vector<ColumnWeight>& w,
                  CoreModel& m)
{
    const Matrix93d Ut = translationBasis(m.t);
    for (size_t i = 0; i < h.size(); i++)
    {
        const Vector9d Wu = w[i].W * m.u;
        const double denom = m.u.dot(Wu);
        if (denom > 0)
            m.d[i] = Wu.dot(h[i] - Ut * m.v[i]) / denom;
    }
}

CoreSolution solveCoreAlternation(const std::vector<Vector9d>& h,
                                  const std::vector<ColumnWeight>& w, const CoreModel& start,
                                  int maxIterations, double epsilon)
{
    CoreSolution s = startingSolution(h, w, start);
    while (s.iterations < maxIterations)
    {
        CoreModel next = s.model;
        stepT(h, w, next);
        stepV(h, w, next);
        stepU(h, w, next);
        stepD(h, w, next);
        normalizeGauge(next);
        const double objective = coreObjective(h, w, next);
        s.iterations++;
        if (!std::isfinite(objective))
            break;
        const double change = s.objective - objective;
        s.model = next;
        s.objective = objective;
        if (std::abs(change) < epsilon)
        {
            s.converged = true;
            break;
        }
    }
    return s;
}

}}} // namespace cv::multihomography::detail
