// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Plane plus parallax (Hartley & Zisserman, Sect. 13.3): outliers of the labelling put back on
// a plane by the shared epipolar geometry.

#include "precomp.hpp"
#include "discovery/plane_parallax.hpp"
#include "discovery/plane_proposals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cv { namespace multihomography { namespace detail {

// Distance of x' from the line through e' and H x (both homogeneous); +inf when undefined.
static double epipolarDistance(const Eigen::Vector3d& e, const Eigen::Vector3d& Hx,
                               const Eigen::Vector2d& xp)
{
    const Eigen::Vector3d l = e.cross(Hx);
    const double n = l.head<2>().norm();
    const double d = std::abs(l.dot(xp.homogeneous())) / n;
    return n > 0 && std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

bool epipoleFromParallax(const PlanePoints& all, const Eigen::Matrix3d& H, double threshold,
                         Eigen::Vector3d& epipole)
{
    const Eigen::Matrix3d Hinv = H.inverse();
    std::vector<int> off;
    for (int j = 0; j < all.size(); j++)
    {
        const double d = std::sqrt(0.5 * symmetricTransfer2(H, Hinv, all.src.col(j),
                                                            all.dst.col(j)));
        if (d > threshold && d < 4 * threshold)
            off.push_back(j);
    }
    const int m = (int)off.size();
    if (m < 8)
        return false;
    std::vector<Eigen::Vector3d> Hx(m), lines(m);
    for (int a = 0; a < m; a++)
    {
        Hx[a] = H * all.src.col(off[a]).homogeneous();
        lines[a] = all.dst.col(off[a]).homogeneous().cross(Hx[a]);
    }
    // Every pair when few, else a fixed pseudo-random subset of 2000 pairs.
    const long long pairs = (long long)m * (m - 1) / 2;
    const int tries = (int)std::min<long long>(pairs, 2000);
    uint64_t state = 0x9E3779B97F4A7C15ULL;
    int bestSupport = 0;
    for (int t = 0; t < tries; t++)
    {
        int a, b;
        if (pairs <= 2000)
        {
            // The t-th pair (a < b) in lexicographic order.
            a = 0;
            long long r = t;
            while (r >= m - 1 - a)
            {
                r -= m - 1 - a;
                a++;
            }
            b = a + 1 + (int)r;
        }
        else
        {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            a = (int)((state >> 33) % (uint64_t)m);
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            b = (int)((state >> 33) % (uint64_t)(m - 1));
            b += b >= a;
        }
        const Eigen::Vector3d e = lines[a].cross(lines[b]);
        if (!(e.norm() > 0))
            continue;
        int support = 0;
        for (int c = 0; c < m; c++)
            support += epipolarDistance(e, Hx[c], all.dst.col(off[c])) < 0.5 * threshold;
        if (support > bestSupport)
        {
            bestSupport = support;
            epipole = e.normalized();
        }
    }
    return bestSupport >= 8;
}

int assignByEpipolarGeometry(const LabellingProblem& P, const Eigen::Vector3d& epipole,
                             PlaneLabelling& L)
{
    const PlanePoints& all = P.all;
    const double threshold = P.threshold;
    const int n = all.size(), K = (int)L.H.size(), k = P.k;
    if (K == 0 || k == 0)
        return 0;
    const std::vector<int>& nn = P.neighbours;
    std::vector<Eigen::Matrix3d> Hinv(K);
    for (int p = 0; p < K; p++)
        Hinv[p] = L.H[p].inverse();
    std::vector<int> next = L.labels;
    int moved = 0;
    for (int j = 0; j < n; j++)
    {
        if (L.labels[j] >= 0)
            continue;
        const Eigen::Vector2d x = all.src.col(j), xp = all.dst.col(j);
        double best = 3 * threshold;
        for (int p = 0; p < K; p++)
        {
            const double d = std::sqrt(0.5 * symmetricTransfer2(L.H[p], Hinv[p], x, xp));
            if (!(d < best) ||
                !(epipolarDistance(epipole, L.H[p] * x.homogeneous(), xp) < 0.5 * threshold))
                continue;
            int same = 0;
            for (int m = 0; m < k; m++)
                same += L.labels[nn[(size_t)j * k + m]] == p;
            if (2 * same > k)
            {
                best = d;
                next[j] = p;
            }
        }
        moved += next[j] >= 0;
    }
    L.labels.swap(next);
    return moved;
}

}}} // namespace cv::multihomography::detail
