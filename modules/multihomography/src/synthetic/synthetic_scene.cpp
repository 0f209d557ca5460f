// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The synthetic scenes of Chen & Suter 2009, Sect. 5.1.1.

#include "precomp.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace cv {
namespace multihomography {

SyntheticSceneParams::SyntheticSceneParams()
    : numPlanes(3), pointsPerPlane(20), sigma(1.0), ratio(1.0), noisyPlane(2), imageHalfSize(256),
      occlusion(true)
{
}

SyntheticScene::SyntheticScene()
{
}

namespace {

// Geometry of Sect. 5.1.1 of Chen & Suter (2009), in world units.
const double kCameraRange = 3.0;          // camera 1 at (x, y, 0), x, y ~ U(0, 3)
const double kCameraPerturbation = 0.3;   // camera 2 at (-x, -y, 0) + U(-0.3, 0.3) in x and y
const double kFixationDepth = 40.0;       // both optical axes pass through (0, 0, 40)
const double kPlaneDeltaMin = 35.0;       // plane k passes through (0, 0, delta_k)
const double kPlaneDeltaMax = 45.0;
const double kPlaneAngleMinDeg = 45.0;    // angle between the z-axis and the plane
const double kPlaneAngleMaxDeg = 80.0;
const double kSegmentHalfWidth = 10.0;    // points (and segments): x, y in [-10, 10]
// Bounded rejection sampling of the visible points.
const int kDrawsPerPoint = 1000;          // per plane: at most 1000 * pointsPerPlane draws
const int kMaxPlaneConfigurations = 200;  // planes drawn at most this many times

// Deterministic generator, independent of the platform's <random> distributions (whose
// algorithms the standard leaves to the implementation): only std::mt19937_64 is used, whose
// output sequence is fully specified.
class SceneRng
{
public:
    explicit SceneRng(int seed)
        : engine_((std::uint64_t)(std::int64_t)seed), hasSpare_(false), spare_(0.0)
    {
    }

    //! Uniform in [a, b) with 53 random bits.
    double uniform(double a, double b)
    {
        const double u = (double)(engine_() >> 11) * (1.0 / 9007199254740992.0);
        return a + (b - a) * u;
    }

