// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Decodes arbitrary bytes into a call of cv::refineHomographies or cv::findMultipleHomographies
// and checks its outcome. Shared by the libFuzzer targets (test/fuzz/fuzz_target.cpp, one binary
// per Target), which abort when the check fails, and by the corpus replay in the normal test
// suite (test/test_fuzz_corpus.cpp).
//
// Layout (missing bytes read as 0, so every byte string is a valid input):
//   byte 0      number of planes, 0..8
//   byte 1      mode: how the points are built (see Mode)
//   byte 2      method: 0..4, or an invalid value (the target may fix it, see Target)
//   bytes 3..   parameters (flags, initialization, solver, criteria, ...), then per plane its
//               point count, then the mode's data (scene parameters or raw values), then
//               optional patches that overwrite single coordinates with special values, masks
//               and initial homographies, and last the containers the sets are passed in and
//               the parameters of findMultipleHomographies.
// The total number of points is capped per target (TargetLimits) and the iteration counts are
// small so that one call stays fast.

#ifndef MULTIHOMOGRAPHY_FUZZ_DECODE_HPP
#define MULTIHOMOGRAPHY_FUZZ_DECODE_HPP

#include "opencv2/multihomography.hpp"
#include "input_validation.hpp"  // the module's src/

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

namespace mhfuzz {

const int kMaxPlanes = 8;

//! The fuzz targets, one libFuzzer binary each (test/fuzz/CMakeLists.txt) and one corpus folder
//! each (test/fuzz/corpus/<targetName>), so that each runs as fast as its part of the code allows.
enum Target
{
    TARGET_VALIDATION = 0,  //!< every method and parameter on tiny calls: the input checks, the
                            //!< InputArray containers, the cheap estimators
    TARGET_SUBSPACE,        //!< REFINE_HOMOGRAPHIES_SUBSPACE, up to 8 planes
    TARGET_REFINEMENT,      //!< REFINE_HOMOGRAPHIES_BUNDLE and _ML (Ceres) on small problems
    TARGET_DISCOVERY,       //!< cv::findMultipleHomographies on all planes' points in one set
    TARGET_COUNT
};

inline const char* targetName(int target)
{
    static const char* const names[] = {"validation", "subspace", "refinement", "discovery"};
    return names[target];
}

//! How large one call of a target may get.
struct TargetLimits
{
    int maxPlanes;
    int maxTotalPoints;
    int criteriaCap;            //!< largest params.criteria.maxCount
    int refinementCriteriaCap;  //!< largest params.refinementCriteria.maxCount
};

inline TargetLimits targetLimits(Target target)
{
    switch (target)
    {
    case TARGET_VALIDATION: return {kMaxPlanes, 24, 2, 1};
    case TARGET_SUBSPACE: return {kMaxPlanes, 48, 10, 1};
    case TARGET_REFINEMENT: return {4, 60, 10, 8};
    default: return {kMaxPlanes, 300, 30, 8};
    }
}

//! Reads the input front to back; past its end every read gives 0.
class ByteReader
{
public:
    ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size), pos_(0) {}

    uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }

    uint16_t u16() { const uint16_t lo = u8(); return (uint16_t)(lo | (u8() << 8)); }

    uint32_t u32() { const uint32_t lo = u16(); return lo | ((uint32_t)u16() << 16); }

    double rawDouble()
    {
        uint64_t bits = 0;
        for (int i = 0; i < 8; i++)
            bits |= (uint64_t)u8() << (8 * i);
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
    }

    //! Uniform in [-1, 1].
    double unit() { return u16() / 32767.5 - 1.0; }

    //! A value of one of several kinds: raw IEEE bits, a small fixed-point number, a special
    //! value (NaN, Inf, huge, tiny, denormal, zero), a small integer.
    double value()
    {
        const uint8_t kind = u8();
        switch (kind % 4)
        {
        case 0: return rawDouble();
        case 1: return (int16_t)u16() / 16.0;
        case 2: return special(u8());
        default: return (int8_t)u8();
        }
    }

    static double special(uint8_t k)
    {
        static const double table[] = {
            0.0, -0.0, 1.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            1e300, -1e300, 1e-300, DBL_MIN, DBL_TRUE_MIN, DBL_MAX, -DBL_MAX, 1e6, -1e6, 1e-6,
            1e15, 1e-15, FLT_MAX, FLT_MIN, 1e30, 0.5, 1e8};
        return table[k % (sizeof table / sizeof table[0])];
    }

    bool exhausted() const { return pos_ >= size_; }

