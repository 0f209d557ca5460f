// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Sect. 5.2 of Chen & Suter (2009), "validation without knowing/using ground truth", on the real
// data bundled in samples/data:
//  - every AdelaideRMF scene with at least 2 labelled planes: per plane findHomography(RANSAC)
//    on its labelled points, then a seeded k-fold hold-out of DLT, proposed (SUBSPACE),
//    BA-pro-0 (BUNDLE), BA-DLT-0, BA-pro-1 and ML: mean over the folds of the RMS symmetric
//    transfer error on the held-out points, per plane and pooled;
//  - Merton College I (views 1, 2): the same variants fitted on all measured corners, error
//    against the true homographies (index (20) of the paper);
//  - DLT, proposed and BA-pro-0 fitted on all inliers: their status and per-plane consistency
//    with one shared motion (RefineHomographiesReport::planeConsistency), and optionally the
//    paper's residual pictures (Figs. 8-15), <scene>_residuals.jpg: image 2 with the planes and
//    255 - min(255, 2 |I2 - warp(I1, H_i)|) inside every plane for the three, in a 2 x 2 grid.
// Prints Markdown: a table per scene (planes x variants), a summary (pooled error and gain over
// DLT per scene), per variant the scenes where it beats DLT and its mean and median gain, and
// the model test of BA-pro-0 on every scene (RefineHomographiesReport::modelTest).
// All scenes and variants take a few seconds.
//   real_data_study [--data=samples/data] [--scenes=neem,merton1] [--variants=dlt,proposed,ml]
//                   [--folds=5] [--seed=1] [--ransac-threshold=3] [--csv=FILE]
//                   [--images=DIR] [--image-format=jpg] [--progress]

#include "sample_common.hpp"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

using namespace sample;

