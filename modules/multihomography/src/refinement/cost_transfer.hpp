// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The symmetric transfer cost of one correspondence, the term of Chen & Suter 2009, (17)/(18).

#ifndef OPENCV_MULTIHOMOGRAPHY_COST_TRANSFER_HPP
#define OPENCV_MULTIHOMOGRAPHY_COST_TRANSFER_HPP

#include <Eigen/Core>

namespace cv { namespace multihomography { namespace detail {

/** The symmetric transfer error of one correspondence x -> x', the term of (17)/(18):

  r = ( w' (x' - pi(H x)),  w (x - pi(H^-1 x')) ),
  r^T r = d(x', H x)^2 w'^2 + d(x, H^-1 x')^2 w^2,

with pi the dehomogenization. The points are in normalized coordinates; the caller chooses
w' = 1 / (s' sigma) and w = 1 / (s sigma) (s, s' the normalization scales of the two views), so
that r^T r is the pixel term divided by sigma^2. H^-1 x' is computed as adj(H) x' (the same
point, polynomial in H). H is row-major. */
struct SymmetricTransferCost
{
    enum { kResiduals = 4 };

    SymmetricTransferCost(const Eigen::Vector2d& x, const Eigen::Vector2d& xp, double w,
                          double wp)
        : x_(x), xp_(xp), w_(w), wp_(wp)
    {
    }

    template <typename T>
    bool operator()(const T* H, T* r) const
    {
        const T fx = H[0] * x_.x() + H[1] * x_.y() + H[2];
        const T fy = H[3] * x_.x() + H[4] * x_.y() + H[5];
        const T fw = H[6] * x_.x() + H[7] * x_.y() + H[8];
        r[0] = (T(xp_.x()) - fx / fw) * wp_;
        r[1] = (T(xp_.y()) - fy / fw) * wp_;

        T adj[9];
        adj[0] = H[4] * H[8] - H[5] * H[7];
        adj[1] = H[2] * H[7] - H[1] * H[8];
        adj[2] = H[1] * H[5] - H[2] * H[4];
        adj[3] = H[5] * H[6] - H[3] * H[8];
        adj[4] = H[0] * H[8] - H[2] * H[6];
        adj[5] = H[2] * H[3] - H[0] * H[5];
        adj[6] = H[3] * H[7] - H[4] * H[6];
        adj[7] = H[1] * H[6] - H[0] * H[7];
        adj[8] = H[0] * H[4] - H[1] * H[3];
        const T bx = adj[0] * xp_.x() + adj[1] * xp_.y() + adj[2];
        const T by = adj[3] * xp_.x() + adj[4] * xp_.y() + adj[5];
        const T bw = adj[6] * xp_.x() + adj[7] * xp_.y() + adj[8];
        r[2] = (T(x_.x()) - bx / bw) * w_;
        r[3] = (T(x_.y()) - by / bw) * w_;
        return true;
    }

private:
    Eigen::Vector2d x_, xp_;
    double w_, wp_;
};

}}} // namespace cv::multihomography::detail

#endif
