// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Benchmark of cv::refineHomographies: for n planes and p points per plane, the median time of
//   n calls of findHomography(method 0), DLT, SUBSPACE, BUNDLE from DLT, BUNDLE from SUBSPACE
//   and ML,
// each as a ratio to the n x findHomography figure, the median iterations (SUBSPACE: solver of
// (8); BUNDLE, ML: Levenberg-Marquardt), SUBSPACE's time per plane and on its slowest scene,
// then the targets:
//   (1) SUBSPACE at least 10x faster than BUNDLE from DLT at n = 3, 20 points;
//   (2) SUBSPACE's time growing at most linearly in n;
//   (3) BUNDLE from SUBSPACE needing fewer iterations than BUNDLE from DLT.
// Times are of the overload without a report (what a caller who only wants the homographies
// pays; the report adds the covariances); iterations and status come from one more, untimed call
// with the report. The tables' times are of each variant's first call on a scene ("cold": the
// variants take turns, so the caches and branch predictors hold another variant's code, as in a
// program that calls refineHomographies once per image pair); target (1) also gives the "warm"
// time, the median of kWarmCalls more calls on the same scene right after it. Prints figures
// only; asserts nothing (speed is not tested). A variant that raises cv::Exception (e.g. a
// method not implemented yet) is shown as n/a. It lives with the samples, not in
// modules/multihomography/perf/, which OpenCV's build would compile as a ts perf test.
//
// Usage: perf_refine [--repeats=51] [--budget=12] [--planes=3,5,10,30,100] [--points=20,100,1000]
//                    [--quick] | --scale
//   --repeats  scenes (seeds 0, 1, ...) per cell at most;
//   --budget   seconds per cell: a cell stops after at least 3 scenes once it has used the
//              budget, after 1 once it has used 3 budgets (the table prints the count);
//   --quick    smoke run: n in {3, 5}, 20 and 100 points, 11 scenes, 1 s budget (given options
//              override it);
//   --scale    instead, time and peak memory of one run of every variant on 1000 planes x 20
//              points and on 3 planes x 10^5 points, each in its own child process (fork): its
//              peak resident set size (getrusage) against that of a child that only builds the
//              scene.
//
// Scenes: makeScene of modules/multihomography/perf/perf_scene.hpp (n transparent random planes,
// each seen in a patch of the first image), the same as the perf tests'.

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>
#include <opencv2/multihomography.hpp>

#include "perf_scene.hpp"  // modules/multihomography/perf: makeScene, shared with the perf tests

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace cv;
using namespace multihomography_perf;

namespace {

const char* const kKeys =
    "{help h usage ? | | print this help }"
    "{repeats        | | scenes per cell at most (51; --quick: 11) }"
    "{budget         | | seconds per cell, at least 3 scenes (12; --quick: 1) }"
    "{planes         | | numbers of planes, >= 3 (3,5,10,30,100; --quick: 3,5) }"
    "{points         | | points per plane, >= 8 (20,100,1000; --quick: 20,100) }"
    "{quick          | | smoke run }"
    "{scale          | | time and memory at 1000 planes x 20 points and 3 planes x 1e5 }";

const double kNaN = std::numeric_limits<double>::quiet_NaN();

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

enum Iterations
{
    ITS_NONE,
    ITS_SOLVER,      // RefineHomographiesReport::iterations
    ITS_REFINEMENT   // RefineHomographiesReport::refinementIterations
};

struct Variant
{
    const char* column;  // table heading
    const char* name;
    int method;          // -1: findHomography(method 0) on every plane
    int start;           // RefineHomographiesParams::refinementStart
    Iterations its;
};

const Variant kVariants[] = {
    {"findH x n", "n x findHomography(method 0)", -1, 0, ITS_NONE},
    {"DLT", "DLT", REFINE_HOMOGRAPHIES_DLT, 0, ITS_NONE},
    {"SUBSPACE", "SUBSPACE", REFINE_HOMOGRAPHIES_SUBSPACE, 0, ITS_SOLVER},
    {"BA<-DLT", "BUNDLE from DLT", REFINE_HOMOGRAPHIES_BUNDLE, REFINE_HOMOGRAPHIES_START_DLT,
     ITS_REFINEMENT},
    {"BA<-SUB", "BUNDLE from SUBSPACE", REFINE_HOMOGRAPHIES_BUNDLE,
     REFINE_HOMOGRAPHIES_START_SUBSPACE, ITS_REFINEMENT},
    {"ML", "ML", REFINE_HOMOGRAPHIES_ML, REFINE_HOMOGRAPHIES_START_SUBSPACE, ITS_REFINEMENT},
};
enum { V_FINDH, V_DLT, V_SUBSPACE, V_BA_DLT, V_BA_SUB, V_ML, V_COUNT };

double median(std::vector<double> v)
{
    if (v.empty())
        return kNaN;
    const size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + m, v.end());
    if (v.size() % 2)
        return v[m];
    return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + m));
}

