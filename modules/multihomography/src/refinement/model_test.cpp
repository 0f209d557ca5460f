// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The model test of BUNDLE and ML: does one motion explain all planes? A likelihood-ratio test
// of the shared motion against independent homographies on the Sampson errors.

#include "precomp.hpp"
#include "refinement/refinement_estimator.hpp"
#include "distributions.hpp"

#include <limits>
#include <map>

namespace cv { namespace multihomography { namespace detail {

namespace {

// Noise degrees of freedom below which the variance of 1 / sigma_i^2 is infinite (planes of 5
// or 6 points): such planes enter the F with truncated moments, and add their heavy tail.
const int kSmallestNoiseDof = 5;

// The moments of s = nu / Y, Y ~ chi^2(nu), that the F takes for a plane among m: E[s], E[s^2];
// for nu <= 4 (where E[s^2] is infinite) truncated, E[s^j; s <= tau] with P(s > tau) = 1 / m,
// the part of s that one of m planes reaches; beyond tau is the heavy tail's. With u = Y / 2 at
// tau: nu = 2 gives E1(u) and e^-u / u - E1(u), nu = 4 gives 2 e^-u and 4 E1(u). nu = 1 and 3,
// which 2p - 8 and the pooled sums never give, take nu = 2's.
struct NoiseMoments
{
    double m1, m2;
};

NoiseMoments noiseMoments(int nu, int m)
{
    if (nu >= kSmallestNoiseDof)
        return {nu / (nu - 2.0), (double)nu * nu / ((nu - 2.0) * (nu - 4.0))};
    const double q = 1.0 / std::max(m, 2);
    if (nu <= 3)
    {
        const double u = -std::log1p(-q);  // P(Y < 2u) = 1 - e^-u = q
        const double e1 = exponentialIntegral(u);
        return {e1, std::exp(-u) / u - e1};
    }
    // P(Y < 2u) = 1 - e^-u (1 + u) = q, increasing in u: bisection.
    double lo = 0, hi = 50;
    for (int it = 0; it < 100; it++)
    {
        const double u = 0.5 * (lo + hi);
        (1 - std::exp(-u) * (1 + u) < q ? lo : hi) = u;
    }
    const double u = 0.5 * (lo + hi);
    return {2 * std::exp(-u), 4 * exponentialIntegral(u)};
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

   With nu_i <= 4 (5 or 6 points) the term s_i Q_i = k F(k, nu_i) has infinite variance, and
   for nu_i <= 2 an infinite mean: its tail is a power law of index nu_i / 2, and the sum of m
   such terms is not near any F. Such a plane enters the moments above truncated: m1, m2 are
   E[s^j; s <= tau], P(s > tau) = 1 / m (noiseMoments), the part of s_i that one of the m planes
   reaches. Beyond it, T is large because one term is ("one big jump"), so the p-value adds each
   such plane's heavy tail beyond a light one of the same truncated mean and variance, at the
   rest's mean:

       p = P_F + sum_{nu_i <= 4} max(0, P(k F(k, nu_i) > y_i) - P(G_i > y_i)),
       y_i = T - (E[T] - k m1_i),

   G_i the gamma of k m1_i and its variance. In the bulk both tails are near 1 and p is the F's.
   Against draws of this very model (model_test_p_value_matches_monte_carlo) p rejects
   0.09-0.14 % at 0.001 and 0.9-1.6 % at 0.01 for 2 to 100 planes with nu 2, 3 or 4 among them.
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
    // Planes of equal nu share their moments and tail: per distinct nu (ascending), the count
    // and the mean and variance of one term k F(k, nu) as the F takes it.
    struct Term
    {
        int count;
        double mean, variance;
    };
    std::map<int, Term> terms;
    for (int nu : dof)
        terms[nu].count++;
    double mean = 0, variance = 0;
    for (std::pair<const int, Term>& g : terms)
    {
        const NoiseMoments s = noiseMoments(g.first, m);
        Term& term = g.second;
        term.mean = k * s.m1;
        term.variance = s.m2 * (k * k + 2 * k) - term.mean * term.mean;
        mean += term.count * term.mean;
        variance += term.count * term.variance;
    }
    // With x = d Var / E^2 - 2 (0 for chi^2(d)), e = 4 + (2d + 4) / x.
    const double excess = d * variance / (mean * mean) - 2;
    const double e = excess > 0 ? 4 + (2 * d + 4) / excess
                                : std::numeric_limits<double>::infinity();
    double p = fisherUpperTail(t.statistic / (mean * (1 - 2 / e)), d, e);
    const double inf = std::numeric_limits<double>::infinity();
    for (const std::pair<const int, Term>& g : terms)
    {
        const int nu = g.first;
        if (nu >= kSmallestNoiseDof)
            break;  // ascending: the F's moments hold the rest
        const Term& term = g.second;
        const double y = t.statistic - (mean - term.mean);  // the rest at its (truncated) mean
        if (!(y > 0))
            continue;  // both tails are 1
        // G = gamma of shape a = mu^2 / var and mean mu: P(G > y) = P(chi^2(2a) / 2a > y / mu).
        const double heavy = fisherUpperTail(y / k, k, nu);
        const double light =
            fisherUpperTail(y / term.mean, 2 * term.mean * term.mean / term.variance, inf);
        p += term.count * std::max(0.0, heavy - light);
    }
    t.pValue = std::min(p, 1.0);
    t.rejected = t.pValue < params.modelSignificance;
    return t;
}

}}} // namespace cv::multihomography::detail