private:
    const uint8_t* data_;
    size_t size_;
    size_t pos_;
};

//! How the point sets are built.
enum Mode
{
    MODE_RAW = 0,           //!< every coordinate from ByteReader::value()
    MODE_SCENE,             //!< points of a plausible scene H_i = A + t v_i^T, plus noise
    MODE_DUPLICATES,        //!< scene, then many points copied over others
    MODE_COLLINEAR,         //!< scene, with the source points of some planes on a line
    MODE_IDENTICAL_PLANES,  //!< scene, all planes (nearly) the same v
    MODE_PURE_ROTATION,     //!< scene with t = 0 (one homography for all planes)
    MODE_HUGE,              //!< scene scaled by a huge factor
    MODE_TINY,              //!< scene scaled by a tiny factor
    MODE_SAME_POINTS,       //!< scene, every plane with the same source points
    MODE_COUNT
};

//! How the point sets (and masks) reach the InputArrayOfArrays, and what the output holds before.
enum Container
{
    CONTAINER_MATS = 0,        //!< std::vector<cv::Mat>
    CONTAINER_POINTS_2F,       //!< std::vector<std::vector<cv::Point2f>>, masks as vector<uchar>
    CONTAINER_POINTS_2D,       //!< std::vector<std::vector<cv::Point2d>>
    CONTAINER_UMATS,           //!< std::vector<cv::UMat>
    CONTAINER_ONE_MAT,         //!< all points in one Mat (rejected: not one set per plane)
    CONTAINER_SPLIT_ROWS,      //!< one 1x2 Mat per point (rejected: a split single array)
    CONTAINER_FILLED_OUTPUT,   //!< std::vector<cv::Mat>, the output holding Mats of other shapes
    CONTAINER_COUNT
};

//! Everything one call needs.
struct FuzzCase
{
    Target target = TARGET_VALIDATION;
    std::vector<cv::Mat> src, dst, masks, initial;
    cv::RefineHomographiesParams params;
    cv::MultipleHomographiesParams discovery;
    bool withReport = false;
    int numPlanes = 0;
    int container = CONTAINER_MATS;
};

//! Small deterministic generator (for the scene's point positions and noise).
struct Lcg
{
    uint64_t s;
    explicit Lcg(uint64_t seed) : s(seed * 6364136223846793005ULL + 1442695040888963407ULL) {}
    double unit()  // in [-1, 1)
    {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return (double)(s >> 11) / (double)(1ULL << 52) - 1.0;
    }
};

inline cv::Mat layoutPoints(const std::vector<cv::Point2d>& pts, int layout)
{
    const int n = (int)pts.size();
    cv::Mat m64(n, 2, CV_64F);
    for (int j = 0; j < n; j++)
    {
        m64.at<double>(j, 0) = pts[j].x;
        m64.at<double>(j, 1) = pts[j].y;
    }
    cv::Mat out;
    switch (layout % 8)
    {
    case 0: case 1: case 2: out = m64; break;                        // Nx2 CV_64F
    case 3: m64.convertTo(out, CV_32F); break;                         // Nx2 CV_32F
    case 4: out = m64.reshape(2, n); break;                            // Nx1 CV_64FC2
    case 5: m64.convertTo(out, CV_32F); out = out.reshape(2, n); break; // Nx1 CV_32FC2
    case 6: m64.convertTo(out, CV_32S); break;                         // unsupported type
    default: out = n > 0 ? m64.t() : m64; break;                      // 2xN (unsupported)
    }
    return out;
}

