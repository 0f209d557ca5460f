// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Labelling matches by planes: energy minimization (data, spatial smoothness, label cost) by
// alternating assignment and re-estimation.

#include "precomp.hpp"
#include "discovery/plane_labelling.hpp"
#include "discovery/plane_proposals.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cv { namespace multihomography { namespace detail {

double matchCost(const Eigen::Matrix3d& H, const Eigen::Matrix3d& Hinv, const Eigen::Vector2d& x,
                 const Eigen::Vector2d& xp, double threshold)
{
    const double c = 0.5 * symmetricTransfer2(H, Hinv, x, xp) / (threshold * threshold);
    return c < 1 ? c : 1.0;  // NaN (a point mapped to infinity) is an outlier too
}

// costs[k][j] of every match under every plane.
static std::vector<std::vector<double> > planeCosts(const PlanePoints& all,
                                                    const std::vector<Eigen::Matrix3d>& H,
                                                    double threshold)
{
    std::vector<std::vector<double> > costs(H.size(), std::vector<double>(all.size()));
    for (size_t k = 0; k < H.size(); k++)
    {
        const Eigen::Matrix3d Hinv = H[k].inverse();
        for (int j = 0; j < all.size(); j++)
            costs[k][j] = matchCost(H[k], Hinv, all.src.col(j), all.dst.col(j), threshold);
    }
    return costs;
}

static std::vector<int> labelsFromCosts(const std::vector<std::vector<double> >& costs, int n)
{
    std::vector<int> labels(n, -1);
    for (int j = 0; j < n; j++)
    {
        double best = 1;
        for (size_t k = 0; k < costs.size(); k++)
            if (costs[k][j] < best)
            {
                best = costs[k][j];
                labels[j] = (int)k;
            }
    }
    return labels;
}

static std::vector<int> smoothedLabels(const LabellingProblem& P,
                                       const std::vector<std::vector<double> >& costs)
{
    const int n = P.all.size(), K = (int)costs.size();
    std::vector<int> labels = labelsFromCosts(costs, n);
    if (!(P.smoothness > 0) || P.k == 0 || K < 2)
        return labels;
    std::vector<int> differ(K);
    for (int sweep = 0; sweep < 10; sweep++)
    {
        bool changed = false;
        for (int j = 0; j < n; j++)
        {
            if (labels[j] < 0)
                continue;
            int planeNeighbours = 0;
            std::fill(differ.begin(), differ.end(), 0);
            for (int m = 0; m < P.k; m++)
            {
                const int l = labels[P.neighbours[(size_t)j * P.k + m]];
                if (l >= 0)
                {
                    planeNeighbours++;
                    differ[l]--;
                }
            }
            int best = labels[j];
            double bestE = 2 + P.smoothness;
            for (int k = 0; k < K; k++)
            {
                if (!(costs[k][j] < 1))
                    continue;
                const double e = costs[k][j] + P.smoothness * (planeNeighbours + differ[k]) / P.k;
                if (e < bestE)
                {
                    bestE = e;
                    best = k;
                }
            }
            changed |= best != labels[j];
            labels[j] = best;
        }
        if (!changed)
            break;
    }
    return labels;
}

std::vector<int> assignMatches(const LabellingProblem& P, const std::vector<Eigen::Matrix3d>& H)
{
    return smoothedLabels(P, planeCosts(P.all, H, P.threshold));
}

// E of fitPlanes without the neighbourhood term: each match at its least cost, plus lambda per
// plane.
static double energy(const std::vector<std::vector<double> >& costs, double lambda)
{
    if (costs.empty())
        return 0;
    double e = lambda * (double)costs.size();
    for (size_t j = 0; j < costs[0].size(); j++)
    {
        double c = 1;
        for (const std::vector<double>& ck : costs)
            c = std::min(c, ck[j]);
        e += c;
    }
    return e;
}

// Re-estimates every plane on its matches (keeping the old homography when they do not
// determine a new one) and drops planes with fewer than minInliers matches.
static void refitPlanes(const PlanePoints& all, const std::vector<int>& labels, int minInliers,
                        std::vector<Eigen::Matrix3d>& H)
{
    std::vector<std::vector<int> > members(H.size());
    for (int j = 0; j < (int)labels.size(); j++)
        if (labels[j] >= 0)
            members[labels[j]].push_back(j);
    std::vector<Eigen::Matrix3d> kept;
    for (size_t k = 0; k < H.size(); k++)
    {
        if ((int)members[k].size() < std::max(minInliers, 4))
            continue;
        Eigen::Matrix3d Hk;
        kept.push_back(fitHomography(all, members[k], Hk) ? Hk : H[k]);
    }
    H.swap(kept);
}

PlaneLabelling ordered(const std::vector<Eigen::Matrix3d>& H, const std::vector<int>& labels)
{
    std::vector<int> count(H.size(), 0);
    for (int l : labels)
        if (l >= 0)
            count[l]++;
    std::vector<int> order(H.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return count[a] > count[b]; });
    std::vector<int> rank(H.size());
    PlaneLabelling out;
    for (size_t r = 0; r < order.size(); r++)
    {
        rank[order[r]] = (int)r;
        out.H.push_back(H[order[r]]);
    }
    out.labels = labels;
    for (int& l : out.labels)
        if (l >= 0)
            l = rank[l];
    return out;
}

