// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The experiments of Sect. 5.1 of Chen & Suter (2009).
// Sect. 5.1.1: n synthetic planes of 20 points (3 in the paper), sigma px of noise, the third
// plane r times noisier. Sect. 5.1.2 (--merton=FILE): the same on real geometry, Merton College
// I's corners "purified" onto their planes (triangulated from both views, projected onto the
// plane's fit, reprojected by the true cameras), one plane (--noisy-plane) r times noisier.
// Error index (20) against the noise-free points for the paper's 8 variants (DLT, proposed,
// BA-DLT-0/1, BA-pro-0/1, BA-GT-0/1; 0 = objective (18), 1 = (17)) and the ML refinement.
// Prints a Markdown table of means and medians per (sigma, r); optionally writes every error to
// a CSV file, from which scripts/plot_accuracy.sh draws the layout of the paper's Figs. 2 and 3.
//   accuracy_table [--scenes=100] [--sigmas=1,2.5] [--ratios=1,5] [--planes=3] [--transparent]
//                  [--merton=samples/data/merton1/merton1.yml --noisy-plane=5]
//                  [--csv=errors.csv] [--progress]
//                  [--convergence | --convergence-only] [--model-test]
// --convergence adds the study of Sect. 5.1.3: how often each initialization of
// (8), and both together, reach the minimum reached from the true translation. --model-test adds
// how often the model test rejects these scenes (where one motion does hold).
// The paper's full grid: --sigmas=0.5,1,1.5,2,2.5 --ratios=1,2,3,4,5.

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core/utility.hpp>
#include <opencv2/multihomography.hpp>

#include "merton_scene.hpp"  // modules/multihomography/perf: purifiedMerton, noisyTrial

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

using namespace cv;

namespace {

struct Variant
{
    const char* name;
    int method, objective, start;
};

const Variant kVariants[] = {
    {"DLT", REFINE_HOMOGRAPHIES_DLT, 0, 0},
    {"proposed (SUBSPACE)", REFINE_HOMOGRAPHIES_SUBSPACE, 0, 0},
    {"BA-DLT-0", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED,
     REFINE_HOMOGRAPHIES_START_DLT},
    {"BA-DLT-1", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER,
     REFINE_HOMOGRAPHIES_START_DLT},
    {"BA-pro-0 (BUNDLE)", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED,
     REFINE_HOMOGRAPHIES_START_SUBSPACE},
    {"BA-pro-1", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER,
     REFINE_HOMOGRAPHIES_START_SUBSPACE},
    {"BA-GT-0", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED,
     REFINE_HOMOGRAPHIES_START_INITIAL},
    {"BA-GT-1", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_TRANSFER,
     REFINE_HOMOGRAPHIES_START_INITIAL},
    {"ML", REFINE_HOMOGRAPHIES_ML, 0, REFINE_HOMOGRAPHIES_START_SUBSPACE},
};

std::vector<double> parseList(const String& s)
{
    std::vector<double> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        out.push_back(std::stod(item));
    return out;
}

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v)
        s += x;
    return s / v.size();
}

double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

// A protocol: the scene of one trial, and which plane is the noisy one.
struct Protocol
{
    std::string name;
    int planes, noisy;
    std::function<multihomography::SyntheticScene(double sigma, double ratio, int seed)> scene;
};

// Sect. 5.1.1: generateSyntheticScene, the third plane (the second of 2) noisier; with
// `transparent`, no plane hides another (SyntheticSceneParams::occlusion false), so that more than
// about 6 planes can be drawn.
Protocol syntheticProtocol(int planes, bool transparent)
{
    Protocol p;
    p.name = cv::format("%d %splanes x 20 points", planes, transparent ? "transparent " : "");
    p.planes = planes;
    p.noisy = std::min(2, planes - 1);
    p.scene = [planes, transparent, noisy = p.noisy](double sigma, double ratio, int seed) {
        multihomography::SyntheticSceneParams sp;
        sp.numPlanes = planes;
        sp.sigma = sigma;
        sp.ratio = ratio;
        sp.noisyPlane = noisy;
        sp.occlusion = !transparent;
        return multihomography::generateSyntheticScene(sp, seed);
    };
    return p;
}

