// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Sect. 5.1.2's scenes: Merton College I's corners "purified" onto their planes, then fresh
// noise per trial; shared by samples/cpp/accuracy_table and the module's accuracy tests.

#ifndef OPENCV_MULTIHOMOGRAPHY_MERTON_SCENE_HPP
#define OPENCV_MULTIHOMOGRAPHY_MERTON_SCENE_HPP

#include "opencv2/multihomography/opencv_compat.hpp"
#include <opencv2/core.hpp>
#include <opencv2/multihomography/synthetic.hpp>

#include <string>

namespace multihomography_perf {

using cv::multihomography::SyntheticScene;

// The measured corners of each plane of `file` (samples/data/merton1/merton1.yml: P1, P2,
// numPlanes, src_k, dst_k, plane_k, H_k) triangulated with the true cameras, projected
// orthogonally onto the plane's least-squares fit and reprojected by both cameras. They then
// satisfy the file's true homographies exactly (checked to 1e-6 px; cv::Exception otherwise).
// Fills cleanSrc, cleanDst, homographies, P1, P2 and the canonical form H_k ~ A + t v_k^T:
// t = P2 C1 (unit norm), A = H_1 (v_1 = 0), and for each plane the scale lambda_k that makes
// lambda_k H_k - A a multiple of t in every column, v_k = (lambda_k H_k - A)^T t.
inline SyntheticScene purifiedMerton(const std::string& file)
{
    using namespace cv;
    FileStorage fs(file, FileStorage::READ);
    if (!fs.isOpened())
        CV_Error(Error::StsError, "cannot read " + file);
    Mat P1, P2;
    fs["P1"] >> P1;
    fs["P2"] >> P2;
    const int n = (int)fs["numPlanes"];
    if (P1.size() != Size(4, 3) || P2.size() != Size(4, 3) || n < 3)
        CV_Error(Error::StsBadArg, file + ": expected P1, P2 (3x4) and numPlanes >= 3");
    SyntheticScene clean;
    for (int k = 1; k <= n; k++)
    {
        Mat src, dst, plane, H;
        fs["src_" + std::to_string(k)] >> src;
        fs["dst_" + std::to_string(k)] >> dst;
        fs["plane_" + std::to_string(k)] >> plane;
        fs["H_" + std::to_string(k)] >> H;
        Mat X;
        triangulatePoints(P1, P2, src.t(), dst.t(), X);
        const Vec3d normal(plane.ptr<double>());
        const double d = plane.at<double>(3);
        Mat x1(src.rows, 2, CV_64F), x2(src.rows, 2, CV_64F);
        for (int j = 0; j < src.rows; j++)
        {
            Vec3d Xj(X.at<double>(0, j), X.at<double>(1, j), X.at<double>(2, j));
            Xj *= 1.0 / X.at<double>(3, j);
            Xj -= (normal.dot(Xj) + d) * normal;
            const Vec4d Xh(Xj[0], Xj[1], Xj[2], 1);
            const Mat a = P1 * Mat(Xh), b = P2 * Mat(Xh);
            x1.at<double>(j, 0) = a.at<double>(0) / a.at<double>(2);
            x1.at<double>(j, 1) = a.at<double>(1) / a.at<double>(2);
            x2.at<double>(j, 0) = b.at<double>(0) / b.at<double>(2);
            x2.at<double>(j, 1) = b.at<double>(1) / b.at<double>(2);
        }
        Mat mapped;
        perspectiveTransform(x1.reshape(2), mapped, H);
        const double off = norm(mapped.reshape(1), x2, NORM_INF);
        if (!(off < 1e-6))
            CV_Error(Error::StsError, cv::format("%s: the purified points of plane %d are %g px "
                                                 "off its true homography", file.c_str(), k, off));
        clean.cleanSrc.push_back(x1);
        clean.cleanDst.push_back(x2);
        clean.homographies.push_back(H);
    }
    clean.P1 = P1;
    clean.P2 = P2;
    Mat C1;
    SVD::solveZ(P1, C1);
    const Matx31d t(normalize(Vec3d(Mat(P2 * C1))).val);
    const Matx33d tx(0, -t(2), t(1), t(2), 0, -t(0), -t(1), t(0), 0);
    const Matx33d A(clean.homographies[0]);
    for (const Mat& Hk : clean.homographies)
    {
        const Matx33d H(Hk), a = tx * A, b = tx * H;
        const double lambda = a.dot(b) / b.dot(b);
        clean.v.push_back(Mat((lambda * H - A).t() * t));
    }
    clean.A = Mat(A);
    clean.t = Mat(t);
    return clean;
}

// One trial: Gaussian noise of sigma px added to both views of every plane, ratio * sigma on
// plane `noisy` (0-based), from a generator seeded by `seed`.
inline SyntheticScene noisyTrial(const SyntheticScene& clean, double sigma, double ratio,
                                 int noisy, int seed)
{
    using namespace cv;
    SyntheticScene sc = clean;
    RNG rng((uint64)seed + 1);
    sc.srcPoints.clear();
    sc.dstPoints.clear();
    for (size_t k = 0; k < clean.cleanSrc.size(); k++)
    {
        const double sk = sigma * ((int)k == noisy ? ratio : 1.0);
        Mat a = clean.cleanSrc[k].clone(), b = clean.cleanDst[k].clone(), na(a.size(), CV_64F),
            nb(b.size(), CV_64F);
        rng.fill(na, RNG::NORMAL, 0, sk);
        rng.fill(nb, RNG::NORMAL, 0, sk);
        sc.srcPoints.push_back(a + na);
        sc.dstPoints.push_back(b + nb);
    }
    return sc;
}

} // namespace multihomography_perf

#endif
