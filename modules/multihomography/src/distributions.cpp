// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The distribution functions the tests of the module need: chi-square quantiles, the F upper
// tail, the exponential integral.

#include "precomp.hpp"
#include "distributions.hpp"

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

// Its series for x <= 1, else its continued fraction (modified Lentz).
double exponentialIntegral(double x)
{
    CV_Assert(x > 0);
    if (x <= 1)
    {
        double sum = 0, term = 1;
        for (int j = 1; j < 100; j++)
        {
            term *= -x / j;
            sum -= term / j;
            if (std::abs(term) < 1e-17 * std::abs(sum))
                break;
        }
        return -0.57721566490153286 - std::log(x) + sum;
    }
    const double tiny = 1e-300;
    double b = x + 1, c = 1 / tiny, d = 1 / b, h = d;
    for (int j = 1; j < 1000; j++)
    {
        const double an = -(double)j * j;
        b += 2;
        d = 1 / (an * d + b);
        c = b + an / c;
        const double delta = c * d;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16)
            break;
    }
    return h * std::exp(-x);
}

}}} // namespace cv::multihomography::detail
