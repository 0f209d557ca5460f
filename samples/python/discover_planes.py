#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Planes from raw matches in Python: cv2.findMultipleHomographies (cv2 built with the module).

With --features (the default), SIFT matches of an AdelaideRMF scene's two images are the input;
with --labelled, the data set's own matches, scored against its labels with
cv2.labelMisclassification. Prints the planes found and writes the matches coloured by plane.

    PYTHONPATH=build/python python3 samples/python/discover_planes.py --scene neem
    PYTHONPATH=build/python python3 samples/python/discover_planes.py --scene neem --labelled
"""

import argparse
import os
import time

import numpy as np
import cv2 as cv

import sample_data  # samples/python/sample_data.py, next to this file

HERE = os.path.dirname(os.path.abspath(__file__))
COLORS = [(60, 60, 230), (60, 200, 60), (230, 120, 40), (40, 210, 230), (200, 60, 200),
          (230, 220, 60), (120, 60, 160), (40, 140, 255)]


def sift_matches(img1, img2, ratio):
    sift = cv.SIFT_create(4000)
    k1, d1 = sift.detectAndCompute(img1, None)
    k2, d2 = sift.detectAndCompute(img2, None)
    pairs = cv.BFMatcher(cv.NORM_L2).knnMatch(d1, d2, k=2)
    good = [m[0] for m in pairs if len(m) == 2 and m[0].distance < ratio * m[1].distance]
    src = np.float64([k1[m.queryIdx].pt for m in good])
    dst = np.float64([k2[m.trainIdx].pt for m in good])
    return src, dst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(HERE, "..", "data"))
    ap.add_argument("--scene", default="neem")
    ap.add_argument("--labelled", action="store_true",
                    help="use the data set's matches and score the labels")
    ap.add_argument("--ratio", type=float, default=0.8)
    ap.add_argument("--threshold", type=float, default=cv.MultipleHomographiesParams().threshold)
    ap.add_argument("--out", default=os.path.join(HERE, "..", "..", "build", "sample-output",
                                                  "discover_planes_py.jpg"))
    args = ap.parse_args()

    src, dst, truth, img2 = sample_data.load_adelaide(args.data, args.scene)
    if not args.labelled:
        img1 = sample_data.load_adelaide(args.data, args.scene, "image1")[3]
        src, dst = sift_matches(img1, img2, args.ratio)
        print("%d SIFT matches pass the ratio test %.2f" % (len(src), args.ratio))

    params = cv.MultipleHomographiesParams()
    params.threshold = args.threshold
    t0 = time.perf_counter()
    found, Hs, labels = cv.findMultipleHomographies(src, dst, params=params)
    ms = 1e3 * (time.perf_counter() - t0)
    labels = labels.ravel()
    print("%d plane(s) in %.0f ms; matches per plane: %s; outliers: %d"
          % (found, ms, [int(np.sum(labels == k)) for k in range(found)], np.sum(labels < 0)))
    if args.labelled:
        print("misclassification against the labels: %.2f %%"
              % (100 * cv.labelMisclassification(labels.astype(np.int32), truth.astype(np.int32))))

    for (x, y), l in zip(dst, labels):
        color = (160, 160, 160) if l < 0 else COLORS[l % len(COLORS)]
        cv.circle(img2, (int(round(x)), int(round(y))), 3 if l >= 0 else 1, color, -1, cv.LINE_AA)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    cv.imwrite(args.out, img2)
    print("wrote", os.path.abspath(args.out))


if __name__ == "__main__":
    main()
