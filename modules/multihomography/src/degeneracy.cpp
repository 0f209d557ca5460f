// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

#include "precomp.hpp"
#include "degeneracy.hpp"

namespace cv { namespace multihomography { namespace detail {

double chiSquareQuantile(double dof, double z)
{
    const double a = 2.0 / (9.0 * dof);
    const double c = 1.0 - a + z * std::sqrt(a);
    return dof * c * c * c;
}

bool singleHomographyExplains(const PlanePoints& all, int n, double separateSampson,
                              double s, double sp, DltResult& joint)
{
    joint = estimateDlt(all);
    const int total = all.size();
    const double single = sampsonSum(all, unvecRowMajor(joint.h), s, sp);
    const int dof = 2 * total - 8 * n;
    // Rounding level of a Sampson error in pixels^2: coordinates are O(1) after normalization.
    const double rounding = 1e-20 * total / (s * s);
    if (dof <= 0)
        return single <= rounding;
    const double sigma2 = separateSampson / dof;
    if (!(sigma2 > rounding / total))
        return single <= rounding;
    return (single - separateSampson) / sigma2 < chiSquareQuantile(8.0 * (n - 1), 3.09);
}

}}} // namespace cv::multihomography::detail
