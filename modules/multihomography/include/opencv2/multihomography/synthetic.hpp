// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The synthetic scenes of Chen & Suter 2009, Sect. 5.1.1 (public, for tests, benchmarks and
// samples).

#ifndef OPENCV_MULTIHOMOGRAPHY_SYNTHETIC_HPP
#define OPENCV_MULTIHOMOGRAPHY_SYNTHETIC_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace multihomography {

//! @addtogroup multihomography
//! @{

/** @brief Parameters of cv::multihomography::generateSyntheticScene.

The defaults are the 3-plane setting of Sect. 5.1.1 of @cite ChenSuter2009 with
\f$\sigma = 1\f$ and \f$r = 1\f$.

@sa generateSyntheticScene
*/
struct CV_EXPORTS_W_SIMPLE SyntheticSceneParams
{
    CV_WRAP SyntheticSceneParams();

    //! Number of planes, >= 1 (3 by default).
    CV_PROP_RW int numPlanes;
    //! Visible points drawn on every plane, >= 4 (20 by default).
    CV_PROP_RW int pointsPerPlane;
    //! Standard deviation (pixels) of the zero-mean i.i.d. Gaussian noise added to both
    //! coordinates of every point in both views (1 by default), >= 0.
    CV_PROP_RW double sigma;
    //! Noise multiplier \f$r\f$ of the plane `noisyPlane`, whose noise has standard deviation
    //! \f$r\sigma\f$ (1 by default), >= 0.
    CV_PROP_RW double ratio;
    //! 0-based index of the plane with the stronger noise (2, the paper's "third plane", by
    //! default); -1 for none. Must be < numPlanes.
    CV_PROP_RW int noisyPlane;
    //! The noise-free image points of both views are scaled by one common factor so that all of
    //! them lie in (-imageHalfSize, imageHalfSize) in both coordinates (256 by default), > 0.
    CV_PROP_RW double imageHalfSize;
    //! When true (the default, the paper's setting), a point is kept only where no other plane's
    //! segment hides it from either camera. When false the segments are transparent: every
    //! point is kept, the planes may overlap in the images, and any number of planes can be
    //! drawn (the hidden-plane redraws of generateSyntheticScene give up beyond about 6 planes).
    CV_PROP_RW bool occlusion;
};

/** @brief A synthetic two-view scene of several planes, with ground truth.

Image coordinates are centered (the principal point is the origin) and in pixels. Each plane's
point sets are Nx2 CV_64F Mats (row j of srcPoints[k] corresponds to row j of dstPoints[k]).
All matrices are CV_64F.

@sa generateSyntheticScene
*/
struct CV_EXPORTS_W_SIMPLE SyntheticScene
{
    CV_WRAP SyntheticScene();

    //! Noisy points of each plane in the first view (Nx2).
    CV_PROP_RW std::vector<Mat> srcPoints;
    //! Noisy points of each plane in the second view (Nx2).
    CV_PROP_RW std::vector<Mat> dstPoints;
    //! Noise-free points of each plane in the first view (Nx2).
    CV_PROP_RW std::vector<Mat> cleanSrc;
    //! Noise-free points of each plane in the second view (Nx2).
    CV_PROP_RW std::vector<Mat> cleanDst;
    //! True homography of each plane (3x3), \f$x' \sim \mathcal{H}_k x\f$, scaled so that
    //! \f$h_{33} = 1\f$.
    CV_PROP_RW std::vector<Mat> homographies;
    //! Canonical factor \f$A = K R_2 R_1^T K^{-1}\f$ (3x3) of (1):
    //! \f$\mathcal{H}_k \propto A + t v_k^T\f$.
    CV_PROP_RW Mat A;
    //! Translation direction in image-2 pixel coordinates (3x1, unit norm): the epipole in the
    //! second view, \f$t \propto P_2 C_1\f$ with the same sign.
    CV_PROP_RW Mat t;
    //! Canonical plane vectors \f$v_k\f$ (3x1 each) with \f$\mathcal{H}_k \propto A + t v_k^T\f$
    //! exactly (the proportionality factor is \f$1/h_{33}\f$ of \f$A + t v_k^T\f$).
    CV_PROP_RW std::vector<Mat> v;
    //! First camera (3x4, pixel units): \f$P_1 = K R_1 [I \,|\, -C_1]\f$, \f$K = diag(s, s, 1)\f$.
    CV_PROP_RW Mat P1;
    //! Second camera (3x4, pixel units): \f$P_2 = K R_2 [I \,|\, -C_2]\f$.
    CV_PROP_RW Mat P2;
    //! Standard deviation (pixels) of the noise actually added to each plane
    //! (\f$\sigma\f$, or \f$r\sigma\f$ on the noisy plane).
    CV_PROP_RW std::vector<double> sigmas;
};

