// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Hartley's normalization (Chen & Suter 2009, (13)), frames and the change of a homography's
// frame.

#include "precomp.hpp"
#include "subspace/normalization.hpp"

namespace cv { namespace multihomography { namespace detail {

bool normalizingTransform(const std::vector<const Eigen::Matrix2Xd*>& points, Eigen::Matrix3d& T)
{
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    Eigen::Index count = 0;
    for (const Eigen::Matrix2Xd* p : points)
    {
        centroid += p->rowwise().sum();
        count += p->cols();
    }
    if (count == 0)
        return false;
    centroid /= (double)count;
    double meanDistance = 0;
    for (const Eigen::Matrix2Xd* p : points)
        meanDistance += (p->colwise() - centroid).colwise().norm().sum();
    meanDistance /= (double)count;
    if (!(meanDistance > 0) || !std::isfinite(meanDistance))
        return false;
    const double s = std::sqrt(2.0) / meanDistance;
    T << s, 0, -s * centroid.x(),
         0, s, -s * centroid.y(),
         0, 0, 1;
    return true;
}

bool jointNormalization(const std::vector<PlanePoints>& planes, Eigen::Matrix3d& T,
                        Eigen::Matrix3d& Tp)
{
    std::vector<const Eigen::Matrix2Xd*> src, dst;
    for (const PlanePoints& p : planes)
    {
        src.push_back(&p.src);
        dst.push_back(&p.dst);
    }
    return normalizingTransform(src, T) && normalizingTransform(dst, Tp);
}

static Eigen::Matrix2Xd applySimilarity(const Eigen::Matrix3d& T, const Eigen::Matrix2Xd& x)
{
    return (T.topLeftCorner<2, 2>() * x).colwise() + T.topRightCorner<2, 1>();
}

std::vector<PlanePoints> normalizePlanes(const std::vector<PlanePoints>& planes,
                                         const Eigen::Matrix3d& T, const Eigen::Matrix3d& Tp)
{
    std::vector<PlanePoints> out(planes.size());
    for (size_t i = 0; i < planes.size(); i++)
    {
        out[i].src = applySimilarity(T, planes[i].src);
        out[i].dst = applySimilarity(Tp, planes[i].dst);
    }
    return out;
}

Frame Frame::pixels()
{
    Frame f;
    f.T.setIdentity();
    f.Tp.setIdentity();
    return f;
}

Matrix9d frameChange(const Frame& from, const Frame& to)
{
    // vec_rowmajor(L X R) = (L kron R^T) vec_rowmajor(X)
    const Eigen::Matrix3d L = to.Tp * from.Tp.inverse();
    const Eigen::Matrix3d R = from.T * to.T.inverse();
    Matrix9d K;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            K.block<3, 3>(3 * a, 3 * b) = L(a, b) * R.transpose();
    return K;
}

}}} // namespace cv::multihomography::detail
