// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The accuracy table of Sect. 5.1.1 of Chen & Suter (2009): 3 planes of 20 points, sigma px of
// noise, the third plane r times noisier; error index (20) against the noise-free points for
// the paper's 8 variants (DLT, proposed, BA-DLT-0/1, BA-pro-0/1, BA-GT-0/1; 0 = objective (18),
// 1 = (17)) and the ML refinement. Prints a Markdown table of means and medians; asserts
// nothing.
//   accuracy_table [--scenes=100] [--sigmas=1,2.5] [--ratios=1,5]

#include <opencv2/core/utility.hpp>
#include <opencv2/multihomography.hpp>

#include <algorithm>
#include <cstdio>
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
                             "{ratios|1,5|noise ratios r of the third plane}{help h||}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const int scenes = parser.get<int>("scenes");
    const std::vector<double> sigmas = parseList(parser.get<String>("sigmas"));
    const std::vector<double> ratios = parseList(parser.get<String>("ratios"));
    std::printf("Error index (20), %d scenes per cell, 3 planes x 20 points; mean (median)\n\n",
                scenes);
    for (double sigma : sigmas)
        for (double ratio : ratios)
        {
            std::printf("sigma %.1f, r %.0f\n\n| variant | planes 1-2 | plane 3 |\n|---|---|---|\n",
                        sigma, ratio);
            for (const Variant& v : kVariants)
            {
                std::vector<double> e12, e3;
                int failed = 0;
                for (int seed = 0; seed < scenes; seed++)
                {
                    multihomography::SyntheticSceneParams sp;
                    sp.sigma = sigma;
                    sp.ratio = ratio;
                    const multihomography::SyntheticScene sc =
                        multihomography::generateSyntheticScene(sp, seed);
                    try
                    {
                        const std::vector<Mat> H = estimate(v, sc);
                        for (int k = 0; k < 3; k++)
                            (k == 2 ? e3 : e12).push_back(multihomography::homographyErrorIndex(
                                H[k], sc.cleanSrc[k], sc.cleanDst[k]));
                    }
                    catch (const cv::Exception&)
                    {
                        failed++;
                    }
                }
                std::printf("| %s | %.3f (%.3f) | %.3f (%.3f) |%s\n", v.name, mean(e12),
                            median(e12), mean(e3), median(e3),
                            failed ? cv::format(" %d failed", failed).c_str() : "");
            }
            std::printf("\n");
        }
    return 0;
}