/** @brief Generates the synthetic scene of Sect. 5.1.1 of @cite ChenSuter2009.

World frame: both cameras lie on the plane z = 0, the first at \f$(x, y, 0)\f$ with
\f$x, y \sim U(0, 3)\f$, the second at \f$(-x, -y, 0)\f$ perturbed by \f$U(-0.3, 0.3)\f$ in x
and y. Both optical axes pass through (0, 0, 40), with a random roll \f$U(-\pi, \pi)\f$ about the
axis; the focal length is 1 (image plane at unit distance). Plane k passes through
\f$(0, 0, \delta_k)\f$, \f$\delta_k \sim U(35, 45)\f$, at an angle of U(45, 80) degrees between
the z-axis and the plane (its normal is tilted from the z-axis by 90 degrees minus that angle,
towards a random azimuth \f$U(0, 2\pi)\f$). Its points have \f$x, y \sim U(-10, 10)\f$ and z on
the plane; a point is kept only when no other plane's segment (the part of that plane with
\f$x, y \in [-10, 10]\f$) lies between it and either camera center, until pointsPerPlane points
are kept (with SyntheticSceneParams::occlusion false, every drawn point is kept). The segments
often hide a plane completely (for 3 planes, in about 40% of the
configurations): when fewer than pointsPerPlane visible points of a plane are found in
1000 pointsPerPlane draws, all the planes are drawn again (the cameras are kept), up to 200
times; then cv::Exception is raised (e.g. for too many planes).

The noise-free image points of both views are then scaled by one common factor s so that they all
lie in (-imageHalfSize, imageHalfSize) (the largest absolute coordinate is
imageHalfSize \f$(1 - 10^{-12})\f$), i.e. \f$K = diag(s, s, 1)\f$ for both cameras, and the true
homography of the plane \f$n^T X = c\f$ is computed analytically:
\f[ \mathcal{H} = K R_2 \left(I + \frac{(C_1 - C_2) n^T}{c - n^T C_1}\right) R_1^T K^{-1},
\qquad x \sim K R (X - C). \f]
Finally Gaussian noise (\f$\sigma\f$, or \f$r\sigma\f$ on noisyPlane) is added to both coordinates
of both views.

@param params See SyntheticSceneParams; invalid values raise cv::Exception naming the field.
@param seed Seed of the scene's own random generator (std::mt19937_64; no global state): the same
seed and parameters give bit-identical scenes. The noise is drawn after the geometry and its
standard normal samples do not depend on sigma, ratio or noisyPlane, so these change only the
noise magnitudes of a scene, not its geometry or noise pattern.
@return The scene, with its ground truth.

@sa homographyErrorIndex
*/
CV_EXPORTS_W SyntheticScene generateSyntheticScene(const SyntheticSceneParams& params, int seed);

/** @brief The error index (20) of @cite ChenSuter2009: the RMS symmetric transfer error of a
homography on noise-free correspondences,
\f[ \sqrt{\frac{\sum_{i=1}^{p} d(\bar{x}'_i, \hat{\mathcal{H}} \bar{x}_i)^2
      + d(\bar{x}_i, \hat{\mathcal{H}}^{-1} \bar{x}'_i)^2}{2p}} . \f]

@param H Estimated homography, 3x3 CV_32F or CV_64F, finite and invertible.
@param cleanSrc Noise-free points of the first view: Nx2 or Nx1x2 CV_32F/CV_64F Mat, or a
std::vector<Point2f> / std::vector<Point2d>, N >= 1, finite.
@param cleanDst The corresponding noise-free points of the second view, same count.
@return The index in pixels (+inf when H maps a point to infinity).
*/
CV_EXPORTS_W double homographyErrorIndex(InputArray H, InputArray cleanSrc,
                                         InputArray cleanDst);

//! @}

} // namespace multihomography
} // namespace cv

#endif // OPENCV_MULTIHOMOGRAPHY_SYNTHETIC_HPP
