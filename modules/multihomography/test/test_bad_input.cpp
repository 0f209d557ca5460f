// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Bad input: every argument checked, a cv::Exception naming it.

#include "test_precomp.hpp"

// Every invalid argument of cv::refineHomographies raises cv::Exception whose message names the
// argument and says what was expected; extreme but valid inputs neither crash nor hang.

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace opencv_test {
namespace {

using namespace cv;
using namespace cv::multihomography;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

//! A valid noisy scene (3 planes of 20 points unless told otherwise).
SyntheticScene scene(int seed = 1, int numPlanes = 3, int pointsPerPlane = 20)
{
    SyntheticSceneParams sp;
    sp.numPlanes = numPlanes;
    sp.pointsPerPlane = pointsPerPlane;
    if (numPlanes < 3)
        sp.noisyPlane = -1;
    return generateSyntheticScene(sp, seed);
}

std::vector<Mat> deepCopy(const std::vector<Mat>& sets)
{
    std::vector<Mat> out;
    for (const Mat& m : sets)
        out.push_back(m.clone());
    return out;
}

RefineHomographiesParams withMethod(int method)
{
    RefineHomographiesParams p;
    p.method = method;
    return p;
}

//! The message of the cv::Exception raised by f ("" when none, "<other>" for another type).
std::string errorMessage(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        return e.what();
    }
    catch (...)
    {
        return "<not a cv::Exception>";
    }
    return "";
}

//! f raises cv::Exception naming `argument` and saying what was expected.
void expectRejected(const std::function<void()>& f, const std::string& argument)
{
    EXPECT_THROW(f(), cv::Exception);
    const std::string msg = errorMessage(f);
    EXPECT_NE(msg.find(argument), std::string::npos)
        << "the message does not name " << argument << ": " << msg;
    EXPECT_NE(msg.find("expect"), std::string::npos)
        << "the message does not say what was expected: " << msg;
}

#define EXPECT_REJECTED(call, argument)                                 \
    do                                                                  \
    {                                                                   \
        SCOPED_TRACE(#call);                                            \
        expectRejected([&]() { call; }, argument);                      \
    } while (0)

//! Shorthands: the report overload (with masks/initial homographies) and the plain one.
double run(InputArrayOfArrays src, InputArrayOfArrays dst,
           const RefineHomographiesParams& p = RefineHomographiesParams(),
           InputArrayOfArrays masks = noArray(), InputArrayOfArrays initial = noArray())
{
    std::vector<Mat> H;
    RefineHomographiesReport report;
    return refineHomographies(src, dst, H, report, p, masks, initial);
}

double runPlain(InputArrayOfArrays src, InputArrayOfArrays dst,
                const RefineHomographiesParams& p = RefineHomographiesParams())
{
    std::vector<Mat> H;
    return refineHomographies(src, dst, H, p);
}

TEST(MultiHomography_BadInput, numbers_of_point_sets)
{
    const SyntheticScene sc = scene();
    std::vector<Mat> twoDst(sc.dstPoints.begin(), sc.dstPoints.begin() + 2);
    EXPECT_REJECTED(run(sc.srcPoints, twoDst), "dstPoints");
    EXPECT_REJECTED(runPlain(sc.srcPoints, twoDst), "dstPoints");
    const std::vector<Mat> none;
    EXPECT_REJECTED(run(none, none), "srcPoints");
    EXPECT_REJECTED(runPlain(none, none), "srcPoints");
    // A single Mat (or a single vector of points) instead of one set per plane.
    EXPECT_REJECTED(run(sc.srcPoints[0], sc.dstPoints[0], withMethod(REFINE_HOMOGRAPHIES_DLT)),
                    "srcPoints");
    const std::vector<Point2d> flat(sc.srcPoints[0].reshape(2, sc.srcPoints[0].rows));
    std::vector<Mat> dst0(1, sc.dstPoints[0]);
    EXPECT_REJECTED(run(flat, dst0, withMethod(REFINE_HOMOGRAPHIES_DLT)), "srcPoints");
    std::vector<Mat> src0(1, sc.srcPoints[0]);
    EXPECT_REJECTED(run(src0, sc.dstPoints[0], withMethod(REFINE_HOMOGRAPHIES_DLT)),
                    "dstPoints");
}

// One Nx2 array where a list of per-plane arrays is expected: the message says so, naming the
// argument, instead of complaining about the shape of srcPoints[0].
TEST(MultiHomography_BadInput, single_array_instead_of_one_set_per_plane)
{
    const SyntheticScene sc = scene();
    const std::string expected = "expected one point set per plane (a vector of Nx2 arrays";
    const std::string single = "got a single array";
    // In C++: a Mat (or a vector of points) is not a vector of sets.
    for (const std::string& msg :
         {errorMessage([&]() { run(sc.srcPoints[0], sc.dstPoints); }),
          errorMessage([&]() { runPlain(sc.srcPoints[0], sc.dstPoints); }),
          errorMessage([&]() {
              run(std::vector<Point2d>(sc.srcPoints[0].reshape(2, sc.srcPoints[0].rows)),
                  sc.dstPoints);
          })})
    {
        SCOPED_TRACE(msg);
        EXPECT_EQ(msg.find("srcPoints[0]"), std::string::npos);
        EXPECT_NE(msg.find("srcPoints: " + expected), std::string::npos);
        EXPECT_NE(msg.find(single), std::string::npos);
    }
    EXPECT_NE(errorMessage([&]() { run(sc.srcPoints, sc.dstPoints[1]); })
                  .find("dstPoints: " + expected),
              std::string::npos);
    // What the Python bindings pass for one (N, 2) ndarray: N Mats of 2x1, one per row; for one
    // (N, 1, 2) ndarray, N Mats of 1x2. Any depth, integer too.
    Mat all;
    cv::vconcat(sc.srcPoints, all);
    for (int depth : {CV_64F, CV_32F, CV_32S})
        for (bool columns : {true, false})
        {
            SCOPED_TRACE(cv::format("depth %d, columns %d", depth, (int)columns));
            Mat converted;
            all.convertTo(converted, depth);
            std::vector<Mat> rows;
            for (int j = 0; j < converted.rows; j++)
                rows.push_back(columns ? Mat(converted.row(j).t()) : converted.row(j).clone());
            const std::string msg = errorMessage([&]() { run(rows, sc.dstPoints); });
            EXPECT_NE(msg.find("srcPoints: " + expected), std::string::npos) << msg;
            EXPECT_NE(msg.find(single), std::string::npos) << msg;
            EXPECT_EQ(msg.find("srcPoints[0]"), std::string::npos) << msg;
            const std::string msgDst = errorMessage([&]() { runPlain(sc.srcPoints, rows); });
            EXPECT_NE(msgDst.find("dstPoints: " + expected), std::string::npos) << msgDst;
        }
    // A genuine list of sets with a one-point set among others keeps the per-set message.
    std::vector<Mat> src = sc.srcPoints, dst = sc.dstPoints;
    src[1] = sc.srcPoints[1].row(0).t();
    EXPECT_REJECTED(run(src, dst), "srcPoints[1]");
}

TEST(MultiHomography_BadInput, point_counts)
{
    const SyntheticScene sc = scene();
    std::vector<Mat> src = sc.srcPoints, dst = sc.dstPoints;
    src[1] = sc.srcPoints[1].rowRange(0, 3);
    dst[1] = sc.dstPoints[1].rowRange(0, 3);
    EXPECT_REJECTED(run(src, dst), "srcPoints[1]");
    EXPECT_REJECTED(run(src, dst, withMethod(REFINE_HOMOGRAPHIES_DLT)), "srcPoints[1]");

    src = sc.srcPoints;
    dst = sc.dstPoints;
    dst[1] = sc.dstPoints[1].rowRange(0, 19);
    EXPECT_REJECTED(run(src, dst), "dstPoints[1]");
    dst = sc.dstPoints;
    src[2] = sc.srcPoints[2].rowRange(0, 19);
    EXPECT_REJECTED(run(src, dst), "dstPoints[2]");

    src = sc.srcPoints;
    src[1] = Mat();
    EXPECT_REJECTED(run(src, dst), "srcPoints[1]");
}

TEST(MultiHomography_BadInput, shapes_and_types)
{
    const SyntheticScene sc = scene();
    const RefineHomographiesParams dlt = withMethod(REFINE_HOMOGRAPHIES_DLT);
    std::vector<Mat> src = sc.srcPoints;

    // Nx3 CV_64F (homogeneous points are not accepted).
    Mat nx3;
    hconcat(sc.srcPoints[0], Mat::ones(sc.srcPoints[0].rows, 1, CV_64F), nx3);
    src[0] = nx3;
    EXPECT_REJECTED(run(src, sc.dstPoints), "srcPoints[0]");
    EXPECT_REJECTED(run(src, sc.dstPoints, dlt), "srcPoints[0]");

    // 2xN (points as columns): checkVector(2) accepts it only when N == 2.
    src[0] = sc.srcPoints[0].t();
    EXPECT_REJECTED(run(src, sc.dstPoints), "srcPoints[0]");

    // 8-bit, 16-bit and half-float coordinates (CV_32S is accepted, as by cv::findHomography:
    // MultiHomography_Api.integer_points_agree_with_double).
    std::vector<Mat> dst = sc.dstPoints;
    sc.dstPoints[2].convertTo(dst[2], CV_8U);
    EXPECT_REJECTED(run(sc.srcPoints, dst), "dstPoints[2]");
    sc.dstPoints[2].convertTo(dst[2], CV_16S);
    EXPECT_REJECTED(run(sc.srcPoints, dst), "dstPoints[2]");
    src = sc.srcPoints;
    sc.srcPoints[1].convertTo(src[1], CV_16U);
    src[1] = src[1].reshape(2);
    EXPECT_REJECTED(run(src, sc.dstPoints), "srcPoints[1]");
    sc.srcPoints[1].convertTo(src[1], CV_16F);
    EXPECT_REJECTED(run(src, sc.dstPoints), "srcPoints[1]");
    // The message lists the accepted depths.
    sc.dstPoints[2].convertTo(dst[2], CV_8U);
    EXPECT_NE(errorMessage([&]() { run(sc.srcPoints, dst); }).find("CV_32S/CV_32F/CV_64F"),
              std::string::npos);

    // Integer points (CV_32S, Nx2 and Nx1x2, vector<Point>) are accepted.
    std::vector<std::vector<Point2i> > ints(3);
    std::vector<std::vector<Point3f> > threeD(3);
    std::vector<std::vector<Point3i> > threeDi(3);
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < sc.srcPoints[k].rows; j++)
        {
            const Point2d p(sc.srcPoints[k].at<double>(j, 0), sc.srcPoints[k].at<double>(j, 1));
            ints[k].push_back(Point2i((int)p.x, (int)p.y));
            threeD[k].push_back(Point3f((float)p.x, (float)p.y, 1.f));
            threeDi[k].push_back(Point3i((int)p.x, (int)p.y, 1));
        }
    EXPECT_NO_THROW(run(ints, sc.dstPoints));
    dst = sc.dstPoints;
    sc.dstPoints[2].convertTo(dst[2], CV_32S);
    EXPECT_NO_THROW(run(sc.srcPoints, dst));
    dst[2] = dst[2].reshape(2);
    EXPECT_NO_THROW(run(sc.srcPoints, dst));
    // ... but not with 3 coordinates.
    EXPECT_REJECTED(run(threeDi, sc.dstPoints), "srcPoints[0]");

    // Vectors of the wrong point types.
    EXPECT_REJECTED(run(threeD, sc.dstPoints), "srcPoints[0]");
}

TEST(MultiHomography_BadInput, non_finite_coordinates)
{
    const SyntheticScene sc = scene();
    const double bad[] = {kNaN, kInf, -kInf};
    for (double v : bad)
    {
        std::vector<Mat> src = deepCopy(sc.srcPoints), dst = deepCopy(sc.dstPoints);
        src[2].at<double>(5, 1) = v;
        EXPECT_REJECTED(run(src, sc.dstPoints), "srcPoints[2]");
        dst[0].at<double>(0, 0) = v;
        EXPECT_REJECTED(run(sc.srcPoints, dst), "dstPoints[0]");
        // Also in float input.
        Mat f;
        sc.srcPoints[1].convertTo(f, CV_32F);
        f.at<float>(3, 0) = (float)v;
        src = sc.srcPoints;
        src[1] = f;
        EXPECT_REJECTED(run(src, sc.dstPoints, withMethod(REFINE_HOMOGRAPHIES_DLT)),
                        "srcPoints[1]");
    }
}

TEST(MultiHomography_BadInput, degenerate_point_sets)
{
    const SyntheticScene sc = scene();
    const int methods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                           REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};
    for (int method : methods)
    {
        SCOPED_TRACE(method);
        const RefineHomographiesParams p = withMethod(method);
        // All points of a plane coincide (in both views, then in one view).
        std::vector<Mat> src = deepCopy(sc.srcPoints), dst = deepCopy(sc.dstPoints);
        for (int j = 0; j < src[1].rows; j++)
        {
            sc.srcPoints[1].row(0).copyTo(src[1].row(j));
            sc.dstPoints[1].row(0).copyTo(dst[1].row(j));
        }
        EXPECT_REJECTED(run(src, dst, p), "srcPoints[1]");
        EXPECT_REJECTED(run(sc.srcPoints, dst, p), "[1]");
        // Only 3 distinct correspondences, each repeated.
        src = deepCopy(sc.srcPoints);
        dst = deepCopy(sc.dstPoints);
        for (int j = 0; j < src[1].rows; j++)
        {
            sc.srcPoints[1].row(j % 3).copyTo(src[1].row(j));
            sc.dstPoints[1].row(j % 3).copyTo(dst[1].row(j));
        }
        EXPECT_REJECTED(run(src, dst, p), "srcPoints[1]");
        // Collinear points in view 1 (whatever view 2 holds, the homography is undetermined).
        src = deepCopy(sc.srcPoints);
        for (int j = 0; j < src[2].rows; j++)
        {
            const double a = -200 + 17.0 * j;
            src[2].at<double>(j, 0) = a;
            src[2].at<double>(j, 1) = 0.5 * a + 3;
        }
        EXPECT_REJECTED(run(src, sc.dstPoints, p), "srcPoints[2]");
        // Collinear in both views, mapped by the true homography.
        dst = deepCopy(sc.dstPoints);
        perspectiveTransform(src[2].reshape(2), dst[2], sc.homographies[2]);
        dst[2] = dst[2].reshape(1);
        EXPECT_REJECTED(run(src, dst, p), "srcPoints[2]");
    }
}

