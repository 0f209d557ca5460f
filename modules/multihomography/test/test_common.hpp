// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Small helpers shared by the test files.

#ifndef MULTIHOMOGRAPHY_TEST_COMMON_HPP
#define MULTIHOMOGRAPHY_TEST_COMMON_HPP

#include <opencv2/core.hpp>
#include <opencv2/multihomography/synthetic.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace mhtest {

using namespace cv;

//! Same size, type and bytes.
//! The upper median (element size / 2 in order) of a non-empty sample.
inline double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

inline bool bitIdentical(const Mat& a, const Mat& b)
{
    if (a.size != b.size || a.type() != b.type())
        return false;
    const Mat ac = a.isContinuous() ? a : a.clone(), bc = b.isContinuous() ? b : b.clone();
    return a.empty() || std::memcmp(ac.data, bc.data, a.total() * a.elemSize()) == 0;
}

inline bool bitIdentical(const std::vector<Mat>& a, const std::vector<Mat>& b)
{
    if (a.size() != b.size())
        return false;
    for (size_t i = 0; i < a.size(); i++)
        if (!bitIdentical(a[i], b[i]))
            return false;
    return true;
}

inline Point2d transfer(const Matx33d& H, const Point2d& x)
{
    const Vec3d y = H * Vec3d(x.x, x.y, 1);
    return Point2d(y[0] / y[2], y[1] / y[2]);
}

inline Point2d pointAt(const Mat& pts, int j)
{
    return Point2d(pts.at<double>(j, 0), pts.at<double>(j, 1));
}

//! Independent RMS symmetric transfer error over all (inlier) points of all planes.
inline double rmsSymmetricTransfer(const std::vector<Mat>& src, const std::vector<Mat>& dst,
                            const std::vector<Mat>& H, const std::vector<Mat>& masks = {})
{
    double sum = 0;
    int count = 0;
    for (size_t k = 0; k < H.size(); k++)
    {
        const Matx33d h(H[k]), hi = h.inv();
        for (int j = 0; j < src[k].rows; j++)
        {
            if (!masks.empty() && !masks[k].at<uchar>(j))
                continue;
            const Point2d x = pointAt(src[k], j), xp = pointAt(dst[k], j);
            const Point2d a = transfer(h, x) - xp, b = transfer(hi, xp) - x;
            sum += a.dot(a) + b.dot(b);
            count += 2;
        }
    }
    return std::sqrt(sum / count);
}

//! generateSyntheticScene(sp, seed + 1000 k) for the first k = 0, 1, ..., 20 whose geometry the
//! generator accepts (it rejects a few).
inline multihomography::SyntheticScene sceneWithRetries(
    const multihomography::SyntheticSceneParams& sp, int seed)
{
    for (int attempt = 0;; attempt++)
    {
        try
        {
            return multihomography::generateSyntheticScene(sp, seed + 1000 * attempt);
        }
        catch (const cv::Exception&)
        {
            if (attempt == 20)
                throw;
        }
    }
}

} // namespace mhtest

#endif
