// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Synthetic benchmark of cv::findMultipleHomographies: seeded two-view scenes of 2-8 planes
// (adjacent or apart in the first image), 20-300 matches per plane, Gaussian noise and uniform
// false matches; the misclassification error (cv::labelMisclassification) beside that of an
// oracle labelling that knows the true planes, swept over the outlier ratio, the noise and the
// image size.
//
//   discovery_benchmark [--scenes=20] [--sweep=outliers,noise,size] [--threshold=...]
//                       [--proposals=...] [--planes=2-8] [--refine=...] [--confusion]
//                       [--csv=FILE]
//
// Scene s (seed s) has its geometry drawn first and its noise and false matches after, so that
// the cells of a sweep share their geometries. Oracle: each match goes to the true plane of
// least Sampson distance (sampson2) when that is within 4 sigma (4 px at sigma = 1; it keeps
// 99.97 % of a plane's matches), else it is an outlier.

#include "sample_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace sample;
using cv::Matx33d;
using cv::Vec3d;

const char* const kKeys =
    "{help h       |          | print this message }"
    "{scenes       | 20       | scenes per cell (seeds 0..scenes-1) }"
    "{sweep        | outliers,noise,size | the sweeps to run, comma-separated }"
    "{planes       | 2-8      | planes per scene: a count or a range lo-hi (uniform) }"
    "{threshold    |          | MultipleHomographiesParams::threshold (default: the params') }"
    "{proposals    |          | MultipleHomographiesParams::proposals (default: the params') }"
    "{refine       |          | final estimator: bundle (the params' default), subspace, ml "
    "or dlt }"
    "{scene        | -1       | run only this scene (seed) of every cell, whatever --scenes }"
    "{confusion    | false    | print where every true plane's matches went, scene by scene }"
    "{csv          |          | write sweep,value,seed,planes,layout,matches,error,oracle,found,"
    "ms rows here }";

struct SceneSpec
{
    int minPlanes = 2, maxPlanes = 8;
    double outlierRatio = 0.3;  // false matches / all matches
    double sigma = 1;           // pixels, both coordinates of both views
    int width = 800, height = 600;
    int minMatches = 20, maxMatches = 300;  // per plane
};

struct Scene
{
    Mat src, dst;     // N x 2 CV_64F
    Mat labels;       // N x 1 CV_32S: plane k, or -1 for a false match
    std::vector<Matx33d> H;  // true homographies
    bool adjacent = false;
    int planes = 0;
};

Vec3d randomUnit(std::mt19937_64& rng)
{
    std::normal_distribution<double> g;
    Vec3d v(g(rng), g(rng), g(rng));
    return v / cv::norm(v);
}

// Rotation by `angle` about the unit axis a (Rodrigues).
Matx33d rotation(const Vec3d& a, double angle)
{
    const Matx33d K(0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0);
    return Matx33d::eye() + std::sin(angle) * K + (1 - std::cos(angle)) * K * K;
}

cv::Point2d apply(const Matx33d& H, const cv::Point2d& x)
{
    const Vec3d y = H * Vec3d(x.x, x.y, 1);
    return cv::Point2d(y[0] / y[2], y[1] / y[2]);
}

