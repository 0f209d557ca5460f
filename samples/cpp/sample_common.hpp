// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// What the samples on the bundled real data (samples/data) share: the loaders of Merton College I
// and AdelaideRMF, the symmetric transfer error, the k-fold hold-out evaluation of any list of
// estimators, the pictures (planes, |I2 - warp(I1, H)| inside the planes) and the discovery of
// the data folder.

#ifndef OPENCV_MULTIHOMOGRAPHY_SAMPLE_COMMON_HPP
#define OPENCV_MULTIHOMOGRAPHY_SAMPLE_COMMON_HPP

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/multihomography.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace sample {

namespace fs = std::filesystem;
using cv::Mat;

//! The points of several planes in two views: per plane Nx2 CV_64F, row j of src[i] matches
//! row j of dst[i].
struct Planes
{
    std::vector<Mat> src, dst;
    size_t size() const { return src.size(); }
    int points(size_t i) const { return src[i].rows; }
    int totalPoints() const
    {
        int n = 0;
        for (size_t i = 0; i < size(); i++)
            n += points(i);
        return n;
    }
};

struct Views
{
    Mat img1, img2;
};

// ---------------------------------------------------------------------------------------------
// Errors

//! Sum of the squared symmetric transfer errors (d(x', Hx)^2 + d(x, H^-1 x')^2) / 2 and the
//! number of points, so that per-plane and pooled RMS errors come from the same numbers.
struct ErrorSum
{
    double sq = 0;
    int n = 0;
    void add(const ErrorSum& o) { sq += o.sq; n += o.n; }
    double rms() const { return n > 0 ? std::sqrt(sq / n) : 0.0; }
};

//! Each point's squared symmetric transfer error (d(x', Hx)^2 + d(x, H^-1 x')^2) / 2.
inline std::vector<double> squaredTransferErrors(const Mat& H, const Mat& x, const Mat& xp)
{
    Mat fwd, bwd;
    cv::perspectiveTransform(x.reshape(2), fwd, H);
    cv::perspectiveTransform(xp.reshape(2), bwd, H.inv());
    std::vector<double> e(x.rows);
    for (int j = 0; j < x.rows; j++)
    {
        const cv::Point2d d1 = fwd.at<cv::Point2d>(j) - xp.at<cv::Point2d>(j);
        const cv::Point2d d2 = bwd.at<cv::Point2d>(j) - x.at<cv::Point2d>(j);
        e[j] = (d1.dot(d1) + d2.dot(d2)) / 2;
    }
    return e;
}

inline ErrorSum transferError(const Mat& H, const Mat& x, const Mat& xp)
{
    ErrorSum e;
    for (double sq : squaredTransferErrors(H, x, xp))
        e.sq += sq;
    e.n = x.rows;
    return e;
}

//! Per-plane and pooled RMS symmetric transfer errors (px) of one estimate.
struct Errors
{
    std::vector<double> plane;
    double pooled = 0;
};

//! The errors of the homographies H (one per plane) on the pairs of `eval`.
inline Errors evaluate(const std::vector<Mat>& H, const Planes& eval)
{
    Errors e;
    ErrorSum all;
    for (size_t i = 0; i < eval.size(); i++)
    {
        const ErrorSum ei = transferError(H[i], eval.src[i], eval.dst[i]);
        e.plane.push_back(ei.rms());
        all.add(ei);
    }
    e.pooled = all.rms();
    return e;
}

//! The measured view-1 points x paired with x' = H_true x: the error of an estimate on these
//! pairs is the error index (20) of Chen & Suter 2009.
inline Planes mappedByTruth(const Planes& p, const std::vector<Mat>& trueH)
{
    Planes truth;
    for (size_t i = 0; i < p.size(); i++)
    {
        Mat mapped;
        cv::perspectiveTransform(p.src[i].reshape(2), mapped, trueH[i]);
        truth.src.push_back(p.src[i]);
        truth.dst.push_back(mapped.reshape(1));
    }
    return truth;
}

// ---------------------------------------------------------------------------------------------
// Estimation

//! An estimator to compare: a name and the parameters of cv::refineHomographies.
struct Estimator
{
    std::string name;
    cv::RefineHomographiesParams params;
};

//! The baseline: an independent normalized DLT per plane.
inline cv::RefineHomographiesParams dltParams()
{
    cv::RefineHomographiesParams params;
    params.method = cv::REFINE_HOMOGRAPHIES_DLT;
    return params;
}

//! The homographies of all planes of `p` by one estimator (its report in `report` if given).
inline std::vector<Mat> fitHomographies(const Planes& p, const cv::RefineHomographiesParams& params,
                                        cv::RefineHomographiesReport* report = nullptr)
{
    std::vector<Mat> H;
    cv::RefineHomographiesReport unused;
    cv::refineHomographies(p.src, p.dst, H, report ? *report : unused, params);
    return H;
}

// ---------------------------------------------------------------------------------------------
// Statistics

//! The median (the mean of the two middle values for an even count); 0 for none.
inline double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

//! The mean; 0 for none.
inline double mean(const std::vector<double>& v)
{
    return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// ---------------------------------------------------------------------------------------------
// Command lines

//! The comma-separated items of s, empty ones skipped.
inline std::vector<std::string> splitList(const std::string& s)
{
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

//! s in lower case (ASCII).
inline std::string lower(std::string s)
{
    for (char& c : s)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

//! The cv::RefineHomographiesMethod named bundle, subspace, ml or dlt (case-insensitive), for the
//! --refine option of the discovery samples.
inline int refineMethodNamed(const std::string& name)
{
    const std::string n = lower(name);
    if (n == "bundle")
        return cv::REFINE_HOMOGRAPHIES_BUNDLE;
    if (n == "subspace")
        return cv::REFINE_HOMOGRAPHIES_SUBSPACE;
    if (n == "ml")
        return cv::REFINE_HOMOGRAPHIES_ML;
    if (n == "dlt")
        return cv::REFINE_HOMOGRAPHIES_DLT;
    throw std::runtime_error("--refine: expected bundle, subspace, ml or dlt, got " + name);
}

// ---------------------------------------------------------------------------------------------
// Data

inline cv::FileStorage openStorage(const fs::path& file)
{
    cv::FileStorage store;
    if (!fs::is_regular_file(file) || !store.open(file.string(), cv::FileStorage::READ))
        throw std::runtime_error("cannot read " + file.string());
    return store;
}

inline Mat readMat(const cv::FileStorage& store, const std::string& key, int type, int cols,
                   const fs::path& file)
{
    Mat m;
    store[key] >> m;
    if (m.empty() || m.type() != type || m.cols != cols)
        throw std::runtime_error(file.string() + ": '" + key + "' missing or not a matrix of " +
                                 std::to_string(cols) + " columns of the expected type");
    return m;
}

inline Mat readImage(const cv::FileStorage& store, const std::string& key, const fs::path& file)
{
    const fs::path img = file.parent_path() / std::string(store[key]);
    Mat m = cv::imread(img.string(), cv::IMREAD_COLOR);
    if (m.empty())
        throw std::runtime_error("cannot read the image " + img.string() + " ('" + key +
                                 "' of " + file.string() + ")");
    return m;
}

inline Views readViews(const cv::FileStorage& store, const fs::path& file)
{
    return Views{readImage(store, "image1", file), readImage(store, "image2", file)};
}

//! Merton College I: the measured corners of every plane and the true homographies.
inline Planes loadMerton(const fs::path& file, Views& views, std::vector<Mat>& trueH)
{
    const cv::FileStorage store = openStorage(file);
    const int n = int(store["numPlanes"]);
    if (n < 2)
        throw std::runtime_error(file.string() + ": needs numPlanes >= 2");
    Planes p;
    for (int k = 1; k <= n; k++)
    {
        const std::string s = std::to_string(k);
        p.src.push_back(readMat(store, "src_" + s, CV_64F, 2, file));
        p.dst.push_back(readMat(store, "dst_" + s, CV_64F, 2, file));
        trueH.push_back(readMat(store, "H_" + s, CV_64F, 3, file));
    }
    views = readViews(store, file);
    return p;
}

inline Mat selectRows(const Mat& m, const std::vector<int>& rows)
{
    Mat out(int(rows.size()), m.cols, m.type());
    for (size_t j = 0; j < rows.size(); j++)
        m.row(rows[j]).copyTo(out.row(int(j)));
    return out;
}

//! AdelaideRMF scene: the labelled points of every plane, and the gross outliers (label 0).
inline Planes loadAdelaide(const fs::path& file, Views& views, Planes& outliers)
{
    const cv::FileStorage store = openStorage(file);
    const Mat src = readMat(store, "src", CV_64F, 2, file);
    const Mat dst = readMat(store, "dst", CV_64F, 2, file);
    const Mat labels = readMat(store, "labels", CV_32S, 1, file);
    const int n = int(store["numPlanes"]);
    if (src.rows != dst.rows || src.rows != labels.rows)
        throw std::runtime_error(file.string() + ": src, dst and labels differ in length");
    if (n < 2)
        throw std::runtime_error(file.string() + ": " + std::to_string(n) + " labelled plane(s); "
                                 "the comparison needs at least 2");
    std::vector<std::vector<int>> rows(n + 1);
    for (int j = 0; j < labels.rows; j++)
        if (labels.at<int>(j) >= 0 && labels.at<int>(j) <= n)
            rows[labels.at<int>(j)].push_back(j);
    Planes p;
    for (int k = 0; k <= n; k++)
    {
        Planes& target = k == 0 ? outliers : p;
        target.src.push_back(selectRows(src, rows[k]));
        target.dst.push_back(selectRows(dst, rows[k]));
    }
    views = readViews(store, file);
    return p;
}

//! Per plane, findHomography(RANSAC, `threshold` px) on its labelled points; keeps the inliers
//! and returns the rejected (mislabelled) points in `rejected`.
inline Planes dropMislabelled(const Planes& labelled, Planes& rejected, double threshold = 3.0)
{
    Planes kept;
    for (size_t i = 0; i < labelled.size(); i++)
    {
        std::vector<uchar> mask;
        if (labelled.points(i) >= 4)
            cv::findHomography(labelled.src[i], labelled.dst[i], cv::RANSAC, threshold, mask);
        mask.resize(labelled.points(i), 0);
        std::vector<int> in, out;
        for (int j = 0; j < labelled.points(i); j++)
            (mask[j] ? in : out).push_back(j);
        kept.src.push_back(selectRows(labelled.src[i], in));
        kept.dst.push_back(selectRows(labelled.dst[i], in));
        rejected.src.push_back(selectRows(labelled.src[i], out));
        rejected.dst.push_back(selectRows(labelled.dst[i], out));
    }
    return kept;
}

// ---------------------------------------------------------------------------------------------
// Hold-out evaluation

//! Rows of fold `f` (held out) or of the other folds (training), by position in `order`.
inline std::vector<int> foldRows(const std::vector<int>& order, int folds, int f, bool heldOut)
{
    std::vector<int> rows;
    for (size_t j = 0; j < order.size(); j++)
        if ((int(j % folds) == f) == heldOut)
            rows.push_back(order[j]);
    return rows;
}

inline Planes subset(const Planes& p, const std::vector<std::vector<int>>& order, int folds,
                     int f, bool heldOut)
{
    Planes s;
    for (size_t i = 0; i < p.size(); i++)
    {
        const std::vector<int> rows = foldRows(order[i], folds, f, heldOut);
        s.src.push_back(selectRows(p.src[i], rows));
        s.dst.push_back(selectRows(p.dst[i], rows));
    }
    return s;
}

//! Every training set must keep 4 points of every plane, every held-out fold one.
inline void checkFolds(const Planes& p, int folds)
{
    for (size_t i = 0; i < p.size(); i++)
        if (p.points(i) < folds || p.points(i) - (p.points(i) + folds - 1) / folds < 4)
            throw std::runtime_error(cv::format("plane %d keeps %d inliers, too few for %d "
                                                "folds", int(i + 1), p.points(i), folds));
}

//! k-fold hold-out of every estimator on the same folds: the points of every plane are shuffled
//! (cv::RNG(seed)) and dealt into `folds` folds; each estimator is fitted on all planes' training
//! folds at once and scored on the held-out fold. Returns, per estimator, the mean over the folds
//! of the per-plane and pooled RMS symmetric transfer errors. `afterFit`, if set, is called after
//! every fit (for progress reports). cv::Exception of an estimator propagates.
inline std::vector<Errors> crossValidate(const Planes& p, int folds, uint64_t seed,
                                         const std::vector<Estimator>& estimators,
                                         const std::function<void()>& afterFit = {})
{
    cv::RNG rng(seed);
    std::vector<std::vector<int>> order(p.size());
    for (size_t i = 0; i < p.size(); i++)
    {
        order[i].resize(p.points(i));
        std::iota(order[i].begin(), order[i].end(), 0);
        cv::randShuffle(order[i], 1.0, &rng);
    }
    std::vector<Errors> mean(estimators.size());
    for (Errors& m : mean)
        m.plane.assign(p.size(), 0.0);
    for (int f = 0; f < folds; f++)
    {
        const Planes train = subset(p, order, folds, f, false);
        const Planes test = subset(p, order, folds, f, true);
        for (size_t k = 0; k < estimators.size(); k++)
        {
            const Errors e = evaluate(fitHomographies(train, estimators[k].params), test);
            if (afterFit)
                afterFit();
            for (size_t i = 0; i < p.size(); i++)
                mean[k].plane[i] += e.plane[i] / folds;
            mean[k].pooled += e.pooled / folds;
        }
    }
    return mean;
}

// ---------------------------------------------------------------------------------------------
// Pictures

inline cv::Scalar planeColor(size_t i)
{
    static const cv::Scalar palette[] = {
        {60, 60, 230}, {60, 200, 60}, {230, 120, 40}, {40, 210, 230}, {200, 60, 200},
        {230, 220, 60}, {120, 60, 160}, {40, 140, 255}, {150, 150, 255}, {120, 200, 160}};
    return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

//! The image under a white band with `text`, shrunk to fit the width.
inline Mat withCaption(const Mat& img, const std::string& text)
{
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    int baseline = 0;
    const double width = cv::getTextSize(text, font, 1.0, 1, &baseline).width;
    const double scale = std::min(0.55, (img.cols - 12) / width);
    Mat out;
    cv::copyMakeBorder(img, out, 28, 0, 0, 0, cv::BORDER_CONSTANT, cv::Scalar::all(255));
    cv::putText(out, text, cv::Point(6, 20), font, scale, cv::Scalar::all(0), 1, cv::LINE_AA);
    return out;
}

//! The convex hull of a plane's points in image 2, its vertices multiplied by `scale`.
inline std::vector<cv::Point> hullInImage2(const Mat& dst, double scale = 1.0)
{
    Mat pts;
    dst.reshape(2).convertTo(pts, CV_32FC2);
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    std::vector<cv::Point> out;
    for (const cv::Point2f& q : hull)
        out.push_back(cv::Point(cvRound(q.x * scale), cvRound(q.y * scale)));
    return out;
}

inline void drawPoints(Mat& img, const Mat& pts, const cv::Scalar& color, int marker,
                       double scale = 1.0)
{
    for (int j = 0; j < pts.rows; j++)
    {
        const cv::Point q(cvRound(pts.at<double>(j, 0) * scale),
                          cvRound(pts.at<double>(j, 1) * scale));
        if (marker < 0)
            cv::circle(img, q, 3, color, cv::FILLED, cv::LINE_AA);
        else
            cv::drawMarker(img, q, color, marker, 9, 2, cv::LINE_AA);
    }
}

//! `img` shrunk (INTER_AREA) to at most `maxWidth` columns (0: as is); the factor in `scale`.
inline Mat shrinkToWidth(const Mat& img, int maxWidth, double& scale)
{
    scale = 1.0;
    if (maxWidth <= 0 || img.cols <= maxWidth)
        return img.clone();
    scale = double(maxWidth) / img.cols;
    Mat out;
    cv::resize(img, out, cv::Size(maxWidth, cvRound(img.rows * scale)), 0, 0, cv::INTER_AREA);
    return out;
}

//! Image 2 with the plane inliers (discs), the points dropped by RANSAC (crosses, in the colour
//! of their label) and the gross outliers (small grey dots), shrunk to `maxWidth` (0: as is).
inline Mat drawPlanes(const Mat& img2, const Planes& kept, const Planes& rejected,
                      const Planes& outliers, const std::string& caption, int maxWidth = 0)
{
    double s = 1.0;
    Mat out = shrinkToWidth(img2, maxWidth, s);
    for (const Mat& d : outliers.dst)
        for (int j = 0; j < d.rows; j++)
            cv::circle(out, cv::Point(cvRound(d.at<double>(j, 0) * s),
                                      cvRound(d.at<double>(j, 1) * s)),
                       1, cv::Scalar::all(160), cv::FILLED);
    for (size_t i = 0; i < kept.size(); i++)
    {
        drawPoints(out, kept.dst[i], planeColor(i), -1, s);
        if (i < rejected.size())
            drawPoints(out, rejected.dst[i], planeColor(i), cv::MARKER_TILTED_CROSS, s);
        if (kept.points(i) >= 3)
            cv::polylines(out, hullInImage2(kept.dst[i], s), true, planeColor(i), 1,
                          cv::LINE_AA);
    }
    return withCaption(out, caption);
}

//! How residualPanel shows the differences.
struct ResidualStyle
{
    //! 0: |I2 - warp(I1, H)| as is (small differences dark); g > 0: 255 - min(255, g |diff|),
    //! bigger differences darker (the paper's display, g = 2).
    double darkGain = 0;
    //! Shrink the panel (INTER_AREA) to at most this width; 0 keeps the size of image 2.
    int maxWidth = 0;
};

//! |I2 - warp(I1, H_i)| (CV_8U, full resolution) inside the convex hull of each plane's points
//! in image 2 (where hulls overlap, the later plane is shown), 128 elsewhere; `covered` marks
//! the planes.
inline Mat residualImage(const Views& v, const Planes& p, const std::vector<Mat>& H,
                         Mat& covered)
{
    Mat gray1, gray2;
    cv::cvtColor(v.img1, gray1, cv::COLOR_BGR2GRAY);
    cv::cvtColor(v.img2, gray2, cv::COLOR_BGR2GRAY);
    Mat residual(gray2.size(), CV_8U, cv::Scalar(128));
    covered = Mat(gray2.size(), CV_8U, cv::Scalar(0));
    for (size_t i = 0; i < p.size(); i++)
    {
        Mat warped, diff, region(gray2.size(), CV_8U, cv::Scalar(0));
        cv::warpPerspective(gray1, warped, H[i], gray2.size());
        cv::absdiff(gray2, warped, diff);
        cv::fillConvexPoly(region, hullInImage2(p.dst[i]), cv::Scalar(255));
        diff.copyTo(residual, region);
        covered |= region;
    }
    return residual;
}

//! Outlines each plane's hull on a panel shrunk by `s`.
inline void drawHulls(Mat& panel, const Planes& p, double s)
{
    for (size_t i = 0; i < p.size(); i++)
        cv::polylines(panel, hullInImage2(p.dst[i], s), true, planeColor(i), 1, cv::LINE_AA);
}

//! The residual image of `H` as a picture (see ResidualStyle) with the planes' hulls; returns
//! the mean absolute difference (grey levels, full resolution, unscaled) inside the planes.
inline Mat residualPanel(const Views& v, const Planes& p, const std::vector<Mat>& H,
                         double& meanDiff, const ResidualStyle& style = ResidualStyle())
{
    Mat covered;
    Mat panel = residualImage(v, p, H, covered);
    meanDiff = cv::mean(panel, covered)[0];
    if (style.darkGain > 0)
    {
        Mat shown;
        panel.convertTo(shown, CV_8U, -style.darkGain, 255);  // saturates at 0
        shown.copyTo(panel, covered);
    }
    double s = 1.0;
    panel = shrinkToWidth(panel, style.maxWidth, s);
    Mat out;
    cv::cvtColor(panel, out, cv::COLOR_GRAY2BGR);
    drawHulls(out, p, s);
    return out;
}

//! Where one estimate helps and where it hurts: the signed difference |I2 - warp(I1, A_i)| -
//! |I2 - warp(I1, B_i)| of the two residual images inside the planes, green where B's residual
//! is smaller, red where it is larger, saturated at `saturation` grey levels; grey outside the
//! planes. Returns the fraction of the planes' pixels where B's residual is smaller, equal and
//! larger (in `shares`).
inline Mat residualDifferencePanel(const Views& v, const Planes& p, const std::vector<Mat>& A,
                                   const std::vector<Mat>& B, cv::Vec3d& shares,
                                   double saturation = 16, int maxWidth = 0)
{
    Mat covered, unused;
    Mat a = residualImage(v, p, A, covered), b = residualImage(v, p, B, unused);
    Mat d;
    cv::subtract(a, b, d, cv::noArray(), CV_32F);  // > 0: B better
    const double inside = std::max(1, cv::countNonZero(covered));
    shares = cv::Vec3d(cv::countNonZero((d > 0) & covered) / inside,
                       cv::countNonZero((d == 0) & covered) / inside,
                       cv::countNonZero((d < 0) & covered) / inside);
    Mat better, worse;
    cv::max(d, 0, better);
    cv::max(-d, 0, worse);
    std::vector<Mat> bgr(3);
    const double g = 255.0 / saturation;
    Mat gb, gw;
    better.convertTo(gb, CV_8U, g);  // saturates at 255
    worse.convertTo(gw, CV_8U, g);
    // Black where equal; green channel for B better, red for B worse.
    bgr[0] = Mat::zeros(d.size(), CV_8U);
    bgr[1] = gb;
    bgr[2] = gw;
    Mat panel;
    cv::merge(bgr, panel);
    Mat out(panel.size(), CV_8UC3, cv::Scalar::all(128));
    panel.copyTo(out, covered);
    double s = 1.0;
    out = shrinkToWidth(out, maxWidth, s);
    drawHulls(out, p, s);
    return out;
}

// ---------------------------------------------------------------------------------------------
// Data folder

inline bool isDataFolder(const fs::path& d)
{
    return fs::is_directory(d / "adelaidermf") && fs::is_regular_file(d / "merton1/merton1.yml");
}

//! samples/data next to the executable (build/<...>/<sample> in the repository), or below /
//! above the current folder.
inline fs::path findDataFolder(const char* argv0)
{
    std::vector<fs::path> bases;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    bases.push_back(ec ? fs::absolute(argv0).parent_path() : self.parent_path());
    bases.push_back(fs::current_path());
    for (const fs::path& base : bases)
        for (fs::path d = base; !d.empty(); d = d.parent_path())
        {
            for (const fs::path& c : {d / "samples" / "data", d / "data", d})
                if (isDataFolder(c))
                    return c;
            if (d == d.parent_path())
                break;
        }
    throw std::runtime_error("cannot find the samples/data folder; pass --data=<folder>");
}

//! The AdelaideRMF scene files, sorted by name.
inline std::vector<fs::path> sceneFiles(const fs::path& data)
{
    std::vector<cv::String> files;
    cv::glob((data / "adelaidermf" / "*.yml").string(), files, false);
    std::vector<fs::path> out(files.begin(), files.end());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace sample

#endif // OPENCV_MULTIHOMOGRAPHY_SAMPLE_COMMON_HPP