TEST(MultiHomography_BadInput, method_and_plane_count)
{
    const SyntheticScene sc = scene();
    const std::vector<Mat> src1(1, sc.srcPoints[0]), dst1(1, sc.dstPoints[0]);
    EXPECT_REJECTED(run(src1, dst1), "srcPoints");
    EXPECT_REJECTED(runPlain(src1, dst1), "SUBSPACE");

    const std::vector<Mat> src2(sc.srcPoints.begin(), sc.srcPoints.begin() + 2);
    const std::vector<Mat> dst2(sc.dstPoints.begin(), sc.dstPoints.begin() + 2);
    RefineHomographiesParams p;
    p.initialization = REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES;
    EXPECT_REJECTED(run(src2, dst2, p), "params.initialization");
    // ... which is fine with 3 planes.
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, p));

    const RefineHomographiesParams rank4 = withMethod(REFINE_HOMOGRAPHIES_RANK4);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, rank4), "srcPoints");
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, rank4), "RANK4");
    EXPECT_REJECTED(run(src1, dst1, rank4), "RANK4");

    // DLT works for any number of planes, even one.
    std::vector<Mat> H;
    EXPECT_GT(refineHomographies(src1, dst1, H, withMethod(REFINE_HOMOGRAPHIES_DLT)), 0);
    EXPECT_EQ(1u, H.size());
}