inline cv::TermCriteria decodeCriteria(ByteReader& r, int maxCountCap)
{
    const uint8_t b = r.u8();
    static const double eps[] = {1e-10, 0.0, 1e-3, 1e-20, -1.0,
                                 std::numeric_limits<double>::quiet_NaN()};
    int type = cv::TermCriteria::COUNT + cv::TermCriteria::EPS;
    if ((b & 0x30) == 0x30)
        type = (b & 0x40) ? 0 : cv::TermCriteria::COUNT;  // invalid, or COUNT only
    const int maxCount = (b & 0x80) ? -(b & 3) : 1 + (b & 0x0f) % maxCountCap;
    return cv::TermCriteria(type, maxCount, eps[r.u8() % 6]);
}

//! The parameters of findMultipleHomographies, invalid values included; 0 bytes give small
//! valid ones (few planes and proposals: the replay of the corpus under ASan stays within
//! minutes).
inline void decodeDiscoveryParams(ByteReader& r, const FuzzCase& c, size_t size,
                                  cv::MultipleHomographiesParams& d)
{
    d = cv::MultipleHomographiesParams();
    d.threshold = c.params.inlierThreshold;
    d.refineMethod = c.params.method;
    d.seed = (int)size;
    const uint8_t b = r.u8(), b2 = r.u8();
    static const int maxPlanes[] = {0, 1, 2, 3, -1, 0, 1001};
    d.maxPlanes = b % 7 == 0 ? std::min(1 + c.numPlanes, 4) : maxPlanes[b % 7];
    static const int proposals[] = {50, 1, 10, 0, -5, 2000000, 200};
    d.proposals = proposals[(b / 7) % 7];
    static const int minInliers[] = {15, 4, 3, 100, -1, 8};
    d.minInliers = minInliers[b2 % 6];
    static const int neighbors[] = {10, 3, 2, 64, 65, 5};
    d.neighbors = neighbors[(b2 / 6) % 6];
    static const double weights[] = {0.5, 0.0, 2.0, -0.1,
                                     std::numeric_limits<double>::quiet_NaN(), 1e9};
    d.spatialWeight = weights[(b2 / 36) % 6];
}

