// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The public API: its conventions, overloads, report fields and noise-free exact recovery.

#include "test_precomp.hpp"

// The contract of cv::refineHomographies: input forms, outputs and report, overloads,
// invariances (plane order, similarity transforms), masks, determinism, exactness on noise-free
// data, two planes, pure rotation and nearly parallel planes.

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>

#include "test_common.hpp"
#include "scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace mhtest;
using namespace cv::multihomography;

// ---------------------------------------------------------------------------------------------
// Helpers

//! A synthetic scene of the paper's protocol; with numPlanes > 3 the generator may fail to find
//! visible configurations, so later seeds are tried.
SyntheticScene makeScene(int seed, int numPlanes = 3, double sigma = 1.0, double ratio = 1.0)
{
    SyntheticSceneParams sp;
    sp.numPlanes = numPlanes;
    sp.sigma = sigma;
    sp.ratio = ratio;
    sp.noisyPlane = numPlanes >= 3 ? 2 : -1;
    return sceneWithRetries(sp, seed);
}

RefineHomographiesParams paramsFor(int method, int solver = REFINE_HOMOGRAPHIES_SOLVER_LM,
                                   bool weighted = true,
                                   int init = REFINE_HOMOGRAPHIES_INIT_BOTH)
{
    RefineHomographiesParams p;
    p.method = method;
    p.solver = solver;
    p.weighted = weighted;
    p.initialization = init;
    return p;
}

struct Result
{
    std::vector<Mat> H;
    RefineHomographiesReport report;
    double rms = 0;
};

Result refine(InputArrayOfArrays src, InputArrayOfArrays dst,
              const RefineHomographiesParams& p = RefineHomographiesParams(),
              InputArrayOfArrays masks = noArray(), InputArrayOfArrays initial = noArray())
{
    Result r;
    r.rms = refineHomographies(src, dst, r.H, r.report, p, masks, initial);
    return r;
}

Mat scaledToH33(const Mat& H)
{
    return H / H.at<double>(2, 2);
}

//! max |A_k - B_k| / max |B_k| over the planes, both scaled to h33 = 1.
double relativeDifference(const std::vector<Mat>& A, const std::vector<Mat>& B)
{
    CV_Assert(A.size() == B.size());
    double diff = 0, scale = 0;
    for (size_t k = 0; k < A.size(); k++)
    {
        const Mat a = scaledToH33(A[k]), b = scaledToH33(B[k]);
        diff = std::max(diff, cv::norm(a, b, NORM_INF));
        scale = std::max(scale, cv::norm(b, NORM_INF));
    }
    return diff / scale;
}

bool sameResult(const Result& a, const Result& b)
{
    const RefineHomographiesReport &x = a.report, &y = b.report;
    return bitIdentical(a.H, b.H) && std::memcmp(&a.rms, &b.rms, sizeof(double)) == 0 &&
           bitIdentical(x.t, y.t) && bitIdentical(x.subspace, y.subspace) &&
           bitIdentical(x.normalization, y.normalization) &&
           bitIdentical(x.covariances, y.covariances) && x.objective == y.objective &&
           x.iterations == y.iterations && x.initialization == y.initialization &&
           x.objectiveFromHomographies == y.objectiveFromHomographies &&
           x.objectiveFromEpipole == y.objectiveFromEpipole &&
           x.objectiveFromInitial == y.objectiveFromInitial && x.sigmas == y.sigmas &&
           x.planeConsistency == y.planeConsistency && x.status == y.status &&
           x.message == y.message;
}

//! Row-major vectorization of a 3x3 matrix as a 9x1 column.
Mat vec9(const Mat& H)
{
    return H.reshape(1, 9).clone();
}

//! The 9 x n matrix of the homographies, each column of unit norm, optionally in the frame
//! x_n = T x, x'_n = T' x' (H_n = T' H T^-1).
Mat stackUnitColumns(const std::vector<Mat>& H, const std::vector<Mat>& frame = {})
{
    Mat out(9, (int)H.size(), CV_64F);
    for (size_t k = 0; k < H.size(); k++)
    {
        const Mat h = frame.empty() ? H[k] : Mat(frame[1] * H[k] * frame[0].inv());
        const Mat v = vec9(h);
        Mat(v / cv::norm(v)).copyTo(out.col((int)k));
    }
    return out;
}

Mat singularValues(const Mat& A)
{
    Mat w;
    SVD::compute(A, w, SVD::NO_UV);
    return w;
}

//! Distance between two unit 3-vectors up to sign.
double directionDistance(const Mat& a, const Mat& b)
{
    return std::min(cv::norm(a - b), cv::norm(a + b));
}

double meanErrorIndex(const std::vector<Mat>& H, const SyntheticScene& sc)
{
    double sum = 0;
    for (size_t k = 0; k < H.size(); k++)
        sum += homographyErrorIndex(H[k], sc.cleanSrc[k], sc.cleanDst[k]);
    return sum / (double)H.size();
}

//! Coordinates rounded to float, kept as CV_64F, so that float and double input are identical.
SyntheticScene roundedToFloat(SyntheticScene sc)
{
    for (std::vector<Mat>* sets : {&sc.srcPoints, &sc.dstPoints})
        for (Mat& m : *sets)
        {
            Mat f;
            m.convertTo(f, CV_32F);
            f.convertTo(m, CV_64F);
        }
    return sc;
}

template <typename P>
std::vector<std::vector<P> > asPointVectors(const std::vector<Mat>& sets)
{
    std::vector<std::vector<P> > out;
    for (const Mat& m : sets)
    {
        std::vector<P> v;
        for (int j = 0; j < m.rows; j++)
            v.push_back(P((typename P::value_type)m.at<double>(j, 0),
                          (typename P::value_type)m.at<double>(j, 1)));
        out.push_back(v);
    }
    return out;
}

std::vector<Mat> converted(const std::vector<Mat>& sets, int depth, int channels)
{
    std::vector<Mat> out;
    for (const Mat& m : sets)
    {
        Mat c;
        m.convertTo(c, depth);
        out.push_back(c.reshape(channels).clone());
    }
    return out;
}

const int kMethods[] = {REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_DLT};

// ---------------------------------------------------------------------------------------------
// (a) Input forms