TEST(MultiHomography_BadInput, params)
{
    const SyntheticScene sc = scene();
    const int methods[] = {-1, 5, 100};
    for (int m : methods)
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, withMethod(m)), "params.method");
    // 8 (INIT_SPREAD) only adds starts to the others: alone it is no start.
    const int inits[] = {0, 8, -1, 16, 31};
    for (int init : inits)
    {
        RefineHomographiesParams p;
        p.initialization = init;
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p), "params.initialization");
    }
    {
        RefineHomographiesParams p;  // t from the caller's homographies, which are missing
        p.initialization = REFINE_HOMOGRAPHIES_INIT_INITIAL;
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p), "initialHomographies");
    }
    const int solvers[] = {-1, 2, 3};
    for (int s : solvers)
    {
        RefineHomographiesParams p;
        p.solver = s;
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p), "params.solver");
    }
    const TermCriteria badCriteria[] = {
        TermCriteria(TermCriteria::COUNT, 0, 0),
        TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 0, 1e-10),
        TermCriteria(TermCriteria::COUNT, -5, 0),
        TermCriteria(TermCriteria::EPS, 0, -1e-10),
        TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 100, -1),
        TermCriteria(TermCriteria::EPS, 0, kNaN),
        TermCriteria(TermCriteria::EPS, 0, kInf),
        TermCriteria(0, 100, 1e-10),
    };
    for (const TermCriteria& c : badCriteria)
    {
        SCOPED_TRACE(::testing::Message() << "type " << c.type << " maxCount " << c.maxCount
                                          << " epsilon " << c.epsilon);
        RefineHomographiesParams p;
        p.criteria = c;
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p), "params.criteria");
    }
    const double thresholds[] = {0, -1, kNaN, kInf, -kInf};
    for (double t : thresholds)
    {
        RefineHomographiesParams p;
        p.inlierThreshold = t;
        EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p), "params.inlierThreshold");
    }
    // The valid extremes are accepted.
    RefineHomographiesParams p;
    p.criteria = TermCriteria(TermCriteria::COUNT, 1, 0);
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, p));
    p.criteria = TermCriteria(TermCriteria::EPS, 0, 0.0);
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, p));
}

