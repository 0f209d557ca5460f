#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Local minima of bundle adjustment (18) on Merton College I's geometry (doc/experiments.md,
Sect. 5.1.2): for noisy trials of the purified corners (as `accuracy_table --merton`), the final
objective, largest error index (20) and iterations of BUNDLE from SUBSPACE (BA-pro-0), from the
DLT (BA-DLT-0) and from the true homographies (BA-GT-0).

Data: Oxford VGG "Merton College I" (Visual Geometry Group, University of Oxford, multi-view data
sets), converted in samples/data/merton1 (see samples/data/README.md).

    PYTHONPATH=build/python python3 samples/python/merton_local_minima.py --trials 30
"""
import argparse
import os

import cv2 as cv
import numpy as np

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "merton1",
                    "merton1.yml")


def purified_planes(path):
    """The corners of each plane triangulated, projected onto the plane's fit, reprojected."""
    fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
    P1, P2 = fs.getNode("P1").mat(), fs.getNode("P2").mat()
    src, dst, H = [], [], []
    for k in range(1, int(fs.getNode("numPlanes").real()) + 1):
        s, d = fs.getNode("src_%d" % k).mat(), fs.getNode("dst_%d" % k).mat()
        plane = fs.getNode("plane_%d" % k).mat().ravel()
        X = cv.triangulatePoints(P1, P2, s.T, d.T)
        X = (X[:3] / X[3]).T
        X -= (X @ plane[:3] + plane[3])[:, None] * plane[:3][None]
        Xh = np.hstack([X, np.ones((len(X), 1))])
        a, b = (P1 @ Xh.T).T, (P2 @ Xh.T).T
        src.append(a[:, :2] / a[:, 2:])
        dst.append(b[:, :2] / b[:, 2:])
        H.append(fs.getNode("H_%d" % k).mat())
    return src, dst, H


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=DATA)
    ap.add_argument("--sigma", type=float, default=1.0)
    ap.add_argument("--ratio", type=float, default=5.0)
    ap.add_argument("--noisy-plane", type=int, default=5, help="1-based")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    clean_src, clean_dst, truth = purified_planes(args.data)
    n = len(clean_src)
    rng = np.random.default_rng(args.seed)
    starts = (("BA-pro-0", cv.REFINE_HOMOGRAPHIES_START_SUBSPACE),
              ("BA-DLT-0", cv.REFINE_HOMOGRAPHIES_START_DLT),
              ("BA-GT-0", cv.REFINE_HOMOGRAPHIES_START_INITIAL))
    print("| trial | " + " | ".join("%s: (18), max error, iterations" % s for s, _ in starts)
          + " |\n|---|" + "---|" * len(starts))
    worse = {name: 0 for name, _ in starts}
    ratios = {name: [] for name, _ in starts}
    for trial in range(args.trials):
        sig = [args.sigma * (args.ratio if k == args.noisy_plane - 1 else 1) for k in range(n)]
        src = [c + rng.normal(0, s, c.shape) for c, s in zip(clean_src, sig)]
        dst = [c + rng.normal(0, s, c.shape) for c, s in zip(clean_dst, sig)]
        masks = [np.ones((len(c), 1), np.uint8) for c in src]
        row = []
        costs = {}
        for name, start in starts:
            p = cv.RefineHomographiesParams()
            p.method = cv.REFINE_HOMOGRAPHIES_BUNDLE
            p.refinementStart = start
            _, H, r = cv.refineHomographiesWithReport(src, dst, params=p, masks=masks,
                                                      initialHomographies=truth)
            err = max(cv.multihomography.homographyErrorIndex(H[k], clean_src[k], clean_dst[k])
                      for k in range(n))
            costs[name] = r.refinementCost
            row.append("%.1f, %.2f, %d" % (r.refinementCost, err, r.refinementIterations))
        for name in costs:
            worse[name] += costs[name] > 1.01 * min(costs.values())
            if costs[name] > 1.01 * min(costs.values()):
                ratios[name].append(costs[name] / min(costs.values()))
        print("| %d | %s |" % (trial, " | ".join(row)))
    print("\ntrials (of %d) in which a start ends more than 1 %% above the lowest objective "
          "(18), and its objective there over the lowest:" % args.trials)
    for name in worse:
        r = ratios[name]
        print("- %s: %d%s" % (name, worse[name], ", %.1f to %.0f times" % (min(r), max(r))
                                                  if r else ""))


if __name__ == "__main__":
    main()
