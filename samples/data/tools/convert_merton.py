#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Convert views 1 and 2 of the Oxford VGG "Merton College I" data into files OpenCV reads.

Writes, into <out>/merton1/:
  merton1.yml      cv::FileStorage YAML (see below);
  merton1_1.jpg,   byte copies of images/001.jpg and images/002.jpg.
  merton1_2.jpg

The planes are not labelled in the source, so the 3D points `3D/p3d` seen in both views
(`2D/nview-corners`) are segmented into planes by sequential RANSAC on the 3D points
(seeded; plane distance threshold --threshold, see THRESHOLD_RATIONALE). Each plane found keeps
only the largest spatially connected group of its inliers (points linked by 3D distances below
--radius), so that points of other surfaces that merely lie near the infinite plane are not
taken; the search stops when that group has fewer than --min-points points. Every plane is
then fitted by total least squares and its true homography from view 1 to view 2 follows from
the cameras:
    H = P2 ((pi . C1) I - C1 pi^T) P1^+ ,   pi = (n, d), n . X + d = 0, C1 = null(P1),
scaled to h33 = 1.

merton1.yml holds: numPlanes, image1, image2, P1, P2 (3x4 CV_64F), threshold, seed, and for
k = 1..numPlanes: src_k, dst_k (Nx2 CV_64F, the MEASURED corners `2D/001.corners`,
`2D/002.corners` of the plane's points, x right, y down, origin top-left), plane_k
(4x1 CV_64F: unit n, then d) and H_k (3x3 CV_64F, true homography view 1 -> view 2).

Usage:
  python3 convert_merton.py /path/to/vgg-merton1 [--out samples/data]
Needs numpy.
"""

import argparse
import os
import shutil
import sys

import numpy as np

sys.dont_write_bytecode = True  # keep the source tree clean
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_adelaidermf import FileStorageWriter  # noqa: E402

THRESHOLD_RATIONALE = """\
Plane distance threshold 0.05 (units of p3d; the facade spans about 20 units, the cameras are
about 18 units away). A point at distance delta from a plane moves off the plane's homography
in view 2 by about 9-15 px per unit of delta (median over the points, depending on the plane's
orientation), so 0.05 keeps the off-plane parallax of every inlier below about 0.5-0.75 px,
within a few sigma of the corner noise (the 3D points reproject to within 0.13-0.15 px, median,
of the measured corners): the true homographies explain the measured corners of their planes
at 0.38-0.44 px RMS, against 0.3-0.4 px for the thinnest slices. A looser threshold (0.1) lets
the walls absorb part of the layer of window panes set about 0.25 behind them (RMS up to
0.67 px); a tighter one (0.02-0.03, two to three times the 3D scatter of about 0.01 of a wall)
slices each wall into several parallel planes 0.05-0.1 apart.
Connectivity radius 2 (about 7 times the median nearest-neighbour distance of the points, 0.27,
and about a window's width): without it the infinite planes also collect points of the other
walls and roofs along their intersection lines and accidental coplanar sets across the court,
whose convex hulls then span several surfaces."""


def read_cameras_and_matches(src):
    d2 = os.path.join(src, '2D')
    P1 = np.loadtxt(os.path.join(d2, '001.P'))
    P2 = np.loadtxt(os.path.join(d2, '002.P'))
    c1 = np.loadtxt(os.path.join(d2, '001.corners'))
    c2 = np.loadtxt(os.path.join(d2, '002.corners'))
    X = np.loadtxt(os.path.join(src, '3D', 'p3d'))
    with open(os.path.join(d2, 'nview-corners')) as f:
        rows = [line.split() for line in f if line.strip()]
    if len(rows) != len(X) or P1.shape != (3, 4) or P2.shape != (3, 4):
        raise ValueError('inconsistent Merton data in %s' % src)
    both = [i for i, r in enumerate(rows) if r[0] != '*' and r[1] != '*']
    x1 = c1[[int(rows[i][0]) for i in both]]
    x2 = c2[[int(rows[i][1]) for i in both]]
    return P1, P2, X[both], x1, x2


def fit_plane(X):
    """Total least squares plane (n, d), |n| = 1, n . X + d = 0."""
    m = X.mean(axis=0)
    n = np.linalg.svd(X - m)[2][-1]
    return np.r_[n, -n @ m]


def plane_distances(pi, X):
    return np.abs(X @ pi[:3] + pi[3])


def ransac_plane(X, threshold, rng, iterations):
    best = np.zeros(len(X), bool)
    for _ in range(iterations):
        a, b, c = X[rng.choice(len(X), 3, replace=False)]
        n = np.cross(b - a, c - a)
        if np.linalg.norm(n) < 1e-12:
            continue
        n /= np.linalg.norm(n)
        inliers = plane_distances(np.r_[n, -n @ a], X) < threshold
        if inliers.sum() > best.sum():
            best = inliers
    for _ in range(5):  # least-squares refit, then re-select, until stable
        if best.sum() < 3:
            break
        again = plane_distances(fit_plane(X[best]), X) < threshold
        if (again == best).all():
            break
        best = again
    return best


def largest_component(X, radius):
    """Mask of the largest group of points of X linked by distances below radius."""
    near = np.linalg.norm(X[:, None, :] - X[None, :, :], axis=2) < radius
    label = np.full(len(X), -1)
    for start in range(len(X)):
        if label[start] >= 0:
            continue
        label[start] = start
        stack = [start]
        while stack:
            j = stack.pop()
            for k in np.flatnonzero(near[j] & (label < 0)):
                label[k] = start
                stack.append(k)
    if len(X) == 0:
        return np.zeros(0, bool)
    return label == np.bincount(label).argmax()


def segment_planes(X, threshold, radius, min_points, seed, iterations):
    """Sequential RANSAC: returns a list of index arrays into X (in the order found) and the
    indices left over."""
    rng = np.random.default_rng(seed)
    remaining = np.arange(len(X))
    planes = []
    while len(remaining) >= min_points:
        inliers = remaining[ransac_plane(X[remaining], threshold, rng, iterations)]
        plane = inliers[largest_component(X[inliers], radius)]
        if len(plane) < min_points:
            break
        planes.append(plane)
        remaining = np.setdiff1d(remaining, plane)
    return planes, remaining


def true_homography(P1, P2, pi):
    C1 = np.linalg.svd(P1)[2][-1]
    H = P2 @ ((pi @ C1) * np.eye(4) - np.outer(C1, pi)) @ np.linalg.pinv(P1)
    return H / H[2, 2]


def transfer(H, x):
    y = np.c_[x, np.ones(len(x))] @ H.T
    return y[:, :2] / y[:, 2:]


def rms_symmetric_transfer(H, x1, x2):
    e = (np.sum((transfer(H, x1) - x2) ** 2, axis=1)
         + np.sum((transfer(np.linalg.inv(H), x2) - x1) ** 2, axis=1))
    return float(np.sqrt(np.mean(e) / 2))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('source', help='the vgg-merton1 folder (with 2D/, 3D/, images/)')
    ap.add_argument('--out', default=os.path.dirname(here),
                    help='samples/data folder (default: the parent of this script\'s folder)')
    ap.add_argument('--threshold', type=float, default=0.05,
                    help='RANSAC point-to-plane distance threshold, units of p3d (0.05)')
    ap.add_argument('--radius', type=float, default=2.0,
                    help='3D distance linking the points of one plane, units of p3d (2)')
    ap.add_argument('--min-points', type=int, default=8, help='smallest plane kept (8)')
    ap.add_argument('--seed', type=int, default=0, help='RANSAC seed (0)')
    ap.add_argument('--iterations', type=int, default=5000, help='RANSAC samples per plane')
    args = ap.parse_args()

    P1, P2, X, x1, x2 = read_cameras_and_matches(args.source)
    planes, rest = segment_planes(X, args.threshold, args.radius, args.min_points, args.seed,
                                  args.iterations)
    out_dir = os.path.join(args.out, 'merton1')
    os.makedirs(out_dir, exist_ok=True)
    for k in (1, 2):
        shutil.copyfile(os.path.join(args.source, 'images', '%03d.jpg' % k),
                        os.path.join(out_dir, 'merton1_%d.jpg' % k))

    print('%d 3D points seen in views 1 and 2; threshold %g, radius %g, seed %d: %d planes, '
          '%d points left' % (len(X), args.threshold, args.radius, args.seed, len(planes),
                              len(rest)))
    print('%5s %6s  %-26s %9s %10s  %s' % ('plane', 'points', 'normal n', 'd', 'rms dist',
                                           'RMS sym. transfer of measured corners, true H'))
    with FileStorageWriter(os.path.join(out_dir, 'merton1.yml')) as fs:
        fs.comment('Oxford VGG "Merton College I", views 001 and 002 (Visual Geometry Group,\n'
                   'University of Oxford, multi-view data sets). Converted by\n'
                   'samples/data/tools/convert_merton.py. Planes by sequential RANSAC on 3D/p3d,\n'
                   'seed %d, threshold %g, radius %g:\n%s'
                   % (args.seed, args.threshold, args.radius, THRESHOLD_RATIONALE))
        fs.write('numPlanes', len(planes))
        fs.write('image1', 'merton1_1.jpg')
        fs.write('image2', 'merton1_2.jpg')
        fs.write('P1', P1)
        fs.write('P2', P2)
        fs.write('threshold', float(args.threshold))
        fs.write('radius', float(args.radius))
        fs.write('seed', int(args.seed))
        for k, idx in enumerate(planes, 1):
            pi = fit_plane(X[idx])
            H = true_homography(P1, P2, pi)
            rms = rms_symmetric_transfer(H, x1[idx], x2[idx])
            dist = np.sqrt(np.mean(plane_distances(pi, X[idx]) ** 2))
            print('%5d %6d  %-26s %9.4f %10.4f  %.3f px'
                  % (k, len(idx), np.array2string(pi[:3], precision=3, suppress_small=True),
                     pi[3], dist, rms))
            fs.write('src_%d' % k, np.ascontiguousarray(x1[idx]))
            fs.write('dst_%d' % k, np.ascontiguousarray(x2[idx]))
            fs.write('plane_%d' % k, pi.reshape(4, 1))
            fs.write('H_%d' % k, H)
    print('written to %s' % out_dir)


if __name__ == '__main__':
    main()