TEST(MultiHomography_BadInput, masks)
{
    const SyntheticScene sc = scene();
    const int n = (int)sc.srcPoints.size();
    std::vector<Mat> masks(n);
    for (int k = 0; k < n; k++)
        masks[k] = Mat::ones(sc.srcPoints[k].rows, 1, CV_8U);
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), masks));

    std::vector<Mat> two(masks.begin(), masks.begin() + 2);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), two), "masks");
    std::vector<Mat> four = masks;
    four.push_back(masks[0]);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), four), "masks");
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), masks[0]),
                    "masks");

    std::vector<Mat> bad = masks;
    bad[1] = Mat::ones(sc.srcPoints[1].rows - 1, 1, CV_8U);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "masks[1]");
    bad[1] = Mat::ones(sc.srcPoints[1].rows + 1, 1, CV_8U);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "masks[1]");
    bad = masks;
    bad[0] = Mat::ones(sc.srcPoints[0].rows, 1, CV_32S);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "masks[0]");
    bad[0] = Mat::ones(sc.srcPoints[0].rows, 1, CV_32F);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "masks[0]");

    // Fewer than 4 inliers left in plane 0 (the message names the plane and the inliers).
    bad = masks;
    bad[0] = Mat::zeros(sc.srcPoints[0].rows, 1, CV_8U);
    bad[0].rowRange(5, 8).setTo(1);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "[0]");
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad), "inlier");
    bad[0].row(9).setTo(255);  // 4 inliers: accepted
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, RefineHomographiesParams(), bad));
}

