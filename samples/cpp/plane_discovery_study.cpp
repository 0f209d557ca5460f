// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// cv::findMultipleHomographies on the 17 AdelaideRMF homography scenes (Wong et al., ICCV 2011;
// samples/data/adelaidermf): misclassification error against the labels (Hungarian matching,
// outliers their own class; cv::labelMisclassification) and time per scene, per scene and as
// mean and median. Several thresholds may be given: then a summary row per threshold, and the
// leave-one-scene-out figure (each scene scored at the threshold that is best on the other 16),
// so that choosing the threshold on the data is not mistaken for performance. --oracle scores a
// labelling that knows the planes: what the labels allow a labelling by transfer distance.
//
//   plane_discovery_study [--data=samples/data] [--scenes=neem,...] [--threshold=6[,3,...]]
//                         [--refine=bundle|subspace|ml|dlt] [--proposals=1500]
//                         [--min-inliers=15] [--spatial=0.5] [--seeds=1] [--csv=FILE]
//                         [--confusion] [--oracle=4,6,8,10]

#include "sample_common.hpp"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace {

using namespace sample;

const char* const kKeys =
    "{help h       |          | print this message }"
    "{data         |          | the samples/data folder (found automatically by default) }"
    "{scenes       |          | comma-separated AdelaideRMF scenes (default: all 17) }"
    "{threshold    |          | inlier threshold(s) in pixels, comma-separated (default: the "
    "params' default) }"
    "{refine       | bundle   | final estimator: bundle, subspace, ml or dlt (no joint step) }"
    "{proposals    |          | 4-point proposals per scene (default: the params' default) }"
    "{min-inliers  |          | fewest points per plane (default: the params' default) }"
    "{spatial      |          | weight of the neighbourhood term (default: the params') }"
    "{seeds        | 1        | runs per scene with seeds 0..seeds-1 (figures are their mean) }"
    "{csv          |          | write scene,threshold,seed,planes,found,error,ms rows here }"
    "{confusion    |          | print each scene's table of true label x found label }"
    "{oracle       |          | thresholds (px, comma-separated) of the oracle labelling: each "
    "match to the nearest of the labelled planes' least-squares homographies within them }";

struct Scene
{
    std::string name;
    Mat src, dst, labels;
    int planes;
};

struct Run
{
    double error = 0, ms = 0, found = 0;
    double outliersKept = 0, inliersLost = 0;  // labelled outliers put on a plane, and back
};

//! Rows: the labelled outliers (0) and planes; columns: found outliers (-1) and planes.
void printConfusion(const Scene& sc, const Mat& labels, int found)
{
    std::vector<std::vector<int> > table(sc.planes + 1, std::vector<int>(found + 1, 0));
    for (int j = 0; j < labels.rows; j++)
        table[sc.labels.at<int>(j)][labels.at<int>(j) + 1]++;
    std::cout << sc.name << ": true \\ found  out";
    for (int k = 0; k < found; k++)
        std::cout << std::setw(5) << k;
    std::cout << "\n";
    for (int r = 0; r <= sc.planes; r++)
    {
        std::cout << std::setw(int(sc.name.size()) + 14) << (r == 0 ? std::string("out")
                                                                   : std::to_string(r));
        for (int v : table[r])
            std::cout << std::setw(5) << v;
        std::cout << "\n";
    }
}

//! The oracle labelling at `threshold`: each match to the labelled plane whose least-squares
//! homography (findHomography, method 0, on its labelled matches) gives it the least symmetric
//! transfer distance sqrt((d(x', Hx)^2 + d(x, H^-1 x')^2) / 2), an outlier beyond `threshold`.
Mat oracleLabels(const Scene& sc, double threshold)
{
    Mat labels(sc.labels.rows, 1, CV_32S, cv::Scalar(-1));
    std::vector<double> best(sc.labels.rows, threshold * threshold);
    for (int k = 1; k <= sc.planes; k++)
    {
        Mat a, b;
        for (int j = 0; j < sc.labels.rows; j++)
            if (sc.labels.at<int>(j) == k)
            {
                a.push_back(sc.src.row(j));
                b.push_back(sc.dst.row(j));
            }
        const std::vector<double> e =
            squaredTransferErrors(cv::findHomography(a, b, 0), sc.src, sc.dst);
        for (int j = 0; j < sc.labels.rows; j++)
            if (e[j] < best[j])
            {
                best[j] = e[j];
                labels.at<int>(j) = k - 1;
            }
    }
    return labels;
}

} // namespace