// Sect. 5.1.2 on Merton College I: purifiedMerton and noisyTrial (merton_scene.hpp), one plane
// (`noisy`, 0-based) r times noisier.
Protocol mertonProtocol(const String& file, int noisy)
{
    const multihomography::SyntheticScene clean = multihomography_perf::purifiedMerton(file);
    const int n = (int)clean.homographies.size();
    if (noisy < 0 || noisy >= n)
        CV_Error(Error::StsBadArg, file + ": --noisy-plane must be in 1..numPlanes");
    Protocol p;
    p.name = cv::format("Merton College I, %d planes purified", n);
    p.planes = n;
    p.noisy = noisy;
    p.scene = [clean, noisy](double sigma, double ratio, int seed) {
        return multihomography_perf::noisyTrial(clean, sigma, ratio, noisy, seed);
    };
    return p;
}

// Sect. 5.1.3: objective (8) from each initialization against its minimum reached from the true
// translation (REFINE_HOMOGRAPHIES_INIT_INITIAL), which stands for the global minimum; a start
// "misses" when it ends more than `tolerance` (relative) above the lowest of the three.
struct Convergence
{
    int trials = 0, missHomographies = 0, missEpipole = 0, missBoth = 0, missTruth = 0;
    void add(const Convergence& o)
    {
        trials += o.trials;
        missHomographies += o.missHomographies;
        missEpipole += o.missEpipole;
        missBoth += o.missBoth;
        missTruth += o.missTruth;
    }
};

void countConvergence(const multihomography::SyntheticScene& sc, double tolerance,
                      Convergence& c)
{
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_SUBSPACE;
    p.initialization = REFINE_HOMOGRAPHIES_INIT_BOTH | REFINE_HOMOGRAPHIES_INIT_INITIAL;
    std::vector<Mat> H, masks;
    for (const Mat& m : sc.srcPoints)
        masks.push_back(Mat::ones(m.rows, 1, CV_8U));
    RefineHomographiesReport r;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, r, p, masks, sc.homographies);
    const double fh = r.objectiveFromHomographies, fe = r.objectiveFromEpipole;
    const double best = std::min(std::min(fh, fe), r.objectiveFromInitial);
    const auto misses = [best, tolerance](double f) {
        return f > best + tolerance * std::max(best, 1.0);
    };
    c.trials++;
    c.missHomographies += misses(fh);
    c.missEpipole += misses(fe);
    c.missBoth += misses(std::min(fh, fe));
    c.missTruth += misses(r.objectiveFromInitial);
}

// The model test (RefineHomographiesReport::modelTest) on scenes where the model holds: how
// often BUNDLE's and ML's tests reject at `significance`, and in how many of the rejected
// and of the accepted scenes the joint estimate is worse than the DLT (mean error index (20)
// over the planes).
struct ModelTestCount
{
    int scenes = 0, rejected = 0, rejectedWorse = 0, acceptedWorse = 0;
};

double meanErrorIndex(const std::vector<Mat>& H, const multihomography::SyntheticScene& sc)
{
    double sum = 0;
    for (size_t k = 0; k < H.size(); k++)
        sum += multihomography::homographyErrorIndex(H[k], sc.cleanSrc[k], sc.cleanDst[k]);
    return sum / H.size();
}

void countModelTest(const multihomography::SyntheticScene& sc, int method, double significance,
                    ModelTestCount& c)
{
    RefineHomographiesParams p;
    p.method = REFINE_HOMOGRAPHIES_DLT;
    std::vector<Mat> Hd, H;
    refineHomographies(sc.srcPoints, sc.dstPoints, Hd, p);
    p.method = method;
    p.modelSignificance = significance;
    RefineHomographiesReport r;
    refineHomographies(sc.srcPoints, sc.dstPoints, H, r, p, noArray(), noArray());
    const bool worse = meanErrorIndex(H, sc) > meanErrorIndex(Hd, sc);
    const bool rejected = (r.status & REFINE_HOMOGRAPHIES_MODEL_REJECTED) != 0;
    c.scenes++;
    c.rejected += rejected;
    c.rejectedWorse += rejected && worse;
    c.acceptedWorse += !rejected && worse;
}