    //! Standard normal (Marsaglia's polar method).
    double gaussian()
    {
        if (hasSpare_)
        {
            hasSpare_ = false;
            return spare_;
        }
        double u, v, s;
        do
        {
            u = uniform(-1.0, 1.0);
            v = uniform(-1.0, 1.0);
            s = u * u + v * v;
        } while (s >= 1.0 || s == 0.0);
        const double f = std::sqrt(-2.0 * std::log(s) / s);
        spare_ = v * f;
        hasSpare_ = true;
        return u * f;
    }

private:
    std::mt19937_64 engine_;
    bool hasSpare_;
    double spare_;
};

struct Plane
{
    Vec3d n;  // unit normal, n_z > 0
    double c; // n^T X = c
};

//! Rotation (world to camera, rows = camera axes) of a camera at C whose optical axis passes
//! through `target`, rolled by `roll` about that axis.
Matx33d lookAtRotation(const Vec3d& C, const Vec3d& target, double roll)
{
    const Vec3d z = normalize(target - C);
    // The axis is within a few degrees of the world z-axis: the world x-axis is never parallel.
    Vec3d x0 = Vec3d(1, 0, 0) - z * z[0];
    x0 = normalize(x0);
    const Vec3d y0 = z.cross(x0);
    const double cr = std::cos(roll), sr = std::sin(roll);
    const Vec3d x = cr * x0 + sr * y0;
    const Vec3d y = -sr * x0 + cr * y0;
    return Matx33d(x[0], x[1], x[2],
                   y[0], y[1], y[2],
                   z[0], z[1], z[2]);
}

//! True when no other plane's segment lies strictly between the camera center C and X.
bool isVisible(const Vec3d& X, int plane, const std::vector<Plane>& planes, const Vec3d& C)
{
    const Vec3d d = X - C;
    for (int m = 0; m < (int)planes.size(); m++)
    {
        if (m == plane)
            continue;
        const double denom = planes[m].n.dot(d);
        if (std::abs(denom) < 1e-12 * norm(d))
            continue; // ray parallel to the plane
        const double s = (planes[m].c - planes[m].n.dot(C)) / denom;
        if (s <= 1e-12 || s >= 1.0 - 1e-12)
            continue; // the intersection is not between the camera and the point
        const Vec3d P = C + s * d;
        if (std::abs(P[0]) <= kSegmentHalfWidth && std::abs(P[1]) <= kSegmentHalfWidth)
            return false;
    }
    return true;
}

//! Image point (focal length 1, principal point at the origin) of X, or false when X is not in
//! front of the camera.
bool projectUnitFocal(const Matx33d& R, const Vec3d& C, const Vec3d& X, Vec2d& x)
{
    const Vec3d u = R * (X - C);
    if (!(u[2] > 0))
        return false;
    x = Vec2d(u[0] / u[2], u[1] / u[2]);
    return true;
}

void checkParams(const SyntheticSceneParams& p)
{
    if (p.numPlanes < 1)
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::numPlanes must be >= 1, "
                                                  "got %d", p.numPlanes));
    if (p.pointsPerPlane < 4)
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::pointsPerPlane must be "
                                                  ">= 4, got %d", p.pointsPerPlane));
    if (p.pointsPerPlane > std::numeric_limits<int>::max() / kDrawsPerPoint)
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::pointsPerPlane is too "
                                                  "large: %d", p.pointsPerPlane));
    if (!(p.sigma >= 0) || !std::isfinite(p.sigma))
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::sigma must be finite and "
                                                  ">= 0, got %g", p.sigma));
    if (!(p.ratio >= 0) || !std::isfinite(p.ratio))
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::ratio must be finite and "
                                                  ">= 0, got %g", p.ratio));
    if (p.noisyPlane < -1 || p.noisyPlane >= p.numPlanes)
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::noisyPlane must be -1 "
                                                  "(none) or in [0, numPlanes = %d), got %d",
                                                  p.numPlanes, p.noisyPlane));
    if (!(p.imageHalfSize > 0) || !std::isfinite(p.imageHalfSize))
        CV_Error(Error::StsOutOfRange, cv::format("SyntheticSceneParams::imageHalfSize must be "
                                                  "finite and > 0, got %g", p.imageHalfSize));
}

Mat pointsToMat(const std::vector<Vec2d>& pts, double scale)
{
    Mat m((int)pts.size(), 2, CV_64F);
    for (int i = 0; i < (int)pts.size(); i++)
    {
        m.at<double>(i, 0) = scale * pts[i][0];
        m.at<double>(i, 1) = scale * pts[i][1];
    }
    return m;
}

//! Nx2 CV_64F copy of a point set given as Nx2 / Nx1x2 / 1xNx2 / vector<Point2x>.
Mat toPointMatrix(InputArray arr, const char* name)
{
    CV_Assert(name);
    if (arr.empty())
        CV_Error(Error::StsBadArg, cv::format("%s is empty", name));
    const int depth = arr.depth();
    if (depth != CV_32F && depth != CV_64F)
        CV_Error(Error::StsUnsupportedFormat, cv::format("%s must be CV_32F or CV_64F", name));
    Mat m;
    arr.getMat().convertTo(m, CV_64F);
    const int n = m.checkVector(2, CV_64F);
    if (n <= 0)
        CV_Error(Error::StsBadSize, cv::format("%s must be an Nx2 or Nx1x2 point set", name));
    m = m.reshape(1, n);
    if (!checkRange(m))
        CV_Error(Error::StsBadArg, cv::format("%s has NaN or infinite coordinates", name));
    return m;
}

} // namespace