TEST(MultiHomography_Api, input_forms_agree)
{
    const SyntheticScene sc = roundedToFloat(makeScene(11));
    for (int method : kMethods)
    {
        SCOPED_TRACE(method);
        const RefineHomographiesParams p = paramsFor(method);
        const Result ref = refine(sc.srcPoints, sc.dstPoints, p);
        std::vector<Result> others;
        others.push_back(refine(converted(sc.srcPoints, CV_64F, 2),
                                converted(sc.dstPoints, CV_64F, 2), p));  // Nx1 CV_64FC2
        others.push_back(refine(converted(sc.srcPoints, CV_32F, 1),
                                converted(sc.dstPoints, CV_32F, 1), p));  // Nx2 CV_32F
        others.push_back(refine(converted(sc.srcPoints, CV_32F, 2),
                                converted(sc.dstPoints, CV_32F, 2), p));  // Nx1 CV_32FC2
        others.push_back(refine(asPointVectors<Point2f>(sc.srcPoints),
                                asPointVectors<Point2f>(sc.dstPoints), p));
        others.push_back(refine(asPointVectors<Point2d>(sc.srcPoints),
                                asPointVectors<Point2d>(sc.dstPoints), p));
        // Mixed: float view 1, double view 2.
        others.push_back(refine(asPointVectors<Point2f>(sc.srcPoints), sc.dstPoints, p));
        for (size_t i = 0; i < others.size(); i++)
        {
            SCOPED_TRACE(i);
            ASSERT_EQ(ref.H.size(), others[i].H.size());
            EXPECT_LT(relativeDifference(others[i].H, ref.H), 1e-12);
            EXPECT_NEAR(others[i].rms, ref.rms, 1e-12 * ref.rms);
        }
    }
}

//! Coordinates rounded to integers, kept as CV_64F: the float64 equivalent of CV_32S input.
SyntheticScene roundedToInt(SyntheticScene sc)
{
    for (std::vector<Mat>* sets : {&sc.srcPoints, &sc.dstPoints})
        for (Mat& m : *sets)
        {
            Mat i;
            m.convertTo(i, CV_32S);
            i.convertTo(m, CV_64F);
        }
    return sc;
}

// Integer coordinates (CV_32S, as cv::findHomography takes them) are read as doubles: the same
// result as the equivalent CV_64F input, bit for bit.
TEST(MultiHomography_Api, integer_points_agree_with_double)
{
    const SyntheticScene sc = roundedToInt(makeScene(11));
    for (int method : kMethods)
    {
        SCOPED_TRACE(method);
        const RefineHomographiesParams p = paramsFor(method);
        const Result ref = refine(sc.srcPoints, sc.dstPoints, p);
        std::vector<Result> others;
        others.push_back(refine(converted(sc.srcPoints, CV_32S, 1),
                                converted(sc.dstPoints, CV_32S, 1), p));  // Nx2 CV_32S
        others.push_back(refine(converted(sc.srcPoints, CV_32S, 2),
                                converted(sc.dstPoints, CV_32S, 2), p));  // Nx1 CV_32SC2
        others.push_back(refine(asPointVectors<Point>(sc.srcPoints),
                                asPointVectors<Point>(sc.dstPoints), p));  // vector<Point>
        // Mixed: integer view 1, double view 2.
        others.push_back(refine(asPointVectors<Point>(sc.srcPoints), sc.dstPoints, p));
        for (size_t i = 0; i < others.size(); i++)
        {
            SCOPED_TRACE(i);
            EXPECT_TRUE(sameResult(others[i], ref));
        }
        // The plain overload too.
        std::vector<Mat> H;
        const double rms = refineHomographies(converted(sc.srcPoints, CV_32S, 1),
                                              converted(sc.dstPoints, CV_32S, 1), H, p);
        EXPECT_EQ(rms, ref.rms);
        EXPECT_TRUE(bitIdentical(H, ref.H));
    }
}

TEST(MultiHomography_Api, integer_points_find_multiple_homographies)
{
    const SyntheticScene sc = roundedToInt(makeScene(11));
    Mat src, dst;
    cv::vconcat(sc.srcPoints, src);
    cv::vconcat(sc.dstPoints, dst);
    std::vector<Mat> H64, H32;
    Mat labels64, labels32;
    const int found64 = findMultipleHomographies(src, dst, H64, labels64);
    Mat src32, dst32;
    src.convertTo(src32, CV_32S);
    dst.convertTo(dst32, CV_32S);
    for (int channels : {1, 2})
    {
        SCOPED_TRACE(channels);
        const int found32 = findMultipleHomographies(src32.reshape(channels),
                                                     dst32.reshape(channels), H32, labels32);
        EXPECT_EQ(found32, found64);
        EXPECT_TRUE(bitIdentical(H32, H64));
        ASSERT_EQ(labels32.total(), labels64.total());
        EXPECT_EQ(cv::norm(labels32, labels64, NORM_INF), 0);
    }
    std::vector<Point> srcV, dstV;
    for (int j = 0; j < src.rows; j++)
    {
        srcV.push_back(Point(src32.at<int>(j, 0), src32.at<int>(j, 1)));
        dstV.push_back(Point(dst32.at<int>(j, 0), dst32.at<int>(j, 1)));
    }
    const int foundV = findMultipleHomographies(srcV, dstV, H32, labels32);
    EXPECT_EQ(foundV, found64);
    EXPECT_TRUE(bitIdentical(H32, H64));
    EXPECT_EQ(cv::norm(labels32, labels64, NORM_INF), 0);
}

// ---------------------------------------------------------------------------------------------
// (b) Outputs and report

void expectSymmetricPsd(const Mat& C)
{
    ASSERT_EQ(Size(9, 9), C.size());
    ASSERT_EQ(CV_64F, C.type());
    const double scale = cv::norm(C, NORM_INF);
    EXPECT_GT(scale, 0);
    EXPECT_LE(cv::norm(C, C.t(), NORM_INF), 1e-12 * scale);
    Mat w;
    eigen(Mat((C + C.t()) / 2), w);
    double lo;
    minMaxLoc(w, &lo);
    EXPECT_GE(lo, -1e-12 * scale);
}

