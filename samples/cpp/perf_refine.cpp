// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Benchmark on the synthetic protocol of Sect. 5.1.1: median time per call and iterations of
// the solvers of (8). Prints figures; asserts nothing (speed is not tested). It lives with the
// samples, not in modules/multihomography/perf/, which OpenCV's build would compile as a
// ts-based perf test.
//   perf_refine [scenes=100] [planes=3] [points=20]

#include <opencv2/calib3d.hpp>
#include <opencv2/multihomography.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace cv;

static double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

int main(int argc, char** argv)
{
    const int scenes = argc > 1 ? std::atoi(argv[1]) : 100;
    multihomography::SyntheticSceneParams sp;
    sp.numPlanes = argc > 2 ? std::atoi(argv[2]) : 3;
    sp.pointsPerPlane = argc > 3 ? std::atoi(argv[3]) : 20;
    struct Variant
    {
        const char* name;
        int method, solver;
    };
    const Variant variants[] = {
        {"findHomography x n", -1, 0},
        {"DLT", REFINE_HOMOGRAPHIES_DLT, 0},
        {"SUBSPACE (LM)", REFINE_HOMOGRAPHIES_SUBSPACE, REFINE_HOMOGRAPHIES_SOLVER_LM},
        {"SUBSPACE (alternation)", REFINE_HOMOGRAPHIES_SUBSPACE,
         REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION},
    };
    std::printf("%d scenes, %d planes x %d points, sigma 1\n", scenes, sp.numPlanes,
                sp.pointsPerPlane);
    std::printf("%-24s %12s %12s %12s\n", "method", "median ms", "median its", "max its");
    for (const Variant& v : variants)
    {
        std::vector<double> ms, its;
        for (int seed = 0; seed < scenes; seed++)
        {
            const multihomography::SyntheticScene sc = multihomography::generateSyntheticScene(sp,
                                                                                              seed);
            RefineHomographiesParams p;
            p.method = std::max(v.method, 0);
            p.solver = v.solver;
            RefineHomographiesReport rep;
            std::vector<Mat> H;
            const auto t0 = std::chrono::steady_clock::now();
            if (v.method < 0)
                for (size_t k = 0; k < sc.srcPoints.size(); k++)
                    H.push_back(findHomography(sc.srcPoints[k], sc.dstPoints[k], 0));
            else
                refineHomographies(sc.srcPoints, sc.dstPoints, H, rep, p);
            ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                             t0).count());
            its.push_back(rep.iterations);
        }
        std::printf("%-24s %12.3f %12.0f %12.0f\n", v.name, median(ms), median(its),
                    *std::max_element(its.begin(), its.end()));
    }
    return 0;
}
