// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The level of the model test (RefineHomographiesReport::modelTest) on scenes where one motion
// does explain all planes: how often BUNDLE (or ML) rejects at significance 0.001 and 0.01.
// Scenes: makeScene of modules/multihomography/perf/perf_scene.hpp (n transparent random planes,
// sigma = 1 px, plane 3 r times noisier), seeds 0, 1, ... per cell. Prints a Markdown table: per
// (planes, points per plane, r) the scenes, those where the test was not run (fewer than 2
// determined planes), the mean of T / dof, the rejection rates and the mean p-value (0.5 when the
// p-value is uniform).
//   model_test_level [--planes=2,3,5,10,30,100] [--points=5,6,8,20,100,300] [--ratios=1,5]
//                    [--scenes=1000] [--large-scenes=200] [--method=bundle|ml]
// --large-scenes applies to cells of at least 3000 points (30 x 100 and larger). The grid of
// doc/method.md (Step 11) took 10-16 minutes per command there.

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core/utility.hpp>
#include <opencv2/multihomography.hpp>

#include "perf_scene.hpp"  // modules/multihomography/perf: makeScene, shared with the perf tests
#include "sample_common.hpp"

#include <cstdio>
#include <string>
#include <vector>

using namespace cv;

int main(int argc, char** argv)
{
    CommandLineParser parser(argc, argv,
                             "{planes|2,3,5,10,30,100|numbers of planes}"
                             "{points|5,6,8,20,100,300|points per plane}"
                             "{ratios|1,5|noise ratios r of plane 3}"
                             "{scenes|1000|scenes per cell}"
                             "{large-scenes|200|scenes per cell of at least 3000 points}"
                             "{method|bundle|bundle or ml}{help h||}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const std::string method = parser.get<std::string>("method");
    if (method != "bundle" && method != "ml")
    {
        std::fprintf(stderr, "--method must be bundle or ml, got %s\n", method.c_str());
        return 1;
    }
    RefineHomographiesParams params;
    params.method = method == "ml" ? REFINE_HOMOGRAPHIES_ML : REFINE_HOMOGRAPHIES_BUNDLE;
    params.modelSignificance = 0;  // the rejections are counted here, at both levels
    std::vector<int> planeCounts, pointCounts;
    std::vector<double> ratios;
    try
    {
        for (const std::string& s : sample::splitList(parser.get<std::string>("planes")))
            planeCounts.push_back(std::stoi(s));
        for (const std::string& s : sample::splitList(parser.get<std::string>("points")))
            pointCounts.push_back(std::stoi(s));
        for (const std::string& s : sample::splitList(parser.get<std::string>("ratios")))
            ratios.push_back(std::stod(s));
    }
    catch (const std::exception&)  // std::stoi, std::stod
    {
        std::fprintf(stderr, "--planes, --points and --ratios take comma-separated numbers\n");
        return 1;
    }
    for (int n : planeCounts)
        for (int p : pointCounts)
            for (double ratio : ratios)
                if (n < 2 || p < 4 || !(ratio >= 0))
                {
                    std::fprintf(stderr, "expected planes >= 2, points >= 4 and ratios >= 0\n");
                    return 1;
                }
    std::printf("Model test of %s on scenes where one motion holds (makeScene, sigma = 1 px)\n\n"
                "| planes | points per plane | r | scenes | not run | mean T / dof | "
                "rejected at 0.001 | at 0.01 | mean p |\n|---:|---:|---:|---:|---:|---:|---:|---:|"
                "---:|\n", method == "ml" ? "ML" : "BUNDLE");
    for (int n : planeCounts)
        for (int p : pointCounts)
            for (double ratio : ratios)
            {
                const int scenes = n * p >= 3000 ? parser.get<int>("large-scenes")
                                                 : parser.get<int>("scenes");
                int run = 0, notRun = 0, at3 = 0, at2 = 0;
                double ratioSum = 0, pSum = 0;
                for (int seed = 0; seed < scenes; seed++)
                {
                    const multihomography_perf::Scene sc =
                        multihomography_perf::makeScene(n, p, seed, ratio);
                    std::vector<Mat> H;
                    RefineHomographiesReport r;
                    refineHomographies(sc.src, sc.dst, H, r, params);
                    if (r.modelTestDof <= 0)
                    {
                        notRun++;
                        continue;
                    }
                    run++;
                    ratioSum += r.modelTest / r.modelTestDof;
                    pSum += r.modelTestPValue;
                    at3 += r.modelTestPValue < 0.001;
                    at2 += r.modelTestPValue < 0.01;
                }
                const double runs = std::max(run, 1);
                std::printf("| %d | %d | %g | %d | %d | %.3f | %.1f %% | %.1f %% | %.3f |\n", n, p,
                            ratio, scenes, notRun, ratioSum / runs, 100.0 * at3 / runs,
                            100.0 * at2 / runs, pSum / runs);
                std::fflush(stdout);
            }
    return 0;
}
