// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// What the joint refinement of several homographies (cv::refineHomographies, Chen & Suter 2009)
// gains over an independent DLT per plane, on real data bundled in samples/data:
//  (a) Merton College I (views 1, 2; true homographies from the cameras): error of each plane's
//      estimate against its true homography, index (20) of the paper;
//  (b) an AdelaideRMF scene (hand-labelled planes, no ground truth): k-fold hold-out error;
//  (c) pictures: the planes, and |I2 - warp(I1, H)| inside every plane, DLT beside joint.

#include "sample_common.hpp"

#include <cmath>
#include <cstdint>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

using namespace sample;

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
    "bundle adjustment (18)) or ml (then the maximum-likelihood Gold Standard) }"
    "{independent-if-rejected | | bundle, ml: independent DLT homographies when the model test "
    "rejects one shared motion (RefineHomographiesParams::independentIfRejected) }";

// ---------------------------------------------------------------------------------------------
// Errors

//! Per-plane and pooled errors of the two estimators.
struct Comparison
{
    std::vector<int> points;
    std::vector<double> dlt, joint;
    double dltTotal = 0, jointTotal = 0;
};

Comparison compare(const Planes& p, const Errors& dlt, const Errors& joint)
{
    Comparison c;
    for (size_t i = 0; i < p.size(); i++)
        c.points.push_back(p.points(i));
    c.dlt = dlt.plane;
    c.joint = joint.plane;
    c.dltTotal = dlt.pooled;
    c.jointTotal = joint.pooled;
    return c;
}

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
// Estimation: the baseline (an independent normalized DLT per plane, dltParams) and the joint
// refinement, run with the method chosen by --method, the other parameters at their defaults.

//! Both estimates of the homographies of all planes, and the report of the joint one.
struct Fits
{
    std::vector<Mat> dlt, joint;
    cv::RefineHomographiesReport report;
};

Fits fitBoth(const Planes& p, const cv::RefineHomographiesParams& joint)
{
    Fits f;
    f.dlt = fitHomographies(p, dltParams());
    f.joint = fitHomographies(p, joint, &f.report);
    return f;
}

void printReport(const cv::RefineHomographiesReport& r, const cv::RefineHomographiesParams& p)
{
    const char* init = r.initialization == cv::REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES
                           ? "from the homographies"
                           : (r.initialization == cv::REFINE_HOMOGRAPHIES_INIT_EPIPOLE
                                  ? "from the epipole" : "none");
    std::cout << "joint refinement on all points: " << (r.message.empty() ? "ok" : r.message)
              << cv::format(" (status %d; objective (8) = %.4g after %d iterations, "
                            "initialization %s)\n", r.status, r.objective, r.iterations, init);
    if (r.modelTestDof > 0)
        std::cout << cv::format("model test: T = %.1f on %d dof, p = %.2g: one shared motion %s "
                                "at significance %g\n", r.modelTest, r.modelTestDof,
                                r.modelTestPValue,
                                (r.status & cv::REFINE_HOMOGRAPHIES_MODEL_REJECTED) ? "REJECTED"
                                                                                   : "accepted",
                                p.modelSignificance);
    if (r.refinementCost >= 0)
        std::cout << cv::format("refinement (BUNDLE/ML): objective %.6g -> %.6g in %d "
                                "iterations\n", r.refinementInitialCost, r.refinementCost,
                                r.refinementIterations);
}

// ---------------------------------------------------------------------------------------------
// (a) against the ground truth, (b) hold-out

//! Error index (20) of the paper: the measured view-1 corners x against x' = H_true x.
Comparison compareToTruth(const Planes& p, const std::vector<Mat>& trueH, const Fits& fit)
{
    const Planes truth = mappedByTruth(p, trueH);
    return compare(p, evaluate(fit.dlt, truth), evaluate(fit.joint, truth));
}

//! k-fold hold-out of the DLT and the joint refinement on the same folds.
Comparison crossValidateBoth(const Planes& p, int folds, uint64_t seed,
                             const cv::RefineHomographiesParams& joint)
{
    const std::vector<Errors> e =
        crossValidate(p, folds, seed, {{"DLT", dltParams()}, {"joint", joint}});
    return compare(p, e[0], e[1]);
}

// ---------------------------------------------------------------------------------------------
// (c) Pictures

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
    printReport(fit.report, joint);
    const Planes none;
    writePicture(out / "refine_merton1_planes.png",
                 drawPlanes(views.img2, p, none, none, "merton1: view 2, corners by plane"));
    writeResidualPicture(out / "refine_merton1_residuals.png", "merton1", views, p, fit);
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
    printComparison(crossValidateBoth(p, folds, seed, joint), "inliers");

    const Fits fit = fitBoth(p, joint);
    printReport(fit.report, joint);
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
    const bool fallback = parser.has("independent-if-rejected");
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
        joint.independentIfRejected = fallback;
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
        std::cout << "joint estimator: " << method
                  << (fallback ? " (independent DLT when the model test rejects)" : "") << "\n";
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
