// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// cv::labelMisclassification: the error of a labelling against the truth, planes matched
// by the Hungarian algorithm.

#include "precomp.hpp"

#include <algorithm>
#include <limits>
#include <map>

namespace cv {

namespace multihomography { namespace detail {

//! Minimum-cost perfect matching of a square cost matrix (Hungarian algorithm with potentials,
//! O(n^3)): assignment[row] = column.
static std::vector<int> hungarian(const std::vector<std::vector<double> >& cost)
{
    const int n = (int)cost.size();
    const double inf = std::numeric_limits<double>::infinity();
    // 1-based potentials u (rows), v (columns); p[col] = row matched to col; way = augmenting path.
    std::vector<double> u(n + 1, 0), v(n + 1, 0);
    std::vector<int> p(n + 1, 0), way(n + 1, 0);
    for (int i = 1; i <= n; i++)
    {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(n + 1, inf);
        std::vector<char> used(n + 1, false);
        do
        {
            used[j0] = true;
            const int i0 = p[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= n; j++)
                if (!used[j])
                {
                    const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                    if (cur < minv[j])
                    {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if (minv[j] < delta)
                    {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            for (int j = 0; j <= n; j++)
                if (used[j])
                {
                    u[p[j]] += delta;
                    v[j] -= delta;
                }
                else
                    minv[j] -= delta;
            j0 = j1;
        } while (p[j0] != 0);
        do
        {
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> assignment(n, -1);
    for (int j = 1; j <= n; j++)
        if (p[j] > 0)
            assignment[p[j] - 1] = j - 1;
    return assignment;
}

static std::vector<int> readLabels(InputArray a, const char* name)
{
    const Mat m = a.getMat();
    if (m.empty())
        return std::vector<int>();
    if (m.type() != CV_32SC1 || (m.rows != 1 && m.cols != 1 && !m.isContinuous()))
        CV_Error_(Error::StsUnsupportedFormat, ("%s: expected a vector of CV_32S labels, got "
                                                "%dx%d type %s", name, m.rows, m.cols,
                                                typeToString(m.type()).c_str()));
    const Mat c = m.isContinuous() ? m : m.clone();
    return std::vector<int>(c.ptr<int>(), c.ptr<int>() + c.total());
}

}} // namespace multihomography::detail

double labelMisclassification(InputArray labels, InputArray groundTruth)
{
    using namespace multihomography::detail;
    const std::vector<int> a = readLabels(labels, "labels");
    const std::vector<int> b = readLabels(groundTruth, "groundTruth");
    if (a.size() != b.size())
        CV_Error_(Error::StsBadSize, ("groundTruth: expected as many labels as `labels` (%d), "
                                      "got %d", (int)a.size(), (int)b.size()));
    if (a.empty())
        return 0;
    std::map<int, int> ia, ib;
    for (int l : a)
        ia.emplace(l, (int)ia.size());
    for (int l : b)
        ib.emplace(l, (int)ib.size());
    const int n = (int)std::max(ia.size(), ib.size());
    // Maximum agreement = minimum of the negated contingency table (padded square).
    std::vector<std::vector<double> > cost(n, std::vector<double>(n, 0.0));
    for (size_t j = 0; j < a.size(); j++)
        cost[ia[a[j]]][ib[b[j]]] -= 1;
    const std::vector<int> match = hungarian(cost);
    double agree = 0;
    for (int r = 0; r < n; r++)
        agree -= cost[r][match[r]];
    return 1.0 - agree / (double)a.size();
}

} // namespace cv