TEST(MultiHomography_Api, outputs_and_report)
{
    const SyntheticScene sc = makeScene(4);
    const int n = (int)sc.srcPoints.size();
    const Result r = refine(sc.srcPoints, sc.dstPoints);
    const RefineHomographiesReport& rep = r.report;
    ASSERT_EQ((size_t)n, r.H.size());
    for (const Mat& H : r.H)
    {
        EXPECT_EQ(Size(3, 3), H.size());
        EXPECT_EQ(CV_64F, H.type());
        EXPECT_EQ(1.0, H.at<double>(2, 2));
    }
    EXPECT_NEAR(r.rms, rmsSymmetricTransfer(sc.srcPoints, sc.dstPoints, r.H), 1e-10 * r.rms);

    EXPECT_EQ(0, rep.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY);
    ASSERT_EQ(Size(1, 3), rep.t.size());
    EXPECT_EQ(CV_64F, rep.t.type());
    EXPECT_NEAR(1.0, cv::norm(rep.t), 1e-12);
    ASSERT_EQ(Size(4, 9), rep.subspace.size());
    EXPECT_EQ(CV_64F, rep.subspace.type());
    EXPECT_LT(cv::norm(rep.subspace.t() * rep.subspace, Mat::eye(4, 4, CV_64F), NORM_INF), 1e-12);
    ASSERT_EQ(2u, rep.normalization.size());
    for (const Mat& T : rep.normalization)
    {
        EXPECT_EQ(Size(3, 3), T.size());
        EXPECT_EQ(CV_64F, T.type());
        EXPECT_GT(std::abs(determinant(T)), 0);
    }
    ASSERT_EQ((size_t)n, rep.sigmas.size());
    for (double s : rep.sigmas)
        EXPECT_GT(s, 0);
    ASSERT_EQ((size_t)n, rep.covariances.size());
    for (const Mat& C : rep.covariances)
    {
        expectSymmetricPsd(C);
        // h33 is fixed to 1, so the covariance has no h33 row or column.
        EXPECT_LE(cv::norm(C.row(8), NORM_INF), 1e-12 * cv::norm(C, NORM_INF));
    }
    EXPECT_GT(rep.iterations, 0);
    EXPECT_TRUE(rep.initialization == REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES ||
                rep.initialization == REFINE_HOMOGRAPHIES_INIT_EPIPOLE)
        << rep.initialization;
    EXPECT_GE(rep.objective, 0);
    EXPECT_GE(rep.objectiveFromHomographies, 0);  // both ran (3 planes, INIT_BOTH)
    EXPECT_GE(rep.objectiveFromEpipole, 0);
    EXPECT_EQ(std::min(rep.objectiveFromHomographies, rep.objectiveFromEpipole), rep.objective);
    EXPECT_EQ(rep.initialization == REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES
                  ? rep.objectiveFromHomographies
                  : rep.objectiveFromEpipole,
              rep.objective);
    ASSERT_EQ((size_t)n, rep.planeConsistency.size());
    for (double c : rep.planeConsistency)
        EXPECT_TRUE(std::isfinite(c));
    EXPECT_FALSE(rep.message.empty());

    // A single initialization reports -1 for the other.
    const Result rh = refine(sc.srcPoints, sc.dstPoints,
                             paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_SOLVER_LM,
                                       true, REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES));
    EXPECT_EQ(REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES, rh.report.initialization);
    EXPECT_EQ(-1, rh.report.objectiveFromEpipole);
    EXPECT_EQ(rh.report.objectiveFromHomographies, rh.report.objective);
}

// INIT_INITIAL: (8) from the t of the caller's homographies. From the true ones it reaches at
// least the lower of the usual two minima (in this scene, where both find the same minimum),
// the three bits together keep the lowest, and the noise-free scene is recovered exactly.
TEST(MultiHomography_Api, initialization_from_initial_homographies)
{
    const SyntheticScene sc = makeScene(11);
    std::vector<Mat> masks;
    for (const Mat& m : sc.srcPoints)
        masks.push_back(Mat::ones(m.rows, 1, CV_8U));
    const RefineHomographiesParams pBoth = paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE);
    const Result both = refine(sc.srcPoints, sc.dstPoints, pBoth);
    const RefineHomographiesParams pInit = paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE,
                                                     REFINE_HOMOGRAPHIES_SOLVER_LM, true,
                                                     REFINE_HOMOGRAPHIES_INIT_INITIAL);
    const Result fromTruth = refine(sc.srcPoints, sc.dstPoints, pInit, masks, sc.homographies);
    EXPECT_EQ(REFINE_HOMOGRAPHIES_INIT_INITIAL, fromTruth.report.initialization);
    EXPECT_EQ(-1, fromTruth.report.objectiveFromHomographies);
    EXPECT_EQ(-1, fromTruth.report.objectiveFromEpipole);
    EXPECT_EQ(fromTruth.report.objective, fromTruth.report.objectiveFromInitial);
    EXPECT_EQ(-1, both.report.objectiveFromInitial);
    EXPECT_NEAR(both.report.objective, fromTruth.report.objective,
                1e-6 * both.report.objective);

    const RefineHomographiesParams pAll = paramsFor(
        REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_SOLVER_LM, true,
        REFINE_HOMOGRAPHIES_INIT_BOTH | REFINE_HOMOGRAPHIES_INIT_INITIAL);
    const RefineHomographiesReport all =
        refine(sc.srcPoints, sc.dstPoints, pAll, masks, sc.homographies).report;
    EXPECT_EQ(std::min(std::min(all.objectiveFromHomographies, all.objectiveFromEpipole),
                       all.objectiveFromInitial), all.objective);
    EXPECT_GE(all.objectiveFromInitial, 0);

    const Result clean = refine(sc.cleanSrc, sc.cleanDst, pInit, noArray(), sc.homographies);
    for (size_t i = 0; i < sc.homographies.size(); i++)
        EXPECT_LT(cv::norm(scaledToH33(clean.H[i]) - scaledToH33(sc.homographies[i]), NORM_INF),
                  1e-8) << i;
}

// INIT_INITIAL with 2 planes (t from the homology of the caller's homographies, stop 39; until
// then 2 planes needed INIT_EPIPOLE): alone it runs, and the noise-free scene is recovered.
TEST(MultiHomography_Api, initialization_from_initial_homographies_two_planes)
{
    multihomography::SyntheticSceneParams sp;
    sp.numPlanes = 2;
    sp.noisyPlane = -1;
    const SyntheticScene sc = multihomography::generateSyntheticScene(sp, 3);
    const RefineHomographiesParams pInit = paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE,
                                                     REFINE_HOMOGRAPHIES_SOLVER_LM, true,
                                                     REFINE_HOMOGRAPHIES_INIT_INITIAL);
    const Result clean = refine(sc.cleanSrc, sc.cleanDst, pInit, noArray(), sc.homographies);
    EXPECT_EQ(REFINE_HOMOGRAPHIES_INIT_INITIAL, clean.report.initialization);
    EXPECT_EQ(-1, clean.report.objectiveFromEpipole);
    for (size_t i = 0; i < sc.homographies.size(); i++)
        EXPECT_LT(cv::norm(scaledToH33(clean.H[i]) - scaledToH33(sc.homographies[i]), NORM_INF),
                  1e-8) << i;
}

