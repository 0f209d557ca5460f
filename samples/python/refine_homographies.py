#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Joint refinement of several planes' homographies from Python (cv2 built with the module).

Reads a bundled AdelaideRMF scene, estimates each plane with cv2.findHomography (RANSAC on its
labelled points), then k-fold hold-out: fit on k-1 folds of every plane, evaluate the symmetric
transfer error on the held-out fold, independently (DLT) and jointly (cv2.refineHomographies).
Prints the per-plane errors and writes a picture of the planes with their held-out errors.

    PYTHONPATH=build/python python3 samples/python/refine_homographies.py --scene neem
"""

import argparse
import os

import numpy as np
import cv2 as cv

import sample_data  # samples/python/sample_data.py, next to this file

HERE = os.path.dirname(os.path.abspath(__file__))


def transfer_errors(H, src, dst):
    """Per point: d(x', H x)^2 + d(x, H^-1 x')^2."""
    fwd = cv.perspectiveTransform(src.reshape(-1, 1, 2), H).reshape(-1, 2)
    bwd = cv.perspectiveTransform(dst.reshape(-1, 1, 2), np.linalg.inv(H)).reshape(-1, 2)
    return np.sum((fwd - dst) ** 2, axis=1) + np.sum((bwd - src) ** 2, axis=1)


def hold_out(src, dst, folds, seed):
    """Mean over folds of the per-plane RMS held-out error, for DLT and the joint refinement."""
    rng = np.random.default_rng(seed)
    fold_of = [rng.permutation(len(s)) % folds for s in src]
    dlt_params = cv.RefineHomographiesParams()
    dlt_params.method = cv.REFINE_HOMOGRAPHIES_DLT
    errors = {"DLT": np.zeros(len(src)), "joint": np.zeros(len(src))}
    for f in range(folds):
        fit_src = [s[fo != f] for s, fo in zip(src, fold_of)]
        fit_dst = [d[fo != f] for d, fo in zip(dst, fold_of)]
        for name, params in (("DLT", dlt_params), ("joint", cv.RefineHomographiesParams())):
            _, H = cv.refineHomographies(fit_src, fit_dst, params=params)
            for k, Hk in enumerate(H):
                held = fold_of[k] == f
                e = transfer_errors(Hk, src[k][held], dst[k][held])
                errors[name][k] += np.sqrt(np.mean(e) / 2) / folds
    return errors


def draw(image, src, dst, errors, out):
    colors = [(0, 0, 255), (0, 200, 0), (255, 0, 0), (0, 200, 255), (255, 0, 255), (255, 255, 0)]
    canvas = image.copy()
    for k, d in enumerate(dst):
        c = colors[k % len(colors)]
        for x, y in d:
            cv.circle(canvas, (int(round(x)), int(round(y))), 4, c, -1, cv.LINE_AA)
        hull = cv.convexHull(d.astype(np.float32)).astype(np.int32)
        cv.polylines(canvas, [hull], True, c, 2, cv.LINE_AA)
        text = "%d: DLT %.3f joint %.3f px" % (k + 1, errors["DLT"][k], errors["joint"][k])
        (w, _), _ = cv.getTextSize(text, cv.FONT_HERSHEY_SIMPLEX, 0.5, 1)
        x, y = hull.reshape(-1, 2).min(axis=0)
        x = int(min(x, canvas.shape[1] - w - 2))
        cv.putText(canvas, text, (x, max(int(y) - 6, 14)), cv.FONT_HERSHEY_SIMPLEX, 0.5, c, 1,
                   cv.LINE_AA)
    cv.imwrite(out, canvas)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(HERE, "..", "data"))
    ap.add_argument("--scene", default="neem")
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="refine_homographies_python.png")
    args = ap.parse_args()

    src_all, dst_all, labels, image = sample_data.load_adelaide(args.data, args.scene)
    src, dst = [], []
    for k in range(1, int(labels.max()) + 1):
        s, d = src_all[labels == k], dst_all[labels == k]
        _, mask = cv.findHomography(s, d, cv.RANSAC, 3.0)
        keep = mask.ravel() != 0
        src.append(s[keep])
        dst.append(d[keep])
    errors = hold_out(src, dst, args.folds, args.seed)
    print("AdelaideRMF %s: %d-fold hold-out, RMS symmetric transfer error (px) on held-out points"
          % (args.scene, args.folds))
    print("%6s %8s %9s %9s %8s" % ("plane", "inliers", "DLT", "joint", "gain"))
    for k in range(len(src)):
        gain = 100 * (1 - errors["joint"][k] / errors["DLT"][k])
        print("%6d %8d %9.4f %9.4f %7.1f%%" % (k + 1, len(src[k]), errors["DLT"][k],
                                                errors["joint"][k], gain))
    draw(image, src, dst, errors, args.out)
    print("picture: %s" % args.out)


if __name__ == "__main__":
    main()
