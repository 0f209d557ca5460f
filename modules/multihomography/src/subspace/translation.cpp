// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// t from >= 3 homographies (Chen & Suter 2009, Sect. 3.2.1: M, its null space, S), from two
// (their homology) and from the epipole.

#include "precomp.hpp"
#include "subspace/translation.hpp"
#include "subspace/dlt.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <numeric>

namespace cv { namespace multihomography { namespace detail {

// Indices (r, s) of l_r l_s in L = (lx^2, ly^2, lz^2, lx ly, lx lz, ly lz).
static const int kQuadR[6] = {0, 1, 2, 0, 0, 1};
static const int kQuadS[6] = {0, 1, 2, 1, 2, 2};
// Cross-product components a_p b_q - a_q b_p in the row order of Appendix A.
static const int kCrossP[3] = {0, 0, 1};
static const int kCrossQ[3] = {1, 2, 2};

Eigen::Matrix<double, 3, 6> pairMatrix(const Eigen::Matrix3d& Hi, const Eigen::Matrix3d& Hj)
{
    // a_p = sum_r Hi(r, p) l_r, b_q = sum_s Hj(s, q) l_s; the coefficient of l_r l_s in
    // a_p b_q - a_q b_p, symmetrized over (r, s).
    Eigen::Matrix<double, 3, 6> M;
    for (int row = 0; row < 3; row++)
    {
        const int p = kCrossP[row], q = kCrossQ[row];
        for (int col = 0; col < 6; col++)
        {
            const int r = kQuadR[col], s = kQuadS[col];
            double v = Hi(r, p) * Hj(s, q) - Hi(r, q) * Hj(s, p);
            if (r != s)
                v += Hi(s, p) * Hj(r, q) - Hi(s, q) * Hj(r, p);
            M(row, col) = v;
        }
    }
    return M;
}

std::vector<std::pair<int, int> > selectPairs(const std::vector<Matrix9d>& covariances,
                                              int maxPlanes)
{
    const int n = (int)covariances.size();
    std::vector<int> planes(n);
    std::iota(planes.begin(), planes.end(), 0);
    if (n > maxPlanes)
    {
        std::stable_sort(planes.begin(), planes.end(), [&](int a, int b) {
            return covariances[a].trace() < covariances[b].trace();
        });
        planes.resize(maxPlanes);
        std::sort(planes.begin(), planes.end());
    }
    std::vector<std::pair<int, int> > pairs;
    for (size_t a = 0; a < planes.size(); a++)
        for (size_t b = a + 1; b < planes.size(); b++)
            pairs.push_back(std::make_pair(planes[a], planes[b]));
    return pairs;
}

Eigen::MatrixXd buildM(const std::vector<Vector9d>& h,
                       const std::vector<std::pair<int, int> >& pairs)
{
    Eigen::MatrixXd M(3 * pairs.size(), 6);
    for (size_t k = 0; k < pairs.size(); k++)
        M.block<3, 6>(3 * k, 0) =
            pairMatrix(unvecRowMajor(h[pairs[k].first]), unvecRowMajor(h[pairs[k].second]));
    return M;
}

Eigen::Matrix<double, 3, 9> buildS(const Eigen::Matrix<double, 6, 3>& N)
{
    Eigen::Matrix<double, 3, 9> S;
    for (int i = 0; i < 3; i++)
    {
        const Eigen::Matrix<double, 6, 1> n = N.col(i);
        S.block<3, 3>(0, 3 * i) << n[0], n[3], n[4],
                                   n[3], n[1], n[5],
                                   n[4], n[5], n[2];
    }
    return S;
}

TranslationEstimate translationFromHomographies(const std::vector<Vector9d>& h,
                                                const std::vector<Matrix9d>& covariances,
                                                int maxPlanes)
{
    CV_Assert(h.size() >= 3 && h.size() == covariances.size() && maxPlanes >= 3);
    const Eigen::MatrixXd M = buildM(h, selectPairs(covariances, maxPlanes));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svdM(M, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 6, 3> N = svdM.matrixV().rightCols(3);
    const Eigen::VectorXd sv = svdM.singularValues();
    Eigen::JacobiSVD<Eigen::Matrix<double, 3, 9> > svdS(buildS(N), Eigen::ComputeFullU);
    TranslationEstimate out;
    out.t = svdS.matrixU().col(2);
    const Eigen::Vector3d sS = svdS.singularValues();
    // Rank 3 for M (Appendix B) and rank 2 for S (Appendix C) need non-parallel planes.
    const double tol = 1e-3;
    out.wellConditioned = sv.size() >= 3 && sv[0] > 0 && sv[2] > tol * sv[0] &&
                          sS[0] > 0 && sS[1] > tol * sS[0];
    return out;
}

bool translationFromHomology(const Vector9d& h1, const Vector9d& h2, Eigen::Vector3d& t)
{
    const Eigen::Matrix3d H1 = unvecRowMajor(h1), H2 = unvecRowMajor(h2);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(H1);
    if (!lu.isInvertible())
        return false;
    const Eigen::Matrix3d G = H2 * lu.inverse();
    const Eigen::Vector3cd lambda = Eigen::EigenSolver<Eigen::Matrix3d>(G, false).eigenvalues();
    int a = 0, b = 1;
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (std::abs(lambda[i] - lambda[j]) < std::abs(lambda[a] - lambda[b]))
                a = i, b = j;
    const double mu = 0.5 * (lambda[a].real() + lambda[b].real());
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(G - mu * Eigen::Matrix3d::Identity(),
                                          Eigen::ComputeFullU);
    const Eigen::Vector3d s = svd.singularValues();
    if (!(s[0] > 1e-12 * G.norm()))
        return false;
    t = svd.matrixU().col(0);
    return true;
}

bool translationFromInitial(const std::vector<Vector9d>& h,
                            const std::vector<Matrix9d>& covariances, Eigen::Vector3d& t)
{
    CV_Assert(h.size() >= 2 && h.size() == covariances.size());
    if (h.size() == 2)
        return translationFromHomology(h[0], h[1], t);
    t = translationFromHomographies(h, covariances).t;
    return true;
}

bool epipoleFromFundamental(const PlanePoints& all, Eigen::Vector3d& t)
{
    const int total = all.size();
    if (total < 8)
        return false;
    // x'^T F x = 0, f row-major.
    Eigen::MatrixXd A(total, 9);
    for (int j = 0; j < total; j++)
        for (int r = 0; r < 3; r++)
            A.block<1, 3>(j, 3 * r) = (r < 2 ? all.dst(r, j) : 1.0) *
                                      all.src.col(j).homogeneous().transpose();
    // f: the least right singular vector; its conditioning is s_7 / s_0 (0 when s_0 = 0).
    const NullVector null = leastRightSingularVector(A);
    if (!(null.conditioning >= 1e-8))
        return false;
    const Vector9d f = null.x;
    const Eigen::Matrix3d F = unvecRowMajor(f);
    // The left null vector of F is the epipole of view 2; it is also the left null vector of
    // its rank-2 projection.
    Eigen::JacobiSVD<Eigen::Matrix3d> svdF(F, Eigen::ComputeFullU);
    t = svdF.matrixU().col(2);
    return true;
}

}}} // namespace cv::multihomography::detail
