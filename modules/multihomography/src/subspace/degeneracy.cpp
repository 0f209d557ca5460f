// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Chi-square quantiles, the F tail, and the single-homography test of step 3 (doc/method.md).

#include "precomp.hpp"
#include "subspace/degeneracy.hpp"

namespace cv { namespace multihomography { namespace detail {

double chiSquareQuantile(double dof, double z)
{
    const double a = 2.0 / (9.0 * dof);
    const double c = 1.0 - a + z * std::sqrt(a);
    return dof * c * c * c;
}

namespace {

// The continued fraction of the incomplete beta function I_x(a, b) = x^a (1 - x)^b / (a B(a, b))
// / (1 + d_1 / (1 + d_2 / (1 + ...))), d_2m = m (b - m) x / ((a + 2m - 1)(a + 2m)),
// d_2m+1 = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)), evaluated by the modified Lentz
// method. It converges fast for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x)
{
    const double tiny = 1e-300, eps = 1e-14;
    auto guard = [tiny](double v) { return std::abs(v) < tiny ? tiny : v; };
    double c = 1, d = 1 / guard(1 - (a + b) * x / (a + 1)), f = d;
    for (int m = 1; m <= 100000; m++)
    {
        const double even = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
        d = 1 / guard(1 + even * d);
        c = guard(1 + even / c);
        f *= c * d;
        const double odd = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
        d = 1 / guard(1 + odd * d);
        c = guard(1 + odd / c);
        f *= c * d;
        if (std::abs(c * d - 1) < eps)
            break;
    }
    return f;
}

// The regularized incomplete beta function I_x(a, b), 0 <= x <= 1.
double incompleteBeta(double a, double b, double x)
{
    if (x <= 0)
        return 0;
    if (x >= 1)
        return 1;
    const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                  a * std::log(x) + b * std::log1p(-x));
    if (x < (a + 1) / (a + b + 2))
        return front * betaContinuedFraction(a, b, x) / a;
    return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

} // namespace

double fisherUpperTail(double x, double d1, double d2)
{
    CV_Assert(d1 > 0 && d2 > 0);
    if (!(x > 0))
        return 1;
    d2 = std::min(d2, 1e8);
    const double y = d2 / (d2 + d1 * x);
    return incompleteBeta(0.5 * d2, 0.5 * d1, y);
}

SingleHomographyTest singleHomographyTest(const std::vector<PlanePoints>& planes,
                                          const PlanePoints& all,
                                          const std::vector<double>& separateSampson,
                                          const std::vector<double>& sigmas, double s, double sp)
{
    SingleHomographyTest t;
    t.planes = (int)planes.size();
    t.joint = estimateDlt(all);
    const Eigen::Matrix3d H = unvecRowMajor(t.joint.h);
    t.statistic = 0;
    t.jointSampson = 0;
    t.noiseFree = true;
    for (int i = 0; i < t.planes; i++)
    {
        const double si = sampsonSum(planes[i], H, s, sp);
        t.jointSampson += si;
        if (sigmas[i] > 0)
        {
            t.noiseFree = false;
            t.statistic += (si - separateSampson[i]) / (sigmas[i] * sigmas[i]);
        }
    }
    // Rounding level of a Sampson error in pixels^2: coordinates are O(1) after normalization.
    t.exactFit = t.noiseFree && t.jointSampson <= 1e-20 * all.size() / (s * s);
    return t;
}

bool SingleHomographyTest::keptAgainstSeparate() const
{
    if (noiseFree)
        return exactFit;
    return statistic < chiSquareQuantile(8.0 * (planes - 1), kTestLevelZ);
}

bool SingleHomographyTest::keptAgainstSharedMotion(const std::vector<double>& consistencies) const
{
    if (noiseFree)
        return exactFit;
    double excess = statistic;
    for (double c : consistencies)
        excess -= c;
    return excess < chiSquareQuantile(3.0 * planes - 1, kTestLevelZ);
}

}}} // namespace cv::multihomography::detail
