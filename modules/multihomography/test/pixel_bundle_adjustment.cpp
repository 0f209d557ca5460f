// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Test-only: the pixel-level bundle adjustment of pixel_bundle_adjustment.hpp.

#include "test_precomp.hpp"
#include "pixel_bundle_adjustment.hpp"
#include "refinement/bundle_adjustment.hpp"

namespace mhtest {

using namespace cv;
using namespace cv::multihomography::detail;

namespace {

Eigen::Matrix2Xd toEigen(const std::vector<Point2d>& p)
{
    Eigen::Matrix2Xd m(2, (Eigen::Index)p.size());
    for (size_t j = 0; j < p.size(); j++)
        m.col((Eigen::Index)j) = Eigen::Vector2d(p[j].x, p[j].y);
    return m;
}

Eigen::Matrix3d toEigen(const Matx33d& H)
{
    Eigen::Matrix3d e;
    for (int i = 0; i < 9; i++)
        e(i / 3, i % 3) = H.val[i];
    return e;
}

// Sum over one plane's points of the symmetric transfer error (pixels^2).
double planeTransferSum(const std::vector<Point2d>& src, const std::vector<Point2d>& dst,
                        const Matx33d& H)
{
    PlanePoints plane;
    plane.src = toEigen(src);
    plane.dst = toEigen(dst);
    const Eigen::Matrix3d He = toEigen(H);
    return addSymmetricTransfer(He, He.inverse(), plane);
}

void checkPlanes(const std::vector<std::vector<Point2d> >& src,
                 const std::vector<std::vector<Point2d> >& dst, size_t minPoints)
{
    CV_Assert(!src.empty() && src.size() == dst.size());
    for (size_t k = 0; k < src.size(); k++)
        CV_Assert(src[k].size() == dst[k].size() && src[k].size() >= minPoints);
}

} // namespace

double symmetricTransferCost(const std::vector<std::vector<Point2d> >& src,
                             const std::vector<std::vector<Point2d> >& dst,
                             const std::vector<Matx33d>& homographies,
                             const std::vector<double>& sigmas)
{
    checkPlanes(src, dst, 0);
    CV_Assert(homographies.size() == src.size());
    CV_Assert(sigmas.empty() || sigmas.size() == src.size());
    double cost = 0;
    for (size_t k = 0; k < src.size(); k++)
    {
        const double w = sigmas.empty() ? 1.0 : 1.0 / (sigmas[k] * sigmas[k]);
        cost += w * planeTransferSum(src[k], dst[k], homographies[k]);
    }
    return cost;
}

std::vector<double> dltSigmas(const std::vector<std::vector<Point2d> >& src,
                              const std::vector<std::vector<Point2d> >& dst,
                              const std::vector<Matx33d>& homographies)
{
    checkPlanes(src, dst, 5);
    CV_Assert(homographies.size() == src.size());
    std::vector<double> sigmas(src.size());
    for (size_t k = 0; k < src.size(); k++)
        sigmas[k] = std::sqrt(planeTransferSum(src[k], dst[k], homographies[k]) /
                              (2.0 * ((double)src[k].size() - 4)));
    return sigmas;
}

BundleAdjustmentResult bundleAdjustHomographies(const std::vector<std::vector<Point2d> >& src,
                                                const std::vector<std::vector<Point2d> >& dst,
                                                const Matx33d& A, const Vec3d& t,
                                                const std::vector<Vec3d>& v,
                                                const std::vector<double>& sigmas)
{
    checkPlanes(src, dst, 1);
    const size_t n = src.size();
    CV_Assert(v.size() == n && (sigmas.empty() || sigmas.size() == n));
    std::vector<PlanePoints> pixels(n);
    for (size_t k = 0; k < n; k++)
    {
        pixels[k].src = toEigen(src[k]);
        pixels[k].dst = toEigen(dst[k]);
    }
    Frame f;
    CV_Assert(jointNormalization(pixels, f.T, f.Tp));
    // In the frame H~ = T' H T^-1, i.e. A~ = T' A T^-1, t~ = T' t, v~ = T^-T v.
    const Eigen::Matrix3d Tinv = f.T.inverse(), Tpinv = f.Tp.inverse();
    MotionModel start;
    start.A = f.Tp * toEigen(A) * Tinv;
    start.t = f.Tp * Eigen::Vector3d(t[0], t[1], t[2]);
    for (size_t k = 0; k < n; k++)
        start.v.push_back(Tinv.transpose() * Eigen::Vector3d(v[k][0], v[k][1], v[k][2]));

    RefinementOptions options;
    options.sigmas = sigmas;
    const RefinementResult r = refineMotion(normalizePlanes(pixels, f.T, f.Tp), f, start,
                                            options);
    BundleAdjustmentResult result;
    result.initialCost = r.initialCost;
    result.finalCost = r.finalCost;
    result.iterations = r.iterations;
    result.converged = r.converged;
    for (size_t k = 0; k < n; k++)
    {
        const Vector9d h = vecRowMajor(Tpinv * r.model.homography((int)k) * f.T).normalized();
        const Eigen::Matrix3d H = unvecRowMajor(h / findHomographyScale(h));
        Matx33d Hc;
        for (int i = 0; i < 9; i++)
            Hc.val[i] = H(i / 3, i % 3);
        result.homographies.push_back(Hc);
    }
    return result;
}

} // namespace mhtest