int main(int argc, char** argv)
{
    cv::CommandLineParser parser(argc, argv, kKeys);
    parser.about("cv::findMultipleHomographies on AdelaideRMF: misclassification and time.");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const std::string dataArg = parser.get<std::string>("data");
    const std::string scenesArg = parser.get<std::string>("scenes");
    const std::string thresholdArg = parser.get<std::string>("threshold");
    const std::string refineArg = parser.get<std::string>("refine");
    cv::MultipleHomographiesParams params;
    if (!thresholdArg.empty())
        params.threshold = -1;  // parsed below, as a list
    if (parser.has("proposals"))
        params.proposals = parser.get<int>("proposals");
    if (parser.has("min-inliers"))
        params.minInliers = parser.get<int>("min-inliers");
    if (parser.has("spatial"))
        params.spatialWeight = parser.get<double>("spatial");
    const int proposals = params.proposals, minInliers = params.minInliers;
    const double spatial = params.spatialWeight;
    const int seeds = parser.get<int>("seeds");
    const std::string csvPath = parser.get<std::string>("csv");
    const bool confusion = parser.has("confusion");
    const std::string oracleArg = parser.get<std::string>("oracle");
    if (!parser.check())
    {
        parser.printErrors();
        return 2;
    }
    try
    {
        if (seeds < 1)
            throw std::runtime_error("--seeds must be at least 1");
        std::vector<double> thresholds;
        for (const std::string& t : splitList(thresholdArg))
            thresholds.push_back(std::stod(t));
        if (thresholdArg.empty())
            thresholds.push_back(params.threshold);
        if (thresholds.empty())
            throw std::runtime_error("--threshold: expected at least one value");
        const fs::path data = dataArg.empty() ? findDataFolder(argv[0]) : fs::path(dataArg);
        std::vector<Scene> scenes;
        const std::vector<std::string> wanted = splitList(scenesArg);
        for (const fs::path& f : sceneFiles(data))
        {
            const std::string name = f.stem().string();
            if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), name) == wanted.end())
                continue;
            const cv::FileStorage store = openStorage(f);
            scenes.push_back(Scene{name, readMat(store, "src", CV_64F, 2, f),
                                   readMat(store, "dst", CV_64F, 2, f),
                                   readMat(store, "labels", CV_32S, 1, f),
                                   int(store["numPlanes"])});
        }
        if (scenes.empty())
            throw std::runtime_error("no AdelaideRMF scene selected in " + data.string());
        std::ofstream csv;
        if (!csvPath.empty())
        {
            csv.open(csvPath);
            if (!csv)
                throw std::runtime_error("cannot write " + csvPath);
            csv << "scene,threshold,seed,planes,found,error,ms\n";
        }

        params.refineMethod = refineMethodNamed(refineArg);
        // runs[t][s]: scene s at threshold t, averaged over the seeds.
        std::vector<std::vector<Run> > runs(thresholds.size(), std::vector<Run>(scenes.size()));
        for (size_t t = 0; t < thresholds.size(); t++)
        {
            params.threshold = thresholds[t];
            for (size_t s = 0; s < scenes.size(); s++)
                for (int seed = 0; seed < seeds; seed++)
                {
                    params.seed = seed;
                    std::vector<Mat> H;
                    Mat labels;
                    const auto t0 = std::chrono::steady_clock::now();
                    const int found = cv::findMultipleHomographies(scenes[s].src, scenes[s].dst,
                                                                   H, labels, params);
                    const double ms = std::chrono::duration<double, std::milli>(
                                          std::chrono::steady_clock::now() - t0).count();
                    const double err = cv::labelMisclassification(labels, scenes[s].labels);
                    Run& r = runs[t][s];
                    r.error += err / seeds;
                    r.ms += ms / seeds;
                    r.found += double(found) / seeds;
                    for (int j = 0; j < labels.rows; j++)
                    {
                        const bool trueOutlier = scenes[s].labels.at<int>(j) == 0;
                        const bool outlier = labels.at<int>(j) < 0;
                        r.outliersKept += double(trueOutlier && !outlier) / seeds;
                        r.inliersLost += double(!trueOutlier && outlier) / seeds;
                    }
                    if (confusion && t == 0 && seed == 0)
                        printConfusion(scenes[s], labels, found);
                    if (csv)
                        csv << scenes[s].name << ',' << thresholds[t] << ',' << seed << ','
                            << scenes[s].planes << ',' << found << ',' << err << ',' << ms
                            << '\n';
                }
        }

        std::cout << std::fixed << "# cv::findMultipleHomographies on AdelaideRMF ("
                  << scenes.size() << " scenes, refine " << lower(refineArg) << ", "
                  << proposals << " proposals, min inliers " << minInliers << ", spatial weight "
                  << std::setprecision(2) << spatial << ", " << seeds
                  << " seed(s))\n\n| scene | points | outliers | planes | found | "
                     "misclassification % | outliers on a plane | inliers as outliers | ms |\n"
                     "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        const std::vector<Run>& first = runs[0];
        for (size_t s = 0; s < scenes.size(); s++)
        {
            const int outliers = cv::countNonZero(scenes[s].labels == 0);
            std::cout << "| " << scenes[s].name << " | " << scenes[s].src.rows << " | "
                      << outliers << " | " << scenes[s].planes << " | "
                      << std::setprecision(seeds > 1 ? 1 : 0) << first[s].found << " | "
                      << std::setprecision(2) << 100 * first[s].error << " | "
                      << std::setprecision(seeds > 1 ? 1 : 0) << first[s].outliersKept << " | "
                      << first[s].inliersLost << " | " << std::setprecision(0) << first[s].ms
                      << " |\n";
        }
        std::cout << "\n| threshold px | mean % | median % | max % | mean ms |\n"
                     "|---:|---:|---:|---:|---:|\n";
        std::vector<double> meanAt(thresholds.size());
        for (size_t t = 0; t < thresholds.size(); t++)
        {
            std::vector<double> e, ms;
            for (const Run& r : runs[t])
            {
                e.push_back(100 * r.error);
                ms.push_back(r.ms);
            }
            meanAt[t] = mean(e);
            std::cout << "| " << std::setprecision(2) << thresholds[t] << " | " << mean(e)
                      << " | " << median(e) << " | " << *std::max_element(e.begin(), e.end())
                      << " | " << std::setprecision(0) << mean(ms) << " |\n";
        }
        if (thresholds.size() > 1 && scenes.size() > 1)
        {
            // Each scene at the threshold with the lowest mean error over the other scenes.
            std::vector<double> loo;
            for (size_t s = 0; s < scenes.size(); s++)
            {
                size_t best = 0;
                double bestMean = 1e300;
                for (size_t t = 0; t < thresholds.size(); t++)
                {
                    double sum = 0;
                    for (size_t o = 0; o < scenes.size(); o++)
                        if (o != s)
                            sum += runs[t][o].error;
                    if (sum < bestMean)
                    {
                        bestMean = sum;
                        best = t;
                    }
                }
                loo.push_back(100 * runs[best][s].error);
            }
            std::cout << "\nleave-one-scene-out threshold choice: mean " << std::setprecision(2)
                      << mean(loo) << " %, median " << median(loo) << " %\n";
        }
        if (!oracleArg.empty())
        {
            std::cout << "\n| oracle threshold px | mean % | median % | max % |\n"
                         "|---:|---:|---:|---:|\n";
            for (const std::string& t : splitList(oracleArg))
            {
                std::vector<double> e;
                for (const Scene& sc : scenes)
                    e.push_back(100 * cv::labelMisclassification(oracleLabels(sc, std::stod(t)),
                                                                 sc.labels));
                std::cout << "| " << std::setprecision(2) << std::stod(t) << " | " << mean(e)
                          << " | " << median(e) << " | " << *std::max_element(e.begin(), e.end())
                          << " |\n";
            }
        }
    }
    catch (const std::exception& e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