//! Decodes data into c for the target (never fails: every byte string gives some call).
//! TARGET_SUBSPACE fixes the method to SUBSPACE, TARGET_REFINEMENT to BUNDLE or ML; the others
//! take it from the byte, invalid values included.
inline void decodeFuzzCase(Target target, const uint8_t* data, size_t size, FuzzCase& c)
{
    const TargetLimits limits = targetLimits(target);
    ByteReader r(data, size);
    const int n = std::min<int>(r.u8() % (kMaxPlanes + 1), limits.maxPlanes);
    const int mode = r.u8() % MODE_COUNT;
    static const int methods[] = {0, 1, 2, 3, 4, 2, 3, 4, -1, 5, 1000, 2};
    c.target = target;
    c.numPlanes = n;
    c.params = cv::RefineHomographiesParams();
    cv::RefineHomographiesParams& p = c.params;
    const uint8_t methodByte = r.u8();
    p.method = methods[methodByte % 12];
    if (target == TARGET_SUBSPACE)
        p.method = cv::REFINE_HOMOGRAPHIES_SUBSPACE;
    else if (target == TARGET_REFINEMENT)
        p.method = (methodByte & 1) ? cv::REFINE_HOMOGRAPHIES_ML : cv::REFINE_HOMOGRAPHIES_BUNDLE;

    const uint8_t flags = r.u8();
    p.weighted = !(flags & 1);
    const bool useMasks = flags & 2, useInitial = flags & 4;
    c.withReport = (flags & 8) || useMasks || useInitial;
    const bool cameras = flags & 16;
    p.independentIfRejected = flags & 32;
    const int layout = (flags & 64) ? r.u8() : 0;
    const bool patches = flags & 128;

    const uint8_t pb = r.u8();
    p.initialization = (pb % 9 == 8) ? 9 : pb % 9;  // 0 and 9 are invalid
    p.solver = (pb / 9) % 3;                          // 2 is invalid
    const uint8_t pb2 = r.u8();
    p.bundleObjective = pb2 % 3;                      // 2 is invalid
    p.refinementStart = (pb2 / 3) % 4;                // 3 is invalid
    p.criteria = decodeCriteria(r, limits.criteriaCap);
    p.refinementCriteria = decodeCriteria(r, limits.refinementCriteriaCap);
    static const double significance[] = {0.001, 0.0, 0.5, 1.0, -1.0, 2.0, 1e-300,
                                          std::numeric_limits<double>::quiet_NaN()};
    p.modelSignificance = significance[pb2 / 12 % 8];
    static const double thresholds[] = {3.0, 1.0, 1e-9, 1e9, 0.0, -1.0,
                                        std::numeric_limits<double>::infinity()};
    p.inlierThreshold = thresholds[r.u8() % 7];
    if (cameras)
    {
        const uint8_t k = r.u8();
        static const double focal[] = {500.0, 1.0, 1e6, 1e-6, 0.0, -300.0};
        const double f = focal[k % 6];
        const cv::Matx33d K(f, 0, (k & 8) ? 320.0 : 0.0, 0, f, (k & 8) ? 240.0 : 0.0, 0, 0, 1);
        p.cameraMatrix1 = cv::Mat(K);
        if (!(k & 64))  // else only one of the two (invalid)
            p.cameraMatrix2 = (k & 128) ? cv::Mat(K * 1.5) : cv::Mat(K);
        if ((k & 48) == 48)
            p.cameraMatrix2 = cv::Mat::eye(2, 3, CV_64F);  // wrong shape
    }

    // Point counts: mostly small, sometimes 0..3 (invalid), capped in total. The validation
    // target keeps BUNDLE and ML (Ceres) to a few points per plane.
    const bool ceres = p.method == cv::REFINE_HOMOGRAPHIES_BUNDLE ||
                       p.method == cv::REFINE_HOMOGRAPHIES_ML;
    const int perPlaneCap = target == TARGET_VALIDATION && ceres ? 5 : limits.maxTotalPoints;
    std::vector<int> counts(n);
    int total = 0;
    for (int i = 0; i < n; i++)
    {
        const uint8_t b = r.u8();
        int count = (b & 0x80) ? 4 + (b & 0x7f) * 2 : b % 40;
        count = std::min({count, perPlaneCap, limits.maxTotalPoints - total});
        counts[i] = count;
        total += count;
    }

    std::vector<std::vector<cv::Point2d>> src(n), dst(n);
    std::vector<cv::Matx33d> truth(n, cv::Matx33d::eye());
    if (mode == MODE_RAW)
    {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < counts[i]; j++)
            {
                const double a = r.value(), b = r.value(), e = r.value(), d = r.value();
                src[i].emplace_back(a, b);
                dst[i].emplace_back(e, d);
            }
    }
    else
    {
        // H_i = A + t v_i^T in coordinates of about unit size, mapped to pixels by scale.
        cv::Matx33d A = cv::Matx33d::eye();
        for (int k = 0; k < 9; k++)
            A.val[k] += 0.3 * r.unit();
        cv::Vec3d t(r.unit(), r.unit(), r.unit());
        if (mode == MODE_PURE_ROTATION)
            t = cv::Vec3d(0, 0, 0);
        const cv::Vec3d vBase(r.unit(), r.unit(), r.unit());
        double scale = 100.0 * (1 + (r.u8() % 10));
        if (mode == MODE_HUGE)
            scale = std::pow(10.0, 6 + r.u8() % 12);
        else if (mode == MODE_TINY)
            scale = std::pow(10.0, -(int)(r.u8() % 16));
        const double noise = (r.u8() % 8) * 1e-3;
        const double nearEps = (r.u8() % 4) == 0 ? 0.0 : std::pow(10.0, -(int)(r.u8() % 12));
        const uint32_t seed = r.u32();
        Lcg g(seed);
        const cv::Matx33d S(scale, 0, 0, 0, scale, 0, 0, 0, 1), Si = S.inv();
        std::vector<cv::Point2d> shared;
        for (int i = 0; i < n; i++)
        {
            cv::Vec3d v = mode == MODE_IDENTICAL_PLANES ?
                vBase + nearEps * cv::Vec3d(r.unit(), r.unit(), r.unit()) :
                cv::Vec3d(r.unit(), r.unit(), r.unit());
            const cv::Matx33d H = S * (A + cv::Matx31d(t) * v.t()) * Si;
            truth[i] = H;
            const bool collinear = mode == MODE_COLLINEAR && ((seed >> i) & 1);
            const double lineA = g.unit(), lineB = g.unit();
            for (int j = 0; j < counts[i]; j++)
            {
                cv::Point2d x(g.unit(), g.unit());
                if (collinear)
                    x.y = lineA * x.x + lineB;
                if (mode == MODE_SAME_POINTS)
                {
                    if ((int)shared.size() <= j)
                        shared.push_back(x);
                    x = shared[j];
                }
                x *= scale;
                const cv::Vec3d y = H * cv::Vec3d(x.x, x.y, 1);
                cv::Point2d xp(y[0] / y[2], y[1] / y[2]);
                x += scale * noise * cv::Point2d(g.unit(), g.unit());
                xp += scale * noise * cv::Point2d(g.unit(), g.unit());
                src[i].push_back(x);
                dst[i].push_back(xp);
            }
            if (mode == MODE_DUPLICATES && counts[i] > 0)
            {
                const int copies = r.u8() % (counts[i] + 1);
                for (int k = 0; k < copies; k++)
                {
                    const int from = r.u8() % counts[i], to = r.u8() % counts[i];
                    src[i][to] = src[i][from];
                    dst[i][to] = dst[i][from];
                }
            }
        }
    }

    // Patches: overwrite single coordinates with values of any kind.
    if (patches && total > 0)
    {
        const int numPatches = 1 + r.u8() % 4;
        for (int k = 0; k < numPatches; k++)
        {
            const int plane = r.u8() % n;
            if (counts[plane] == 0)
                continue;
            const int j = r.u8() % counts[plane];
            const uint8_t which = r.u8();
            const double val = r.value();
            cv::Point2d& q = (which & 1) ? dst[plane][j] : src[plane][j];
            ((which & 2) ? q.y : q.x) = val;
        }
    }

    c.src.clear();
    c.dst.clear();
    c.masks.clear();
    c.initial.clear();
    for (int i = 0; i < n; i++)
    {
        c.src.push_back(layoutPoints(src[i], layout));
        c.dst.push_back(layoutPoints(dst[i], layout >> 3));
    }
    if (useMasks)
    {
        const uint8_t mb = r.u8();
        for (int i = 0; i < n; i++)
        {
            const int len = (mb & 0x80) ? std::max(0, counts[i] - 1) : counts[i];  // wrong size
            cv::Mat m((mb & 1) ? 1 : len, (mb & 1) ? len : 1, CV_8U);
            uint8_t bits = r.u8();
            for (int j = 0; j < len; j++)
            {
                if (j % 8 == 0 && j > 0)
                    bits = (mb & 2) ? r.u8() : 0xff;
                m.at<uchar>((mb & 1) ? 0 : j, (mb & 1) ? j : 0) = (bits >> (j % 8)) & 1;
            }
            c.masks.push_back(m);
        }
    }
    if (useInitial)
    {
        const uint8_t hb = r.u8();
        for (int i = 0; i < n; i++)
        {
            cv::Matx33d H = truth[i];
            if (hb & 1)  // perturbed
                for (int k = 0; k < 9; k++)
                    H.val[k] *= 1 + 0.01 * r.unit();
            if ((hb & 6) == 2)  // raw values
                for (int k = 0; k < 9; k++)
                    H.val[k] = r.value();
            cv::Mat m(H);
            if ((hb & 6) == 4)
                m.convertTo(m, CV_32F);
            if ((hb & 6) == 6 && (hb & 8))
                m = cv::Mat::eye(3, 4, CV_64F);  // wrong shape
            c.initial.push_back(m);
        }
        if ((hb & 0x30) == 0x30 && !c.initial.empty())
            c.initial.pop_back();  // wrong count
    }
    const uint8_t tail = r.u8();
    c.container = tail % CONTAINER_COUNT;
    p.jointCovariance = c.withReport && (tail & 0x80);
    decodeDiscoveryParams(r, c, size, c.discovery);
}

