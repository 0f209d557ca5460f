// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The model test of BUNDLE and ML: does one motion explain all planes? A likelihood-ratio test
// of the shared motion against independent homographies on the Sampson errors.

#include "precomp.hpp"
#include "refinement/refinement_estimator.hpp"
#include "subspace/degeneracy.hpp"

#include <limits>

namespace cv { namespace multihomography { namespace detail {

namespace {

// Noise degrees of freedom below which the variance of 1 / sigma_i^2 is infinite; such planes
// (5 or 6 points) enter the moments with this many.
const double kSmallestNoiseDof = 5;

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
   e -> infinity and a F(d, e) -> chi^2(d). */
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
    double mean = 0, variance = 0;
    for (int nu : dof)
    {
        const double v = std::max((double)nu, kSmallestNoiseDof);
        const double m1 = v / (v - 2), m2 = v * v / ((v - 2) * (v - 4));
        mean += k * m1;
        variance += m2 * (k * k + 2 * k) - m1 * m1 * k * k;
    }
    // With x = d Var / E^2 - 2 (0 for chi^2(d)), e = 4 + (2d + 4) / x.
    const double excess = d * variance / (mean * mean) - 2;
    const double e = excess > 0 ? 4 + (2 * d + 4) / excess
                                : std::numeric_limits<double>::infinity();
    t.pValue = fisherUpperTail(t.statistic / (mean * (1 - 2 / e)), d, e);
    t.rejected = t.pValue < params.modelSignificance;
    return t;
}

}}} // namespace cv::multihomography::detail