/** Camera 1 is K[I|0] with f = max(width, height) and the principal point at the centre; the
scene lies around depth D = 10. Camera 2 is at C2, 1.5-3.5 units from camera 1 in a random
direction (mostly sideways), looking at (0, 0, D) with a roll of up to 5 degrees. The first
image is cut into a grid of cells, and each plane takes one cell: the whole cell (adjacent
layout, neighbouring planes touch) or 50-75 % of its width and height at a random place in it
(apart). Plane k passes through its cell centre's ray at depth U(0.7, 1.3) D, with its normal
tilted by U(0, 60) degrees from that ray and facing both cameras. Its matches are drawn
uniformly in its region of image 1, kept when they land inside image 2; the false matches are
uniform in both images. */
Scene generateScene(const SceneSpec& spec, bool adjacent, uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0, 1);
    auto U = [&](double a, double b) { return a + (b - a) * u01(rng); };
    const double w = spec.width, h = spec.height, f = std::max(w, h), D = 10;
    const Matx33d K(f, 0, w / 2, 0, f, h / 2, 0, 0, 1), Kinv = K.inv();
    Scene sc;
    sc.adjacent = adjacent;
    sc.planes = spec.minPlanes +
                int(rng() % uint64_t(spec.maxPlanes - spec.minPlanes + 1));
    const int n = sc.planes;

    // Camera 2.
    const double phi = U(0, 2 * CV_PI);
    Vec3d dir(std::cos(phi), std::sin(phi), U(-0.3, 0.3));
    const Vec3d C2 = U(1.5, 3.5) * dir / cv::norm(dir);
    const Vec3d z2 = (Vec3d(0, 0, D) - C2) / cv::norm(Vec3d(0, 0, D) - C2);
    Vec3d x2 = Vec3d(0, 1, 0).cross(z2);
    x2 /= cv::norm(x2);
    const Vec3d y2 = z2.cross(x2);
    const Matx33d look(x2[0], x2[1], x2[2], y2[0], y2[1], y2[2], z2[0], z2[1], z2[2]);
    const Matx33d R = rotation(Vec3d(0, 0, 1), U(-5, 5) * CV_PI / 180) * look;

    // Regions: a grid of at least n cells, n of them taken at random.
    const int cols = std::max(1, (int)std::lround(std::sqrt(n * w / h)));
    const int rows = (n + cols - 1) / cols;
    std::vector<int> cells(cols * rows);
    std::iota(cells.begin(), cells.end(), 0);
    std::shuffle(cells.begin(), cells.end(), rng);
    const double cw = w / cols, ch = h / rows;

    std::vector<cv::Point2d> src, dst;
    std::vector<int> labels;
    std::vector<std::vector<cv::Point2d> > clean1(n), clean2(n);
    for (int k = 0; k < n; k++)
    {
        const int c = cells[k];
        double x0 = (c % cols) * cw, y0 = (c / cols) * ch, rw = cw, rh = ch;
        if (!adjacent)
        {
            rw = U(0.5, 0.75) * cw;
            rh = U(0.5, 0.75) * ch;
            x0 += U(0, cw - rw);
            y0 += U(0, ch - rh);
        }
        const int m = spec.minMatches + int(rng() % uint64_t(spec.maxMatches -
                                                              spec.minMatches + 1));
        for (int attempt = 0;; attempt++)
        {
            if (attempt == 200)
                throw std::runtime_error("generateScene: no visible plane after 200 draws");
            const Vec3d ray = Kinv * Vec3d(x0 + rw / 2, y0 + rh / 2, 1);
            const Vec3d X0 = U(0.7, 1.3) * D * ray / ray[2];
            // Normal: -ray tilted by U(0, 60) degrees towards a random direction.
            const Vec3d back = -ray / cv::norm(ray);
            Vec3d side = randomUnit(rng).cross(back);
            side /= cv::norm(side);
            const double tilt = U(0, 60) * CV_PI / 180;
            const Vec3d nrm = std::cos(tilt) * back + std::sin(tilt) * side;
            if (nrm.dot(C2 - X0) <= 0.05 * cv::norm(C2 - X0))
                continue;  // seen edge-on or from behind by camera 2
            const double d = nrm.dot(X0);  // plane n^T X = d, d < 0 (camera 1 in front)
            // x' ~ K R (X - C2) with X on the plane: H = K R (I - C2 n^T / d) K^-1.
            const Matx33d H = K * R * (Matx33d::eye() - C2 * nrm.t() * (1.0 / d)) * Kinv;
            clean1[k].clear();
            clean2[k].clear();
            for (int tries = 0; tries < 50 * m && (int)clean1[k].size() < m; tries++)
            {
                const cv::Point2d x(U(x0, x0 + rw), U(y0, y0 + rh));
                const Vec3d r = Kinv * Vec3d(x.x, x.y, 1);
                const Vec3d X = (d / nrm.dot(r)) * r;
                const Vec3d Y = R * (X - C2);
                if (X[2] <= 0 || Y[2] <= 0)
                    continue;
                const cv::Point2d xp = apply(H, x);
                if (xp.x < 0 || xp.x >= w || xp.y < 0 || xp.y >= h)
                    continue;
                clean1[k].push_back(x);
                clean2[k].push_back(xp);
            }
            if ((int)clean1[k].size() == m)
            {
                sc.H.push_back(H * (1.0 / H(2, 2)));
                break;
            }
        }
    }
    // Noise and false matches after the whole geometry.
    std::normal_distribution<double> noise(0, spec.sigma);
    for (int k = 0; k < n; k++)
        for (size_t j = 0; j < clean1[k].size(); j++)
        {
            src.push_back(clean1[k][j] + cv::Point2d(noise(rng), noise(rng)));
            dst.push_back(clean2[k][j] + cv::Point2d(noise(rng), noise(rng)));
            labels.push_back(k);
        }
    const int inliers = (int)src.size();
    const int outliers = (int)std::lround(spec.outlierRatio / (1 - spec.outlierRatio) * inliers);
    for (int j = 0; j < outliers; j++)
    {
        src.push_back(cv::Point2d(U(0, w), U(0, h)));
        dst.push_back(cv::Point2d(U(0, w), U(0, h)));
        labels.push_back(-1);
    }
    // Shuffled, so that no method can read the planes from the order.
    std::vector<int> order(src.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    sc.src.create((int)src.size(), 2, CV_64F);
    sc.dst.create((int)src.size(), 2, CV_64F);
    sc.labels.create((int)src.size(), 1, CV_32S);
    for (size_t i = 0; i < order.size(); i++)
    {
        sc.src.at<double>((int)i, 0) = src[order[i]].x;
        sc.src.at<double>((int)i, 1) = src[order[i]].y;
        sc.dst.at<double>((int)i, 0) = dst[order[i]].x;
        sc.dst.at<double>((int)i, 1) = dst[order[i]].y;
        sc.labels.at<int>((int)i) = labels[order[i]];
    }
    return sc;
}