// Calls after the cold one whose median is the warm time; not counted in a cell's budget.
const int kWarmCalls = 3;

struct Run
{
    double ms, its;
    int status;
    double warmMs;       // median of the warm calls
    double warmSeconds;  // their total
};

// Times one variant on one scene; lets the estimator's exceptions through.
Run runVariant(const Variant& v, const Scene& sc, int warmCalls = 0)
{
    RefineHomographiesParams params;
    if (v.method >= 0)
    {
        params.method = v.method;
        params.refinementStart = v.start;
    }
    RefineHomographiesReport report;
    std::vector<Mat> H;
    auto timedCall = [&]() {
        const Clock::time_point t0 = Clock::now();
        if (v.method < 0)
        {
            H.clear();
            for (size_t k = 0; k < sc.src.size(); k++)
                H.push_back(findHomography(sc.src[k], sc.dst[k], 0));
        }
        else
            refineHomographies(sc.src, sc.dst, H, params);
        return 1e3 * secondsSince(t0);
    };
    const double ms = timedCall();
    std::vector<double> warm;
    for (int k = 0; k < warmCalls; k++)
        warm.push_back(timedCall());
    if (v.method >= 0)
        refineHomographies(sc.src, sc.dst, H, report, params);
    const double its = v.its == ITS_SOLVER       ? report.iterations
                       : v.its == ITS_REFINEMENT ? report.refinementIterations
                                                 : kNaN;
    return {ms, its, v.method >= 0 ? report.status : 0, median(warm),
            1e-3 * std::accumulate(warm.begin(), warm.end(), 0.0)};
}

struct Series
{
    std::vector<double> ms, warm, its;  // cold and warm times per scene
    int failures = 0;
    std::string error;  // the first one
    double ms50() const { return median(ms); }
    double warm50() const { return median(warm); }
    double its50() const { return median(its); }
};

struct Cell
{
    int n = 0, points = 0, repeats = 0;
    int subspaceFlagged = 0, subspaceFlags = 0;  // SUBSPACE runs with a nonzero status, their OR
    Series s[V_COUNT];
};

struct Options
{
    int repeats;
    double budget;
    std::vector<int> planes, points;
};

Cell measureCell(int n, int points, const Options& o)
{
    Cell c;
    c.n = n;
    c.points = points;
    const Clock::time_point t0 = Clock::now();
    double warmSpent = 0;
    for (int r = 0; r < o.repeats; r++)
    {
        const double used = secondsSince(t0) - warmSpent;
        if ((r >= 3 && used >= o.budget) || (r >= 1 && used >= 3 * o.budget))
            break;
        const Scene sc = makeScene(n, points, r);
        for (int k = 0; k < V_COUNT; k++)
        {
            Series& s = c.s[k];
            try
            {
                const Run run = runVariant(kVariants[k], sc, kWarmCalls);
                warmSpent += run.warmSeconds;
                s.ms.push_back(run.ms);
                s.warm.push_back(run.warmMs);
                if (!std::isnan(run.its))
                    s.its.push_back(run.its);
                if (k == V_SUBSPACE && run.status != REFINE_HOMOGRAPHIES_OK)
                {
                    c.subspaceFlagged++;
                    c.subspaceFlags |= run.status;
                }
            }
            catch (const cv::Exception& e)
            {
                if (s.failures++ == 0)
                    s.error = e.err;
            }
        }
        c.repeats = r + 1;
    }
    return c;
}