TEST(MultiHomography_BadInput, initial_homographies)
{
    const SyntheticScene sc = scene();
    const std::vector<Mat>& Ht = sc.homographies;
    const RefineHomographiesParams p;
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, p, noArray(), Ht));

    std::vector<Mat> two(Ht.begin(), Ht.begin() + 2);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), two), "initialHomographies");
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), Ht[0]), "initialHomographies");

    std::vector<Mat> bad = Ht;
    bad[1] = Mat::eye(3, 4, CV_64F);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[1]");
    bad[1] = Mat::eye(2, 2, CV_64F);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[1]");
    bad[1] = Mat::eye(3, 3, CV_32S);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[1]");
    bad[1] = Mat(Ht[1].reshape(9, 1));  // one 9-channel element
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[1]");

    bad = deepCopy(Ht);
    bad[0].at<double>(1, 2) = kNaN;
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[0]");
    bad[0].at<double>(1, 2) = kInf;
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[0]");

    // Exactly singular matrices.
    bad = Ht;
    bad[2] = Mat::zeros(3, 3, CV_64F);
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[2]");
    bad[2] = Mat(Matx33d(1, 0, 0, 0, 1, 0, 0, 0, 0));
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[2]");
    // Rank 1 up to rounding: singular for any practical purpose.
    const Mat u = Mat(Vec3d(0.3, -1.7, 0.9)), v = Mat(Vec3d(2.1, 0.7, 1.3));
    bad[2] = u * v.t();
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), bad), "initialHomographies[2]");
}