// First-order geometric (Sampson) distance of a match to a homography, squared: the residual
// r = x' - pi(H x) weighted by its covariance over sigma^2, I + J J^T, with J = d pi(H x) / d x.
double sampson2(const Matx33d& H, const cv::Point2d& x, const cv::Point2d& xp)
{
    const Vec3d y = H * Vec3d(x.x, x.y, 1);
    const double u = y[0] / y[2], v = y[1] / y[2];
    const cv::Matx22d J((H(0, 0) - u * H(2, 0)) / y[2], (H(0, 1) - u * H(2, 1)) / y[2],
                        (H(1, 0) - v * H(2, 0)) / y[2], (H(1, 1) - v * H(2, 1)) / y[2]);
    const cv::Vec2d r(xp.x - u, xp.y - v);
    const cv::Matx22d C = cv::Matx22d::eye() + J * J.t();
    const double d2 = (r.t() * C.inv() * r)(0);
    return std::isfinite(d2) ? d2 : HUGE_VAL;
}

Mat oracleLabels(const Scene& sc, double sigma)
{
    Mat out(sc.labels.size(), CV_32S);
    const double limit2 = 16 * sigma * sigma;
    for (int j = 0; j < sc.src.rows; j++)
    {
        const cv::Point2d x(sc.src.at<double>(j, 0), sc.src.at<double>(j, 1));
        const cv::Point2d xp(sc.dst.at<double>(j, 0), sc.dst.at<double>(j, 1));
        int best = -1;
        double bestD2 = limit2;
        for (size_t k = 0; k < sc.H.size(); k++)
        {
            const double d2 = sampson2(sc.H[k], x, xp);
            if (d2 <= bestD2)
            {
                bestD2 = d2;
                best = (int)k;
            }
        }
        out.at<int>(j) = best;
    }
    return out;
}

struct Cell
{
    std::string sweep, value;
    SceneSpec spec;
};

std::vector<Cell> cellsOf(const std::string& sweep, const SceneSpec& base)
{
    std::vector<Cell> cells;
    if (sweep == "outliers")
        for (double r : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6})
        {
            Cell c{sweep, cv::format("%.0f %%", 100 * r), base};
            c.spec.outlierRatio = r;
            cells.push_back(c);
        }
    else if (sweep == "noise")
        for (double s : {0.25, 0.5, 1.0, 2.0, 3.0})
        {
            Cell c{sweep, cv::format("%.2f px", s), base};
            c.spec.sigma = s;
            cells.push_back(c);
        }
    else if (sweep == "size")
        for (int wd : {320, 800, 1600, 4000})
        {
            Cell c{sweep, cv::format("%dx%d", wd, wd * 3 / 4), base};
            c.spec.width = wd;
            c.spec.height = wd * 3 / 4;
            cells.push_back(c);
        }
    else
        throw std::runtime_error("--sweep: unknown sweep '" + sweep +
                                 "' (expected outliers, noise or size)");
    return cells;
}

// One line per scene: for each true plane its size and "found plane:count" of its matches
// (o = outliers), then the false matches that went onto planes.
void printConfusion(int seed, const Scene& sc, const Mat& labels, int found, double error)
{
    std::cout << "  scene " << seed << ": " << found << " found, error "
              << cv::format("%.1f", error) << " %:";
    for (int k = -1; k < sc.planes; k++)
    {
        std::vector<int> to(found + 1, 0);
        int size = 0;
        for (int j = 0; j < sc.labels.rows; j++)
            if (sc.labels.at<int>(j) == k)
            {
                size++;
                to[labels.at<int>(j) + 1]++;
            }
        std::cout << (k < 0 ? " false " : cv::format(" | %d (%d):", k, size));
        for (int f = 0; f <= found; f++)
            if (to[f] > 0 && (f > 0 || k >= 0))
                std::cout << " " << (f == 0 ? std::string("o") : std::to_string(f - 1)) << ":"
                          << to[f];
    }
    std::cout << "\n";
}

} // namespace