namespace {

const char* const kKeys =
    "{help h usage ?   |      | print this help }"
    "{data             |      | the samples/data folder (default: found next to the executable "
    "or the current folder) }"
    "{scenes           |      | comma-separated scenes: AdelaideRMF names with >= 2 labelled "
    "planes and/or merton1 (default: all of them) }"
    "{variants         |      | comma-separated variants among DLT, proposed, BA-pro-0, "
    "BA-DLT-0, BA-pro-1, BA-DLT-1, ML, or all (default: all but BA-DLT-1); DLT is always run, "
    "as the reference }"
    "{folds            | 5    | folds of the hold-out evaluation }"
    "{seed             | 1    | seed of the shuffle that makes the folds }"
    "{ransac-threshold | 3    | threshold (px) of the findHomography(RANSAC) run on the labelled "
    "points of every plane }"
    "{csv              |      | write every number to this CSV file }"
    "{images           |      | write the residual picture of every scene into this folder "
    "(created if missing) }"
    "{image-format     | jpg  | jpg (quality 85) or png (compression 9) }"
    "{progress         |      | print the progress to stderr }";

struct Variant
{
    const char* name;
    int method, objective, start;
    bool byDefault;
};

const Variant kVariants[] = {
    {"DLT", cv::REFINE_HOMOGRAPHIES_DLT, 0, 0, true},
    {"proposed", cv::REFINE_HOMOGRAPHIES_SUBSPACE, 0, 0, true},
    {"BA-pro-0", cv::REFINE_HOMOGRAPHIES_BUNDLE, cv::REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED,
     cv::REFINE_HOMOGRAPHIES_START_SUBSPACE, true},
    {"BA-DLT-0", cv::REFINE_HOMOGRAPHIES_BUNDLE, cv::REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED,
     cv::REFINE_HOMOGRAPHIES_START_DLT, true},
    {"BA-pro-1", cv::REFINE_HOMOGRAPHIES_BUNDLE, cv::REFINE_HOMOGRAPHIES_TRANSFER,
     cv::REFINE_HOMOGRAPHIES_START_SUBSPACE, true},
    {"BA-DLT-1", cv::REFINE_HOMOGRAPHIES_BUNDLE, cv::REFINE_HOMOGRAPHIES_TRANSFER,
     cv::REFINE_HOMOGRAPHIES_START_DLT, false},
    {"ML", cv::REFINE_HOMOGRAPHIES_ML, 0, cv::REFINE_HOMOGRAPHIES_START_SUBSPACE, true},
};

//! The variants fitted on all inliers of every scene, for the residual pictures (the paper's
//! Figs. 8-15 show these and more) and the consistency of the planes with one motion.
const char* const kPictured[] = {"DLT", "proposed", "BA-pro-0"};

Estimator estimator(const Variant& v)
{
    Estimator e{v.name, cv::RefineHomographiesParams()};
    e.params.method = v.method;
    e.params.bundleObjective = v.objective;
    e.params.refinementStart = v.start;
    return e;
}

Estimator estimator(const std::string& name)
{
    for (const Variant& v : kVariants)
        if (name == v.name)
            return estimator(v);
    throw std::logic_error("no variant " + name);
}

//! The variants named by --variants, in the order of kVariants, DLT first and always.
std::vector<Estimator> chooseVariants(const std::string& arg)
{
    const std::vector<std::string> names = splitList(lower(arg));
    const bool all = std::find(names.begin(), names.end(), "all") != names.end();
    for (const std::string& n : names)
    {
        bool known = n == "all";
        for (const Variant& v : kVariants)
            known = known || n == lower(v.name);
        if (!known)
            throw std::runtime_error("unknown variant '" + n + "' in --variants; the variants "
                                     "are DLT, proposed, BA-pro-0, BA-DLT-0, BA-pro-1, BA-DLT-1, "
                                     "ML");
    }
    std::vector<Estimator> out;
    for (const Variant& v : kVariants)
    {
        const bool named = std::find(names.begin(), names.end(), lower(v.name)) != names.end();
        if (v.method == cv::REFINE_HOMOGRAPHIES_DLT || all || named ||
            (names.empty() && v.byDefault))
            out.push_back(estimator(v));
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Results

//! One variant of kPictured fitted on all inliers of a scene.
struct FullFit
{
    std::vector<Mat> H;
    cv::RefineHomographiesReport report;
    std::string failure;
    double meanDiff = -1;  // mean |I2 - H I1| inside the planes, -1 without a picture
};

//! One scene: the inliers of every plane and, per variant, the errors (or why it failed) and
//! the run time; the fits of kPictured on all inliers.
struct SceneResult
{
    std::string name;
    bool truth = false;  // merton1: error against the true homographies
    std::vector<int> labelled, inliers;
    std::string error;  // the scene could not be evaluated at all
    std::string pictureError;
    std::vector<Errors> errors;
    std::vector<std::string> failures;  // per variant, empty when it ran
    std::vector<double> seconds;
    std::vector<FullFit> full;  // per kPictured
    int totalInliers() const { return std::accumulate(inliers.begin(), inliers.end(), 0); }
    bool evaluated() const { return error.empty(); }
    bool ok(size_t v) const { return evaluated() && failures[v].empty(); }
};

double gainPercent(double dlt, double v) { return dlt > 0 ? 100 * (dlt - v) / dlt : 0; }

//! The short message of an exception (cv::Exception::what() spans a whole line of context).
std::string shortMessage(const std::exception& e)
{
    const cv::Exception* cve = dynamic_cast<const cv::Exception*>(&e);
    std::string m = cve ? cve->err + " (in " + cve->func + ")" : std::string(e.what());
    std::replace(m.begin(), m.end(), '\n', ' ');
    std::replace(m.begin(), m.end(), '|', '/');  // keeps the Markdown tables intact
    return m;
}

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// ---------------------------------------------------------------------------------------------
// Progress

class Progress
{
public:
    Progress(bool enabled, int total) : enabled_(enabled), total_(std::max(total, 1)) {}
    void setLabel(const std::string& label)
    {
        label_ = label;
        print();
    }
    void tick(int n = 1)
    {
        done_ = std::min(done_ + n, total_);
        print();
    }
    void finish()
    {
        if (enabled_)
            std::fprintf(stderr, "\n");
    }

private:
    void print() const
    {
        if (enabled_)
            std::fprintf(stderr, "\r[%3d%%] %-40s", 100 * done_ / total_, label_.c_str());
    }
    bool enabled_;
    int total_, done_ = 0;
    std::string label_;
};

// ---------------------------------------------------------------------------------------------
// Pictures

struct PictureInput
{
    Views views;
    Planes kept, rejected, outliers;
};

void writeImage(const fs::path& file, const Mat& img)
{
    const bool jpg = file.extension() == ".jpg";
    const std::vector<int> params = jpg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 85}
                                        : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 9};
    if (!cv::imwrite(file.string(), img, params))
        throw std::runtime_error("cannot write " + file.string());
}

//! A grey panel that says why a variant has no picture.
Mat failedPanel(const cv::Size& size, const std::string& why)
{
    Mat out(size, CV_8UC3, cv::Scalar::all(128));
    cv::putText(out, "failed: " + why.substr(0, 40), cv::Point(6, out.rows / 2),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(0), 1, cv::LINE_AA);
    return out;
}

//! 3 x 2 grid: image 2 with the planes, the residuals of DLT, proposed and BA-pro-0 (the fits in
//! r.full), then the signed differences DLT - proposed and DLT - BA-pro-0; every panel at most
//! 400 px wide. Fills FullFit::meanDiff.
void writeResidualPicture(const fs::path& file, const PictureInput& in, SceneResult& r,
                          const std::vector<double>& heldOut)
{
    const int width = 400;
    ResidualStyle style;
    style.darkGain = 2;
    style.maxWidth = width;
    std::vector<Mat> panels;
    panels.push_back(drawPlanes(in.views.img2, in.kept, in.rejected, in.outliers,
                                r.name + ": image 2, inliers by plane" +
                                    (in.rejected.size() ? "; x = dropped by RANSAC" : ""),
                                width));
    for (size_t k = 0; k < r.full.size(); k++)
    {
        FullFit& f = r.full[k];
        Mat panel;
        std::string caption = kPictured[k];
        if (f.failure.empty())
        {
            panel = residualPanel(in.views, in.kept, f.H, f.meanDiff, style);
            caption += cv::format(": mean |diff| %.2f", f.meanDiff);
            if (heldOut[k] >= 0)
                caption += cv::format(r.truth ? ", vs. true H %.3f px" : ", hold-out %.3f px",
                                      heldOut[k]);
        }
        else
        {
            double s = 1;
            panel = failedPanel(shrinkToWidth(in.views.img2, width, s).size(), f.failure);
        }
        panels.push_back(withCaption(panel, caption));
    }
    // Where each joint estimate helps and hurts against the DLT: the signed difference of the
    // residuals (the residual pictures alone look alike when the gains are small).
    for (size_t k = 1; k < r.full.size(); k++)
    {
        Mat panel;
        std::string caption = std::string("|DLT| - |") + kPictured[k] + "|";
        if (r.full[0].failure.empty() && r.full[k].failure.empty())
        {
            cv::Vec3d shares;
            panel = residualDifferencePanel(in.views, in.kept, r.full[0].H, r.full[k].H, shares,
                                            16, width);
            caption += cv::format(": smaller %.0f %%, larger %.0f %%", 100 * shares[0],
                                  100 * shares[2]);
        }
        else
        {
            double s = 1;
            panel = failedPanel(shrinkToWidth(in.views.img2, width, s).size(), "a fit failed");
        }
        panels.push_back(withCaption(panel, caption));
    }
    Mat rows[3], grid;
    for (int i = 0; i < 3; i++)
        cv::hconcat(panels[2 * i], panels[2 * i + 1], rows[i]);
    cv::vconcat(std::vector<Mat>(rows, rows + 3), grid);
    grid = withCaption(grid, "inside each plane (hull of its inliers in image 2); grey outside. "
                             "mean |diff| in grey levels, unscaled. Last row: green where the "
                             "joint residual is smaller, red where larger (16 levels saturate)");
    grid = withCaption(grid, "Residuals 255 - min(255, 2 |I2 - H_i I1|): the darker, the bigger "
                             "the difference (as Chen & Suter 2009, Figs. 8-15)");
    writeImage(file, grid);
}

// ---------------------------------------------------------------------------------------------
// Evaluation

//! Runs every variant of `est` on `p` (hold-out, or against the truth when `truthH` is given),
//! catching the failures of each.
void runVariants(const Planes& p, const std::vector<Estimator>& est, int folds, uint64_t seed,
                 const std::vector<Mat>* truthH, SceneResult& r, Progress& progress)
{
    for (size_t v = 0; v < est.size(); v++)
    {
        progress.setLabel(r.name + ", " + est[v].name);
        const auto t0 = std::chrono::steady_clock::now();
        int ticks = 0;
        try
        {
            if (truthH)
                r.errors[v] = evaluate(fitHomographies(p, est[v].params),
                                       mappedByTruth(p, *truthH));
            else
                r.errors[v] = crossValidate(p, folds, seed, {est[v]}, [&]() {
                    ticks++;
                    progress.tick();
                })[0];
        }
        catch (const std::exception& e)  // cv::Exception derives from std::exception
        {
            r.failures[v] = shortMessage(e);
        }
        progress.tick((truthH ? 1 : folds) - ticks);
        r.seconds[v] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
}

SceneResult runScene(const fs::path& data, const std::string& scene,
                     const std::vector<Estimator>& est, int folds, uint64_t seed,
                     double ransacThreshold, const fs::path& images, const std::string& format,
                     Progress& progress)
{
    SceneResult r;
    r.name = scene;
    r.truth = scene == "merton1";
    r.errors.resize(est.size());
    r.failures.resize(est.size());
    r.seconds.assign(est.size(), 0.0);
    const int steps = int(est.size()) * (r.truth ? 1 : folds);
    PictureInput pic;
    Planes p;
    try
    {
        if (r.truth)
        {
            std::vector<Mat> trueH;
            p = loadMerton(data / "merton1" / "merton1.yml", pic.views, trueH);
            for (size_t i = 0; i < p.size(); i++)
                r.labelled.push_back(p.points(i));
            r.inliers = r.labelled;
            runVariants(p, est, folds, seed, &trueH, r, progress);
        }
        else
        {
            const Planes labelled =
                loadAdelaide(data / "adelaidermf" / (scene + ".yml"), pic.views, pic.outliers);
            p = dropMislabelled(labelled, pic.rejected, ransacThreshold);
            for (size_t i = 0; i < p.size(); i++)
            {
                r.labelled.push_back(labelled.points(i));
                r.inliers.push_back(p.points(i));
            }
            checkFolds(p, folds);
            runVariants(p, est, folds, seed, nullptr, r, progress);
        }
    }
    catch (const std::exception& e)
    {
        r.error = shortMessage(e);
        progress.tick(steps);
    }
    if (!r.evaluated())
    {
        progress.tick(int(std::size(kPictured)));
        return r;
    }
    std::vector<double> heldOut;  // the pooled errors of the kPictured variants, if they ran
    for (const char* name : kPictured)
    {
        progress.setLabel(scene + ", " + name + " on all inliers");
        FullFit f;
        try
        {
            f.H = fitHomographies(p, estimator(name).params, &f.report);
        }
        catch (const std::exception& ex)
        {
            f.failure = shortMessage(ex);
        }
        r.full.push_back(f);
        heldOut.push_back(-1);
        for (size_t v = 0; v < est.size(); v++)
            if (est[v].name == name && r.ok(v))
                heldOut.back() = r.errors[v].pooled;
        progress.tick();
    }
    if (!images.empty())
    {
        pic.kept = p;  // the RANSAC inliers of every plane
        try
        {
            writeResidualPicture(images / (scene + "_residuals." + format), pic, r, heldOut);
        }
        catch (const std::exception& e)
        {
            r.pictureError = shortMessage(e);
        }
    }
    return r;
}

// ---------------------------------------------------------------------------------------------
// Tables

//! The heading and rule lines of a Markdown table: the leading columns, then one per variant.
void printHeader(const std::string& leading, const std::string& leadingRule,
                 const std::vector<Estimator>& est)
{
    std::cout << leading;
    for (const Estimator& e : est)
        std::cout << " | " << e.name;
    std::cout << " |\n" << leadingRule;
    for (size_t v = 0; v < est.size(); v++)
        std::cout << "|---:";
    std::cout << "|\n";
}

std::string cell(const SceneResult& r, size_t v, double value)
{
    return r.ok(v) ? cv::format("%.4f", value) : std::string("failed");
}

//! The fits on all inliers: status, per-plane consistency with the shared motion, the
//! refinement's objective and the mean residual of the pictures.
void printFullFits(const SceneResult& r)
{
    std::cout << "\nfitted on all " << (r.truth ? "points" : "inliers")
              << " (planeConsistency: about 5 per plane when the planes share one motion):\n";
    for (size_t k = 0; k < r.full.size(); k++)
    {
        const FullFit& f = r.full[k];
        const cv::RefineHomographiesReport& rep = f.report;
        std::vector<std::string> parts;
        if (!f.failure.empty())
            parts.push_back("failed: " + f.failure);
        else if (k > 0)  // DLT has no report
        {
            std::string c = "planeConsistency";
            for (double x : rep.planeConsistency)
                c += cv::format(" %.1f", x);
            parts.push_back(cv::format("status %d", rep.status) +
                            (rep.message.empty() ? "" : " (" + rep.message + ")"));
            parts.push_back(c);
            if (rep.refinementCost >= 0)
                parts.push_back(cv::format("objective (18) %.4g -> %.4g",
                                           rep.refinementInitialCost, rep.refinementCost));
        }
        if (f.meanDiff >= 0)
            parts.push_back(cv::format("mean |I2 - H I1| inside the planes %.3f", f.meanDiff));
        if (parts.empty())
            continue;
        std::cout << "- " << kPictured[k] << ":";
        for (size_t i = 0; i < parts.size(); i++)
            std::cout << (i ? "; " : " ") << parts[i];
        std::cout << "\n";
    }
}

void printScene(const SceneResult& r, const std::vector<Estimator>& est, int folds,
                uint64_t seed, double ransacThreshold)
{
    std::cout << "\n## " << r.name;
    if (r.truth)
        std::cout << " (Merton College I, views 1 -> 2): " << r.inliers.size()
                  << " planes, fitted on all measured corners, RMS symmetric transfer error (px) "
                     "of x' = H_true x (index (20) of the paper)\n\n";
    else
    {
        std::cout << " (AdelaideRMF): " << r.labelled.size() << " planes, " << folds
                  << "-fold hold-out (seed " << seed << "), mean over the folds of the RMS "
                     "symmetric transfer error (px) on the held-out points\n\n"
                  << "inliers of findHomography(RANSAC, " << ransacThreshold
                  << " px) / labelled points per plane:";
        for (size_t i = 0; i < r.inliers.size(); i++)
            std::cout << " " << r.inliers[i] << "/" << r.labelled[i];
        std::cout << "\n\n";
    }
    if (!r.evaluated())
    {
        std::cout << "**not evaluated**: " << r.error << "\n";
        return;
    }
    printHeader(std::string("| plane | ") + (r.truth ? "points" : "inliers"), "|---:|---:",
                est);
    for (size_t i = 0; i < r.inliers.size(); i++)
    {
        std::cout << "| " << i + 1 << " | " << r.inliers[i];
        for (size_t v = 0; v < est.size(); v++)
            std::cout << " | " << cell(r, v, r.ok(v) ? r.errors[v].plane[i] : 0);
        std::cout << " |\n";
    }
    std::cout << "| all | " << r.totalInliers();
    for (size_t v = 0; v < est.size(); v++)
        std::cout << " | **" << cell(r, v, r.errors[v].pooled) << "**";
    std::cout << " |\n| gain vs DLT | ";
    for (size_t v = 0; v < est.size(); v++)
        std::cout << " | "
                  << (v > 0 && r.ok(0) && r.ok(v)
                          ? cv::format("%+.1f%%", gainPercent(r.errors[0].pooled,
                                                              r.errors[v].pooled))
                          : std::string(v == 0 ? "" : "-"));
    std::cout << " |\n| time (s, " << (r.truth ? "1 fit" : std::to_string(folds) + " fits")
              << ") | ";
    for (size_t v = 0; v < est.size(); v++)
        std::cout << cv::format(" | %.2f", r.seconds[v]);
    std::cout << " |\n";
    for (size_t v = 0; v < est.size(); v++)
        if (!r.failures[v].empty())
            std::cout << "\n" << est[v].name << " failed: " << r.failures[v] << "\n";
    printFullFits(r);
    if (!r.pictureError.empty())
        std::cout << "\nno picture: " << r.pictureError << "\n";
}

void printSummary(const std::vector<SceneResult>& results, const std::vector<Estimator>& est)
{
    std::cout << "\n## Summary\n\npooled error (px; AdelaideRMF: hold-out, merton1: against the "
                 "true homographies) and, in parentheses, the gain over DLT, 100 (DLT - variant) "
                 "/ DLT\n\n";
    printHeader("| scene | planes | inliers", "|---|---:|---:", est);
    for (const SceneResult& r : results)
    {
        std::cout << "| " << r.name << (r.truth ? " (vs. true H)" : "") << " | "
                  << r.inliers.size() << " | " << r.totalInliers();
        for (size_t v = 0; v < est.size(); v++)
        {
            std::cout << " | ";
            if (!r.evaluated())
                std::cout << (v == 0 ? "not evaluated: " + r.error : std::string("-"));
            else if (!r.failures[v].empty())
                std::cout << "failed";
            else if (v == 0 || !r.ok(0))
                std::cout << cv::format("%.4f", r.errors[v].pooled);
            else
                std::cout << cv::format("%.4f (%+.1f%%)", r.errors[v].pooled,
                                        gainPercent(r.errors[0].pooled, r.errors[v].pooled));
        }
        std::cout << " |\n";
    }

    std::cout << "\nper variant, over the AdelaideRMF scenes (merton1 apart: another error): "
                 "scenes where it beats DLT (pooled error lower by at least 0.05%), ties, "
                 "losses, failures, and the mean and median gain\n\n"
                 "| variant | better | same | worse | failed | mean gain | median gain | "
                 "merton1 gain |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (size_t v = 1; v < est.size(); v++)
    {
        std::vector<double> gains;
        int better = 0, same = 0, worse = 0, failed = 0;
        std::string merton = "-";
        for (const SceneResult& r : results)
        {
            if (!r.ok(0))
                continue;
            if (!r.failures[v].empty())
            {
                if (!r.truth)
                    failed++;
                continue;
            }
            const double g = gainPercent(r.errors[0].pooled, r.errors[v].pooled);
            if (r.truth)
            {
                merton = cv::format("%+.1f%%", g);
                continue;
            }
            gains.push_back(g);
            (g >= 0.05 ? better : (g <= -0.05 ? worse : same))++;
        }
        std::string meanGain = "-", medianGain = "-";
        if (!gains.empty())
        {
            std::vector<double> s = gains;
            std::sort(s.begin(), s.end());
            const size_t m = s.size() / 2;
            meanGain = cv::format("%+.1f%%", std::accumulate(s.begin(), s.end(), 0.0) /
                                                 double(s.size()));
            medianGain =
                cv::format("%+.1f%%", s.size() % 2 ? s[m] : (s[m - 1] + s[m]) / 2);
        }
        std::cout << "| " << est[v].name << " | " << better << " | " << same << " | " << worse
                  << " | " << failed << " | " << meanGain << " | " << medianGain << " | "
                  << merton << " |\n";
    }
}

//! The model test of BA-pro-0 (BUNDLE, fitted on all inliers) beside BA-pro-0's gain over DLT:
//! does the test flag the scenes where the joint estimate predicts held-out points worse?
void printModelTests(const std::vector<SceneResult>& results, const std::vector<Estimator>& est)
{
    const size_t bundle = std::find_if(est.begin(), est.end(), [](const Estimator& e) {
                              return e.name == kPictured[2];
                          }) - est.begin();
    std::cout << "\n## Model test\n\nBA-pro-0 fitted on all inliers: T = sum of planeConsistency "
                 "on 5n - 7 dof, its p-value allowing for the estimated noise levels "
                 "(RefineHomographiesReport::modelTest), and BA-pro-0's gain over DLT from the "
                 "summary\n\n| scene | T | dof | p | rejected at 0.001 | "
                 "at 0.01 | BA-pro-0 gain |\n|---|---:|---:|---:|---|---|---:|\n";
    for (const SceneResult& r : results)
    {
        if (!r.evaluated() || r.full.size() < 3 || !r.full[2].failure.empty())
            continue;
        const cv::RefineHomographiesReport& rep = r.full[2].report;
        std::string gain = "-";
        if (bundle < est.size() && r.ok(0) && r.ok(bundle))
            gain = cv::format("%+.1f%%", gainPercent(r.errors[0].pooled,
                                                      r.errors[bundle].pooled));
        std::cout << cv::format("| %s | %.1f | %d | %.2g | %s | %s | %s |\n", r.name.c_str(),
                                rep.modelTest, rep.modelTestDof, rep.modelTestPValue,
                                rep.modelTestPValue < 0.001 ? "yes" : "no",
                                rep.modelTestPValue < 0.01 ? "yes" : "no", gain.c_str());
    }
}

void writeCsv(std::ostream& csv, const std::vector<SceneResult>& results,
              const std::vector<Estimator>& est)
{
    csv << "scene,measure,variant,plane,labelled,inliers,value,gain_vs_dlt_pct,status\n";
    for (const SceneResult& r : results)
    {
        const std::string rms = r.truth ? "truth_rms_px" : "holdout_rms_px";
        if (!r.evaluated())
        {
            csv << r.name << ",scene,,,,,,," << csvField("failed: " + r.error) << "\n";
            continue;
        }
        for (size_t v = 0; v < est.size(); v++)
        {
            const std::string status = r.ok(v) ? "ok" : "failed: " + r.failures[v];
            for (size_t i = 0; i <= r.inliers.size(); i++)
            {
                const bool all = i == r.inliers.size();
                csv << r.name << ',' << rms << ',' << est[v].name << ','
                    << (all ? std::string("all") : std::to_string(i + 1)) << ','
                    << (all ? std::accumulate(r.labelled.begin(), r.labelled.end(), 0)
                            : r.labelled[i])
                    << ',' << (all ? r.totalInliers() : r.inliers[i]) << ',';
                if (r.ok(v))
                {
                    const double e = all ? r.errors[v].pooled : r.errors[v].plane[i];
                    csv << cv::format("%.6f", e) << ',';
                    if (r.ok(0))
                        csv << cv::format("%.3f", gainPercent(all ? r.errors[0].pooled
                                                                  : r.errors[0].plane[i], e));
                }
                else
                    csv << ',';
                csv << ',' << csvField(status) << "\n";
            }
            csv << r.name << ",time_s," << est[v].name << ",all,,,"
                << cv::format("%.3f", r.seconds[v]) << ",," << csvField(status) << "\n";
        }
        for (size_t k = 0; k < r.full.size(); k++)
        {
            const FullFit& f = r.full[k];
            const cv::RefineHomographiesReport& rep = f.report;
            // scene, measure, variant, plane, (labelled), inliers, value, (gain), status
            const auto row = [&](const char* measure, size_t plane, const std::string& value,
                                 const std::string& status) {
                const bool all = plane == r.inliers.size();
                csv << r.name << ',' << measure << ',' << kPictured[k] << ','
                    << (all ? std::string("all") : std::to_string(plane + 1)) << ",,"
                    << (all ? r.totalInliers() : r.inliers[plane]) << ',' << value << ",,"
                    << csvField(status) << "\n";
            };
            const size_t all = r.inliers.size();
            if (!f.failure.empty())
            {
                row("status_all_inliers", all, "", "failed: " + f.failure);
                continue;
            }
            row("status_all_inliers", all, std::to_string(rep.status),
                rep.message.empty() ? "ok" : rep.message);
            for (size_t i = 0; i < rep.planeConsistency.size(); i++)
                row("plane_consistency", i, cv::format("%.4f", rep.planeConsistency[i]), "ok");
            if (rep.refinementCost >= 0)
            {
                row("objective18_start", all, cv::format("%.6g", rep.refinementInitialCost), "ok");
                row("objective18_end", all, cv::format("%.6g", rep.refinementCost), "ok");
            }
            if (f.meanDiff >= 0)
                row("residual_mean_abs_diff", all, cv::format("%.4f", f.meanDiff), "ok");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Scenes

//! The AdelaideRMF scenes with >= 2 labelled planes (the others in `skipped`), then merton1.
std::vector<std::string> allScenes(const fs::path& data, std::vector<std::string>& skipped)
{
    std::vector<std::string> out;
    for (const fs::path& f : sceneFiles(data))
        (int(openStorage(f)["numPlanes"]) >= 2 ? out : skipped).push_back(f.stem().string());
    out.push_back("merton1");
    return out;
}

std::vector<std::string> chooseScenes(const fs::path& data, const std::string& arg,
                                      std::vector<std::string>& skipped)
{
    const std::vector<std::string> all = allScenes(data, skipped);
    if (arg.empty())
        return all;
    std::vector<std::string> out;
    for (const std::string& s : splitList(arg))
    {
        if (std::find(all.begin(), all.end(), s) != all.end())
            out.push_back(s);
        else if (std::find(skipped.begin(), skipped.end(), s) != skipped.end())
            throw std::runtime_error("the AdelaideRMF scene '" + s + "' has a single labelled "
                                     "plane; the study needs at least 2");
        else
        {
            std::string known;
            for (const std::string& k : all)
                known += " " + k;
            throw std::runtime_error("unknown scene '" + s + "'; the scenes are:" + known);
        }
    }
    skipped.clear();
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    cv::CommandLineParser parser(argc, argv, kKeys);
    parser.about("Sect. 5.2 of Chen & Suter (2009) on the bundled real data: hold-out errors of "
                 "the joint refinements against independent DLT, and residual pictures.");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const std::string dataArg = parser.get<std::string>("data");
    const std::string scenesArg = parser.get<std::string>("scenes");
    const std::string variantsArg = parser.get<std::string>("variants");
    const int folds = parser.get<int>("folds");
    const uint64_t seed = uint64_t(parser.get<int>("seed"));
    const double ransacThreshold = parser.get<double>("ransac-threshold");
    const std::string csvPath = parser.get<std::string>("csv");
    const std::string imagesArg = parser.get<std::string>("images");
    const std::string format = lower(parser.get<std::string>("image-format"));
    const bool progressOn = parser.has("progress");
    if (!parser.check())
    {
        parser.printErrors();
        return 2;
    }
    try
    {
        if (folds < 2)
            throw std::runtime_error("--folds must be at least 2");
        if (!(ransacThreshold > 0))
            throw std::runtime_error("--ransac-threshold must be positive");
        if (format != "png" && format != "jpg")
            throw std::runtime_error("--image-format must be png or jpg, got " + format);
        const std::vector<Estimator> est = chooseVariants(variantsArg);
        const fs::path data = dataArg.empty() ? findDataFolder(argv[0]) : fs::path(dataArg);
        if (!isDataFolder(data))
            throw std::runtime_error(data.string() + " is not the samples/data folder (no "
                                     "adelaidermf/ and merton1/merton1.yml in it)");
        const fs::path images = imagesArg;
        std::error_code ec;
        if (!images.empty() && !fs::is_directory(images) &&
            !fs::create_directories(images, ec))
            throw std::runtime_error("cannot create the image folder " + images.string() + ": " +
                                     ec.message());
        std::vector<std::string> skipped;
        const std::vector<std::string> scenes = chooseScenes(data, scenesArg, skipped);
        std::ofstream csv;
        if (!csvPath.empty())
        {
            csv.open(csvPath);
            if (!csv)
                throw std::runtime_error("cannot write " + csvPath);
        }

        std::cout << "# Sect. 5.2 of Chen & Suter (2009) on the bundled real data\n\n"
                  << "data: " << data.string() << "; " << folds << "-fold hold-out, seed "
                  << seed << "; findHomography(RANSAC, " << ransacThreshold
                  << " px) on the labelled points of every AdelaideRMF plane; variants:";
        for (const Estimator& e : est)
            std::cout << " " << e.name;
        std::cout << "\n";
        if (!skipped.empty())
        {
            std::cout << "\nskipped (a single labelled plane):";
            for (const std::string& s : skipped)
                std::cout << " " << s;
            std::cout << "\n";
        }
        std::cout.flush();

        int total = 0;
        for (const std::string& s : scenes)
            total += int(est.size()) * (s == "merton1" ? 1 : folds) + int(std::size(kPictured));
        Progress progress(progressOn, total);
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<SceneResult> results;
        for (const std::string& s : scenes)
        {
            results.push_back(runScene(data, s, est, folds, seed, ransacThreshold, images,
                                       format, progress));
            printScene(results.back(), est, folds, seed, ransacThreshold);
            std::cout.flush();
        }
        progress.finish();
        printSummary(results, est);
        printModelTests(results, est);
        if (csv.is_open())
            writeCsv(csv, results, est);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cout << cv::format("\ntotal run time %.1f s\n", seconds);
        if (!images.empty())
            std::cout << "pictures: " << (images / ("<scene>_residuals." + format)).string()
                      << "\n";
    }
    catch (const std::exception& e)  // cv::Exception derives from std::exception
    {
        std::cerr << "error: " << e.what() << std::endl;
        return 1;
    }
    return 0;
}