//! All planes' points as one N x 1 CV_64FC2 set (empty when some set is not a point array).
inline cv::Mat concatenatedPoints(const std::vector<cv::Mat>& sets)
{
    cv::Mat all(0, 1, CV_64FC2);
    for (const cv::Mat& m : sets)
    {
        const int n = m.checkVector(2);
        if (n < 0 || (m.depth() != CV_32F && m.depth() != CV_64F))
            return cv::Mat();
        if (n == 0)
            continue;
        cv::Mat m64;
        m.reshape(2, n).convertTo(m64, CV_64F);
        all.push_back(m64);
    }
    return all;
}

//! "" when a cv::Exception's message begins by naming the argument at fault, as every check of
//! the module does (input_validation.cpp, find_multiple_homographies.cpp; CV_Check* puts "> "
//! first), else what it said.
inline std::string checkRejection(const cv::Exception& e)
{
    static const char* const arguments[] = {"srcPoints", "dstPoints", "masks",
                                            "initialHomographies", "params."};
    const size_t start = e.err.compare(0, 2, "> ") == 0 ? 2 : 0;
    for (const char* a : arguments)
        if (e.err.compare(start, std::strlen(a), a) == 0)
            return "";
    return "cv::Exception that names no argument: " + e.err;
}

//! The sets as points of type P, one vector per plane; false when some set is not an array of
//! 2-D points of a floating-point type (the Mats are then passed as they are).
template <typename P>
inline bool asPointVectors(const std::vector<cv::Mat>& sets, std::vector<std::vector<P>>& out)
{
    out.assign(sets.size(), std::vector<P>());
    for (size_t i = 0; i < sets.size(); i++)
    {
        const int n = sets[i].checkVector(2);
        if (n < 0 || (sets[i].depth() != CV_32F && sets[i].depth() != CV_64F))
            return false;
        sets[i].reshape(2, n).convertTo(out[i], cv::traits::Type<P>::value);
    }
    return true;
}

