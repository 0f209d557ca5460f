// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The model test of BUNDLE and ML: does one motion explain all planes? A likelihood-ratio test
// of the shared motion against independent homographies on the Sampson errors.

#include "precomp.hpp"
#include "refinement/refinement_estimator.hpp"
#include "subspace/degeneracy.hpp"

#include <limits>
#include <map>

namespace cv { namespace multihomography { namespace detail {

namespace {

// Noise degrees of freedom below which the variance of 1 / sigma_i^2 is infinite: such planes
// (5 or 6 points) enter the moments of the F with this many.
const double kSmallestNoiseDof = 5;
// Below this the mean is infinite: a plane of 5 points is placed at the mean of 3.
const double kSmallestLocationDof = 3;

// E[nu / chi^2(nu)] with nu taken as at least `smallest`.
double termMean(int nu, double smallest)
{
    const double v = std::max((double)nu, smallest);
    return v / (v - 2);
}

// E[(s Q)^2] for s = nu / chi^2(nu), Q ~ chi^2(k), nu taken as at least kSmallestNoiseDof.
double termSecondMoment(int nu, double k)
{
    const double v = std::max((double)nu, kSmallestNoiseDof);
    return v * v / ((v - 2) * (v - 4)) * (k * k + 2 * k);
}

} // namespace

/* The statistic leaves out the planes whose homography their points do not determine
   (PLANE_UNDETERMINED: within 3 sigma of a line in some view). Their DLT then fits part of the
   noise, so their sigma_i comes out low (5 planes, r 5, seed 142: 1.7 px for 5) and their excess
   is no likelihood ratio. With m determined planes, T = sum of their c_i on d = 5m - 7 degrees
   of freedom: the test of those planes, the motion taken from all.

   The p-value of T with estimated noise levels. c_i = dS_i / sigma_i^2 uses
   sigma_i^2 = sigma^2 Y_i / nu_i, Y_i ~ chi^2(nu_i), nearly independent of dS_i (its points'
   residuals off their own homography). With the true noise, T ~ chi^2(d); with the estimated
   one T ~ sum_i s_i Q_i, s_i = nu_i / Y_i, Q_i ~ chi^2(k_i), k_i = d / m. Then

       E[T] = sum_i k_i m1_i,   Var[T] = sum_i m2_i (k_i^2 + 2 k_i) - m1_i^2 k_i^2,
       m1 = nu / (nu - 2),      m2 = nu^2 / ((nu - 2)(nu - 4)),

   and T is taken as a F(d, e), its mean and variance matched:
   Var / E^2 = 2 (d + e - 2) / (d (e - 4)) gives e, and a = E (1 - 2 / e). As every nu grows,
   e -> infinity and a F(d, e) -> chi^2(d).

   The F's tail is too light when some nu_i <= 4 (5 or 6 points): each term s_i Q_i = k F(k, nu_i)
   then has infinite variance (the moments above take nu_i as 5), and for nu_i <= 2 an infinite
   mean. Far out, T is large because one term is ("one big jump"). So the p-value adds to the F's
   each such plane's heavy tail beyond a light one of the same (clamped) mean and variance, at the
   rest's location:

       p = P_F + sum_{nu_i <= 4} max(0, P(k F(k, nu_i) > y_i) - P(G_i > y_i)),
       y_i = T - (L - l_i),

   G_i the gamma of the moments above, l_i = k m1 with nu_i taken as at least 3, L = sum_i l_i.
   In the bulk both tails are near 1 and p is the F's. Against draws of this very model
   (model_test_p_value_matches_monte_carlo) p rejects 0.06-0.14 % at 0.001 and 0.9-1.5 % at 0.01
   for 2 to 100 planes with nu 2 and 4 among them, but 0.7 % and 5.2 % with 100 planes of nu = 2.
   The fits' T is lighter-tailed than the model: a plane whose sigma_i came out low weighs more in
   the joint fit, which then bends towards it (5 planes of 6 points: c_i / s_i averages 4.8 on the
   half of the planes with the larger sigma_i, 1.9 on the 1 % with the smallest, k = 3.6), so the
   test is conservative with few points (doc/method.md, Step 11). For the same reason the heavy
   part is left out from nu_i = 5 on: the F alone fits the fits there. */
ModelTest testModel(const RefineHomographiesParams& params,
                    const std::vector<double>& planeConsistency, const std::vector<int>& noiseDof,
                    const std::vector<bool>& undetermined)
{
    ModelTest t;
    if (params.method != REFINE_HOMOGRAPHIES_BUNDLE && params.method != REFINE_HOMOGRAPHIES_ML)
        return t;
    const size_t n = planeConsistency.size();
    CV_Assert(n == 0 || (noiseDof.size() == n && undetermined.size() == n));
    std::vector<double> consistency;
    std::vector<int> dof;
    for (size_t i = 0; i < n; i++)
        if (!undetermined[i])
        {
            consistency.push_back(planeConsistency[i]);
            dof.push_back(noiseDof[i]);
        }
    const int m = (int)consistency.size();
    if (m < 2 || dof[0] <= 0)  // dof 0: no plane has more than 4 points, the noise is unknown
        return t;
    const bool calibrated = !params.cameraMatrix1.empty();
    t.statistic = 0;
    for (double c : consistency)
        t.statistic += c;
    t.dof = 5 * m - (calibrated ? 5 : 7);
    const double d = t.dof, k = d / m;
    double mean = 0, variance = 0, location = 0;
    std::map<int, int> planesOfDof;
    for (int nu : dof)
    {
        const double m1 = termMean(nu, kSmallestNoiseDof);
        mean += k * m1;
        variance += termSecondMoment(nu, k) - m1 * m1 * k * k;
        location += k * termMean(nu, kSmallestLocationDof);
        planesOfDof[nu]++;
    }
    // With x = d Var / E^2 - 2 (0 for chi^2(d)), e = 4 + (2d + 4) / x.
    const double excess = d * variance / (mean * mean) - 2;
    const double e = excess > 0 ? 4 + (2 * d + 4) / excess
                                : std::numeric_limits<double>::infinity();
    double p = fisherUpperTail(t.statistic / (mean * (1 - 2 / e)), d, e);
    const double inf = std::numeric_limits<double>::infinity();
    for (const std::pair<const int, int>& g : planesOfDof)
    {
        const int nu = g.first;
        if (nu >= kSmallestNoiseDof)
            break;  // ascending: the F's moments hold the rest
        const double m1 = termMean(nu, kSmallestNoiseDof);
        const double mu = k * m1, var = termSecondMoment(nu, k) - mu * mu;
        const double y = t.statistic - (location - k * termMean(nu, kSmallestLocationDof));
        if (!(y > 0))
            continue;  // both tails are 1
        // G = gamma of shape a = mu^2 / var and mean mu: P(G > y) = P(chi^2(2a) / 2a > y / mu).
        const double heavy = fisherUpperTail(y / k, k, nu);
        const double light = fisherUpperTail(y / mu, 2 * mu * mu / var, inf);
        p += g.second * std::max(0.0, heavy - light);
    }
    t.pValue = std::min(p, 1.0);
    t.rejected = t.pValue < params.modelSignificance;
    return t;
}

}}} // namespace cv::multihomography::detail
