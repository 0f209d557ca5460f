// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The model test of BUNDLE and ML: does one motion explain all planes? A likelihood-ratio test
// of the shared motion against independent homographies on the Sampson errors.

#include "precomp.hpp"
#include "refinement/refinement_estimator.hpp"
#include "subspace/degeneracy.hpp"

namespace cv { namespace multihomography { namespace detail {

ModelTest testModel(const RefineHomographiesParams& params,
                    const std::vector<double>& planeConsistency)
{
    const int n = (int)planeConsistency.size();
    ModelTest t;
    if ((params.method != REFINE_HOMOGRAPHIES_BUNDLE && params.method != REFINE_HOMOGRAPHIES_ML) ||
        n < 2)
        return t;
    const bool calibrated = !params.cameraMatrix1.empty();
    t.statistic = 0;
    for (double c : planeConsistency)
        t.statistic += c;
    t.dof = 5 * n - (calibrated ? 5 : 7);
    t.pValue = chiSquareUpperTail(t.statistic, t.dof);
    t.rejected = t.pValue < params.modelSignificance;
    return t;
}

}}} // namespace cv::multihomography::detail