PlaneLabelling settleLabelling(const LabellingProblem& P, std::vector<Eigen::Matrix3d> H)
{
    std::vector<int> labels = assignMatches(P, H);
    for (int round = 0; round < 20 && !H.empty(); round++)
    {
        refitPlanes(P.all, labels, P.minInliers, H);
        const std::vector<int> next = assignMatches(P, H);
        const bool same = next == labels;
        labels = next;
        if (same)
            break;
    }
    return ordered(H, labels);
}

PlaneLabelling fitPlanes(const LabellingProblem& P, const std::vector<Eigen::Matrix3d>& proposals,
                         int maxPlanes)
{
    const PlanePoints& all = P.all;
    const double threshold = P.threshold;
    const int n = all.size();
    const double lambda = 0.5 * P.minInliers;
    // Each proposal's matches of cost below 1: the only ones its addition can improve.
    std::vector<std::vector<std::pair<int, float> > > support(proposals.size());
    for (size_t h = 0; h < proposals.size(); h++)
    {
        const Eigen::Matrix3d Hinv = proposals[h].inverse();
        for (int j = 0; j < n; j++)
        {
            const double c = matchCost(proposals[h], Hinv, all.src.col(j), all.dst.col(j),
                                       threshold);
            if (c < 1)
                support[h].push_back(std::make_pair(j, (float)c));
        }
    }

    std::vector<Eigen::Matrix3d> H;
    std::vector<int> labels(n, -1);
    for (int round = 0; round < 50; round++)
    {
        std::vector<std::vector<double> > costs = planeCosts(all, H, threshold);
        std::vector<double> current(n, 1.0);
        for (const std::vector<double>& c : costs)
            for (int j = 0; j < n; j++)
                current[j] = std::min(current[j], c[j]);
        // Greedy additions: the proposal of largest energy decrease, while it exceeds lambda.
        bool changed = false;
        while ((int)H.size() < maxPlanes)
        {
            double bestGain = lambda;
            int best = -1;
            for (size_t h = 0; h < support.size(); h++)
            {
                double gain = 0;
                for (const std::pair<int, float>& s : support[h])
                    gain += std::max(0.0, current[s.first] - s.second);
                if (gain > bestGain)
                {
                    bestGain = gain;
                    best = (int)h;
                }
            }
            if (best < 0)
                break;
            H.push_back(proposals[best]);
            for (const std::pair<int, float>& s : support[best])
                current[s.first] = std::min(current[s.first], (double)s.second);
            changed = true;
        }
        if (changed)
            costs = planeCosts(all, H, threshold);
        // Removal of the plane whose removal lowers the energy most, if any: its matches fall
        // back to their next best plane or become outliers.
        if (H.size() > 1)
        {
            const std::vector<int> l = labelsFromCosts(costs, n);
            std::vector<double> delta(H.size(), -lambda);
            for (int j = 0; j < n; j++)
            {
                if (l[j] < 0)
                    continue;
                double second = 1;
                for (size_t k = 0; k < H.size(); k++)
                    if ((int)k != l[j])
                        second = std::min(second, costs[k][j]);
                delta[l[j]] += second - costs[l[j]][j];
            }
            const int worst = (int)(std::min_element(delta.begin(), delta.end()) - delta.begin());
            if (delta[worst] < 0)
            {
                H.erase(H.begin() + worst);
                costs.erase(costs.begin() + worst);
                changed = true;
            }
        }
        // Merge of the pair of planes whose union, fitted as one plane, lowers the energy most:
        // a plane split between two local proposals that each extrapolate poorly.
        if (!changed && H.size() > 1)
        {
            const std::vector<int> l = labelsFromCosts(costs, n);
            double bestE = energy(costs, lambda);
            int bestA = -1, bestB = -1;
            Eigen::Matrix3d bestH;
            for (size_t a = 0; a < H.size(); a++)
                for (size_t b = a + 1; b < H.size(); b++)
                {
                    std::vector<int> members;
                    for (int j = 0; j < n; j++)
                        if (l[j] == (int)a || l[j] == (int)b)
                            members.push_back(j);
                    Eigen::Matrix3d Hab;
                    if (!fitHomography(all, members, Hab))
                        continue;
                    std::vector<std::vector<double> > merged;
                    for (size_t k = 0; k < H.size(); k++)
                        if (k != a && k != b)
                            merged.push_back(costs[k]);
                    merged.push_back(planeCosts(all, {Hab}, threshold)[0]);
                    const double e = energy(merged, lambda);
                    if (e < bestE)
                    {
                        bestE = e;
                        bestA = (int)a;
                        bestB = (int)b;
                        bestH = Hab;
                    }
                }
            if (bestA >= 0)
            {
                H[bestA] = bestH;
                H.erase(H.begin() + bestB);
                costs = planeCosts(all, H, threshold);
                changed = true;
            }
        }
        const std::vector<int> next = smoothedLabels(P, costs);
        if (!changed && next == labels)
            break;
        labels = next;
        refitPlanes(all, labels, P.minInliers, H);
        if (H.empty() && !changed)
            break;
    }
    return settleLabelling(P, H);
}

}}} // namespace cv::multihomography::detail
