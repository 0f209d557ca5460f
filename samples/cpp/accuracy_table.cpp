// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The experiment of Sect. 5.1.1 of Chen & Suter (2009): n planes of 20 points (3 in the paper),
// sigma px of noise, the third plane r times noisier; error index (20) against the noise-free
// points for the paper's 8 variants (DLT, proposed, BA-DLT-0/1, BA-pro-0/1, BA-GT-0/1;
// 0 = objective (18), 1 = (17)) and the ML refinement. Prints a Markdown table of means and
// medians per (sigma, r); optionally writes every error to a CSV file and draws the mean errors
// in the layout of the paper's Figs. 2 and 3 (one panel per sigma, r on the abscissa).
//   accuracy_table [--scenes=100] [--sigmas=1,2.5] [--ratios=1,5] [--planes=3]
//                  [--csv=errors.csv] [--plot=prefix] [--progress]
// --plot writes <prefix>_planes12.png, <prefix>_plane3.png (means, as the paper) and the same
// with _median.
// The paper's full grid: --sigmas=0.5,1,1.5,2,2.5 --ratios=1,2,3,4,5.

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/multihomography.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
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

// The errors (means or medians) of every variant over r, one panel per sigma, for the noisy
// plane (plane 3) or the others (the layout of the paper's Figs. 2 and 3). Curves are clipped at
// twice the largest median in the panel: the plain DLT of a small plane under strong noise fails
// by hundreds of pixels now and then, and its mean would flatten every other curve.
typedef std::map<std::pair<double, double>, std::vector<std::vector<double> > > Means;

void drawFigure(const std::string& file, const std::string& title,
                const std::vector<double>& sigmas, const std::vector<double>& ratios,
                const Means& means, const Means& medians)
{
    const int pw = 420, ph = 320, m = 48, legend = 240;
    Mat img(ph + 40, pw * (int)sigmas.size() + legend, CV_8UC3, Scalar::all(255));
    putText(img, title, Point(10, 24), FONT_HERSHEY_SIMPLEX, 0.6, Scalar::all(0), 1, LINE_AA);
    const Scalar colours[] = {{0, 0, 0}, {0, 0, 220}, {200, 120, 0}, {200, 120, 0},
                              {0, 160, 0}, {0, 160, 0}, {150, 150, 150}, {150, 150, 150},
                              {200, 0, 200}};
    const int nv = (int)(sizeof(kVariants) / sizeof(kVariants[0]));
    for (size_t si = 0; si < sigmas.size(); si++)
    {
        double top = 0;
        for (double r : ratios)
            for (double v : medians.at({sigmas[si], r})[0])
                top = std::max(top, 2 * v);
        const Point o((int)si * pw + m, 40 + ph - m);
        const int w = pw - m - 12, h = ph - m - 20;
        rectangle(img, Point(o.x, o.y - h), Point(o.x + w, o.y), Scalar::all(0));
        putText(img, cv::format("sigma %.1f", sigmas[si]), Point(o.x + 8, o.y - h + 18),
                FONT_HERSHEY_SIMPLEX, 0.5, Scalar::all(0), 1, LINE_AA);
        for (int t = 0; t <= 4; t++)
            putText(img, cv::format("%.2f", top * t / 4), Point(o.x - 44, o.y - h * t / 4 + 4),
                    FONT_HERSHEY_SIMPLEX, 0.35, Scalar::all(0), 1, LINE_AA);
        const double r0 = *std::min_element(ratios.begin(), ratios.end());
        const double r1 = *std::max_element(ratios.begin(), ratios.end());
        const auto x = [&](size_t i) {
            return r1 > r0 ? o.x + (int)(w * (ratios[i] - r0) / (r1 - r0)) : o.x + w / 2;
        };
        for (size_t i = 0; i < ratios.size(); i++)
            putText(img, cv::format("%g", ratios[i]), Point(x(i) - 4, o.y + 16),
                    FONT_HERSHEY_SIMPLEX, 0.4, Scalar::all(0), 1, LINE_AA);
        putText(img, "r", Point(o.x + w / 2, o.y + 34), FONT_HERSHEY_SIMPLEX, 0.45,
                Scalar::all(0), 1, LINE_AA);
        for (int v = 0; v < nv; v++)
        {
            std::vector<Point> curve;
            for (size_t i = 0; i < ratios.size(); i++)
            {
                const double e = std::min(means.at({sigmas[si], ratios[i]})[0][v], top);
                curve.push_back(Point(x(i), o.y - (int)(h * e / top)));
            }
            const int thickness = v % 2 == 1 && v >= 2 && v <= 7 ? 1 : 2; // dashed-like: (17)
            polylines(img, curve, false, colours[v], thickness, LINE_AA);
            for (const Point& p : curve)
                circle(img, p, 3, colours[v], FILLED, LINE_AA);
        }
    }
    for (int v = 0; v < nv; v++)
    {
        const Point p(pw * (int)sigmas.size() + 10, 60 + 22 * v);
        line(img, p, p + Point(24, 0), colours[v], v % 2 == 1 && v >= 2 && v <= 7 ? 1 : 2);
        putText(img, kVariants[v].name, p + Point(30, 4), FONT_HERSHEY_SIMPLEX, 0.4,
                Scalar::all(0), 1, LINE_AA);
    }
    putText(img, "clipped at 2 x the largest median",
            Point(pw * (int)sigmas.size() + 10, 60 + 22 * nv), FONT_HERSHEY_SIMPLEX, 0.35,
            Scalar::all(0), 1, LINE_AA);
    imwrite(file, img, {IMWRITE_PNG_COMPRESSION, 9});
    std::printf("-> %s\n", file.c_str());
}

} // namespace

