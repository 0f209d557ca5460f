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

double chiSquareUpperTail(double x, double dof)
{
    const double a = 2.0 / (9.0 * dof);
    const double z = (std::cbrt(std::max(x, 0.0) / dof) - (1.0 - a)) / std::sqrt(a);
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

bool singleHomographyExplains(const std::vector<PlanePoints>& planes, const PlanePoints& all,
                              const std::vector<double>& separateSampson,
                              const std::vector<double>& sigmas, double s, double sp,
                              DltResult& joint, double& jointSampson)
{
    const int n = (int)planes.size();
    joint = estimateDlt(all);
    const Eigen::Matrix3d H = unvecRowMajor(joint.h);
    double statistic = 0, single = 0;
    bool exact = true;
    for (int i = 0; i < n; i++)
    {
        const double si = sampsonSum(planes[i], H, s, sp);
        single += si;
        if (sigmas[i] > 0)
        {
            exact = false;
            statistic += (si - separateSampson[i]) / (sigmas[i] * sigmas[i]);
        }
    }
    jointSampson = single;
    // Rounding level of a Sampson error in pixels^2: coordinates are O(1) after normalization.
    if (exact)
        return single <= 1e-20 * all.size() / (s * s);
    return statistic < chiSquareQuantile(8.0 * (n - 1), 3.09);
}

}}} // namespace cv::multihomography::detail