//! f(src, dst, masks) with the case's sets (and masks) in the case's container (see Container).
template <typename F>
inline double withContainers(const FuzzCase& c, F f)
{
    switch (c.container)
    {
    case CONTAINER_POINTS_2F:
    {
        std::vector<std::vector<cv::Point2f>> src, dst;
        if (!asPointVectors(c.src, src) || !asPointVectors(c.dst, dst))
            break;
        std::vector<std::vector<uchar>> masks(c.masks.size());
        for (size_t i = 0; i < c.masks.size(); i++)
            if (c.masks[i].type() == CV_8UC1)
                for (int row = 0; row < c.masks[i].rows; row++)
                    for (int col = 0; col < c.masks[i].cols; col++)
                        masks[i].push_back(c.masks[i].at<uchar>(row, col));
        return c.masks.empty() ? f(src, dst, cv::noArray()) : f(src, dst, masks);
    }
    case CONTAINER_POINTS_2D:
    {
        std::vector<std::vector<cv::Point2d>> src, dst;
        if (!asPointVectors(c.src, src) || !asPointVectors(c.dst, dst))
            break;
        return f(src, dst, c.masks);
    }
    case CONTAINER_UMATS:
    {
        std::vector<cv::UMat> src(c.src.size()), dst(c.dst.size());
        for (size_t i = 0; i < c.src.size(); i++)
        {
            c.src[i].copyTo(src[i]);
            c.dst[i].copyTo(dst[i]);
        }
        return f(src, dst, c.masks);
    }
    case CONTAINER_ONE_MAT:
    {
        const cv::Mat src = concatenatedPoints(c.src), dst = concatenatedPoints(c.dst);
        if (src.empty() || dst.rows != src.rows)
            break;
        return f(src, dst, c.masks);
    }
    case CONTAINER_SPLIT_ROWS:
    {
        const cv::Mat src = concatenatedPoints(c.src), dst = concatenatedPoints(c.dst);
        if (src.empty() || dst.rows != src.rows)
            break;
        std::vector<cv::Mat> srcRows, dstRows;
        for (int j = 0; j < src.rows; j++)
        {
            srcRows.push_back(src.row(j).reshape(1, 1));
            dstRows.push_back(dst.row(j).reshape(1, 1));
        }
        return f(srcRows, dstRows, c.masks);
    }
    default:
        break;
    }
    return f(c.src, c.dst, c.masks);
}