int main(int argc, char** argv)
{
    CommandLineParser parser(argc, argv,
                             "{scenes|100|scenes per cell}{sigmas|1,2.5|noise levels (px)}"
                             "{ratios|1,5|noise ratios r of the third plane}"
                             "{planes|3|planes per scene (the third is the noisy one)}"
                             "{csv||write every error to this CSV file}"
                             "{plot||draw <plot>_planes12[_median].png, <plot>_plane3[...].png}"
                             "{progress||print the progress to stderr}{help h||}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const int scenes = parser.get<int>("scenes"), planes = parser.get<int>("planes");
    const std::vector<double> sigmas = parseList(parser.get<String>("sigmas"));
    const std::vector<double> ratios = parseList(parser.get<String>("ratios"));
    const String csvPath = parser.get<String>("csv"), plotPrefix = parser.get<String>("plot");
    const bool progress = parser.has("progress");
    if (!parser.check() || scenes < 1 || planes < 3)
    {
        parser.printErrors();
        std::fprintf(stderr, "expected --scenes >= 1 and --planes >= 3\n");
        return 2;
    }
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
    std::printf("Error index (20), %d scenes per cell, %d planes x 20 points (the third r times "
                "noisier); mean (median)\n\n", scenes, planes);
    const int nv = (int)(sizeof(kVariants) / sizeof(kVariants[0]));
    const int cells = (int)(sigmas.size() * ratios.size());
    Means means, medians;  // per (sigma, r): [others, noisy plane][variant]
    int done = 0;
    for (double sigma : sigmas)
        for (double ratio : ratios)
        {
            std::vector<std::vector<double> >& mean2 = means[{sigma, ratio}];
            std::vector<std::vector<double> >& median2 = medians[{sigma, ratio}];
            mean2.assign(2, std::vector<double>(nv));
            median2 = mean2;
            std::printf("sigma %.1f, r %g\n\n| variant | planes other than 3 | plane 3 |\n"
                        "|---|---|---|\n", sigma, ratio);
            for (int vi = 0; vi < nv; vi++)
            {
                const Variant& v = kVariants[vi];
                std::vector<double> others, noisy;
                int failed = 0;
                for (int seed = 0; seed < scenes; seed++)
                {
                    multihomography::SyntheticSceneParams sp;
                    sp.numPlanes = planes;
                    sp.sigma = sigma;
                    sp.ratio = ratio;
                    const multihomography::SyntheticScene sc =
                        multihomography::generateSyntheticScene(sp, seed);
                    try
                    {
                        const std::vector<Mat> H = estimate(v, sc);
                        for (int k = 0; k < planes; k++)
                        {
                            const double e = multihomography::homographyErrorIndex(
                                H[k], sc.cleanSrc[k], sc.cleanDst[k]);
                            (k == 2 ? noisy : others).push_back(e);
                            if (csv.is_open())
                                csv << planes << ',' << sigma << ',' << ratio << ',' << v.name
                                    << ',' << seed << ',' << k + 1 << ',' << e << '\n';
                        }
                    }
                    catch (const cv::Exception&)
                    {
                        failed++;
                    }
                }
                mean2[0][vi] = mean(others);
                mean2[1][vi] = mean(noisy);
                median2[0][vi] = median(others);
                median2[1][vi] = median(noisy);
                std::printf("| %s | %.3f (%.3f) | %.3f (%.3f) |%s\n", v.name, mean2[0][vi],
                            median2[0][vi], mean2[1][vi], median2[1][vi],
                            failed ? cv::format(" %d failed", failed).c_str() : "");
                if (progress)
                    std::fprintf(stderr, "\r[%3d%%] sigma %.1f r %g %-20s",
                                 100 * (done * nv + vi + 1) / (cells * nv), sigma, ratio, v.name);
            }
            done++;
            std::printf("\n");
            std::fflush(stdout);
        }
    if (progress)
        std::fprintf(stderr, "\n");
    if (!plotPrefix.empty())
    {
        // Panels read the noisy plane's curves from index 1, the others' from index 0; the
        // paper plots means, the medians show the typical scene.
        for (int which = 0; which < 2; which++)
            for (int useMedian = 0; useMedian < 2; useMedian++)
            {
                Means m, md;
                for (const auto& kv : useMedian ? medians : means)
                    m[kv.first] = {kv.second[which]};
                for (const auto& kv : medians)
                    md[kv.first] = {kv.second[which]};
                drawFigure(plotPrefix + (which ? "_plane3" : "_planes12") +
                               (useMedian ? "_median.png" : ".png"),
                           cv::format("%d planes, %s: %s error index (20) against r", planes,
                                      which ? "the noisy plane 3" : "the other planes",
                                      useMedian ? "median" : "mean"),
                           sigmas, ratios, m, md);
            }
    }
    return 0;
}