SyntheticScene generateSyntheticScene(const SyntheticSceneParams& params, int seed)
{
    checkParams(params);
    SceneRng rng(seed);
    const int nPlanes = params.numPlanes;
    const int nPoints = params.pointsPerPlane;

    // Cameras.
    const double cx = rng.uniform(0, kCameraRange);
    const double cy = rng.uniform(0, kCameraRange);
    const Vec3d C1(cx, cy, 0);
    const double px = rng.uniform(-kCameraPerturbation, kCameraPerturbation);
    const double py = rng.uniform(-kCameraPerturbation, kCameraPerturbation);
    const Vec3d C2(-cx + px, -cy + py, 0);
    const Vec3d target(0, 0, kFixationDepth);
    const Matx33d R1 = lookAtRotation(C1, target, rng.uniform(-CV_PI, CV_PI));
    const Matx33d R2 = lookAtRotation(C2, target, rng.uniform(-CV_PI, CV_PI));

    // Planes and their visible points; the planes are drawn again when one of them is hidden.
    std::vector<Plane> planes(nPlanes);
    std::vector<std::vector<Vec2d> > img1(nPlanes), img2(nPlanes);
    bool found = false;
    for (int config = 0; config < kMaxPlaneConfigurations && !found; config++)
    {
        for (int k = 0; k < nPlanes; k++)
        {
            const double delta = rng.uniform(kPlaneDeltaMin, kPlaneDeltaMax);
            const double angle = rng.uniform(kPlaneAngleMinDeg, kPlaneAngleMaxDeg) * CV_PI / 180;
            const double azimuth = rng.uniform(0, 2 * CV_PI);
            // The angle between a line and a plane is 90 degrees minus the angle between the
            // line and the plane's normal.
            const double tilt = CV_PI / 2 - angle;
            planes[k].n = Vec3d(std::sin(tilt) * std::cos(azimuth),
                                std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
            planes[k].c = planes[k].n[2] * delta;
        }
        found = true;
        for (int k = 0; k < nPlanes && found; k++)
        {
            img1[k].clear();
            img2[k].clear();
            const Plane& P = planes[k];
            for (int draw = 0; draw < kDrawsPerPoint * nPoints && (int)img1[k].size() < nPoints;
                 draw++)
            {
                const double x = rng.uniform(-kSegmentHalfWidth, kSegmentHalfWidth);
                const double y = rng.uniform(-kSegmentHalfWidth, kSegmentHalfWidth);
                const Vec3d X(x, y, (P.c - P.n[0] * x - P.n[1] * y) / P.n[2]);
                Vec2d u1, u2;
                if ((params.occlusion &&
                     (!isVisible(X, k, planes, C1) || !isVisible(X, k, planes, C2))) ||
                    !projectUnitFocal(R1, C1, X, u1) || !projectUnitFocal(R2, C2, X, u2))
                    continue;
                img1[k].push_back(u1);
                img2[k].push_back(u2);
            }
            found = (int)img1[k].size() == nPoints;
        }
    }
    if (!found)
        CV_Error(Error::StsError, cv::format("generateSyntheticScene: could not find %d visible "
                                             "points on each of %d planes (seed %d)",
                                             nPoints, nPlanes, seed));

    // One common scale for both views: all noise-free coordinates inside the open square
    // (-imageHalfSize, imageHalfSize); the extreme one lies 1e-12 (relative) inside.
    double maxAbs = 0;
    for (int k = 0; k < nPlanes; k++)
        for (int j = 0; j < nPoints; j++)
            for (int c = 0; c < 2; c++)
                maxAbs = std::max(maxAbs, std::max(std::abs(img1[k][j][c]),
                                                   std::abs(img2[k][j][c])));
    CV_Assert(maxAbs > 0);
    const double s = params.imageHalfSize * (1 - 1e-12) / maxAbs;
    const Matx33d K(s, 0, 0, 0, s, 0, 0, 0, 1);
    const Matx33d Kinv(1 / s, 0, 0, 0, 1 / s, 0, 0, 0, 1);

    SyntheticScene scene;
    // Canonical factors: H_k = K R2 R1^T K^-1 + K R2 (C1 - C2) n_k^T R1^T K^-1 / (c_k - n_k^T C1).
    const Matx33d A = K * R2 * R1.t() * Kinv;
    const Vec3d tRaw = K * (R2 * (C1 - C2));
    const double tNorm = norm(tRaw);
    CV_Assert(tNorm > 0);
    const Vec3d t = tRaw * (1 / tNorm);
    scene.A = Mat(A, true);
    scene.t = Mat(t, true);

    Matx34d E1, E2;
    for (int r = 0; r < 3; r++)
    {
        E1(r, r) = 1;
        E2(r, r) = 1;
        E1(r, 3) = -C1[r];
        E2(r, 3) = -C2[r];
    }
    scene.P1 = Mat(K * R1 * E1, true);
    scene.P2 = Mat(K * R2 * E2, true);

    for (int k = 0; k < nPlanes; k++)
    {
        const Plane& P = planes[k];
        const double depth = P.c - P.n.dot(C1);
        CV_Assert(depth > 0); // C1 is on the near side of every plane
        const Matx33d I = Matx33d::eye();
        Matx33d H = K * R2 * (I + (C1 - C2) * P.n.t() * (1 / depth)) * R1.t() * Kinv;
        CV_Assert(std::abs(H(2, 2)) > 0);
        const double h33 = H(2, 2);
        for (int i = 0; i < 9; i++)
            H.val[i] /= h33; // h33 / h33 is exactly 1
        scene.homographies.push_back(Mat(H, true));
        // v_k^T = n^T R1^T K^-1 / depth, rescaled for the unit-norm t.
        const Vec3d vk = (Kinv * (R1 * P.n)) * (tNorm / depth);
        scene.v.push_back(Mat(vk, true));
        scene.cleanSrc.push_back(pointsToMat(img1[k], s));
        scene.cleanDst.push_back(pointsToMat(img2[k], s));
    }

    // Noise: drawn after all the geometry, as standard normal samples scaled by each plane's
    // sigma, in the order plane, point, (x, y) of view 1, (x, y) of view 2.
    for (int k = 0; k < nPlanes; k++)
    {
        const double sk = params.sigma * (k == params.noisyPlane ? params.ratio : 1.0);
        scene.sigmas.push_back(sk);
        Mat src = scene.cleanSrc[k].clone(), dst = scene.cleanDst[k].clone();
        for (int j = 0; j < nPoints; j++)
        {
            src.at<double>(j, 0) += sk * rng.gaussian();
            src.at<double>(j, 1) += sk * rng.gaussian();
            dst.at<double>(j, 0) += sk * rng.gaussian();
            dst.at<double>(j, 1) += sk * rng.gaussian();
        }
        scene.srcPoints.push_back(src);
        scene.dstPoints.push_back(dst);
    }
    return scene;
}

double homographyErrorIndex(InputArray H_, InputArray cleanSrc, InputArray cleanDst)
{
    if (H_.empty() || H_.rows() != 3 || H_.cols() != 3 || H_.channels() != 1 ||
        (H_.depth() != CV_32F && H_.depth() != CV_64F))
        CV_Error(Error::StsBadArg, "homographyErrorIndex: H must be a 3x3 CV_32F or CV_64F matrix");
    Matx33d H;
    H_.getMat().convertTo(H, CV_64F);
    if (!checkRange(H))
        CV_Error(Error::StsBadArg, "homographyErrorIndex: H has NaN or infinite entries");
    // A nearly singular estimate has a large but well-defined error; only an exactly singular
    // one (no inverse) is rejected.
    const Matx33d Hinv = H.inv();
    if (determinant(H) == 0 || !checkRange(Hinv))
        CV_Error(Error::StsBadArg, "homographyErrorIndex: H is singular");

    const Mat src = toPointMatrix(cleanSrc, "homographyErrorIndex: cleanSrc");
    const Mat dst = toPointMatrix(cleanDst, "homographyErrorIndex: cleanDst");
    if (src.rows != dst.rows)
        CV_Error(Error::StsBadSize, cv::format("homographyErrorIndex: cleanSrc and cleanDst have "
                                               "different numbers of points (%d and %d)",
                                               src.rows, dst.rows));
    const int p = src.rows;
    double sum = 0;
    for (int i = 0; i < p; i++)
    {
        const Vec3d x(src.at<double>(i, 0), src.at<double>(i, 1), 1);
        const Vec3d xp(dst.at<double>(i, 0), dst.at<double>(i, 1), 1);
        const Vec3d a = H * x, b = Hinv * xp;
        if (a[2] == 0 || b[2] == 0)
            return std::numeric_limits<double>::infinity();
        const double dx1 = xp[0] - a[0] / a[2], dy1 = xp[1] - a[1] / a[2];
        const double dx2 = x[0] - b[0] / b[2], dy2 = x[1] - b[1] / b[2];
        sum += dx1 * dx1 + dy1 * dy1 + dx2 * dx2 + dy2 * dy2;
    }
    return std::sqrt(sum / (2.0 * p));
}

} // namespace multihomography
} // namespace cv