// A table entry: v printed with fmt, or n/a.
std::string text(double v, const char* fmt)
{
    return std::isnan(v) ? "n/a" : cv::format(fmt, v);
}

void printTables(const std::vector<Cell>& cells, int points)
{
    std::printf("\n%d points per plane: median time, n x findHomography in ms, the others as "
                "ratios to it\n%5s %5s", points, "n", "reps");
    for (const Variant& v : kVariants)
        std::printf(" %10s", v.column);
    std::printf("\n");
    bool partial = false;
    for (const Cell& c : cells)
    {
        if (c.points != points)
            continue;
        const double base = c.s[V_FINDH].ms50();
        std::printf("%5d %5d", c.n, c.repeats);
        for (int k = 0; k < V_COUNT; k++)
        {
            const Series& s = c.s[k];
            const bool some = s.failures && !s.ms.empty();
            partial = partial || some;
            const std::string entry = k == V_FINDH ? text(base, "%.3f")
                                                   : text(s.ms50() / base, "%.2f");
            std::printf(" %10s", (entry + (some ? "*" : "")).c_str());
        }
        std::printf("\n");
    }
    if (partial)
        std::printf("* some runs raised cv::Exception (see the notes): median of the others\n");
    std::printf("%d points per plane: median iterations; SUBSPACE: median time, per plane, the "
                "slowest scene's, runs with a nonzero status (OR of the flags)\n%5s",
                points, "n");
    for (const Variant& v : kVariants)
        if (v.its != ITS_NONE)
            std::printf(" %10s", v.column);
    std::printf(" %10s %10s %10s  %s\n", "SUB ms", "SUB ms/n", "SUB max", "status");
    for (const Cell& c : cells)
    {
        if (c.points != points)
            continue;
        std::printf("%5d", c.n);
        for (int k = 0; k < V_COUNT; k++)
            if (kVariants[k].its != ITS_NONE)
                std::printf(" %10s", text(c.s[k].its50(), "%.0f").c_str());
        const std::vector<double>& all = c.s[V_SUBSPACE].ms;
        const double ms = c.s[V_SUBSPACE].ms50();
        const double slowest = all.empty() ? kNaN : *std::max_element(all.begin(), all.end());
        std::printf(" %10s %10s %10s  %d of %d (0x%x)\n", text(ms, "%.3f").c_str(),
                    text(ms / c.n, "%.4f").c_str(), text(slowest, "%.3f").c_str(),
                    c.subspaceFlagged,
                    (int)c.s[V_SUBSPACE].ms.size(), c.subspaceFlags);
    }
    std::fflush(stdout);
}

const char* verdict(bool met)
{
    return met ? "met" : "NOT met";
}

const Cell* findCell(const std::vector<Cell>& cells, int n, int points)
{
    for (const Cell& c : cells)
        if (c.n == n && c.points == points)
            return &c;
    return nullptr;
}

