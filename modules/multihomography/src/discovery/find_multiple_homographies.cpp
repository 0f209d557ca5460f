// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// cv::findMultipleHomographies: plane discovery by energy minimization over 4-point proposals
// (plane_labelling.hpp), then the joint refinement of cv::refineHomographies with removal of the
// planes that the shared motion cannot explain.

#include "precomp.hpp"
#include "estimate.hpp"
#include "input_validation.hpp"
#include "discovery/plane_labelling.hpp"
#include "discovery/plane_parallax.hpp"
#include "discovery/plane_proposals.hpp"

#include <opencv2/core/eigen.hpp>

#include <cmath>

namespace cv {

MultipleHomographiesParams::MultipleHomographiesParams()
    : threshold(0),
      maxPlanes(8),
      minInliers(15),
      proposals(1500),
      neighbors(10),
      spatialWeight(0.5),
      refineMethod(REFINE_HOMOGRAPHIES_BUNDLE),
      seed(0)
{
}

namespace multihomography { namespace detail {

// The estimated threshold (params.threshold = 0): the first fit's threshold (pixels), the
// threshold per unit of noise and the most fits. A Gaussian match lies beyond 6 sigma with
// probability exp(-9) = 1.2e-4; the module's discovery.md derives 5.5-7 sigma as where a match is
// as likely false as true.
static const double kInitialThreshold = 6.0;
static const double kThresholdPerSigma = 6.0;
static const int kThresholdPasses = 4;
// The final classification of the estimated threshold: with the planes and their motion fixed,
// the planes that another explains as well at this multiple of the threshold of the fit are
// removed, and the matches assigned at it (classifyMatches). Real matches' errors
// are heavier-tailed than Gaussian (AdelaideRMF's labelled matches: 90th percentile of their
// distance 1-4 px, 98th 1.5-15 px) while a false match falls within c epsilon of one of K
// planes with probability about K pi (c epsilon)^2 / area. Chosen by leave-one-scene-out on
// AdelaideRMF (3 in 16 folds of 17, 2.5 in one); on the synthetic benchmark 2.5 and 3 are within
// 1.3 times the oracle up to 50 % false matches; discovery.md.
static const double kClassificationPerThreshold = 3.0;
// Termination of the joint refinements of discovery (BUNDLE, ML): an accepted step that changes
// the objective, a chi-square in units of each plane's noise, by less than this. Near the minimum
// the objective exceeds its minimum by (p - p*)^T J^T J (p - p*), so the homographies are then
// within a few hundredths of their standard deviation of it, far below what moves a match across
// a threshold of several sigma. The paper's 1e-10 costs about a fifth of the time on AdelaideRMF
// for labels identical on all 17 scenes x 10 seeds.
static const double kRefinementEpsilon = 1e-3;

static void validateDiscoveryParams(const MultipleHomographiesParams& p)
{
    if (!(p.threshold >= 0) || !std::isfinite(p.threshold))
        CV_Error_(Error::StsBadArg, ("params.threshold: expected a finite inlier threshold > 0 "
                                     "(pixels), or 0 to estimate it, got %g", p.threshold));
    CV_CheckGE(p.maxPlanes, 1, "params.maxPlanes: expected at least 1 plane");
    CV_CheckLE(p.maxPlanes, 1000, "params.maxPlanes: expected at most 1000 planes");
    CV_CheckGE(p.minInliers, 4, "params.minInliers: expected at least 4 points per plane");
    CV_CheckGE(p.proposals, 1, "params.proposals: expected at least 1 proposal");
    CV_CheckLE(p.proposals, 1000000, "params.proposals: expected at most 10^6 proposals");
    CV_CheckGE(p.neighbors, 3, "params.neighbors: expected at least 3 neighbours");
    CV_CheckLE(p.neighbors, 64, "params.neighbors: expected at most 64 neighbours");
    if (!(p.spatialWeight >= 0) || !std::isfinite(p.spatialWeight))
        CV_Error_(Error::StsBadArg, ("params.spatialWeight: expected a finite weight >= 0, got "
                                     "%g", p.spatialWeight));
    const int m = p.refineMethod;
    if (m != REFINE_HOMOGRAPHIES_DLT && m != REFINE_HOMOGRAPHIES_SUBSPACE &&
        m != REFINE_HOMOGRAPHIES_BUNDLE && m != REFINE_HOMOGRAPHIES_ML)
        CV_Error_(Error::StsBadArg, ("params.refineMethod: expected REFINE_HOMOGRAPHIES_DLT (0), "
                                     "_SUBSPACE (2), _BUNDLE (3) or _ML (4), got %d",
                                     p.refineMethod));
}

// The matches of every plane, as refineHomographies takes them.
static void splitByPlane(const PlanePoints& all, const PlaneLabelling& L, std::vector<Mat>& src,
                         std::vector<Mat>& dst)
{
    src.assign(L.H.size(), Mat());
    dst.assign(L.H.size(), Mat());
    for (int j = 0; j < all.size(); j++)
        if (L.labels[j] >= 0)
        {
            src[L.labels[j]].push_back(Point2d(all.src(0, j), all.src(1, j)));
            dst[L.labels[j]].push_back(Point2d(all.dst(0, j), all.dst(1, j)));
        }
}

static std::vector<Eigen::Matrix3d> toEigen(const std::vector<Mat>& Hs)
{
    std::vector<Eigen::Matrix3d> out;
    for (const Mat& H : Hs)
    {
        Eigen::Matrix3d E;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                E(r, c) = H.at<double>(r, c);
        out.push_back(E);
    }
    return out;
}

// Joint refinement of the labelled planes, and their shared epipole e' (pixels) when the
// estimate has one. Returns false when refineHomographies cannot run on them (e.g. two planes
// whose matches do not determine the epipole); `H` is then unchanged.
static bool refineJointly(const PlanePoints& all, const PlaneLabelling& L, int method,
                          std::vector<Eigen::Matrix3d>& H, Eigen::Vector3d* epipole = nullptr,
                          bool* haveEpipole = nullptr, std::vector<double>* consistency = nullptr)
{
    std::vector<Mat> src, dst, joint;
    splitByPlane(all, L, src, dst);
    RefineHomographiesParams rp;
    rp.method = method;
    rp.refinementCriteria.epsilon = kRefinementEpsilon;
    RefineHomographiesReport report;
    try
    {
        refineWithoutCovariances(src, dst, joint, report, rp);
    }
    catch (const cv::Exception&)
    {
        return false;
    }
    H = toEigen(joint);
    if (consistency)
        *consistency = report.planeConsistency;
    if (haveEpipole)
    {
        *haveEpipole = report.t.total() == 3;
        if (*haveEpipole)
            *epipole = Eigen::Vector3d(report.t.at<double>(0), report.t.at<double>(1),
                                       report.t.at<double>(2));
    }
    return true;
}

// How well the other planes agree without plane k: the fraction of their matches within the
// threshold of their joint homographies (BUNDLE: SUBSPACE would give an inconsistent plane
// its own DLT homography); 0 when that refinement fails.
static double othersAgreeWithout(const LabellingProblem& P, const PlaneLabelling& L, size_t k)
{
    PlaneLabelling others;
    std::vector<int> remap(L.H.size(), -1);
    for (size_t o = 0; o < L.H.size(); o++)
        if (o != k)
        {
            remap[o] = (int)others.H.size();
            others.H.push_back(L.H[o]);
        }
    for (int j = 0; j < P.all.size(); j++)
        others.labels.push_back(L.labels[j] < 0 ? -1 : remap[L.labels[j]]);
    std::vector<Eigen::Matrix3d> H = others.H;
    if (!refineJointly(P.all, others, REFINE_HOMOGRAPHIES_BUNDLE, H))
        return 0;
    int members = 0, kept = 0;
    for (size_t o = 0; o < H.size(); o++)
    {
        const Eigen::Matrix3d Hinv = H[o].inverse();
        for (int j = 0; j < P.all.size(); j++)
            if (others.labels[j] == (int)o)
            {
                members++;
                kept += matchCost(H[o], Hinv, P.all.src.col(j), P.all.dst.col(j),
                                  P.threshold) < 1;
            }
    }
    return members > 0 ? (double)kept / members : 0;
}

/** Joint refinement with removal of incompatible planes: after refining, every plane must keep
at least half of its matches (and minInliers) under its refined homography. Otherwise one plane
is removed, the others are settled again on their own homographies, and the refinement is
repeated. With 4 or more planes the removed plane is, among those that lost their matches, the
one without which the others agree best under their joint motion (othersAgreeWithout: from 3
or more planes that motion is well determined); with 3 or 2 planes, whose epipole is poorly
determined without one of them, the
plane that the joint motion fits worst (largest RefineHomographiesReport::planeConsistency, its
misfit relative to its own noise). The final matches are those of the refined homographies,
refined once more on them. */
static PlaneLabelling refineAndPrune(const LabellingProblem& P, PlaneLabelling L, int method,
                                     Eigen::Vector3d& epipole, bool& haveEpipole)
{
    const PlanePoints& all = P.all;
    haveEpipole = false;
    while (L.H.size() >= 2)
    {
        std::vector<Eigen::Matrix3d> H = L.H;
        std::vector<double> consistency;
        if (!refineJointly(all, L, method, H, &epipole, &haveEpipole, &consistency))
            return L;
        const std::vector<int> joint = assignMatches(P, H);
        std::vector<int> before(H.size(), 0), after(H.size(), 0);
        for (int j = 0; j < all.size(); j++)
        {
            if (L.labels[j] >= 0)
                before[L.labels[j]]++;
            if (joint[j] >= 0)
                after[joint[j]]++;
        }
        std::vector<char> flagged(H.size());
        bool incompatible = false;
        for (size_t k = 0; k < H.size(); k++)
        {
            flagged[k] = after[k] < 0.5 * before[k] || after[k] < P.minInliers;
            incompatible |= flagged[k] != 0;
        }
        int worst = -1;
        if (incompatible && H.size() >= 4)
        {
            double best = -1;
            for (size_t k = 0; k < H.size(); k++)
            {
                if (!flagged[k])
                    continue;
                const double agree = othersAgreeWithout(P, L, k);
                if (agree > best)
                {
                    best = agree;
                    worst = (int)k;
                }
            }
        }
        else if (incompatible && consistency.size() == H.size())
            worst = (int)(std::max_element(consistency.begin(), consistency.end()) -
                          consistency.begin());
        else if (incompatible)  // no consistency reported: the plane keeping the least
            for (size_t k = 0; k < H.size(); k++)
                if (worst < 0 || after[k] * before[worst] < after[worst] * before[k])
                    worst = (int)k;
        if (worst < 0)
        {
            // Compatible: refine once more on the matches of the refined homographies, unless
            // they are the matches just refined on.
            PlaneLabelling R;
            R.H = H;
            R.labels = joint;
            if (joint == L.labels)
                return R;
            if (refineJointly(all, R, method, R.H, &epipole, &haveEpipole))
                R.labels = assignMatches(P, R.H);
            return R;
        }
        haveEpipole = false;
        std::vector<Eigen::Matrix3d> rest = L.H;
        rest.erase(rest.begin() + worst);
        L = settleLabelling(P, rest);
    }
    return L;
}

/** The classification thresholds of the planes of L, a labelling at P.threshold: each plane's
kClassificationPerThreshold times the threshold its own noise level would give
(kThresholdPerSigma sigma_k, sigma_k from its matches alone), at most kClassificationPerThreshold
times P.threshold (the pooled noise level's). A plane whose matches fit it more tightly than the
image pair's pooled noise says takes fewer false matches near it; one with relief keeps the
pooled threshold. */
static std::vector<double> classificationThresholds(const LabellingProblem& P,
                                                    const PlaneLabelling& L)
{
    std::vector<double> thresholds;
    for (size_t k = 0; k < L.H.size(); k++)
    {
        const double sigma = inlierScale(P.all, L, P.threshold, (int)k);
        const double own = kThresholdPerSigma * sigma;
        thresholds.push_back(kClassificationPerThreshold *
                             (own > 0 && own < P.threshold ? own : P.threshold));
    }
    return thresholds;
}

/** The threshold estimated from the data (params.threshold = 0): from a labelling at threshold
epsilon, the noise level sigma of its matches (inlierScale), and the planes fitted again at
kThresholdPerSigma sigma, from the same proposals and the planes found; until the threshold
moves by less than 10 % (at most kThresholdPasses fits, each at most 3 times the previous
threshold). P.threshold is left at the threshold of the returned labelling. */
static PlaneLabelling withEstimatedThreshold(LabellingProblem& P,
                                             std::vector<Eigen::Matrix3d>& proposals,
                                             int maxPlanes, PlaneLabelling L)
{
    for (int pass = 1; pass < kThresholdPasses; pass++)
    {
        const double sigma = inlierScale(P.all, L, P.threshold);
        if (!(sigma > 0))
            break;
        const double next = std::min(kThresholdPerSigma * sigma, 3 * P.threshold);
        if (std::abs(next / P.threshold - 1) < 0.1)
            break;
        P.threshold = next;
        proposals.insert(proposals.end(), L.H.begin(), L.H.end());
        L = fitPlanes(P, proposals, maxPlanes);
    }
    return L;
}

}} // namespace multihomography::detail

int findMultipleHomographies(InputArray srcPoints, InputArray dstPoints,
                             OutputArrayOfArrays homographies, OutputArray labels,
                             const MultipleHomographiesParams& params)
{
    using namespace multihomography::detail;
    validateDiscoveryParams(params);
    LabellingProblem P;
    PlanePoints& all = P.all;
    // No matches at all is the documented empty result, whatever the empty array's shape.
    const Mat srcMat = srcPoints.getMat(), dstMat = dstPoints.getMat();
    all.src = srcMat.empty() ? Eigen::Matrix2Xd(2, 0) : readPointArray(srcMat, "srcPoints");
    all.dst = dstMat.empty() ? Eigen::Matrix2Xd(2, 0) : readPointArray(dstMat, "dstPoints");
    if (all.src.cols() != all.dst.cols())
        CV_Error_(Error::StsBadSize, ("dstPoints: expected as many points as srcPoints (%d), got "
                                      "%d", (int)all.src.cols(), (int)all.dst.cols()));
    const int n = all.size();

    PlaneLabelling L;
    L.labels.assign(n, -1);
    if (n >= 4)
    {
        P.threshold = params.threshold > 0 ? params.threshold : kInitialThreshold;
        P.minInliers = params.minInliers;
        P.k = std::min(params.neighbors, n - 1);
        P.neighbours = nearestNeighbours(all.src, P.k);
        P.smoothness = params.spatialWeight;
        P.seed = (uint64_t)params.seed;
        std::vector<Eigen::Matrix3d> proposals =
            proposeHomographies(all, P.neighbours, P.k, params.proposals, (uint64_t)params.seed);
        L = fitPlanes(P, proposals, params.maxPlanes);
        if (params.threshold == 0)
            L = withEstimatedThreshold(P, proposals, params.maxPlanes, L);
        Eigen::Vector3d epipole;
        bool haveEpipole = false;
        if (params.refineMethod != REFINE_HOMOGRAPHIES_DLT)
            L = refineAndPrune(P, L, params.refineMethod, epipole, haveEpipole);
        if (!haveEpipole && !L.H.empty())
            haveEpipole = epipoleFromParallax(all, L.H[0], P.threshold, epipole);
        if (params.threshold == 0 && !L.H.empty())
        {
            const std::vector<double> thresholds = classificationThresholds(P, L);
            P.threshold *= kClassificationPerThreshold;
            L = classifyMatches(P, L.H, thresholds);
        }
        if (haveEpipole)
            assignByEpipolarGeometry(P, epipole, L);
        L = ordered(L.H, L.labels);
    }

    const int K = (int)L.H.size();
    if (homographies.needed())
    {
        homographies.create(K, 1, CV_64F);
        for (int k = 0; k < K; k++)
        {
            const Vector9d h = vecRowMajor(L.H[k]).normalized();
            const Eigen::Matrix3d E = unvecRowMajor(h / findHomographyScale(h));
            Mat H;
            eigen2cv(E, H);
            homographies.create(3, 3, CV_64F, k, true);
            H.copyTo(homographies.getMat(k));
        }
    }
    if (labels.needed())
    {
        labels.create(n, 1, CV_32S);
        if (n > 0)
            Mat(L.labels, true).copyTo(labels.getMat());
    }
    return K;
}

} // namespace cv
