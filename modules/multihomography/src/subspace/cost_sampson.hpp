// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The Sampson error of one correspondence (Hartley & Zisserman, Sect. 4.2.6).

#ifndef OPENCV_MULTIHOMOGRAPHY_COST_SAMPSON_HPP
#define OPENCV_MULTIHOMOGRAPHY_COST_SAMPSON_HPP

#include <Eigen/Core>
#include <cmath>

namespace cv { namespace multihomography { namespace detail {

/** The Sampson error of one correspondence x -> x' under H (Hartley & Zisserman, Sect. 4.2.6):
the first-order distance from the measured (x, x') to the nearest pair that H maps exactly onto
each other. With a = H (x1, x2, 1)^T, the algebraic residual is the first two rows of (11),

  e = ( x2' a3 - a2,  a1 - x1' a3 ),

G = de / d(x1, x2, x1', x2') and C = G diag(s^2, s^2, s'^2, s'^2) G^T, where s, s' are the
normalization scales (pixel noise -> normalized noise) of the two views:

  e^T C^-1 e = r^T r,   r = w L^-1 e,   L L^T = C (2x2 Cholesky),

in pixels^2 (times w^2). Points are normalized, H
row-major. Returns false when C is not positive definite (H maps x to infinity and x' is
degenerate), where the error is undefined. */
struct SampsonCost
{
    enum { kResiduals = 2 };

    SampsonCost(const Eigen::Vector2d& x, const Eigen::Vector2d& xp, double s, double sp,
                double w)
        : x_(x), xp_(xp), s2_(s * s), sp2_(sp * sp), w_(w)
    {
    }

    template <typename T>
    bool operator()(const T* H, T* r) const
    {
        using std::sqrt;
        const double x1 = x_.x(), x2 = x_.y(), y1 = xp_.x(), y2 = xp_.y();
        const T a1 = H[0] * x1 + H[1] * x2 + H[2];
        const T a2 = H[3] * x1 + H[4] * x2 + H[5];
        const T a3 = H[6] * x1 + H[7] * x2 + H[8];
        const T e1 = y2 * a3 - a2;
        const T e2 = a1 - y1 * a3;
        // G = [g11 g12 0 a3; g21 g22 -a3 0]
        const T g11 = y2 * H[6] - H[3], g12 = y2 * H[7] - H[4];
        const T g21 = H[0] - y1 * H[6], g22 = H[1] - y1 * H[7];
        const T c11 = s2_ * (g11 * g11 + g12 * g12) + sp2_ * a3 * a3;
        const T c22 = s2_ * (g21 * g21 + g22 * g22) + sp2_ * a3 * a3;
        const T c12 = s2_ * (g11 * g21 + g12 * g22);
        if (!(c11 > T(0)))
            return false;
        const T l11 = sqrt(c11);
        const T l21 = c12 / l11;
        const T d22 = c22 - l21 * l21;
        if (!(d22 > T(0)))
            return false;
        const T l22 = sqrt(d22);
        r[0] = w_ * e1 / l11;
        r[1] = w_ * (e2 - l21 * (e1 / l11)) / l22;
        return true;
    }

private:
    Eigen::Vector2d x_, xp_;
    double s2_, sp2_, w_;
};

}}} // namespace cv::multihomography::detail

#endif