TEST(MultiHomography_Api, dlt_report)
{
    const SyntheticScene sc = makeScene(4);
    const Result r = refine(sc.srcPoints, sc.dstPoints, paramsFor(REFINE_HOMOGRAPHIES_DLT));
    EXPECT_TRUE(r.report.t.empty());
    EXPECT_TRUE(r.report.subspace.empty());
    EXPECT_TRUE(r.report.planeConsistency.empty());
    EXPECT_EQ(0, r.report.objective);
    ASSERT_EQ(3u, r.report.sigmas.size());
    ASSERT_EQ(3u, r.report.covariances.size());
    for (const Mat& C : r.report.covariances)
        expectSymmetricPsd(C);
    EXPECT_NEAR(r.rms, rmsSymmetricTransfer(sc.srcPoints, sc.dstPoints, r.H), 1e-10 * r.rms);
    for (const Mat& H : r.H)
        EXPECT_EQ(1.0, H.at<double>(2, 2));
}

TEST(MultiHomography_Api, sigmas_and_consistency_statistics)
{
    // Plane 2 is 3 times noisier than the others.
    const int scenes = 50;
    std::vector<double> ratio(3, 0.0);
    std::vector<double> consistency;
    for (int seed = 0; seed < scenes; seed++)
    {
        const SyntheticScene sc = makeScene(100 + seed, 3, 1.0, 3.0);
        const Result r = refine(sc.srcPoints, sc.dstPoints);
        ASSERT_EQ(3u, r.report.sigmas.size());
        for (int k = 0; k < 3; k++)
            ratio[k] += r.report.sigmas[k] / sc.sigmas[k] / scenes;
        consistency.insert(consistency.end(), r.report.planeConsistency.begin(),
                           r.report.planeConsistency.end());
    }
    const double middle = median(consistency);
    std::printf("[api] mean estimated / true sigma per plane over %d scenes: %.3f %.3f %.3f; "
                "median planeConsistency %.3f, largest %.1f\n", scenes, ratio[0], ratio[1],
                ratio[2], middle, *std::max_element(consistency.begin(), consistency.end()));
    for (int k = 0; k < 3; k++)
        EXPECT_NEAR(1.0, ratio[k], 0.3) << "plane " << k;
    // chi^2_5 (median 4.35) when the subspace is known; less since it is fitted to the same
    // data. The median, since one scene whose subspace is wrong (seed 104: 209 and 3780, its
    // planes flagged REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE) decides the mean (34.5).
    EXPECT_GT(middle, 0.5);
    EXPECT_LT(middle, 4.35);
}

// ---------------------------------------------------------------------------------------------
// (c) Overloads

TEST(MultiHomography_Api, overloads_agree)
{
    const SyntheticScene sc = makeScene(6);
    for (int method : kMethods)
    {
        const RefineHomographiesParams p = paramsFor(method);
        std::vector<Mat> H;
        const double rms = refineHomographies(sc.srcPoints, sc.dstPoints, H, p);
        const Result r = refine(sc.srcPoints, sc.dstPoints, p);
        EXPECT_TRUE(bitIdentical(H, r.H));
        EXPECT_EQ(rms, r.rms);
        // Default parameters are those of RefineHomographiesParams().
        std::vector<Mat> Hd;
        refineHomographies(sc.srcPoints, sc.dstPoints, Hd);
        const Result rd = refine(sc.srcPoints, sc.dstPoints, paramsFor(method));
        if (method == REFINE_HOMOGRAPHIES_SUBSPACE)
            EXPECT_TRUE(bitIdentical(Hd, rd.H));
    }
    // Output into a std::vector<Mat> that already holds other matrices.
    std::vector<Mat> H(5, Mat::zeros(2, 2, CV_8U));
    refineHomographies(sc.srcPoints, sc.dstPoints, H);
    ASSERT_EQ(3u, H.size());
    for (const Mat& h : H)
        EXPECT_EQ(CV_64F, h.type());
}

// ---------------------------------------------------------------------------------------------
// (d) Plane order

