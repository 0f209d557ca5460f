// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// t from >= 3 homographies (Chen & Suter 2009, Sect. 3.2.1: M, its null space, S), from two
// (their homology) and from the epipole.

#ifndef OPENCV_MULTIHOMOGRAPHY_TRANSLATION_HPP
#define OPENCV_MULTIHOMOGRAPHY_TRANSLATION_HPP

#include "types.hpp"
#include <Eigen/Core>
#include <utility>

namespace cv { namespace multihomography { namespace detail {

/** The 3 x 6 block M_ij of Appendix A. For l orthogonal to t, l^T H_i ~ l^T H_j (21), so
\f$(H_i^T l) \times (H_j^T l) = M_{ij} L = 0\f$ (22) with
\f$L = (l_x^2, l_y^2, l_z^2, l_x l_y, l_x l_z, l_y l_z)^T\f$. The rows are the cross-product
components (a_1 b_2 - a_2 b_1, a_1 b_3 - a_3 b_1, a_2 b_3 - a_3 b_2) of a = H_i^T l,
b = H_j^T l, in the order of Appendix A. M_ij is bilinear in (h_i, h_j). */
Eigen::Matrix<double, 3, 6> pairMatrix(const Eigen::Matrix3d& Hi, const Eigen::Matrix3d& Hj);

//! Pairs (i, j), i < j, stacked into M (4). All pairs when there are at most `maxPlanes`
//! homographies; otherwise all pairs of the `maxPlanes` planes with the smallest relative
//! covariance (trace of C_i): M has 3 C(n,2) rows, so its size is bounded this way.
std::vector<std::pair<int, int> > selectPairs(const std::vector<Matrix9d>& covariances,
                                              int maxPlanes);

//! M (4) from the pairs.
Eigen::MatrixXd buildM(const std::vector<Vector9d>& h,
                       const std::vector<std::pair<int, int> >& pairs);

//! S (5): the three null vectors of M arranged as symmetric 3x3 matrices (6), side by side.
Eigen::Matrix<double, 3, 9> buildS(const Eigen::Matrix<double, 6, 3>& N);

struct TranslationEstimate
{
    Eigen::Vector3d t;     //!< unit norm
    bool wellConditioned;  //!< rank-3 structure of M and rank-2 structure of S both found
};

/** t from >= 3 homographies (Sect. 3.2.1): M (4), its null space (the right singular vectors
of its three least singular values), S (5) and its left null vector (Appendix C). M is built from
the pairs of selectPairs(covariances, maxPlanes); the covariances only choose the planes. This t
only starts (8): from 3 planes it is a worse start than from 5 or all, but the final estimate is
not worse and (8) is 4x faster at 5 planes (test_translation_pairs.cpp). The paper's
C_M-weighted null space (Appendix E) was measured and not kept: it moved SUBSPACE's errors by
0.2 % or less on balance, in both directions, and cost 30 % of its time (doc/method.md, step 4). */
const int kMaxPlanesInM = 3;
TranslationEstimate translationFromHomographies(const std::vector<Vector9d>& h,
                                                const std::vector<Matrix9d>& covariances,
                                                int maxPlanes = kMaxPlanesInM);

/** t from two homographies: \f$G = H_2 H_1^{-1} \propto I + t w^T\f$ (a planar homology,
\f$w^T = (v_2 - v_1)^T (A + t v_1^T)^{-1}\f$), so \f$G - \mu I\f$ is of rank one, its columns
along t, for \f$\mu\f$ the double eigenvalue of G. \f$\mu\f$ is the mean real part of the two
closest eigenvalues and t the left singular vector of \f$G - \mu I\f$ of its largest singular
value. Exact for noise-free homographies. Returns false when H_1 is singular or G is a multiple of
the identity to working precision (the two planes coincide). */
bool translationFromHomology(const Vector9d& h1, const Vector9d& h2, Eigen::Vector3d& t);

/** t from the caller's homographies (REFINE_HOMOGRAPHIES_START_INITIAL and INIT_INITIAL), exact
for the true ones: translationFromHomographies for n >= 3 (the covariances only rank the planes
for M), translationFromHomology for n = 2. False when n = 2 and the homology has no t. */
bool translationFromInitial(const std::vector<Vector9d>& h,
                            const std::vector<Matrix9d>& covariances, Eigen::Vector3d& t);

/** The epipole in view 2, t ~ e' with e'^T F = 0, from the fundamental matrix F of all
correspondences by the 8-point algorithm with rank-2 enforcement (points already jointly
normalized, so this is the normalized 8-point algorithm). Returns false with fewer than 8 points
or when the 8-point system has more than a one-dimensional null space. */
bool epipoleFromFundamental(const PlanePoints& all, Eigen::Vector3d& t);

}}} // namespace cv::multihomography::detail

#endif
