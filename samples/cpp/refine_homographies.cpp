// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// What the joint refinement of several homographies (cv::refineHomographies, Chen & Suter 2009)
// gains over an independent DLT per plane, on real data bundled in samples/data:
//  (a) Merton College I (views 1, 2; true homographies from the cameras): error of each plane's
//      estimate against its true homography, index (20) of the paper;
//  (b) an AdelaideRMF scene (hand-labelled planes, no ground truth): k-fold hold-out error;
//  (c) pictures: the planes, and |I2 - warp(I1, H)| inside every plane, DLT beside joint.

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/multihomography.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using cv::Mat;

namespace {

const char* const kKeys =
    "{help h usage ? |      | print this help }"
    "{data           |      | the samples/data folder (default: found next to the executable "
    "or the current folder) }"
    "{scene          |      | AdelaideRMF scene (default: the first one alphabetically with at "
    "least 3 labelled planes) }"
    "{out            | .    | folder for the pictures }"
    "{folds          | 5    | folds of the hold-out evaluation on the AdelaideRMF scene }"
    "{seed           | 1    | seed of the shuffle that makes the folds }"
    "{method         | subspace | the joint estimator: subspace (the paper's), bundle (it, then "
    "bundle adjustment (18)) or ml (then the maximum-likelihood Gold Standard) }";

//! The points of several planes in two views: per plane Nx2 CV_64F, row j of src[i] matches
//! row j of dst[i].
struct Planes
{
    std::vector<Mat> src, dst;
    size_t size() const { return src.size(); }
    int points(size_t i) const { return src[i].rows; }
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

ErrorSum transferError(const Mat& H, const Mat& x, const Mat& xp)
{
    Mat fwd, bwd;
    cv::perspectiveTransform(x.reshape(2), fwd, H);
    cv::perspectiveTransform(xp.reshape(2), bwd, H.inv());
    ErrorSum e;
    for (int j = 0; j < x.rows; j++)
    {
        const cv::Point2d d1 = fwd.at<cv::Point2d>(j) - xp.at<cv::Point2d>(j);
        const cv::Point2d d2 = bwd.at<cv::Point2d>(j) - x.at<cv::Point2d>(j);
        e.sq += (d1.dot(d1) + d2.dot(d2)) / 2;
    }
    e.n = x.rows;
    return e;
}

//! Per-plane and pooled errors of the two estimators.
struct Comparison
{
    std::vector<int> points;
    std::vector<double> dlt, joint;
    double dltTotal = 0, jointTotal = 0;
};

double gainPercent(double dlt, double joint) { return dlt > 0 ? 100 * (dlt - joint) / dlt : 0; }

void printComparison(const Comparison& c, const std::string& countLabel)
{
    std::cout << cv::format("%6s %8s %9s %9s %8s\n", "plane", countLabel.c_str(), "DLT", "joint",
                            "gain");
    for (size_t i = 0; i < c.dlt.size(); i++)
        std::cout << cv::format("%6d %8d %9.4f %9.4f %7.1f%%\n", int(i + 1), c.points[i],
                                c.dlt[i], c.joint[i], gainPercent(c.dlt[i], c.joint[i]));
    const int total = std::accumulate(c.points.begin(), c.points.end(), 0);
    const double gain = gainPercent(c.dltTotal, c.jointTotal);
    std::cout << cv::format("%6s %8d %9.4f %9.4f %7.1f%%\n", "all", total, c.dltTotal,
                            c.jointTotal, gain)
              << "gain = (DLT - joint) / DLT. The joint refinement is "
              << (gain > 0 ? "BETTER" : (gain < 0 ? "WORSE" : "no different"))
              << " than the independent DLT here, by " << cv::format("%.1f%%", std::abs(gain))
              << " overall.\n";
}

// ---------------------------------------------------------------------------------------------
// Estimation

//! The baseline: an independent normalized DLT per plane. The joint refinement is run with the
//! method chosen by --method, the other parameters at their defaults.
cv::RefineHomographiesParams dltParams()
{
    cv::RefineHomographiesParams params;
    params.method = cv::REFINE_HOMOGRAPHIES_DLT;
    return params;
}

//! Both estimates of the homographies of all planes, and the report of the joint one.
struct Fits
{
    std::vector<Mat> dlt, joint;
    cv::RefineHomographiesReport report;
};

Fits fitBoth(const Planes& p, const cv::RefineHomographiesParams& joint)
{
    Fits f;
    cv::RefineHomographiesReport unused;
    cv::refineHomographies(p.src, p.dst, f.dlt, unused, dltParams());
    cv::refineHomographies(p.src, p.dst, f.joint, f.report, joint);
    return f;
}

void printReport(const cv::RefineHomographiesReport& r, size_t planes)
{
    const char* init = r.initialization == cv::REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES
                           ? "from the homographies"
                           : (r.initialization == cv::REFINE_HOMOGRAPHIES_INIT_EPIPOLE
                                  ? "from the epipole" : "none");
    std::cout << "joint refinement on all points: " << (r.message.empty() ? "ok" : r.message)
              << cv::format(" (status %d; objective (8) = %.4g, about chi-square with 5n - 7 = "
                            "%d dof if the model holds; %d iterations; initialization %s)\n",
                            r.status, r.objective, 5 * int(planes) - 7, r.iterations, init);
    if (r.refinementCost >= 0)
        std::cout << cv::format("refinement (BUNDLE/ML): objective %.6g -> %.6g in %d "
                                "iterations\n", r.refinementInitialCost, r.refinementCost,
                                r.refinementIterations);
}

// ---------------------------------------------------------------------------------------------
// Data

cv::FileStorage openStorage(const fs::path& file)
{
    cv::FileStorage store;
    if (!fs::is_regular_file(file) || !store.open(file.string(), cv::FileStorage::READ))
        throw std::runtime_error("cannot read " + file.string());
    return store;
}

Mat readMat(const cv::FileStorage& store, const std::string& key, int type, int cols,
            const fs::path& file)
{
    Mat m;
    store[key] >> m;
    if (m.empty() || m.type() != type || m.cols != cols)
        throw std::runtime_error(file.string() + ": '" + key + "' missing or not a matrix of " +
                                 std::to_string(cols) + " columns of the expected type");
    return m;
}

Mat readImage(const cv::FileStorage& store, const std::string& key, const fs::path& file)
{
    const fs::path img = file.parent_path() / std::string(store[key]);
    Mat m = cv::imread(img.string(), cv::IMREAD_COLOR);
    if (m.empty())
        throw std::runtime_error("cannot read the image " + img.string() + " ('" + key +
                                 "' of " + file.string() + ")");
    return m;
}

Views readViews(const cv::FileStorage& store, const fs::path& file)
{
    return Views{readImage(store, "image1", file), readImage(store, "image2", file)};
}

Planes loadMerton(const fs::path& file, Views& views, std::vector<Mat>& trueH)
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

Mat selectRows(const Mat& m, const std::vector<int>& rows)
{
    Mat out(int(rows.size()), m.cols, m.type());
    for (size_t j = 0; j < rows.size(); j++)
        m.row(rows[j]).copyTo(out.row(int(j)));
    return out;
}

//! AdelaideRMF scene: the labelled points of every plane, and the gross outliers (label 0).
Planes loadAdelaide(const fs::path& file, Views& views, Planes& outliers)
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

//! Per plane, findHomography(RANSAC, 3 px) on its labelled points; keeps the inliers and
//! returns the rejected (mislabelled) points in `rejected`.
Planes dropMislabelled(const Planes& labelled, Planes& rejected)
{
    Planes kept;
    for (size_t i = 0; i < labelled.size(); i++)
    {
        std::vector<uchar> mask;
        if (labelled.points(i) >= 4)
            cv::findHomography(labelled.src[i], labelled.dst[i], cv::RANSAC, 3.0, mask);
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
// (a) against the ground truth, (b) hold-out

//! Per-plane and pooled RMS symmetric transfer errors of both fits on the pairs of `eval`.
Comparison evaluate(const Fits& fit, const Planes& eval)
{
    Comparison c;
    ErrorSum dltAll, jointAll;
    for (size_t i = 0; i < eval.size(); i++)
    {
        const ErrorSum ed = transferError(fit.dlt[i], eval.src[i], eval.dst[i]);
        const ErrorSum ej = transferError(fit.joint[i], eval.src[i], eval.dst[i]);
        c.points.push_back(eval.points(i));
        c.dlt.push_back(ed.rms());
        c.joint.push_back(ej.rms());
        dltAll.add(ed);
        jointAll.add(ej);
    }
    c.dltTotal = dltAll.rms();
    c.jointTotal = jointAll.rms();
    return c;
}

//! Error index (20) of the paper: the measured view-1 corners x against x' = H_true x.
Comparison compareToTruth(const Planes& p, const std::vector<Mat>& trueH, const Fits& fit)
{
    Planes truth;
    for (size_t i = 0; i < p.size(); i++)
    {
        Mat mapped;
        cv::perspectiveTransform(p.src[i].reshape(2), mapped, trueH[i]);
        truth.src.push_back(p.src[i]);
        truth.dst.push_back(mapped.reshape(1));
    }
    return evaluate(fit, truth);
}

//! Rows of fold `f` (held out) or of the other folds (training), by position in `order`.
std::vector<int> foldRows(const std::vector<int>& order, int folds, int f, bool heldOut)
{
    std::vector<int> rows;
    for (size_t j = 0; j < order.size(); j++)
        if ((int(j % folds) == f) == heldOut)
            rows.push_back(order[j]);
    return rows;
}

Planes subset(const Planes& p, const std::vector<std::vector<int>>& order, int folds, int f,
              bool heldOut)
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

Comparison crossValidate(const Planes& p, int folds, uint64_t seed,
                         const cv::RefineHomographiesParams& joint)
{
    cv::RNG rng(seed);
    std::vector<std::vector<int>> order(p.size());
    for (size_t i = 0; i < p.size(); i++)
    {
        order[i].resize(p.points(i));
        std::iota(order[i].begin(), order[i].end(), 0);
        cv::randShuffle(order[i], 1.0, &rng);
    }
    Comparison c;  // the mean over the folds
    c.dlt.assign(p.size(), 0.0);
    c.joint.assign(p.size(), 0.0);
    for (size_t i = 0; i < p.size(); i++)
        c.points.push_back(p.points(i));
    for (int f = 0; f < folds; f++)
    {
        const Comparison cf = evaluate(fitBoth(subset(p, order, folds, f, false), joint),
                                       subset(p, order, folds, f, true));
        for (size_t i = 0; i < p.size(); i++)
        {
            c.dlt[i] += cf.dlt[i] / folds;
            c.joint[i] += cf.joint[i] / folds;
        }
        c.dltTotal += cf.dltTotal / folds;
        c.jointTotal += cf.jointTotal / folds;
    }
    return c;
}

// ---------------------------------------------------------------------------------------------
// (c) Pictures

cv::Scalar planeColor(size_t i)
{
    static const cv::Scalar palette[] = {
        {60, 60, 230}, {60, 200, 60}, {230, 120, 40}, {40, 210, 230}, {200, 60, 200},
        {230, 220, 60}, {120, 60, 160}, {40, 140, 255}, {150, 150, 255}, {120, 200, 160}};
    return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

//! The image under a white band with `text`, shrunk to fit the width.
Mat withCaption(const Mat& img, const std::string& text)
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

std::vector<cv::Point> hullInImage2(const Mat& dst)
{
    Mat pts;
    dst.reshape(2).convertTo(pts, CV_32FC2);
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    std::vector<cv::Point> out;
    for (const cv::Point2f& q : hull)
        out.push_back(cv::Point(cvRound(q.x), cvRound(q.y)));
    return out;
}

void drawPoints(Mat& img, const Mat& pts, const cv::Scalar& color, int marker)
{
    for (int j = 0; j < pts.rows; j++)
    {
        const cv::Point q(cvRound(pts.at<double>(j, 0)), cvRound(pts.at<double>(j, 1)));
        if (marker < 0)
            cv::circle(img, q, 3, color, cv::FILLED, cv::LINE_AA);
        else
            cv::drawMarker(img, q, color, marker, 9, 2, cv::LINE_AA);
    }
}

//! Image 2 with the plane inliers (discs), the points dropped by RANSAC (crosses, in the colour
//! of their label) and the gross outliers (small grey dots).
Mat drawPlanes(const Mat& img2, const Planes& kept, const Planes& rejected,
               const Planes& outliers, const std::string& caption)
{
    Mat out = img2.clone();
    for (const Mat& d : outliers.dst)
        for (int j = 0; j < d.rows; j++)
            cv::circle(out, cv::Point(cvRound(d.at<double>(j, 0)), cvRound(d.at<double>(j, 1))),
                       1, cv::Scalar::all(160), cv::FILLED);
    for (size_t i = 0; i < kept.size(); i++)
    {
        drawPoints(out, kept.dst[i], planeColor(i), -1);
        if (i < rejected.size())
            drawPoints(out, rejected.dst[i], planeColor(i), cv::MARKER_TILTED_CROSS);
        if (kept.points(i) >= 3)
            cv::polylines(out, hullInImage2(kept.dst[i]), true, planeColor(i), 1, cv::LINE_AA);
    }
    return withCaption(out, caption);
}

//! |I2 - warp(I1, H_i)| inside the convex hull of each plane's points in image 2 (where hulls
//! overlap, the later plane is shown), grey elsewhere; returns the picture and the mean absolute
//! difference inside the planes.
Mat residualPanel(const Views& v, const Planes& p, const std::vector<Mat>& H, double& meanDiff)
{
    Mat gray1, gray2;
    cv::cvtColor(v.img1, gray1, cv::COLOR_BGR2GRAY);
    cv::cvtColor(v.img2, gray2, cv::COLOR_BGR2GRAY);
    Mat panel(gray2.size(), CV_8U, cv::Scalar(128)), covered(gray2.size(), CV_8U, cv::Scalar(0));
    std::vector<std::vector<cv::Point>> hulls;
    for (size_t i = 0; i < p.size(); i++)
    {
        Mat warped, diff, region(gray2.size(), CV_8U, cv::Scalar(0));
        cv::warpPerspective(gray1, warped, H[i], gray2.size());
        cv::absdiff(gray2, warped, diff);
        hulls.push_back(hullInImage2(p.dst[i]));
        cv::fillConvexPoly(region, hulls.back(), cv::Scalar(255));
        diff.copyTo(panel, region);
        covered |= region;
    }
    meanDiff = cv::mean(panel, covered)[0];
    Mat out;
    cv::cvtColor(panel, out, cv::COLOR_GRAY2BGR);
    for (size_t i = 0; i < hulls.size(); i++)
        cv::polylines(out, hulls[i], true, planeColor(i), 1, cv::LINE_AA);
    return out;
}

void writePicture(const fs::path& file, const Mat& img)
{
    if (!cv::imwrite(file.string(), img))
        throw std::runtime_error("cannot write " + file.string());
    std::cout << "  -> " << file.string() << "\n";
}

void writeResidualPicture(const fs::path& file, const std::string& name, const Views& v,
                          const Planes& p, const Fits& fit)
{
    double dDlt = 0, dJoint = 0;
    const Mat a = residualPanel(v, p, fit.dlt, dDlt);
    const Mat b = residualPanel(v, p, fit.joint, dJoint);
    Mat both;
    cv::hconcat(withCaption(a, cv::format("%s, DLT: |I2 - H I1| in the planes, mean %.2f",
                                          name.c_str(), dDlt)),
                withCaption(b, cv::format("%s, joint refinement: mean %.2f", name.c_str(),
                                          dJoint)),
                both);
    std::cout << cv::format("mean |I2 - H I1| (grey levels) inside the planes: DLT %.3f, "
                            "joint %.3f\n", dDlt, dJoint);
    writePicture(file, both);
}

// ---------------------------------------------------------------------------------------------
// Command line

bool isDataFolder(const fs::path& d)
{
    return fs::is_directory(d / "adelaidermf") && fs::is_regular_file(d / "merton1/merton1.yml");
}

//! samples/data next to the executable (build/<...>/refine_homographies in the repository), or
//! below / above the current folder.
fs::path findDataFolder(const char* argv0)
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
std::vector<fs::path> sceneFiles(const fs::path& data)
{
    std::vector<cv::String> files;
    cv::glob((data / "adelaidermf" / "*.yml").string(), files, false);
    std::vector<fs::path> out(files.begin(), files.end());
    std::sort(out.begin(), out.end());
    return out;
}

//! The first AdelaideRMF scene (alphabetically) with at least 3 labelled planes.
std::string defaultScene(const fs::path& data)
{
    for (const fs::path& f : sceneFiles(data))
        if (int(openStorage(f)["numPlanes"]) >= 3)
            return f.stem().string();
    throw std::runtime_error("no AdelaideRMF scene with >= 3 planes in " + data.string());
}

//! Fails early (before the Merton part runs) on an unknown scene or one with < 2 planes.
void checkScene(const fs::path& data, const std::string& scene)
{
    const fs::path file = data / "adelaidermf" / (scene + ".yml");
    if (fs::is_regular_file(file))
    {
        const int n = int(openStorage(file)["numPlanes"]);
        if (n < 2)
            throw std::runtime_error("the AdelaideRMF scene '" + scene + "' has " +
                                     std::to_string(n) + " labelled plane(s); the comparison "
                                     "needs at least 2");
        return;
    }
    std::string known;
    for (const fs::path& f : sceneFiles(data))
        known += " " + f.stem().string();
    throw std::runtime_error("unknown AdelaideRMF scene '" + scene + "'; the scenes are:" + known);
}

void runMerton(const fs::path& data, const fs::path& out,
               const cv::RefineHomographiesParams& joint)
{
    Views views;
    std::vector<Mat> trueH;
    const Planes p = loadMerton(data / "merton1" / "merton1.yml", views, trueH);
    std::cout << "== (a) Merton College I, views 1 -> 2: " << p.size()
              << " planes, error against the TRUE homography ==\n"
              << "RMS symmetric transfer error (px) of x' = H_true x, x the measured view-1 "
                 "corners (index (20) of Chen & Suter 2009)\n";
    const Fits fit = fitBoth(p, joint);
    printComparison(compareToTruth(p, trueH, fit), "points");
    printReport(fit.report, p.size());
    const Planes none;
    writePicture(out / "refine_merton1_planes.png",
                 drawPlanes(views.img2, p, none, none, "merton1: view 2, corners by plane"));
    writeResidualPicture(out / "refine_merton1_residuals.png", "merton1", views, p, fit);
}

//! Every training set must keep 4 points of every plane, every held-out fold one.
void checkFolds(const Planes& p, int folds)
{
    for (size_t i = 0; i < p.size(); i++)
        if (p.points(i) < folds || p.points(i) - (p.points(i) + folds - 1) / folds < 4)
            throw std::runtime_error(cv::format("plane %d keeps %d inliers, too few for %d "
                                                "folds", int(i + 1), p.points(i), folds));
}

void runAdelaide(const fs::path& data, const std::string& scene, const fs::path& out,
                 const cv::RefineHomographiesParams& joint, int folds, uint64_t seed)
{
    Views views;
    Planes outliers, rejected;
    const Planes labelled = loadAdelaide(data / "adelaidermf" / (scene + ".yml"), views, outliers);
    const Planes p = dropMislabelled(labelled, rejected);
    std::cout << "\n== (b) AdelaideRMF " << scene << ": " << p.size() << " planes, " << folds
              << "-fold hold-out (seed " << seed << ") ==\n"
              << "labelled points kept by findHomography(RANSAC, 3 px) per plane:";
    for (size_t i = 0; i < p.size(); i++)
        std::cout << " " << p.points(i) << "/" << labelled.points(i);
    std::cout << "\n";
    checkFolds(p, folds);
    std::cout << "mean over folds of the RMS symmetric transfer error (px) on the held-out "
                 "points; fit on the other folds of every plane at once\n";
    printComparison(crossValidate(p, folds, seed, joint), "inliers");

    const Fits fit = fitBoth(p, joint);
    printReport(fit.report, p.size());
    writePicture(out / ("refine_" + scene + "_planes.png"),
                 drawPlanes(views.img2, p, rejected, outliers,
                            scene + ": image 2; discs = inliers, x = dropped by RANSAC, "
                                    "grey = outliers"));
    writeResidualPicture(out / ("refine_" + scene + "_residuals.png"), scene, views, p, fit);
}

} // namespace

int main(int argc, char** argv)
{
    cv::CommandLineParser parser(argc, argv, kKeys);
    parser.about("Joint refinement of the homographies of several planes (Chen & Suter 2009) "
                 "against independent DLT, on the bundled real data.");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const std::string dataArg = parser.get<std::string>("data");
    const std::string sceneArg = parser.get<std::string>("scene");
    const fs::path out = parser.get<std::string>("out");
    const int folds = parser.get<int>("folds");
    const uint64_t seed = uint64_t(parser.get<int>("seed"));
    const std::string method = parser.get<std::string>("method");
    if (!parser.check())
    {
        parser.printErrors();
        return 2;
    }
    try
    {
        if (folds < 2)
            throw std::runtime_error("--folds must be at least 2");
        cv::RefineHomographiesParams joint;
        if (method == "bundle")
            joint.method = cv::REFINE_HOMOGRAPHIES_BUNDLE;
        else if (method == "ml")
            joint.method = cv::REFINE_HOMOGRAPHIES_ML;
        else if (method != "subspace")
            throw std::runtime_error("--method must be subspace, bundle or ml, got " + method);
        const fs::path data = dataArg.empty() ? findDataFolder(argv[0]) : fs::path(dataArg);
        if (!isDataFolder(data))
            throw std::runtime_error(data.string() + " is not the samples/data folder (no "
                                     "adelaidermf/ and merton1/merton1.yml in it)");
        if (!fs::is_directory(out))
            throw std::runtime_error("the output folder " + out.string() + " does not exist");
        const std::string scene = sceneArg.empty() ? defaultScene(data) : sceneArg;
        checkScene(data, scene);
        std::cout << "data: " << data.string() << "\nAdelaideRMF scene: " << scene
                  << (sceneArg.empty() ? " (default: the first one alphabetically with at least "
                                         "3 labelled planes)\n" : "\n");
        std::cout << "joint estimator: " << method << "\n";
        runMerton(data, out, joint);
        runAdelaide(data, scene, out, joint, folds, seed);
    }
    catch (const std::exception& e)  // cv::Exception derives from std::exception
    {
        std::cerr << "error: " << e.what() << std::endl;
        return 1;
    }
    return 0;
}
