// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Plane proposals for findMultipleHomographies: homographies of 4 spatially close matches.

#include "precomp.hpp"
#include "discovery/plane_proposals.hpp"
#include "subspace/dlt.hpp"
#include "subspace/normalization.hpp"

#include <algorithm>
#include <cmath>

namespace cv { namespace multihomography { namespace detail {

std::vector<int> nearestNeighbours(const Eigen::Matrix2Xd& x, int k)
{
    const int n = (int)x.cols();
    k = std::min(k, n - 1);
    std::vector<int> out((size_t)std::max(n, 0) * std::max(k, 0));
    if (k <= 0)
        return out;
    // Coordinates so large that the extent or a squared distance overflows are scaled first:
    // the neighbours do not change with a uniform scale.
    const double largest = x.cwiseAbs().maxCoeff();
    if (largest > 1e150)
        return nearestNeighbours(x / largest, k);
    // Grid of about k points per cell over the bounding box.
    const Eigen::Vector2d lo = x.rowwise().minCoeff(), hi = x.rowwise().maxCoeff();
    const Eigen::Vector2d extent = (hi - lo).cwiseMax(1e-12);
    const double cell = std::max(std::sqrt(extent[0] * extent[1] * k / n),
                                 std::max(extent[0], extent[1]) / 1024);
    const int gx = std::max(1, std::min(1024, (int)(extent[0] / cell) + 1));
    const int gy = std::max(1, std::min(1024, (int)(extent[1] / cell) + 1));
    auto cellOf = [&](int j, int axis, int g) {
        return std::min(g - 1, (int)((x(axis, j) - lo[axis]) / extent[axis] * g));
    };
    std::vector<std::vector<int> > grid((size_t)gx * gy);
    for (int j = 0; j < n; j++)
        grid[(size_t)cellOf(j, 1, gy) * gx + cellOf(j, 0, gx)].push_back(j);
    const double cw = extent[0] / gx, ch = extent[1] / gy;

    std::vector<std::pair<double, int> > cand;
    for (int j = 0; j < n; j++)
    {
        const int cx = cellOf(j, 0, gx), cy = cellOf(j, 1, gy);
        cand.clear();
        // Rings of cells until k candidates are found and the ring lies beyond the k-th.
        const auto visit = [&](int xx, int yy) {
            for (int m : grid[(size_t)yy * gx + xx])
                if (m != j)
                    cand.push_back(std::make_pair((x.col(m) - x.col(j)).squaredNorm(), m));
        };
        for (int r = 0;; r++)
        {
            // The cells of ring r inside the grid only: O(gx + gy) per ring at most, also for a
            // long thin grid (degenerate coordinates).
            const int x0 = std::max(0, cx - r), x1 = std::min(gx - 1, cx + r);
            const int y0 = std::max(0, cy - r), y1 = std::min(gy - 1, cy + r);
            for (int yy = y0; yy <= y1; yy++)
            {
                if (yy == cy - r || yy == cy + r)
                    for (int xx = x0; xx <= x1; xx++)
                        visit(xx, yy);
                else
                {
                    if (cx - r >= 0)
                        visit(cx - r, yy);
                    if (r > 0 && cx + r < gx)
                        visit(cx + r, yy);
                }
            }
            const bool covered = r >= std::max(gx, gy);
            if ((int)cand.size() >= k || covered)
            {
                std::nth_element(cand.begin(), cand.begin() + (k - 1), cand.end());
                const double reach = r * std::min(cw, ch);
                if (covered || cand[k - 1].first <= reach * reach)
                    break;
            }
        }
        std::partial_sort(cand.begin(), cand.begin() + k, cand.end());
        for (int m = 0; m < k; m++)
            out[(size_t)j * k + m] = cand[m].second;
    }
    return out;
}

PlanePoints selectMatches(const PlanePoints& all, const std::vector<int>& idx)
{
    PlanePoints p;
    p.src.resize(2, idx.size());
    p.dst.resize(2, idx.size());
    for (size_t m = 0; m < idx.size(); m++)
    {
        p.src.col(m) = all.src.col(idx[m]);
        p.dst.col(m) = all.dst.col(idx[m]);
    }
    return p;
}

bool fitHomography(const PlanePoints& all, const std::vector<int>& idx, Eigen::Matrix3d& H)
{
    if (idx.size() < 4)
        return false;
    const std::vector<PlanePoints> one(1, selectMatches(all, idx));
    Eigen::Matrix3d T, Tp;
    if (!jointNormalization(one, T, Tp))
        return false;
    const PlanePoints normalized = normalizePlanes(one, T, Tp)[0];
    const DltResult dlt = estimateDlt(normalized);
    if (!(dlt.null.conditioning > 1e-10))
        return false;
    Vector9d h = dlt.h;
    if (idx.size() > 4)
    {
        double sampson = 0;
        const Vector9d r = sampsonRefinedHomography(normalized, h, T(0, 0), Tp(0, 0), sampson,
                                                    1);
        if (r.allFinite())
            h = r;
    }
    H = Tp.inverse() * unvecRowMajor(h) * T;
    const double s = H.norm();
    if (!(s > 0) || !std::isfinite(s))
        return false;
    H /= s;
    return true;
}

// The projective basis of homographyFromFourPoints in one view (points the columns of x), in
// the four points' normalized frame T.
static bool projectiveBasis(const Eigen::Matrix2Xd& x, const int idx[4], Eigen::Matrix3d& B,
                            Eigen::Matrix3d& T)
{
    Eigen::Matrix2Xd four(2, 4);
    for (int m = 0; m < 4; m++)
        four.col(m) = x.col(idx[m]);
    if (!normalizingTransform({&four}, T))
        return false;
    Eigen::Matrix3d P;
    for (int m = 0; m < 3; m++)
        P.col(m) = T * four.col(m).homogeneous();
    const Eigen::Vector3d x4 = T * four.col(3).homogeneous();
    const double det = P.determinant();
    if (!(std::abs(det) > 1e-12 * P.cwiseAbs().maxCoeff()))
        return false;
    const Eigen::Vector3d l = P.inverse() * x4;
    B = P * l.asDiagonal();
    return B.allFinite();
}

bool homographyFromFourPoints(const PlanePoints& all, const int idx[4], Eigen::Matrix3d& H)
{
    Eigen::Matrix3d B, Bp, T, Tp;
    if (!projectiveBasis(all.src, idx, B, T) || !projectiveBasis(all.dst, idx, Bp, Tp))
        return false;
    const double det = B.determinant();
    if (!(std::abs(det) > 1e-12 * std::pow(B.cwiseAbs().maxCoeff(), 3)))
        return false;
    H = Tp.inverse() * Bp * B.inverse() * T;
    const double norm = H.norm();
    if (!(norm > 0) || !std::isfinite(norm))
        return false;
    H /= norm;
    return true;
}

static double orientation(const Eigen::Matrix2Xd& x, int a, int b, int c)
{
    const Eigen::Vector2d u = x.col(b) - x.col(a), v = x.col(c) - x.col(a);
    return u[0] * v[1] - u[1] * v[0];
}

bool minimalSampleValid(const PlanePoints& all, const int idx[4], double minArea,
                        double minAreaDst)
{
    static const int triples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    int sign = 0;
    for (const int* t : triples)
    {
        const double a = orientation(all.src, idx[t[0]], idx[t[1]], idx[t[2]]);
        const double b = orientation(all.dst, idx[t[0]], idx[t[1]], idx[t[2]]);
        if (!(std::abs(a) > 2 * minArea) || !(std::abs(b) > 2 * minAreaDst))
            return false;
        const int s = (a > 0) == (b > 0) ? 1 : -1;
        if (sign != 0 && s != sign)
            return false;
        sign = s;
    }
    return true;
}

// xorshift64*: small, fast and the same on every platform.
static uint64_t nextRandom(uint64_t& state)
{
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return state * 2685821657736338717ULL;
}

std::vector<Eigen::Matrix3d> proposeHomographies(const PlanePoints& all,
                                                 const std::vector<int>& nn, int k, int count,
                                                 uint64_t seed)
{
    const int n = all.size();
    std::vector<Eigen::Matrix3d> out;
    if (n < 4 || k < 3)
        return out;
    // Degenerate triangles: area below 1e-6 of the squared extent of the view's points.
    const double areaSrc = 1e-6 * (all.src.rowwise().maxCoeff() -
                                   all.src.rowwise().minCoeff()).squaredNorm();
    const double areaDst = 1e-6 * (all.dst.rowwise().maxCoeff() -
                                   all.dst.rowwise().minCoeff()).squaredNorm();
    uint64_t state = seed * 0x9E3779B97F4A7C15ULL + 0x2545F4914F6CDD1DULL;
    out.reserve(count);
    for (int p = 0; p < count; p++)
        for (int attempt = 0; attempt < 10; attempt++)
        {
            int idx[4];
            idx[0] = (int)(nextRandom(state) % (uint64_t)n);
            // 3 distinct neighbours of idx[0] (partial Fisher-Yates over its list).
            int pick[64];
            const int kk = std::min(k, 64);
            for (int m = 0; m < kk; m++)
                pick[m] = nn[(size_t)idx[0] * k + m];
            for (int m = 0; m < 3; m++)
            {
                const int r = m + (int)(nextRandom(state) % (uint64_t)(kk - m));
                std::swap(pick[m], pick[r]);
                idx[m + 1] = pick[m];
            }
            if (!minimalSampleValid(all, idx, areaSrc, areaDst))
                continue;
            Eigen::Matrix3d H;
            if (homographyFromFourPoints(all, idx, H))
            {
                out.push_back(H);
                break;
            }
        }
    return out;
}

}}} // namespace cv::multihomography::detail