void printTargets(const std::vector<Cell>& cells, const Options& o)
{
    std::printf("\ntargets\n");
    // (1) the ratio of the medians at n = 3, 20 points
    const Cell* c3 = findCell(cells, 3, 20);
    const double speedup = c3 ? c3->s[V_BA_DLT].ms50() / c3->s[V_SUBSPACE].ms50() : kNaN;
    std::printf("(1) SUBSPACE >= 10x faster than BUNDLE from DLT at n = 3, 20 points: ");
    if (std::isnan(speedup))
        std::printf("not measured\n");
    else
    {
        const double warm = c3->s[V_BA_DLT].warm50() / c3->s[V_SUBSPACE].warm50();
        std::printf("cold %.3f ms / %.3f ms = %.1fx, warm %.3f ms / %.3f ms = %.1fx: %s\n",
                    c3->s[V_BA_DLT].ms50(), c3->s[V_SUBSPACE].ms50(), speedup,
                    c3->s[V_BA_DLT].warm50(), c3->s[V_SUBSPACE].warm50(), warm,
                    verdict(speedup >= 10 && warm >= 10));
    }
    // (2) log-log slope of the median SUBSPACE time between consecutive n
    const double maxSlope = 1.15;
    std::printf("(2) SUBSPACE time at most linear in n (every log-log slope between consecutive "
                "n <= %.2f):\n", maxSlope);
    bool linear = true, measured = false;
    for (int p : o.points)
    {
        std::ostringstream line;
        const Cell* prev = nullptr;
        for (int n : o.planes)
        {
            const Cell* c = findCell(cells, n, p);
            if (!c || c->s[V_SUBSPACE].ms.empty())
                continue;
            if (prev)
            {
                const double slope = std::log(c->s[V_SUBSPACE].ms50() /
                                              prev->s[V_SUBSPACE].ms50()) /
                                     std::log((double)c->n / prev->n);
                line << cv::format("  %d->%d: %.2f", prev->n, c->n, slope);
                linear = linear && slope <= maxSlope;
                measured = true;
            }
            prev = c;
        }
        std::printf("    %4d points:%s\n", p, line.str().empty() ? "  not measured"
                                                                  : line.str().c_str());
    }
    std::printf("    %s\n", measured ? verdict(linear) : "not measured");
    // (3) the medians of every cell where both ran
    int fewer = 0, equal = 0, compared = 0;
    double sum[V_COUNT] = {}, count[V_COUNT] = {};
    std::ostringstream worse;
    for (const Cell& c : cells)
    {
        for (int k : {V_BA_DLT, V_BA_SUB})
            for (double its : c.s[k].its)
            {
                sum[k] += its;
                count[k]++;
            }
        const double fromDlt = c.s[V_BA_DLT].its50(), fromSub = c.s[V_BA_SUB].its50();
        if (std::isnan(fromDlt) || std::isnan(fromSub))
            continue;
        compared++;
        fewer += fromSub < fromDlt;
        equal += fromSub == fromDlt;
        if (!(fromSub < fromDlt))
            worse << cv::format(" (n %d, %d points: %.0f vs %.0f)", c.n, c.points, fromSub,
                                fromDlt);
    }
    std::printf("(3) BUNDLE from SUBSPACE needs fewer iterations than from DLT (median, every "
                "cell): ");
    if (!compared)
        std::printf("not measured\n");
    else
        std::printf("fewer in %d of %d cells, equal in %d%s%s: %s\n    mean over all runs: "
                    "%.2f from SUBSPACE, %.2f from DLT\n", fewer, compared, equal,
                    worse.str().empty() ? "" : "; not fewer in", worse.str().c_str(),
                    verdict(fewer == compared), sum[V_BA_SUB] / count[V_BA_SUB],
                    sum[V_BA_DLT] / count[V_BA_DLT]);
}

void printNotes(const std::vector<Cell>& cells)
{
    std::printf("\nnotes\n");
    int flagged = 0, flags = 0, runs = 0;
    for (const Cell& c : cells)
    {
        flagged += c.subspaceFlagged;
        flags |= c.subspaceFlags;
        runs += c.repeats;
    }
    for (int k = 0; k < V_COUNT; k++)
    {
        int failures = 0;
        std::string error;
        for (const Cell& c : cells)
        {
            failures += c.s[k].failures;
            if (error.empty())
                error = c.s[k].error;
        }
        if (failures)
            std::printf("%s raised cv::Exception in %d of %d runs, first: %s\n",
                        kVariants[k].name, failures, runs, error.c_str());
    }
    std::printf("SUBSPACE reported a nonzero status in %d of %d runs (flags seen: 0x%x)\n",
                flagged, runs, flags);
}