//! cv::refineHomographies on the case, its output holding other Mats first with
//! CONTAINER_FILLED_OUTPUT.
inline double callRefine(const FuzzCase& c, std::vector<cv::Mat>& H,
                         cv::RefineHomographiesReport& report)
{
    if (c.container == CONTAINER_FILLED_OUTPUT)
        H = {cv::Mat(2, 5, CV_8U, cv::Scalar(7)), cv::Mat(3, 3, CV_32F, cv::Scalar(1)),
             cv::Mat()};
    return withContainers(c, [&](cv::InputArrayOfArrays src, cv::InputArrayOfArrays dst,
                                 cv::InputArrayOfArrays masks) {
        return c.withReport ? cv::refineHomographies(src, dst, H, report, c.params, masks,
                                                     c.initial)
                            : cv::refineHomographies(src, dst, H, c.params);
    });
}

//! "" when the report of an accepted call is consistent with n planes, else what is wrong.
inline std::string checkReport(const FuzzCase& c, const cv::RefineHomographiesReport& report)
{
    const int n = c.numPlanes;
    if ((int)report.sigmas.size() != n)
        return "report.sigmas has " + std::to_string(report.sigmas.size()) + " entries";
    if ((int)report.covariances.size() != n)
        return "report.covariances has " + std::to_string(report.covariances.size()) +
               " entries";
    for (const cv::Mat& C : report.covariances)
        if (C.rows != 9 || C.cols != 9 || !cv::checkRange(C))
            return "a covariance is not a finite 9x9 matrix";
    if (!report.t.empty() && !cv::checkRange(report.t))
        return "report.t is not finite";
    if (c.params.jointCovariance)
    {
        const cv::Mat& J = report.jointCovariance;
        if (J.rows != 9 * n || J.cols != 9 * n || J.type() != CV_64F || !cv::checkRange(J))
            return "report.jointCovariance is not a finite 9n x 9n CV_64F matrix";
        for (int i = 0; i < n; i++)
            if (cv::norm(J(cv::Rect(9 * i, 9 * i, 9, 9)), report.covariances[i],
                         cv::NORM_INF) > 1e-9 * (1 + cv::norm(report.covariances[i],
                                                              cv::NORM_INF)))
                return "report.jointCovariance's diagonal block " + std::to_string(i) +
                       " is not report.covariances[" + std::to_string(i) + "]";
    }
    return "";
}

//! cv::findMultipleHomographies on the decoded planes' points in one set: "" when it raises a
//! cv::Exception naming an argument or returns K planes, K finite 3x3 CV_64F homographies and
//! N labels in [-1, K), else what went wrong.
inline std::string checkDiscovery(const FuzzCase& c)
{
    const cv::Mat src = concatenatedPoints(c.src), dst = concatenatedPoints(c.dst);
    const cv::MultipleHomographiesParams& p = c.discovery;
    std::vector<cv::Mat> H;
    cv::Mat labels;
    int found = 0;
    const std::string where = "findMultipleHomographies: ";
    try
    {
        found = cv::findMultipleHomographies(src, dst, H, labels, p);
    }
    catch (const cv::Exception& e)
    {
        const std::string failure = checkRejection(e);
        return failure.empty() ? "" : where + failure;
    }
    catch (const std::exception& e)
    {
        return where + "unexpected exception: " + e.what();
    }
    if (found < 0 || found > p.maxPlanes || (int)H.size() != found)
        return where + std::to_string(found) + " planes, " + std::to_string(H.size()) +
               " homographies";
    for (const cv::Mat& h : H)
        if (h.rows != 3 || h.cols != 3 || h.type() != CV_64F || !cv::checkRange(h))
            return where + "a homography is not a finite 3x3 CV_64F matrix";
    if (labels.type() != CV_32S || (int)labels.total() != src.rows)
        return where + "labels are not one CV_32S per match";
    for (size_t j = 0; j < labels.total(); j++)
        if (labels.at<int>((int)j) < -1 || labels.at<int>((int)j) >= found)
            return where + "label out of range";
    return "";
}