// Two planes and no translation to start from: the message names what was tried. With
// INIT_INITIAL alone, SUBSPACE takes t from the homology of the caller's homographies, which
// two equal ones do not have; BUNDLE from them also tries the fundamental matrix, which points
// of one plane do not determine.
TEST(MultiHomography_BadInput, two_planes_without_a_translation)
{
    const SyntheticScene sc = scene(1, 2);
    const std::vector<Mat> same(2, sc.homographies[0]);
    RefineHomographiesParams p;
    p.initialization = REFINE_HOMOGRAPHIES_INIT_INITIAL;
    EXPECT_REJECTED(run(sc.srcPoints, sc.dstPoints, p, noArray(), same), "initialHomographies");
    EXPECT_NE(errorMessage([&]() { run(sc.srcPoints, sc.dstPoints, p, noArray(), same); })
                  .find("homology"),
              std::string::npos);
    // ... and it runs from the true, distinct homographies.
    EXPECT_NO_THROW(run(sc.srcPoints, sc.dstPoints, p, noArray(), sc.homographies));

    // Both point sets from plane 0 (noise-free): equal homographies and no fundamental matrix.
    const Mat& s0 = sc.cleanSrc[0];
    const Mat& d0 = sc.cleanDst[0];
    const int half = s0.rows / 2;
    const std::vector<Mat> src = {s0.rowRange(0, half), s0.rowRange(half, s0.rows)};
    const std::vector<Mat> dst = {d0.rowRange(0, half), d0.rowRange(half, d0.rows)};
    RefineHomographiesParams b = withMethod(REFINE_HOMOGRAPHIES_BUNDLE);
    b.refinementStart = REFINE_HOMOGRAPHIES_START_INITIAL;
    EXPECT_REJECTED(run(src, dst, b, noArray(), same), "srcPoints, dstPoints, initialHomographies");
    b.refinementStart = REFINE_HOMOGRAPHIES_START_DLT;
    EXPECT_REJECTED(run(src, dst, b), "srcPoints, dstPoints");
    EXPECT_EQ(std::string::npos, errorMessage([&]() { run(src, dst, b); }).find("homology"));
}

// The singularity test of the initial homographies must not depend on their arbitrary scale:
// a homography is defined up to a factor, so 2^k H is as valid as H and selects the same
// inliers. k is chosen so that |det(2^k H)| is just below 1e-301, still a normal double (the
// scaling by a power of two is exact, so the results must be bit-identical).
TEST(MultiHomography_BadInput, initial_homographies_scale_free)
{
    const SyntheticScene sc = scene();
    std::vector<Mat> scaled;
    for (const Mat& H : sc.homographies)
    {
        const double d = std::abs(determinant(H));
        const int k = (int)std::floor(std::log2(std::cbrt(1e-301 / d)));
        scaled.push_back(H * std::ldexp(1.0, k));
        const double ds = std::abs(determinant(scaled.back()));
        ASSERT_TRUE(ds > DBL_MIN && ds < 1e-300) << ds;
    }
    std::vector<Mat> H1, H2;
    RefineHomographiesReport r1, r2;
    const double e1 = refineHomographies(sc.srcPoints, sc.dstPoints, H1, r1,
                                         RefineHomographiesParams(), noArray(), sc.homographies);
    const std::string msg = errorMessage([&]() {
        refineHomographies(sc.srcPoints, sc.dstPoints, H2, r2, RefineHomographiesParams(),
                           noArray(), scaled);
    });
    ASSERT_EQ("", msg) << "a scaled valid homography was rejected";
    const double e2 = refineHomographies(sc.srcPoints, sc.dstPoints, H2, r2,
                                         RefineHomographiesParams(), noArray(), scaled);
    EXPECT_EQ(e1, e2);
    ASSERT_EQ(H1.size(), H2.size());
    for (size_t i = 0; i < H1.size(); i++)
        EXPECT_EQ(0, cv::norm(H1[i], H2[i], NORM_INF));
}