std::vector<int> parseList(const String& s)
{
    std::vector<int> out;
    std::istringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        out.push_back(std::stoi(item));
    return out;
}

} // namespace

// One run of variant `v` (or, v < 0, only the scene) on makeScene(n, points, 1) in a child
// process; prints the child's time and status, and its peak resident set size in MiB.
double peakMiB(int v, int n, int points)
{
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0)
    {
        const Scene sc = makeScene(n, points, 1);
        if (v >= 0)
        {
            try
            {
                const Run r = runVariant(kVariants[v], sc);
                std::printf("%5d %7d  %-22s %10.1f %9.0f %7d", n, points, kVariants[v].name,
                            r.ms, r.its, r.status);
            }
            catch (const cv::Exception& e)
            {
                std::printf("%5d %7d  %-22s raised: %s", n, points, kVariants[v].name,
                            e.err.c_str());
            }
        }
        std::fflush(stdout);
        _exit(0);
    }
    int status = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status))
        return kNaN;
    return ru.ru_maxrss / 1024.0;  // KiB on Linux
}

void printScale()
{
    std::printf("perf_refine --scale: one run per line, each in its own process; peak = its peak "
                "resident set size, extra = peak minus that of a process that only builds the "
                "scene\n%5s %7s  %-22s %10s %9s %7s %9s %9s\n", "n", "points", "variant", "ms",
                "its", "status", "peak MiB", "extra");
    const int cases[][2] = {{1000, 20}, {3, 100000}};
    for (const auto& c : cases)
    {
        const double base = peakMiB(-1, c[0], c[1]);
        for (int v = 0; v < V_COUNT; v++)
        {
            const double peak = peakMiB(v, c[0], c[1]);
            std::printf(" %9.1f %9.1f\n", peak, peak - base);
        }
    }
}

int main(int argc, char** argv)
{
    CommandLineParser parser(argc, argv, kKeys);
    parser.about("Benchmark of cv::refineHomographies (prints figures, asserts nothing)");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    if (parser.has("scale"))
    {
        printScale();
        return 0;
    }
    const bool quick = parser.has("quick");
    // The option given, else the default of the mode.
    auto option = [&](const char* key, const char* full, const char* smoke) {
        return parser.has(key) ? parser.get<String>(key) : String(quick ? smoke : full);
    };
    Options o{0, 0, {}, {}};
    bool valid = parser.check();
    try
    {
        o.repeats = std::stoi(option("repeats", "51", "11"));
        o.budget = std::stod(option("budget", "12", "1"));
        o.planes = parseList(option("planes", "3,5,10,30,100", "3,5"));
        o.points = parseList(option("points", "20,100,1000", "20,100"));
    }
    catch (const std::exception&)  // std::stoi, std::stod
    {
        valid = false;
    }
    if (!valid || o.repeats < 1 || !(o.budget > 0) || o.planes.empty() || o.points.empty() ||
        *std::min_element(o.planes.begin(), o.planes.end()) < 3 ||
        *std::min_element(o.points.begin(), o.points.end()) < 8)
    {
        parser.printErrors();
        std::fprintf(stderr, "expected repeats >= 1, budget > 0, planes >= 3, points >= 8\n");
        return 1;
    }

    std::printf("perf_refine: local random scenes (see makeScene), first image %.0f px wide, "
                "f = %.0f px, sigma = %g px;\nmedians over `reps` scenes (at most %d, %g s per "
                "cell); OpenCV threads: %d\n", 2 * kHalfImage, kFocal, kSigma, o.repeats,
                o.budget, getNumThreads());
    measureCell(3, 20, Options{1, o.budget, {}, {}});  // warm-up, discarded
    std::vector<Cell> cells;
    const Clock::time_point t0 = Clock::now();
    for (int p : o.points)
    {
        for (int n : o.planes)
            cells.push_back(measureCell(n, p, o));
        printTables(cells, p);
    }
    printTargets(cells, o);
    printNotes(cells);
    std::printf("total %.1f s\n", secondsSince(t0));
    return 0;
}