// The homographies of one variant on one scene; the ground-truth start keeps every point.
std::vector<Mat> estimate(const Variant& v, const multihomography::SyntheticScene& sc)
{
    RefineHomographiesParams p;
    p.method = v.method;
    p.bundleObjective = v.objective;
    p.refinementStart = v.start;
    std::vector<Mat> H;
    RefineHomographiesReport report;
    if (v.start == REFINE_HOMOGRAPHIES_START_INITIAL)
    {
        std::vector<Mat> masks;
        for (const Mat& m : sc.srcPoints)
            masks.push_back(Mat::ones(m.rows, 1, CV_8U));
        refineHomographies(sc.srcPoints, sc.dstPoints, H, report, p, masks, sc.homographies);
    }
    else
        refineHomographies(sc.srcPoints, sc.dstPoints, H, report, p);
    return H;
}


} // namespace

int main(int argc, char** argv)
{
    CommandLineParser parser(argc, argv,
                             "{scenes|100|scenes per cell}{sigmas|1,2.5|noise levels (px)}"
                             "{ratios|1,5|noise ratios r of the third plane}"
                             "{planes|3|planes per scene (the third is the noisy one; of 2, the second)}"
                             "{transparent||no plane hides another (for more than ~6 planes)}"
                             "{merton||Sect. 5.1.2: purified Merton College I (its merton1.yml)}"
                             "{noisy-plane|5|with --merton: the noisier plane (1-based)}"
                             "{convergence||also the study of Sect. 5.1.3}"
                             "{convergence-only||only the study of Sect. 5.1.3}"
                             "{model-test||also the model test's rejections, at 0.001}"
                             "{tolerance|1e-6|Sect. 5.1.3: relative excess over the lowest "
                             "minimum that counts as a miss}"
                             "{csv||write every error to this CSV file}"
                             "{progress||print the progress to stderr}{help h||}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const int scenes = parser.get<int>("scenes"), planes = parser.get<int>("planes");
    const std::vector<double> sigmas = parseList(parser.get<String>("sigmas"));
    const std::vector<double> ratios = parseList(parser.get<String>("ratios"));
    const String csvPath = parser.get<String>("csv");
    const String mertonFile = parser.get<String>("merton");
    const int noisyPlane = parser.get<int>("noisy-plane");
    const bool progress = parser.has("progress"), only = parser.has("convergence-only");
    // --convergence-only skips the variants (the model test still runs if asked).
    const bool convergence = only || parser.has("convergence");
    const double tolerance = parser.get<double>("tolerance");
    const bool modelTest = parser.has("model-test");
    if (!parser.check() || scenes < 1 || planes < 2)
    {
        parser.printErrors();
        std::fprintf(stderr, "expected --scenes >= 1 and --planes >= 2\n");
        return 2;
    }
    Protocol proto;
    try
    {
        proto = mertonFile.empty() ? syntheticProtocol(planes, parser.has("transparent"))
                                   : mertonProtocol(mertonFile, noisyPlane - 1);
    }
    catch (const cv::Exception& e)
    {
        std::fprintf(stderr, "%s\n", e.err.c_str());
        return 1;
    }
    const int noisy = proto.noisy;
    std::ofstream csv;
    if (!csvPath.empty())
    {
        csv.open(csvPath);
        if (!csv)
        {
            std::fprintf(stderr, "cannot write %s\n", csvPath.c_str());
            return 1;
        }
        csv << "planes,sigma,ratio,variant,seed,plane,error\n";
    }
    std::printf("Error index (20), %d scenes per cell, %s (plane %d r times noisier); mean "
                "(median)\n\n", scenes, proto.name.c_str(), noisy + 1);
    const int nv = (int)(sizeof(kVariants) / sizeof(kVariants[0]));
    const int cells = (int)(sigmas.size() * ratios.size());
    int done = 0;
    for (double sigma : sigmas)
        for (double ratio : only ? std::vector<double>() : ratios)
        {
            std::printf("sigma %.1f, r %g\n\n| variant | planes other than %d | plane %d |\n"
                        "|---|---|---|\n", sigma, ratio, noisy + 1, noisy + 1);
            for (int vi = 0; vi < nv; vi++)
            {
                const Variant& v = kVariants[vi];
                std::vector<double> others, noisyErrors;
                int failed = 0;
                for (int seed = 0; seed < scenes; seed++)
                {
                    const multihomography::SyntheticScene sc = proto.scene(sigma, ratio, seed);
                    try
                    {
                        const std::vector<Mat> H = estimate(v, sc);
                        for (int k = 0; k < proto.planes; k++)
                        {
                            const double e = multihomography::homographyErrorIndex(
                                H[k], sc.cleanSrc[k], sc.cleanDst[k]);
                            (k == noisy ? noisyErrors : others).push_back(e);
                            if (csv.is_open())
                                csv << proto.planes << ',' << sigma << ',' << ratio << ',' << v.name
                                    << ',' << seed << ',' << k + 1 << ',' << e << '\n';
                        }
                    }
                    catch (const cv::Exception&)
                    {
                        failed++;
                    }
                }
                std::printf("| %s | %.3f (%.3f) | %.3f (%.3f) |%s\n", v.name, mean(others),
                            median(others), mean(noisyErrors), median(noisyErrors),
                            failed ? cv::format(" %d failed", failed).c_str() : "");
                if (progress)
                    std::fprintf(stderr, "\r[%3d%%] sigma %.1f r %g %-20s",
                                 100 * (done * nv + vi + 1) / (cells * nv), sigma, ratio, v.name);
            }
            done++;
            std::printf("\n");
            std::fflush(stdout);
        }
    if (modelTest)
    {
        std::printf("Model test at significance 0.001 (scenes where one motion does hold): "
                    "rejected scenes, and scenes where the joint estimate's mean error index "
                    "(20) is worse than the DLT's among the rejected / accepted ones\n\n"
                    "| sigma | r | method | scenes | rejected | worse, rejected | "
                    "worse, accepted |\n|---|---|---|---|---|---|---|\n");
        for (double sigma : sigmas)
            for (double ratio : ratios)
                for (int method : {REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_ML})
                {
                    ModelTestCount c;
                    for (int seed = 0; seed < scenes; seed++)
                    {
                        try
                        {
                            countModelTest(proto.scene(sigma, ratio, seed), method, 1e-3, c);
                        }
                        catch (const cv::Exception&)
                        {
                        }
                    }
                    std::printf("| %.1f | %g | %s | %d | %d | %d | %d |\n", sigma, ratio,
                                method == REFINE_HOMOGRAPHIES_BUNDLE ? "BUNDLE" : "ML",
                                c.scenes, c.rejected, c.rejectedWorse, c.acceptedWorse);
                }
        std::printf("\n");
    }
    if (convergence)
    {
        // Sect. 5.1.3, over the same scenes.
        std::printf("Sect. 5.1.3: trials in which objective (8) from each initialization ends "
                    "above the lowest minimum found (relative tolerance %g), the minimum from "
                    "the true t included\n\n| sigma | r | trials | from M (INIT_HOMOGRAPHIES) "
                    "| from the epipole | both (INIT_BOTH) | from the true t |\n"
                    "|---|---|---|---|---|---|---|\n", tolerance);
        Convergence total;
        for (double sigma : sigmas)
            for (double ratio : ratios)
            {
                Convergence c;
                for (int seed = 0; seed < scenes; seed++)
                {
                    try
                    {
                        countConvergence(proto.scene(sigma, ratio, seed), tolerance, c);
                    }
                    catch (const cv::Exception&)
                    {
                    }
                }
                std::printf("| %.1f | %g | %d | %d | %d | %d | %d |\n", sigma, ratio, c.trials,
                            c.missHomographies, c.missEpipole, c.missBoth, c.missTruth);
                total.add(c);
            }
        std::printf("| all | | %d | %d | %d | %d | %d |\n\n", total.trials,
                    total.missHomographies, total.missEpipole, total.missBoth, total.missTruth);
    }
    if (progress)
        std::fprintf(stderr, "\n");
    return 0;
}
