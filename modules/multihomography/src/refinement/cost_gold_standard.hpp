// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The Gold Standard cost of one correspondence: reprojection error with a latent point.

#ifndef OPENCV_MULTIHOMOGRAPHY_COST_GOLD_STANDARD_HPP
#define OPENCV_MULTIHOMOGRAPHY_COST_GOLD_STANDARD_HPP

#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

/** The reprojection error of one correspondence x -> x' with a latent corrected point y in the
first view (the Gold Standard of Hartley & Zisserman, Sect. 4.5): y is mapped exactly by H, and
the residual is the distance of both measurements from their corrected positions,

  r = ( w (x - y),  w' (x' - pi(H y)) ),   r^T r = d(x, y)^2 w^2 + d(x', H y)^2 w'^2,

minimized over y and H jointly. With Gaussian noise of standard deviation sigma in pixels and
w = 1 / (s sigma), w' = 1 / (s' sigma) (s, s' the normalization scales of the points), the sum
over all correspondences is the negative log-likelihood up to a constant: the maximum-likelihood
objective. Points and y normalized, H row-major.

The third coordinate of H y must keep the sign `side` it has at the start: a corrected point
never crosses the line that H maps to infinity (where the residual jumps and its Jacobian
explodes); a step that would cross it cannot be evaluated and is rejected. */
struct GoldStandardCost
{
    enum { kResiduals = 4 };

    GoldStandardCost(const Eigen::Vector2d& x, const Eigen::Vector2d& xp, double w, double wp,
                     double side)
        : x_(x), xp_(xp), w_(w), wp_(wp), side_(side)
    {
    }

    template <typename T>
    bool operator()(const T* H, const T* y, T* r) const
    {
        const T fx = H[0] * y[0] + H[1] * y[1] + H[2];
        const T fy = H[3] * y[0] + H[4] * y[1] + H[5];
        const T fw = H[6] * y[0] + H[7] * y[1] + H[8];
        if (!(fw * side_ > T(0)))
            return false;
        r[0] = (T(x_.x()) - y[0]) * w_;
        r[1] = (T(x_.y()) - y[1]) * w_;
        r[2] = (T(xp_.x()) - fx / fw) * wp_;
        r[3] = (T(xp_.y()) - fy / fw) * wp_;
        return true;
    }

private:
    Eigen::Vector2d x_, xp_;
    double w_, wp_, side_;
};

}}} // namespace cv::multihomography::detail

#endif
