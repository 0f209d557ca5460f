// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The single-homography test of step 3 (doc/method.md).

#include "precomp.hpp"
#include "subspace/degeneracy.hpp"

namespace cv { namespace multihomography { namespace detail {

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