//! cv::refineHomographies on the case: "" when it raises a cv::Exception naming an argument or
//! returns one finite 3x3 CV_64F homography per plane, a finite error and a consistent report,
//! else what went wrong.
inline std::string checkRefinement(const FuzzCase& c)
{
    std::vector<cv::Mat> H;
    cv::RefineHomographiesReport report;
    double rms = 0;
    const std::string where = "method " + std::to_string(c.params.method) + ", container " +
                              std::to_string(c.container) + ": ";
    try
    {
        rms = callRefine(c, H, report);
    }
    catch (const cv::Exception& e)
    {
        const std::string failure = checkRejection(e);
        return failure.empty() ? "" : where + failure;
    }
    catch (const std::exception& e)
    {
        return where + "unexpected exception: " + e.what();
    }
    catch (...)
    {
        return where + "unexpected exception of unknown type";
    }
    if (c.container == CONTAINER_ONE_MAT || c.container == CONTAINER_SPLIT_ROWS)
    {
        const cv::Mat src = concatenatedPoints(c.src), dst = concatenatedPoints(c.dst);
        if (!src.empty() && dst.rows == src.rows)
            return where + "a single array was accepted as one set per plane";
    }
    if ((int)H.size() != c.numPlanes)
        return where + "expected " + std::to_string(c.numPlanes) + " homographies, got " +
               std::to_string(H.size());
    for (int i = 0; i < c.numPlanes; i++)
    {
        if (H[i].rows != 3 || H[i].cols != 3 || H[i].type() != CV_64F)
            return where + "homography " + std::to_string(i) + " is not 3x3 CV_64F";
        if (!cv::checkRange(H[i]))
            return where + "homography " + std::to_string(i) + " is not finite";
    }
    if (std::isnan(rms) || rms < 0)
        return where + "returned error is " + std::to_string(rms);
    const std::string report_failure = c.withReport ? checkReport(c, report) : "";
    return report_failure.empty() ? "" : where + report_failure;
}

//! The input checks of cv::refineHomographies alone (detail::readRefineInput, what the public
//! call runs first): "" when they raise a cv::Exception naming an argument, or accept the input
//! and the public call with REFINE_HOMOGRAPHIES_DLT on it (the cheapest method, valid wherever
//! another is; it adds the degeneracy check and the output) passes checkRefinement.
inline std::string checkValidation(const FuzzCase& c)
{
    try
    {
        // The overload without a report takes no masks and no initial homographies.
        withContainers(c, [&](cv::InputArrayOfArrays src, cv::InputArrayOfArrays dst,
                              cv::InputArrayOfArrays masks) {
            const cv::_InputArray none = cv::noArray(), initial(c.initial);
            cv::multihomography::detail::readRefineInput(
                src, dst, c.withReport ? masks : none, c.withReport ? initial : none, c.params);
            return 0.0;
        });
    }
    catch (const cv::Exception& e)
    {
        const std::string failure = checkRejection(e);
        return failure.empty() ? "" : "readRefineInput: " + failure;
    }
    catch (const std::exception& e)
    {
        return std::string("readRefineInput: unexpected exception: ") + e.what();
    }
    FuzzCase dlt = c;
    dlt.params.method = cv::REFINE_HOMOGRAPHIES_DLT;
    return checkRefinement(dlt);
}

//! Runs the target's call decoded from data: "" when the outcome is acceptable, else what went
//! wrong.
inline std::string checkFuzzInput(Target target, const uint8_t* data, size_t size)
{
    FuzzCase c;
    decodeFuzzCase(target, data, size, c);
    switch (target)
    {
    case TARGET_VALIDATION: return checkValidation(c);
    case TARGET_DISCOVERY: return checkDiscovery(c);
    default: return checkRefinement(c);
    }
}

} // namespace mhfuzz

#endif // MULTIHOMOGRAPHY_FUZZ_DECODE_HPP