// --- Extreme but valid input: either finite homographies or cv::Exception, never a crash.

struct Outcome
{
    bool threw = false;
    std::string message;
    bool finite = false;  //!< homographies returned, all 3x3 and finite
    double rms = 0;
    std::vector<Mat> H;
};

Outcome attempt(InputArrayOfArrays src, InputArrayOfArrays dst, const RefineHomographiesParams& p)
{
    Outcome o;
    RefineHomographiesReport report;
    try
    {
        o.rms = refineHomographies(src, dst, o.H, report, p);
        o.finite = !o.H.empty();
        for (const Mat& H : o.H)
            o.finite = o.finite && H.rows == 3 && H.cols == 3 && checkRange(H);
    }
    catch (const cv::Exception& e)
    {
        o.threw = true;
        o.message = e.what();
    }
    return o;
}

//! Applies x <- a x + b to every point.
std::vector<Mat> affine(const std::vector<Mat>& sets, double a, double b)
{
    std::vector<Mat> out;
    for (const Mat& m : sets)
        out.push_back(m * a + b);
    return out;
}

//! max |A - B| / max |B| over the planes, both scaled to h33 = 1.
double relativeDifference(const std::vector<Mat>& A, const std::vector<Mat>& B)
{
    double diff = 0, scale = 0;
    for (size_t k = 0; k < A.size(); k++)
    {
        const Mat a = A[k] / A[k].at<double>(2, 2), b = B[k] / B[k].at<double>(2, 2);
        diff = std::max(diff, cv::norm(a, b, NORM_INF));
        scale = std::max(scale, cv::norm(b, NORM_INF));
    }
    return diff / scale;
}

//! The homographies of the original scene from those of the scene moved by x <- a x + b in
//! both views: S^-1 H S with S = [a 0 b; 0 a b; 0 0 1].
std::vector<Mat> undoAffine(const std::vector<Mat>& H, double a, double b)
{
    const Mat S = Mat(Matx33d(a, 0, b, 0, a, b, 0, 0, 1));
    const Mat Sinv = Mat(Matx33d(1 / a, 0, -b / a, 0, 1 / a, -b / a, 0, 0, 1));
    std::vector<Mat> out;
    for (const Mat& h : H)
        out.push_back(Sinv * h * S);
    return out;
}

const char* methodName(int m)
{
    const char* const names[] = {"DLT", "RANK4", "SUBSPACE", "BUNDLE", "ML"};
    return m >= 0 && m <= REFINE_HOMOGRAPHIES_ML ? names[m] : "?";
}

void printOutcome(const char* method, const char* what, const Outcome& o)
{
    std::printf("[extreme] %-8s %-22s: %s\n", method, what,
                o.threw ? ("threw: " + o.message).c_str()
                        : cv::format("returned, homographies %s, rms %.6g",
                                     o.finite ? "finite" : "NOT FINITE", o.rms).c_str());
}