TEST(MultiHomography_Api, permuting_planes_permutes_outputs)
{
    const SyntheticScene sc = makeScene(8, 4);
    const int perm[] = {2, 0, 3, 1};  // plane k of the permuted input is plane perm[k]
    std::vector<Mat> src, dst;
    for (int k : perm)
    {
        src.push_back(sc.srcPoints[k]);
        dst.push_back(sc.dstPoints[k]);
    }
    for (int method : kMethods)
    {
        SCOPED_TRACE(method);
        const Result a = refine(sc.srcPoints, sc.dstPoints, paramsFor(method));
        const Result b = refine(src, dst, paramsFor(method));
        std::vector<Mat> aPermuted;
        for (int k = 0; k < 4; k++)
        {
            aPermuted.push_back(a.H[perm[k]]);
            EXPECT_NEAR(a.report.sigmas[perm[k]], b.report.sigmas[k],
                        1e-9 * a.report.sigmas[perm[k]]);
        }
        EXPECT_LT(relativeDifference(b.H, aPermuted), 1e-9);
        EXPECT_NEAR(a.rms, b.rms, 1e-9 * a.rms);
        EXPECT_EQ(a.report.status, b.report.status);
        if (method == REFINE_HOMOGRAPHIES_SUBSPACE)
        {
            EXPECT_LT(directionDistance(a.report.t, b.report.t), 1e-9);
            EXPECT_NEAR(a.report.objective, b.report.objective, 1e-9 * a.report.objective);
            for (int k = 0; k < 4; k++)
                EXPECT_NEAR(a.report.planeConsistency[perm[k]], b.report.planeConsistency[k],
                            1e-6 * (1 + std::abs(a.report.planeConsistency[perm[k]])));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (e) Similarity transforms of the images

Mat similarity(double angle, double scale, double tx, double ty)
{
    const double c = scale * std::cos(angle), s = scale * std::sin(angle);
    return Mat(Matx33d(c, -s, tx, s, c, ty, 0, 0, 1));
}

std::vector<Mat> transformed(const std::vector<Mat>& sets, const Mat& S)
{
    std::vector<Mat> out;
    for (const Mat& m : sets)
    {
        Mat t;
        perspectiveTransform(m.reshape(2), t, S);
        out.push_back(t.reshape(1));
    }
    return out;
}

// The noise model is isotropic with the same sigma in both images, so a similarity with the
// same scale in both images is an exact invariance of every estimator. The DLT (algebraic, each
// plane normalized on its own) is invariant to any pair of similarities; the covariance-weighted
// SUBSPACE estimator is not when the scales differ, since the relative noise of the two views
// then changes (and with it the optimal estimate).
TEST(MultiHomography_Api, similarity_covariance)
{
    struct Case
    {
        int method;
        double scale1, scale2;
    };
    const Case cases[] = {{REFINE_HOMOGRAPHIES_DLT, 2.5, 0.7},
                          {REFINE_HOMOGRAPHIES_DLT, 2.5, 2.5},
                          {REFINE_HOMOGRAPHIES_SUBSPACE, 2.5, 2.5},
                          {REFINE_HOMOGRAPHIES_SUBSPACE, 0.3, 0.3}};
    for (const Case& c : cases)
    {
        const Mat S1 = similarity(0.52, c.scale1, 100, -50);
        const Mat S2 = similarity(-1.2, c.scale2, -30, 400);
        for (int seed = 20; seed < 25; seed++)
        {
            SCOPED_TRACE(::testing::Message() << "seed " << seed << " method " << c.method
                                              << " scales " << c.scale1 << ", " << c.scale2);
            const SyntheticScene sc = makeScene(seed);
            const Result a = refine(sc.srcPoints, sc.dstPoints, paramsFor(c.method));
            const Result b = refine(transformed(sc.srcPoints, S1), transformed(sc.dstPoints, S2),
                                    paramsFor(c.method));
            std::vector<Mat> expected;
            for (const Mat& H : a.H)
                expected.push_back(S2 * H * S1.inv());
            // The solvers stop on a change of their objective (1e-10 absolute; 1e-6 relative in
            // the passes of SUBSPACE's transfer step), which bounds how closely two equivalent
            // problems agree.
            EXPECT_LT(relativeDifference(b.H, expected), 1e-5);
            EXPECT_EQ(a.report.status, b.report.status);
            ASSERT_EQ(a.report.t.empty(), b.report.t.empty());
            if (!a.report.t.empty())
            {
                const Mat t = S2 * a.report.t;
                // t comes out of the iterative solver of (8): looser than the homographies.
                // With 3 planes (8) can be nearly flat along t, and the transfer step's passes,
                // which stop at 1e-6 of (8), then decide how closely t agrees: seed 24 at scale
                // 0.3 gives 2.0e-4 (1e-7 with passes to 1e-12; criteria.epsilon 1e-13 instead
                // of 1e-10 changes nothing).
                EXPECT_LT(directionDistance(b.report.t, t / cv::norm(t)), 5e-4);
            }
            if (c.scale1 == c.scale2)
                for (size_t k = 0; k < a.report.sigmas.size(); k++)
                    EXPECT_NEAR(c.scale1 * a.report.sigmas[k], b.report.sigmas[k],
                                1e-7 * b.report.sigmas[k]);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (f) Masks and initial homographies

//! Appends `count` gross outliers to every plane; masks[k] marks the original points.
void appendOutliers(const SyntheticScene& sc, int count, uint64 seed, std::vector<Mat>& src,
                    std::vector<Mat>& dst, std::vector<Mat>& masks)
{
    RNG rng(seed);
    src.clear();
    dst.clear();
    masks.clear();
    for (size_t k = 0; k < sc.srcPoints.size(); k++)
    {
        Mat s = sc.srcPoints[k].clone(), d = sc.dstPoints[k].clone();
        const Matx33d H(sc.homographies[k]);
        for (int i = 0; i < count; i++)
        {
            Mat a(1, 2, CV_64F), b(1, 2, CV_64F);
            do
            {
                rng.fill(a, RNG::UNIFORM, -256, 256);
                rng.fill(b, RNG::UNIFORM, -256, 256);
            } while (cv::norm(transfer(H, pointAt(a, 0)) - pointAt(b, 0)) < 30);
            s.push_back(a);
            d.push_back(b);
        }
        Mat m = Mat::zeros(s.rows, 1, CV_8U);
        m.rowRange(0, sc.srcPoints[k].rows).setTo(1);
        src.push_back(s);
        dst.push_back(d);
        masks.push_back(m);
    }
}

//! The inliers of the initial homographies by the documented rule (symmetric transfer error
//! below the threshold), computed independently.
std::vector<Mat> inliersOf(const std::vector<Mat>& src, const std::vector<Mat>& dst,
                           const std::vector<Mat>& H, double threshold)
{
    std::vector<Mat> masks;
    for (size_t k = 0; k < H.size(); k++)
    {
        const Matx33d h(H[k]), hi = h.inv();
        Mat m(src[k].rows, 1, CV_8U);
        for (int j = 0; j < src[k].rows; j++)
        {
            const Point2d x = pointAt(src[k], j), xp = pointAt(dst[k], j);
            const Point2d a = transfer(h, x) - xp, b = transfer(hi, xp) - x;
            m.at<uchar>(j) = a.dot(a) + b.dot(b) < threshold * threshold;
        }
        masks.push_back(m);
    }
    return masks;
}

TEST(MultiHomography_Api, masks_exclude_outliers)
{
    for (int method : kMethods)
    {
        SCOPED_TRACE(method);
        const SyntheticScene sc = makeScene(31);
        std::vector<Mat> src, dst, masks;
        appendOutliers(sc, 7, 5, src, dst, masks);
        const RefineHomographiesParams p = paramsFor(method);
        const Result clean = refine(sc.srcPoints, sc.dstPoints, p);
        const Result masked = refine(src, dst, p, masks);
        EXPECT_TRUE(sameResult(clean, masked));
        EXPECT_NEAR(masked.rms, rmsSymmetricTransfer(src, dst, masked.H, masks),
                    1e-10 * masked.rms);
        // The outliers matter when not masked.
        const Result all = refine(src, dst, p);
        EXPECT_GT(relativeDifference(all.H, clean.H), 1e-3);
        // Masks as 1xN rows with other nonzero values, or as vectors of uchar.
        std::vector<Mat> rows;
        std::vector<std::vector<uchar> > vectors;
        for (const Mat& m : masks)
        {
            rows.push_back(m.t() * 200);
            vectors.push_back(std::vector<uchar>(m.begin<uchar>(), m.end<uchar>()));
        }
        EXPECT_TRUE(bitIdentical(clean.H, refine(src, dst, p, rows).H));
        EXPECT_TRUE(bitIdentical(clean.H, refine(src, dst, p, vectors).H));
    }
}

TEST(MultiHomography_Api, initial_homographies_select_inliers)
{
    // sigma 0.3: the symmetric transfer error of the genuine points stays far below 3 px.
    const SyntheticScene sc = makeScene(32, 3, 0.3);
    std::vector<Mat> src, dst, masks;
    appendOutliers(sc, 7, 6, src, dst, masks);
    const std::vector<Mat> expected = inliersOf(src, dst, sc.homographies, 3.0);
    for (size_t k = 0; k < masks.size(); k++)
        ASSERT_EQ(0, cv::norm(expected[k], masks[k], NORM_INF)) << "plane " << k;
    for (int method : kMethods)
    {
        SCOPED_TRACE(method);
        RefineHomographiesParams p = paramsFor(method);
        p.inlierThreshold = 3;
        const Result clean = refine(sc.srcPoints, sc.dstPoints, p);
        const Result viaH = refine(src, dst, p, noArray(), sc.homographies);
        EXPECT_TRUE(sameResult(clean, viaH));
        // Masks take precedence over the initial homographies.
        const Result both = refine(src, dst, p, masks, std::vector<Mat>(3, Mat::eye(3, 3,
                                                                                    CV_64F)));
        EXPECT_TRUE(sameResult(clean, both));
    }
    // A tighter threshold drops genuine points too, exactly by the documented rule.
    RefineHomographiesParams p;
    p.inlierThreshold = 0.6;
    const std::vector<Mat> tight = inliersOf(src, dst, sc.homographies, 0.6);
    int kept = 0, genuine = 0;
    for (size_t k = 0; k < tight.size(); k++)
    {
        kept += countNonZero(tight[k]);
        genuine += sc.srcPoints[k].rows;
    }
    std::printf("[api] inlierThreshold 0.6 keeps %d of %d genuine points\n", kept, genuine);
    EXPECT_LT(kept, genuine);
    EXPECT_TRUE(sameResult(refine(src, dst, p, tight), refine(src, dst, p, noArray(),
                                                                  sc.homographies)));
}

// ---------------------------------------------------------------------------------------------
// (g) Determinism

TEST(MultiHomography_Api, deterministic)
{
    const SyntheticScene sc = makeScene(40, 4);
    const int solvers[] = {REFINE_HOMOGRAPHIES_SOLVER_LM, REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION};
    for (int solver : solvers)
    {
        const RefineHomographiesParams p = paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE, solver);
        EXPECT_TRUE(sameResult(refine(sc.srcPoints, sc.dstPoints, p),
                                 refine(sc.srcPoints, sc.dstPoints, p)));
    }
    const RefineHomographiesParams dlt = paramsFor(REFINE_HOMOGRAPHIES_DLT);
    EXPECT_TRUE(sameResult(refine(sc.srcPoints, sc.dstPoints, dlt),
                             refine(sc.srcPoints, sc.dstPoints, dlt)));
}

// ---------------------------------------------------------------------------------------------
// (h) Noise-free scenes

struct Variant
{
    std::string name;
    RefineHomographiesParams params;
};

std::vector<Variant> allVariants(bool withRank4)
{
    std::vector<Variant> v;
    v.push_back({"DLT", paramsFor(REFINE_HOMOGRAPHIES_DLT)});
    const int solvers[] = {REFINE_HOMOGRAPHIES_SOLVER_LM, REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION};
    const int inits[] = {REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES, REFINE_HOMOGRAPHIES_INIT_EPIPOLE,
                         REFINE_HOMOGRAPHIES_INIT_BOTH};
    for (int solver : solvers)
        for (int weighted = 0; weighted < 2; weighted++)
            for (int init : inits)
            {
                v.push_back({cv::format("SUBSPACE %s %s init %d",
                                        solver == REFINE_HOMOGRAPHIES_SOLVER_LM ? "LM" : "ALT",
                                        weighted ? "weighted" : "unweighted", init),
                             paramsFor(REFINE_HOMOGRAPHIES_SUBSPACE, solver, weighted != 0,
                                       init)});
            }
    if (withRank4)
        v.push_back({"RANK4", paramsFor(REFINE_HOMOGRAPHIES_RANK4)});
    return v;
}

//! The subspace structure of a SUBSPACE result: in the report's normalized frame, every
//! homography lies in span(subspace), U_t = t_n kron I_3 (t_n = T' t) lies in it too, and the
//! components of the homographies orthogonal to U_t are all parallel (H_i - u d_i in U_t).
void expectSubspaceStructure(const Result& r, double tolerance,
                             const std::vector<int>& planes = {})
{
    const RefineHomographiesReport& rep = r.report;
    ASSERT_EQ(Size(4, 9), rep.subspace.size());
    ASSERT_EQ(2u, rep.normalization.size());
    const Mat& U = rep.subspace;
    const Mat P = Mat::eye(9, 9, CV_64F) - U * U.t();
    std::vector<Mat> H;
    for (size_t k = 0; k < r.H.size(); k++)
        if (planes.empty() || std::find(planes.begin(), planes.end(), (int)k) != planes.end())
            H.push_back(r.H[k]);
    const Mat Hn = stackUnitColumns(H, rep.normalization);
    EXPECT_LT(cv::norm(P * Hn, NORM_INF), tolerance) << "homographies outside the subspace";
    if (rep.t.empty())
        return;
    Mat tn = rep.normalization[1] * rep.t;
    tn /= cv::norm(tn);
    Mat Ut = Mat::zeros(9, 3, CV_64F);
    for (int r3 = 0; r3 < 3; r3++)
        for (int c = 0; c < 3; c++)
            Ut.at<double>(3 * r3 + c, c) = tn.at<double>(r3);
    EXPECT_LT(cv::norm(P * Ut, NORM_INF), tolerance) << "U_t outside the subspace";
    const Mat residual = (Mat::eye(9, 9, CV_64F) - Ut * Ut.t()) * Hn;
    const Mat w = singularValues(residual);
    EXPECT_LT(w.at<double>(1), tolerance * w.at<double>(0))
        << "H_i - U_t v_i are not all parallel: " << w.t();
}

TEST(MultiHomography_Api, noise_free_exact_recovery)
{
    const int planeCounts[] = {3, 5};
    for (int n : planeCounts)
    {
        const SyntheticScene sc = makeScene(50, n, 0.0);
        for (const Variant& v : allVariants(n >= 5))
        {
            SCOPED_TRACE(::testing::Message() << n << " planes, " << v.name);
            const Result r = refine(sc.srcPoints, sc.dstPoints, v.params);
            ASSERT_EQ((size_t)n, r.H.size());
            EXPECT_LT(relativeDifference(r.H, sc.homographies), 1e-8);
            EXPECT_EQ(0, r.report.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY);
            EXPECT_LT(r.rms, 1e-8);
            if (v.params.method == REFINE_HOMOGRAPHIES_SUBSPACE)
            {
                ASSERT_FALSE(r.report.t.empty());
                EXPECT_LT(directionDistance(r.report.t, sc.t), 1e-8);
                expectSubspaceStructure(r, 1e-8);
            }
            if (n >= 5)
            {
                const Mat w = singularValues(stackUnitColumns(r.H));
                EXPECT_LT(w.at<double>(4), 1e-9 * w.at<double>(0)) << w.t();
            }
        }
    }
}

// The documentation lists t as empty only for DLT and for a single homography; RANK4 estimates
// the same subspace, so it must report t as well (and an orthonormal subspace, objective 0 and
// no planeConsistency, as documented).
TEST(MultiHomography_Api, rank4_report)
{
    const SyntheticScene sc = makeScene(50, 5, 0.0);
    const Result r = refine(sc.srcPoints, sc.dstPoints, paramsFor(REFINE_HOMOGRAPHIES_RANK4));
    ASSERT_EQ(Size(4, 9), r.report.subspace.size());
    EXPECT_LT(cv::norm(r.report.subspace.t() * r.report.subspace, Mat::eye(4, 4, CV_64F),
                   NORM_INF), 1e-12);
    EXPECT_EQ(0, r.report.objective);
    EXPECT_TRUE(r.report.planeConsistency.empty());
    expectSubspaceStructure(r, 1e-8);
    EXPECT_TRUE(r.report.t.empty()) << "documented: RANK4 estimates no translation";
}

// 0.999 quantile of chi^2_5 (Wilson-Hilferty), the documented consistency limit.
const double kConsistencyLimit = 5 * std::pow(1 - 2.0 / 45 + 3.09 * std::sqrt(2.0 / 45), 3);

TEST(MultiHomography_Api, noisy_results_keep_the_subspace_structure)
{
    // SUBSPACE constrains every homography to the estimated 4D subspace, noise or not, except a
    // plane flagged inconsistent (planeConsistency above the limit), which gets its own DLT.
    // The independent DLT is not rank 4 (which shows that the check can fail).
    int inconsistent = 0, checked = 0;
    for (int seed = 51; seed < 61; seed++)
    {
        SCOPED_TRACE(seed);
        const SyntheticScene sc = makeScene(seed, 5, 1.0);
        const Result sub = refine(sc.srcPoints, sc.dstPoints);
        if (sub.report.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY)
            continue;
        const Result dlt = refine(sc.srcPoints, sc.dstPoints,
                                  paramsFor(REFINE_HOMOGRAPHIES_DLT));
        std::vector<int> constrained;
        for (int k = 0; k < 5; k++)
        {
            if (sub.report.planeConsistency[k] > kConsistencyLimit)
            {
                inconsistent++;
                EXPECT_NE(0, sub.report.status & REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE);
                EXPECT_LT(relativeDifference(std::vector<Mat>(1, sub.H[k]),
                                             std::vector<Mat>(1, dlt.H[k])), 1e-12)
                    << "plane " << k << " is inconsistent but did not get its own DLT";
            }
            else
                constrained.push_back(k);
        }
        checked++;
        expectSubspaceStructure(sub, 1e-9, constrained);
        if (constrained.size() == 5)
        {
            const Mat ws = singularValues(stackUnitColumns(sub.H, sub.report.normalization));
            const Mat wd = singularValues(stackUnitColumns(dlt.H, sub.report.normalization));
            if (seed == 52)
                std::printf("[api] sigma 1, 5 planes: 5th / 1st singular value, normalized "
                            "frame: SUBSPACE %.2e, DLT %.2e\n",
                            ws.at<double>(4) / ws.at<double>(0),
                            wd.at<double>(4) / wd.at<double>(0));
            EXPECT_LT(ws.at<double>(4), 1e-9 * ws.at<double>(0));
            EXPECT_GT(wd.at<double>(4), 1e-6 * wd.at<double>(0));
        }
        const Result rank4 = refine(sc.srcPoints, sc.dstPoints,
                                    paramsFor(REFINE_HOMOGRAPHIES_RANK4));
        const Mat wr = singularValues(stackUnitColumns(rank4.H, rank4.report.normalization));
        EXPECT_LT(wr.at<double>(4), 1e-9 * wr.at<double>(0));
    }
    std::printf("[api] 5 planes, sigma 1: %d scenes checked, %d planes flagged inconsistent\n",
                checked, inconsistent);
    EXPECT_GE(checked, 5);
}

// ---------------------------------------------------------------------------------------------
// (i) Two planes

TEST(MultiHomography_Api, two_planes_noise_free)
{
    const SyntheticScene sc = makeScene(60, 2, 0.0);
    const Result r = refine(sc.srcPoints, sc.dstPoints);
    EXPECT_LT(relativeDifference(r.H, sc.homographies), 1e-8);
    EXPECT_EQ(REFINE_HOMOGRAPHIES_INIT_EPIPOLE, r.report.initialization);
    EXPECT_EQ(-1, r.report.objectiveFromHomographies);
    EXPECT_LT(directionDistance(r.report.t, sc.t), 1e-8);
    expectSubspaceStructure(r, 1e-8);
}

TEST(MultiHomography_Api, two_planes_noisy)
{
    const int scenes = 100;
    double sub = 0, dlt = 0;
    int single = 0, spread = 0;
    for (int seed = 0; seed < scenes; seed++)
    {
        const SyntheticScene sc = makeScene(200 + seed, 2, 1.0);
        const Result rs = refine(sc.srcPoints, sc.dstPoints);
        const Result rd = refine(sc.srcPoints, sc.dstPoints, paramsFor(REFINE_HOMOGRAPHIES_DLT));
        sub += meanErrorIndex(rs.H, sc) / scenes;
        dlt += meanErrorIndex(rd.H, sc) / scenes;
        if (rs.report.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY)
            single++;
        else if (rs.report.initialization == REFINE_HOMOGRAPHIES_INIT_SPREAD)
            spread++;
        else
            EXPECT_EQ(REFINE_HOMOGRAPHIES_INIT_EPIPOLE, rs.report.initialization);
    }
    std::printf("[api] 2 planes, sigma 1, %d scenes: mean error index SUBSPACE %.4f, DLT %.4f "
                "(ratio %.3f); %d flagged SINGLE_HOMOGRAPHY, %d won by a spread start\n", scenes,
                sub, dlt, sub / dlt, single, spread);
    EXPECT_LE(sub, 1.1 * dlt);
}

// ---------------------------------------------------------------------------------------------
// (j), (k) Scenes built here: cameras K [I | 0] and K [R | t], planes n^T X = d.

// Built by buildScene (scene_builder.hpp).

TEST(MultiHomography_Api, pure_rotation_gives_single_homography)
{
    const int scenes = 20;
    double single = 0, dlt = 0;
    for (int seed = 0; seed < scenes; seed++)
    {
        SCOPED_TRACE(seed);
        std::mt19937_64 rng(700 + seed);
        const Matx33d K = randomK(rng), R = randomRotation(0.25, rng);
        std::uniform_real_distribution<double> depth(6, 12), lateral(-1.5, 1.5);
        std::vector<PlaneSpec> planes;
        for (int k = 0; k < 3; k++)
        {
            const Vec3d normal = tilted(1.0, rng);
            const double x = lateral(rng), y = lateral(rng), z = depth(rng);
            planes.push_back({normal, Vec3d(x, y, z)});
        }
        const SyntheticScene sc = buildScene(K, R, Vec3d(0, 0, 0), planes, 20, 1.5, 1.0, rng);
        const Result r = refine(sc.srcPoints, sc.dstPoints);
        const Result rd = refine(sc.srcPoints, sc.dstPoints, paramsFor(REFINE_HOMOGRAPHIES_DLT));
        EXPECT_NE(0, r.report.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY)
            << r.report.message;
        EXPECT_TRUE(r.report.t.empty());
        EXPECT_FALSE(r.report.message.empty());
        for (size_t k = 1; k < r.H.size(); k++)
            EXPECT_TRUE(bitIdentical(r.H[0], r.H[k]));
        // All planes share the true homography K R K^-1.
        EXPECT_LT(relativeDifference(sc.homographies, std::vector<Mat>(3, sc.homographies[0])),
                  1e-12);
        single += meanErrorIndex(r.H, sc) / scenes;
        dlt += meanErrorIndex(rd.H, sc) / scenes;
    }
    std::printf("[api] pure rotation, sigma 1, %d scenes: mean error index joint homography "
                "%.4f, per-plane DLT %.4f\n", scenes, single, dlt);
    EXPECT_LT(single, dlt);
}

// The generator's scenes include weak-parallax ones (camera centres close together) in which one
// homography explains all planes within the noise. Flagging those is a model choice, and a good
// one only if the single homography is then the more accurate answer: both are checked.
TEST(MultiHomography_Api, normal_scenes_are_rarely_single_homography)
{
    const int scenes = 200;
    int flagged = 0;
    double single = 0, dlt = 0;
    for (int seed = 0; seed < scenes; seed++)
    {
        const SyntheticScene sc = makeScene(seed);
        const Result r = refine(sc.srcPoints, sc.dstPoints);
        if (!(r.report.status & REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY))
            continue;
        flagged++;
        single += meanErrorIndex(r.H, sc);
        dlt += meanErrorIndex(refine(sc.srcPoints, sc.dstPoints,
                                     paramsFor(REFINE_HOMOGRAPHIES_DLT)).H, sc);
    }
    std::printf("[api] sigma 1: %d of %d generator scenes flagged SINGLE_HOMOGRAPHY; on those, "
                "mean error index: single homography %.4f, per-plane DLT %.4f\n", flagged,
                scenes, flagged ? single / flagged : 0.0, flagged ? dlt / flagged : 0.0);
    EXPECT_LE(flagged, scenes * 15 / 100);
    EXPECT_LT(single, dlt);
}

TEST(MultiHomography_Api, nearly_parallel_planes)
{
    // Angle between the normals of planes 0 and 1, and the depth of plane 1's anchor (plane 0
    // through (-2, 0, 9)): parallel 2 apart, nearly parallel, nearly coincident.
    struct Case
    {
        double angle, depth;
    };
    const Case cases[] = {{0.0, 11}, {1e-3, 11}, {1e-2, 11}, {1e-3, 9.01}};
    for (const Case& c : cases)
    {
        const double angle = c.angle;
        const int scenes = 20;
        double sub = 0, dlt = 0;
        int flags[6] = {0, 0, 0, 0, 0, 0};
        for (int seed = 0; seed < scenes; seed++)
        {
            SCOPED_TRACE(::testing::Message() << "angle " << angle << " seed " << seed);
            std::mt19937_64 rng(900 + seed);
            const Matx33d K = randomK(rng), R = randomRotation(0.2, rng);
            std::uniform_real_distribution<double> base(-1, 1);
            const double tx = 2 + base(rng), ty = base(rng), tz = 0.3 * base(rng);
            const Vec3d t(tx, ty, tz);
            const Vec3d n0 = tilted(0.6, rng);
            Vec3d axis = n0.cross(Vec3d(0, 1, 0));
            axis *= angle / cv::norm(axis);
            Matx33d small;
            Rodrigues(axis, small);
            std::vector<PlaneSpec> planes;
            planes.push_back({n0, Vec3d(-2, 0, 9)});
            // Plane 1 through the point of plane 0 at x = 2, moved along z to the given depth.
            const double z0 = 9 - 4 * n0[0] / n0[2];
            planes.push_back({small * n0, Vec3d(2, 0, z0 + c.depth - 9)});
            planes.push_back({tilted(1.2, rng), Vec3d(0, 2, 10)});
            const SyntheticScene sc = buildScene(K, R, t, planes, 20, 1.5, 1.0, rng);
            Result r;
            ASSERT_NO_THROW(r = refine(sc.srcPoints, sc.dstPoints));
            const Result rd = refine(sc.srcPoints, sc.dstPoints,
                                     paramsFor(REFINE_HOMOGRAPHIES_DLT));
            ASSERT_EQ(3u, r.H.size());
            for (const Mat& H : r.H)
                ASSERT_TRUE(checkRange(H)) << H;
            ASSERT_TRUE(std::isfinite(r.rms));
            for (int b = 0; b < 6; b++)
                flags[b] += (r.report.status >> b) & 1;
            sub += meanErrorIndex(r.H, sc) / scenes;
            dlt += meanErrorIndex(rd.H, sc) / scenes;
        }
        std::printf("[api] planes 0, 1 at %.0e rad, %.2f apart, %d scenes: mean error index "
                    "SUBSPACE %.4f, DLT %.4f; status counts SINGLE %d ILL_CONDITIONED_M %d "
                    "NO_EPIPOLE %d MAX_ITERATIONS %d PLANES_REWEIGHTED %d INCONSISTENT %d\n",
                    angle, c.depth - 9, scenes, sub, dlt, flags[0], flags[1], flags[2], flags[3],
                    flags[4], flags[5]);
        // Parallel planes still share the motion: the joint estimate must not be worse.
        EXPECT_LT(sub, 1.1 * dlt);
    }
}

} // namespace

} // namespace opencv_test