int main(int argc, char** argv)
{
    cv::CommandLineParser parser(argc, argv, kKeys);
    parser.about("cv::findMultipleHomographies on synthetic scenes, beside an oracle labelling.");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const int scenes = parser.get<int>("scenes");
    const std::string sweeps = parser.get<std::string>("sweep");
    const std::string planesArg = parser.get<std::string>("planes");
    const std::string csvPath = parser.get<std::string>("csv");
    const bool confusion = parser.get<bool>("confusion");
    const int only = parser.get<int>("scene");
    cv::MultipleHomographiesParams params;
    if (parser.has("threshold"))
        params.threshold = parser.get<double>("threshold");
    if (parser.has("proposals"))
        params.proposals = parser.get<int>("proposals");
    if (parser.has("refine"))
        params.refineMethod = refineMethodNamed(parser.get<std::string>("refine"));
    if (!parser.check())
    {
        parser.printErrors();
        return 2;
    }
    try
    {
        if (scenes < 1)
            throw std::runtime_error("--scenes must be at least 1");
        if (only < -1)
            throw std::runtime_error("--scene: expected a seed >= 0 (or -1: all scenes)");
        SceneSpec base;
        const size_t dash = planesArg.find('-');
        base.minPlanes = std::stoi(planesArg.substr(0, dash));
        base.maxPlanes = dash == std::string::npos ? base.minPlanes
                                                   : std::stoi(planesArg.substr(dash + 1));
        if (base.minPlanes < 1 || base.maxPlanes < base.minPlanes)
            throw std::runtime_error("--planes: expected a count >= 1 or a range lo-hi");
        std::ofstream csv;
        if (!csvPath.empty())
        {
            csv.open(csvPath);
            if (!csv)
                throw std::runtime_error("cannot write " + csvPath);
            csv << "sweep,value,seed,planes,layout,matches,error,oracle,found,ms\n";
        }
        std::cout << "# cv::findMultipleHomographies on synthetic scenes: " << scenes
                  << " per cell, " << base.minPlanes << "-" << base.maxPlanes
                  << " planes, adjacent (even seeds) or apart (odd), " << base.minMatches << "-"
                  << base.maxMatches << " matches per plane; outliers 30 %, noise 1 px and "
                  << "800x600 unless swept; threshold " << params.threshold << " px, "
                  << params.proposals << " proposals.\n"
                  << "# error = misclassification % (mean, median, worst), oracle = the true "
                     "planes within 4 sigma.\n\n"
                  << "| sweep | value | error mean | median | worst | oracle mean | "
                     "error / oracle | adjacent | apart | planes found / true | ms |\n"
                  << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        for (const std::string& sweep : splitList(sweeps))
            for (const Cell& cell : cellsOf(sweep, base))
            {
                std::vector<double> err, oracle, ms, errAdj, errApart;
                double found = 0, planes = 0;
                for (int s = only >= 0 ? only : 0; s < (only >= 0 ? only + 1 : scenes); s++)
                {
                    const bool adjacent = s % 2 == 0;
                    const Scene sc = generateScene(cell.spec, adjacent, (uint64_t)s);
                    params.seed = s;
                    std::vector<Mat> H;
                    Mat labels;
                    const auto t0 = std::chrono::steady_clock::now();
                    const int k = cv::findMultipleHomographies(sc.src, sc.dst, H, labels, params);
                    ms.push_back(std::chrono::duration<double, std::milli>(
                                     std::chrono::steady_clock::now() - t0).count());
                    err.push_back(100 * cv::labelMisclassification(labels, sc.labels));
                    oracle.push_back(100 * cv::labelMisclassification(
                                               oracleLabels(sc, cell.spec.sigma), sc.labels));
                    (adjacent ? errAdj : errApart).push_back(err.back());
                    if (confusion)
                        printConfusion(s, sc, labels, k, err.back());
                    found += k;
                    planes += sc.planes;
                    if (csv)
                        csv << sweep << ',' << cell.value << ',' << s << ',' << sc.planes << ','
                            << (adjacent ? "adjacent" : "apart") << ',' << sc.src.rows << ','
                            << err.back() << ',' << oracle.back() << ',' << k << ','
                            << ms.back() << '\n';
                }
                const double e = mean(err), o = mean(oracle);
                std::cout << std::fixed << std::setprecision(2) << "| " << sweep << " | "
                          << cell.value << " | " << e << " | " << median(err) << " | "
                          << *std::max_element(err.begin(), err.end()) << " | " << o << " | "
                          << (o > 0 ? cv::format("%.2f", e / o) : std::string("-")) << " | "
                          << mean(errAdj) << " | " << mean(errApart) << " | "
                          << std::setprecision(0) << found << " / " << planes << " | "
                          << mean(ms) << " |\n" << std::flush;
            }
    }
    catch (const std::exception& e)
    {
        std::cerr << "discovery_benchmark: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
