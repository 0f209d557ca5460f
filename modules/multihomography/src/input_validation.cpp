// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Reading and validating the input of the public functions (CV_Check* and cv::Exception
// naming the argument).

#include "precomp.hpp"
#include "input_validation.hpp"

namespace cv { namespace multihomography { namespace detail {

static bool isArrayOfArrays(InputArrayOfArrays a)
{
    const _InputArray::KindFlag k = a.kind();
    return k == _InputArray::STD_VECTOR_MAT || k == _InputArray::STD_VECTOR_VECTOR ||
           k == _InputArray::STD_ARRAY_MAT || k == _InputArray::STD_VECTOR_UMAT;
}

// Every set holds exactly 2 numbers in one channel: what a single Nx2 (or Nx1x2) array passed
// where a list of arrays is expected becomes once the Python bindings split it by rows (the
// (2,) rows arrive as 1-D Mats with OpenCV 5, as 2x1 Mats with OpenCV 4; the (1, 2) ones as 1x2
// Mats). A real per-plane set has at least 4 points, so such an input is never a valid one.
static bool looksLikeSplitRows(InputArrayOfArrays a)
{
    if (a.kind() != _InputArray::STD_VECTOR_MAT)
        return false;
    const int n = (int)a.total();
    if (n < 1)
        return false;
    for (int i = 0; i < n; i++)
    {
        const Mat m = a.getMat(i);
        if (m.dims > 2 || m.channels() != 1 || m.total() != 2 ||
            (m.dims == 2 && m.rows != 1 && m.cols != 1))
            return false;
    }
    return true;
}

static int countSets(InputArrayOfArrays a, const char* name)
{
    if (!isArrayOfArrays(a))
        CV_Error_(Error::StsBadArg, ("%s: expected one point set per plane (a vector of Nx2 "
                                     "arrays); got a single array (pass a vector<Mat> or a "
                                     "vector<vector<Point2f>>, one element per plane)", name));
    if (looksLikeSplitRows(a))
        CV_Error_(Error::StsBadArg, ("%s: expected one point set per plane (a vector of Nx2 "
                                     "arrays); got a single array (its %d rows arrived as %d "
                                     "one-point sets; pass a list with one array per plane)",
                                     name, (int)a.total(), (int)a.total()));
    return (int)a.total();
}

Eigen::Matrix2Xd readPointArray(const Mat& m, const std::string& name)
{
    const int count = m.checkVector(2);
    // CV_32S as cv::findHomography takes it (integer keypoint coordinates); converted to double.
    if (count < 0 || (m.depth() != CV_32S && m.depth() != CV_32F && m.depth() != CV_64F))
        CV_Error_(Error::StsUnsupportedFormat,
                  ("%s: expected an Nx2 or Nx1x2 CV_32S/CV_32F/CV_64F array or a vector of "
                   "Point/Point2f/Point2d, got %dx%d type %s", name.c_str(), m.rows, m.cols,
                   typeToString(m.type()).c_str()));
    Mat m64;
    m.reshape(1, count).convertTo(m64, CV_64F);
    if (!checkRange(m64, true, nullptr, -DBL_MAX, DBL_MAX))
        CV_Error_(Error::StsBadArg, ("%s: expected finite coordinates, found NaN or Inf",
                                     name.c_str()));
    Eigen::Matrix2Xd x(2, count);
    for (int j = 0; j < count; j++)
        x.col(j) = Eigen::Vector2d(m64.at<double>(j, 0), m64.at<double>(j, 1));
    return x;
}

// One point set as a 2 x N matrix.
static Eigen::Matrix2Xd readPointSet(InputArrayOfArrays a, int i, const char* name)
{
    return readPointArray(a.getMat(i), format("%s[%d]", name, i));
}

static std::vector<uchar> readMask(InputArrayOfArrays masks, int i, int count)
{
    const Mat m = masks.getMat(i);
    if (m.type() != CV_8UC1 || (int)m.total() != count)
        CV_Error_(Error::StsBadArg, ("masks[%d]: expected a CV_8U mask with one entry per point "
                                     "(%d), got %d entries of type %s", i, count,
                                     (int)m.total(), typeToString(m.type()).c_str()));
    const Mat c = m.isContinuous() ? m : m.clone();
    return std::vector<uchar>(c.ptr(), c.ptr() + count);
}

static Matx33d readHomography(InputArrayOfArrays hs, int i)
{
    const Mat m = hs.getMat(i);
    if (m.rows != 3 || m.cols != 3 || m.channels() != 1 ||
        (m.depth() != CV_32F && m.depth() != CV_64F))
        CV_Error_(Error::StsBadArg, ("initialHomographies[%d]: expected a 3x3 CV_32F/CV_64F "
                                     "matrix", i));
    Matx33d H;
    m.convertTo(H, CV_64F);
    // Scale-free: the singular values' ratio, not the determinant.
    Vec3d w;
    if (checkRange(H, true, nullptr, -DBL_MAX, DBL_MAX))
        SVD::compute(H, w, SVD::NO_UV);
    if (!checkRange(H, true, nullptr, -DBL_MAX, DBL_MAX) || !(w[2] > 1e-12 * w[0]))
        CV_Error_(Error::StsBadArg, ("initialHomographies[%d]: expected a finite invertible "
                                     "3x3 matrix", i));
    return H;
}

// The caller's initial homographies (one invertible 3x3 per plane), for
// REFINE_HOMOGRAPHIES_START_INITIAL and REFINE_HOMOGRAPHIES_INIT_INITIAL.
static std::vector<Eigen::Matrix3d> readInitialHomographies(
    InputArrayOfArrays initialHomographies, int numPlanes)
{
    if (initialHomographies.empty())
        CV_Error(Error::StsBadArg, "initialHomographies: REFINE_HOMOGRAPHIES_START_INITIAL "
                                   "and REFINE_HOMOGRAPHIES_INIT_INITIAL expect one 3x3 "
                                   "homography per plane, got none");
    if (!isArrayOfArrays(initialHomographies) || (int)initialHomographies.total() != numPlanes)
        CV_Error_(Error::StsBadSize, ("initialHomographies: expected one 3x3 matrix per plane "
                                      "(%d)", numPlanes));
    std::vector<Eigen::Matrix3d> out;
    for (int i = 0; i < numPlanes; i++)
    {
        const Matx33d H = readHomography(initialHomographies, i);
        out.push_back(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> >(H.val));
    }
    return out;
}

static void checkCameraMatrix(const Mat& K, const char* name)
{
    Mat K64;
    if (K.rows == 3 && K.cols == 3 && K.channels() == 1 &&
        (K.depth() == CV_32F || K.depth() == CV_64F))
        K.convertTo(K64, CV_64F);
    if (K64.empty() || !checkRange(K64, true, nullptr, -DBL_MAX, DBL_MAX) ||
        !(std::abs(determinant(K64)) > 0))
        CV_Error_(Error::StsBadArg, ("%s: expected a finite invertible 3x3 CV_32F/CV_64F camera "
                                     "matrix, got %dx%d type %s", name, K.rows, K.cols,
                                     typeToString(K.type()).c_str()));
}

static void checkCriteria(const TermCriteria& c, const char* name)
{
    if (!c.isValid() || ((c.type & TermCriteria::COUNT) && c.maxCount < 1) ||
        ((c.type & TermCriteria::EPS) && !(c.epsilon >= 0 && std::isfinite(c.epsilon))))
        CV_Error_(Error::StsBadArg, ("%s: expected COUNT with maxCount >= 1 and/or EPS with a "
                                     "finite epsilon >= 0", name));
}

// The per-plane point sets, checked, each plane's inliers kept.
static std::vector<PlanePoints> readPlanes(InputArrayOfArrays srcPoints,
                                           InputArrayOfArrays dstPoints,
                                           InputArrayOfArrays masks,
                                           InputArrayOfArrays initialHomographies,
                                           double inlierThreshold)
{
    const int n = countSets(srcPoints, "srcPoints");
    const int nDst = countSets(dstPoints, "dstPoints");
    if (n != nDst)
        CV_Error_(Error::StsBadSize, ("dstPoints: expected as many point sets as srcPoints (%d), "
                                      "got %d", n, nDst));
    if (n < 1)
        CV_Error(Error::StsBadArg, "srcPoints: expected at least one plane, got none");
    const bool haveMasks = !masks.empty();
    const bool haveH = !initialHomographies.empty();
    if (haveMasks && (!isArrayOfArrays(masks) || (int)masks.total() != n))
        CV_Error_(Error::StsBadSize, ("masks: expected one mask per plane (%d)", n));
    if (haveH && (!isArrayOfArrays(initialHomographies) ||
                  (int)initialHomographies.total() != n))
        CV_Error_(Error::StsBadSize, ("initialHomographies: expected one 3x3 matrix per plane "
                                      "(%d)", n));

    std::vector<PlanePoints> planes(n);
    for (int i = 0; i < n; i++)
    {
        const Eigen::Matrix2Xd src = readPointSet(srcPoints, i, "srcPoints");
        const Eigen::Matrix2Xd dst = readPointSet(dstPoints, i, "dstPoints");
        if (src.cols() != dst.cols())
            CV_Error_(Error::StsBadSize, ("dstPoints[%d]: expected as many points as "
                                          "srcPoints[%d] (%d), got %d", i, i, (int)src.cols(),
                                          (int)dst.cols()));
        const int count = (int)src.cols();
        std::vector<uchar> inlier(count, 1);
        if (haveMasks)
            inlier = readMask(masks, i, count);
        else if (haveH)
        {
            const Matx33d Hc = readHomography(initialHomographies, i);
            const Eigen::Matrix3d H =
                Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> >(Hc.val);
            const Eigen::Matrix3d Hinv = H.inverse();
            const double t2 = inlierThreshold * inlierThreshold;
            for (int j = 0; j < count; j++)
                inlier[j] = symmetricTransfer2(H, Hinv, src.col(j), dst.col(j)) < t2;
        }
        int kept = 0;
        for (int j = 0; j < count; j++)
            kept += inlier[j] != 0;
        if (kept < 4)
            CV_Error_(Error::StsBadArg, ("%s[%d]: expected at least 4 (inlier) points, got %d",
                                         haveMasks ? "masks" : (haveH ? "initialHomographies"
                                                                      : "srcPoints"),
                                         i, kept));
        planes[i].src.resize(2, kept);
        planes[i].dst.resize(2, kept);
        for (int j = 0, k = 0; j < count; j++)
            if (inlier[j])
            {
                planes[i].src.col(k) = src.col(j);
                planes[i].dst.col(k++) = dst.col(j);
            }
    }
    return planes;
}

// The fields of the parameters against the method and the number of planes.
static void validateParams(const RefineHomographiesParams& params, int n)
{
    const int m = params.method;
    if (m < REFINE_HOMOGRAPHIES_DLT || m > REFINE_HOMOGRAPHIES_ML)
        CV_Error_(Error::StsBadArg, ("params.method: expected REFINE_HOMOGRAPHIES_DLT (0), "
                                     "_RANK4 (1), _SUBSPACE (2), _BUNDLE (3) or _ML (4), got %d",
                                     m));
    if (m == REFINE_HOMOGRAPHIES_RANK4 && n < 5)
        CV_Error_(Error::StsBadArg, ("srcPoints: REFINE_HOMOGRAPHIES_RANK4 expects at least 5 "
                                     "planes, got %d", n));
    const int init = params.initialization;
    const int starts = REFINE_HOMOGRAPHIES_INIT_BOTH | REFINE_HOMOGRAPHIES_INIT_INITIAL;
    if ((init & starts) == 0 || (init & ~(starts | REFINE_HOMOGRAPHIES_INIT_SPREAD)) != 0)
        CV_Error_(Error::StsBadArg, ("params.initialization: expected a non-empty combination "
                                     "of REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES (1), "
                                     "_INIT_EPIPOLE (2) and _INIT_INITIAL (4), optionally with "
                                     "_INIT_SPREAD (8), got %d", init));
    if (params.solver != REFINE_HOMOGRAPHIES_SOLVER_LM &&
        params.solver != REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION)
        CV_Error_(Error::StsBadArg, ("params.solver: expected REFINE_HOMOGRAPHIES_SOLVER_LM (0) "
                                     "or _ALTERNATION (1), got %d", params.solver));
    checkCriteria(params.criteria, "params.criteria");
    checkCriteria(params.refinementCriteria, "params.refinementCriteria");
    if (params.bundleObjective != REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED &&
        params.bundleObjective != REFINE_HOMOGRAPHIES_TRANSFER)
        CV_Error_(Error::StsBadArg, ("params.bundleObjective: expected "
                                     "REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED (0) or _TRANSFER (1), "
                                     "got %d", params.bundleObjective));
    const int start = params.refinementStart;
    if (start < REFINE_HOMOGRAPHIES_START_SUBSPACE || start > REFINE_HOMOGRAPHIES_START_INITIAL)
        CV_Error_(Error::StsBadArg, ("params.refinementStart: expected "
                                     "REFINE_HOMOGRAPHIES_START_SUBSPACE (0), _START_DLT (1) or "
                                     "_START_INITIAL (2), got %d", start));
    if (params.cameraMatrix1.empty() != params.cameraMatrix2.empty())
        CV_Error(Error::StsBadArg, "params.cameraMatrix1, params.cameraMatrix2: expected both "
                                   "camera matrices or neither");
    if (!params.cameraMatrix1.empty())
    {
        checkCameraMatrix(params.cameraMatrix1, "params.cameraMatrix1");
        checkCameraMatrix(params.cameraMatrix2, "params.cameraMatrix2");
    }
    if (!(params.inlierThreshold > 0) || !std::isfinite(params.inlierThreshold))
        CV_Error_(Error::StsBadArg, ("params.inlierThreshold: expected a positive finite "
                                     "threshold in pixels, got %g", params.inlierThreshold));
    if (!(params.modelSignificance >= 0 && params.modelSignificance < 1))
        CV_Error_(Error::StsBadArg, ("params.modelSignificance: expected a probability in "
                                     "[0, 1), got %g", params.modelSignificance));
    const bool refine = m == REFINE_HOMOGRAPHIES_BUNDLE || m == REFINE_HOMOGRAPHIES_ML;
    if (m == REFINE_HOMOGRAPHIES_SUBSPACE || refine)
    {
        if (n < 2)
            CV_Error_(Error::StsBadArg, ("srcPoints: REFINE_HOMOGRAPHIES_%s expects at least 2 "
                                         "planes, got %d", m == REFINE_HOMOGRAPHIES_SUBSPACE
                                         ? "SUBSPACE" : (m == REFINE_HOMOGRAPHIES_ML ? "ML"
                                                                                    : "BUNDLE"),
                                         n));
        const bool subspace = m == REFINE_HOMOGRAPHIES_SUBSPACE ||
                              start == REFINE_HOMOGRAPHIES_START_SUBSPACE;
        if (subspace && n == 2 &&
            !(init & (REFINE_HOMOGRAPHIES_INIT_EPIPOLE | REFINE_HOMOGRAPHIES_INIT_INITIAL)))
            CV_Error(Error::StsBadArg, "params.initialization: with 2 planes the translation "
                                       "can only come from the epipole or the caller's "
                                       "homographies; expected REFINE_HOMOGRAPHIES_INIT_EPIPOLE, "
                                       "_INIT_BOTH or _INIT_INITIAL");
    }
}

RefineInput readRefineInput(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                            InputArrayOfArrays masks, InputArrayOfArrays initialHomographies,
                            const RefineHomographiesParams& params)
{
    RefineInput input;
    input.planes =
        readPlanes(srcPoints, dstPoints, masks, initialHomographies, params.inlierThreshold);
    const int n = (int)input.planes.size();
    validateParams(params, n);
    const bool refine = params.method == REFINE_HOMOGRAPHIES_BUNDLE ||
                        params.method == REFINE_HOMOGRAPHIES_ML;
    const bool subspaceRuns = params.method == REFINE_HOMOGRAPHIES_SUBSPACE ||
                              (refine && params.refinementStart ==
                                             REFINE_HOMOGRAPHIES_START_SUBSPACE);
    if ((refine && params.refinementStart == REFINE_HOMOGRAPHIES_START_INITIAL) ||
        (subspaceRuns && (params.initialization & REFINE_HOMOGRAPHIES_INIT_INITIAL)))
        input.initial = readInitialHomographies(initialHomographies, n);
    return input;
}

void checkPlaneDetermined(double conditioning, int plane)
{
    if (!(conditioning > 1e-10))
        CV_Error_(Error::StsBadArg, ("srcPoints[%d], dstPoints[%d]: the points do not determine "
                                     "a homography (expected at least 4 points in general "
                                     "position; found collinear or repeated points)", plane,
                                     plane));
}

}}} // namespace cv::multihomography::detail