// The estimators work in normalized coordinates, so a scaled or shifted scene is the same
// problem: the same homographies up to the transformation, and an RMS error scaled by the same
// factor. Cases: coordinates up to 2.6e12, spreads of 1e-12 around 0, and a 5e5 px offset
// (e.g. coordinates in a large mosaic or in metres of a map projection).
TEST(MultiHomography_BadInput, huge_and_tiny_scales)
{
    const SyntheticScene sc = scene(3);
    const int methods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                           REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};
    struct Case
    {
        const char* name;
        double a, b, tolerance;
    };
    const Case cases[] = {{"scale 1e10", 1e10, 0, 1e-9},
                          {"scale 4e-15", 4e-15, 0, 1e-9},
                          {"offset 5e5", 1, 5e5, 1e-6}};
    for (int method : methods)
    {
        const Outcome ref = attempt(sc.srcPoints, sc.dstPoints, withMethod(method));
        ASSERT_FALSE(ref.threw) << ref.message;
        for (const Case& c : cases)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << ", " << c.name);
            const Outcome o = attempt(affine(sc.srcPoints, c.a, c.b),
                                      affine(sc.dstPoints, c.a, c.b), withMethod(method));
            printOutcome(methodName(method), c.name, o);
            ASSERT_FALSE(o.threw) << o.message;
            ASSERT_TRUE(o.finite);
            const double d = relativeDifference(undoAffine(o.H, c.a, c.b), ref.H);
            std::printf("[extreme]   relative difference to the original result %.3g\n", d);
            EXPECT_LT(d, c.tolerance);
            EXPECT_TRUE(std::isfinite(o.rms)) << "returned RMS " << o.rms;
            EXPECT_NEAR(o.rms / c.a, ref.rms, c.tolerance * ref.rms);
        }
    }
}

TEST(MultiHomography_BadInput, huge_offset_and_collapsed_spread)
{
    // A 1e12 offset of a normal spread (about 1e-4 px of resolution left; the homographies in
    // pixel coordinates are then numerically meaningless, but must be finite), and a spread of
    // 1e-12 around 1000, below the resolution of double there (1.1e-13): the points collapse onto
    // a few grid values. Observed: no exception, finite homographies.
    const SyntheticScene sc = scene(3);
    const int methods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                           REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};
    struct Case
    {
        const char* name;
        double a, b;
    };
    const Case cases[] = {{"offset 1e12", 1, 1e12}, {"spread 1e-12 at 1000", 4e-15, 1000}};
    for (int method : methods)
        for (const Case& c : cases)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << ", " << c.name);
            const Outcome o = attempt(affine(sc.srcPoints, c.a, c.b),
                                      affine(sc.dstPoints, c.a, c.b), withMethod(method));
            printOutcome(methodName(method), c.name, o);
            ASSERT_FALSE(o.threw) << o.message;
            EXPECT_EQ(sc.srcPoints.size(), o.H.size());
            EXPECT_TRUE(o.finite);
        }
}

TEST(MultiHomography_BadInput, exactly_four_points)
{
    // 4 points per plane: every DLT fits exactly, the noise level cannot be estimated.
    const int planeCounts[] = {2, 3};
    for (int n : planeCounts)
    {
        const SyntheticScene sc = scene(5, n, 4);
        const int methods[] = {REFINE_HOMOGRAPHIES_DLT, REFINE_HOMOGRAPHIES_SUBSPACE,
                               REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML};
        for (int method : methods)
        {
            SCOPED_TRACE(::testing::Message() << n << " planes, " << methodName(method));
            std::vector<Mat> H;
            RefineHomographiesReport report;
            double rms = -1;
            std::string message;
            try
            {
                rms = refineHomographies(sc.srcPoints, sc.dstPoints, H, report,
                                         withMethod(method));
            }
            catch (const cv::Exception& e)
            {
                message = e.what();
            }
            std::printf("[extreme] %-8s %d planes of 4 points: %s (status %d)\n",
                        methodName(method), n,
                        message.empty() ? cv::format("rms %.4g", rms).c_str() : message.c_str(),
                        report.status);
            ASSERT_TRUE(message.empty()) << message;
            ASSERT_EQ((size_t)n, H.size());
            EXPECT_TRUE(std::isfinite(rms));
            for (const Mat& h : H)
                EXPECT_TRUE(checkRange(h));
            if (method == REFINE_HOMOGRAPHIES_DLT)
                EXPECT_LT(rms, 1e-6);  // exact fits
            for (double s : report.sigmas)
                EXPECT_TRUE(std::isfinite(s) && s >= 0);
        }
    }
}

} // namespace

} // namespace opencv_test
