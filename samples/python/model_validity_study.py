#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""When does the shared-motion model H_i ~ A + t v_i^T pay off on real data? A study.

On the bundled AdelaideRMF scenes, the joint estimates of cv2.refineHomographies (SUBSPACE, the
paper's, and BUNDLE, its bundle adjustment (18)) sometimes predict held-out points worse than the
independent DLT of every plane. This script measures why, and whether a statistic computed
without hold-out predicts it. It prints Markdown tables:

1. per scene (every scene with >= 2 planes, and Merton College I with its 6 segmented planes as
   a reference): k-fold hold-out RMS symmetric transfer error of DLT, the gain of SUBSPACE and
   BUNDLE over it (mean and spread over several random fold assignments), and three model tests
   computed on all points, without hold-out: (a) the SUBSPACE objective (8) against
   chi^2(5n - 7), (b) the sum over planes of BUNDLE's planeConsistency against chi^2(5n - 7),
   with the rule "sum < 2 (5n - 7)" (Akaike: the 5n - 7 parameters saved must pay for the
   misfit), (c) the largest per-plane planeConsistency against chi^2_5;
2. per plane: the same hold-out errors, planeConsistency, and how the BUNDLE misfit splits into
   the direction of the epipolar line (parallax: points off the plane, seen by a rigid motion)
   and across it (lens distortion, mislabelled points, anything else);
3. the RANSAC threshold of the per-plane inlier selection (3, 2, 1.5, 1 px): gross or
   mislabelled points go first when it is tightened;
4. the inlier selection itself: by each plane's own RANSAC homography (favours the DLT) or by the
   BUNDLE homographies (favours the joint model);
5. lens distortion: a one-parameter division model shared by both views, x_u = c + (x_d - c) /
   (1 + lambda r^2) (c the image centre, r normalized by the half-diagonal), lambda chosen on
   the training folds only by the BUNDLE cost (18) measured in the original pixels (per scene,
   and one lambda for all scenes);
   the errors are measured back in the original pixels.

The protocol is that of samples/cpp/refine_homographies.cpp: RANSAC (3 px by default) on each
label's points, k-fold hold-out per plane, every plane fitted at once on its training folds, RMS
symmetric transfer error sqrt(mean(d(x', Hx)^2 + d(x, H^-1 x')^2) / 2) of the held-out points
pooled over the planes, averaged over the folds. A positive gain means the joint estimate is
worse than the DLT.

    PYTHONPATH=build/python python3 samples/python/model_validity_study.py
    PYTHONPATH=build/python python3 samples/python/model_validity_study.py --tables 1,2 --seeds 3

Data: AdelaideRMF -- H. S. Wong, T.-J. Chin, J. Yu, D. Suter, "Dynamic and Hierarchical
Multi-Structure Geometric Model Fitting", ICCV 2011 (see samples/data/README.md); Merton
College I from the Visual Geometry Group, University of Oxford.
"""

import argparse
import math
import os
import time

import numpy as np
import cv2 as cv

import sample_data  # samples/python/sample_data.py, next to this file

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = ["barrsmith", "bonhall", "bonython", "elderhalla", "elderhallb", "hartley", "ladysymon",
          "library", "napiera", "napierb", "neem", "nese", "oldclassicswing", "physics", "sene",
          "unihouse", "unionhouse"]
METHODS = {"DLT": cv.REFINE_HOMOGRAPHIES_DLT, "SUBSPACE": cv.REFINE_HOMOGRAPHIES_SUBSPACE,
           "BUNDLE": cv.REFINE_HOMOGRAPHIES_BUNDLE}
CHI2_5_999 = 20.515  # 0.999 quantile of chi^2_5, the module's INCONSISTENT_PLANE threshold


# ----------------------------------------------------------------------------- statistics

def chi2_sf(x, k):
    """P(chi^2_k > x) for an integer k >= 1 (closed forms, no scipy)."""
    if x <= 0:
        return 1.0
    if k % 2 == 0:
        term = total = 1.0
        for j in range(1, k // 2):
            term *= (x / 2) / j
            total += term
        return math.exp(-x / 2) * total
    total = math.erfc(math.sqrt(x / 2))
    term = math.sqrt(2 * x / math.pi) * math.exp(-x / 2)
    for j in range(1, (k - 1) // 2 + 1):
        if j > 1:
            term *= x / (2 * j - 1)
        total += term
    return min(1.0, total)


def fmt_p(p):
    return "%.2g" % p if p >= 1e-4 else "<1e-4"


# ----------------------------------------------------------------------------- data

def load_adelaide(data, scene):
    src, dst, labels, image = sample_data.load_adelaide(data, scene, "image1")
    return src, dst, labels, image.shape[:2]


def load_merton(data):
    path = os.path.join(data, "merton1", "merton1.yml")
    fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
    if not fs.isOpened():
        return None
    k = int(fs.getNode("numPlanes").real())
    src = [fs.getNode("src_%d" % (i + 1)).mat() for i in range(k)]
    dst = [fs.getNode("dst_%d" % (i + 1)).mat() for i in range(k)]
    return src, dst, (768, 1024)


def ransac_planes(src, dst, labels, threshold):
    """Per label: the inliers of cv.findHomography(RANSAC, threshold), deterministic."""
    S, D = [], []
    for k in range(1, int(labels.max()) + 1):
        s, d = src[labels == k], dst[labels == k]
        cv.setRNGSeed(1000 + k)
        _, mask = cv.findHomography(s, d, cv.RANSAC, threshold, maxIters=5000, confidence=0.9999)
        keep = mask.ravel() != 0
        S.append(s[keep])
        D.append(d[keep])
    return S, D


def forward_errors(H, s, d):
    p = cv.perspectiveTransform(s.reshape(-1, 1, 2), H).reshape(-1, 2)
    return np.sqrt(np.sum((p - d) ** 2, axis=1))


def joint_selected_planes(src, dst, labels, threshold):
    """Per label: the points within threshold (px, forward) of the BUNDLE homographies fitted
    on the RANSAC inliers (a selection that favours the joint model instead of the DLT)."""
    S, D = ransac_planes(src, dst, labels, threshold)
    H, _ = fit(S, D, "BUNDLE")
    S2, D2 = [], []
    for k in range(1, int(labels.max()) + 1):
        s, d = src[labels == k], dst[labels == k]
        keep = forward_errors(H[k - 1], s, d) < threshold
        S2.append(s[keep])
        D2.append(d[keep])
    return S2, D2


# ----------------------------------------------------------------------------- lens distortion

def centre_radius(shape):
    h, w = shape
    return np.array([(w - 1) / 2.0, (h - 1) / 2.0]), 0.5 * math.hypot(w, h)


def undistort(p, shape, lam):
    """Division model: x_u = c + (x_d - c) / (1 + lam r_d^2), r_d normalized by half-diagonal."""
    if lam == 0:
        return p
    c, R = centre_radius(shape)
    q = (p - c) / R
    return c + (p - c) / (1 + lam * np.sum(q * q, axis=1, keepdims=True))


def redistort(p, shape, lam):
    """Inverse of undistort (fixed-point iteration, converges for the small lam used here)."""
    if lam == 0:
        return p
    c, R = centre_radius(shape)
    u = (p - c) / R
    d = u.copy()
    for _ in range(50):
        d = u * (1 + lam * np.sum(d * d, axis=1, keepdims=True))
    return c + R * d


def corner_shift(shape, lam):
    """Displacement (px) of an image corner by undistort: positive = moved inwards."""
    _, R = centre_radius(shape)
    return R * (1 - 1 / (1 + lam))


# ----------------------------------------------------------------------------- estimation

def fit(S, D, method):
    params = cv.RefineHomographiesParams()
    params.method = METHODS[method]
    _, H, report = cv.refineHomographiesWithReport(S, D, params=params)
    return H, report


def squared_transfer(H, s, d, shape=None, lam=0.0):
    """Per point d(x', Hx)^2 + d(x, H^-1 x')^2 in original pixels; H acts on undistorted points."""
    su, du = undistort(s, shape, lam), undistort(d, shape, lam)
    f = cv.perspectiveTransform(su.reshape(-1, 1, 2), H).reshape(-1, 2)
    b = cv.perspectiveTransform(du.reshape(-1, 1, 2), np.linalg.inv(H)).reshape(-1, 2)
    f, b = redistort(f, shape, lam), redistort(b, shape, lam)
    return np.sum((f - d) ** 2, axis=1) + np.sum((b - s) ** 2, axis=1)


def folds_of(S, folds, seed):
    rng = np.random.default_rng(seed)
    return [rng.permutation(len(s)) % folds for s in S]


def hold_out(S, D, folds, seeds, methods=("DLT", "SUBSPACE", "BUNDLE"), shape=None, lam=0.0,
             lam_grid=None):
    """Hold-out errors. Returns (scene, plane): scene[m] is the list over seeds of the mean over
    folds of the pooled RMS; plane[m] the per-plane RMS over all folds and seeds. With lam_grid,
    every fold picks its lambda on its training points by the BUNDLE cost (18) (returned as
    plane['lambda'], one per fold and seed)."""
    n = len(S)
    scene = {m: [] for m in methods}
    sse = {m: np.zeros(n) for m in methods}
    count = np.zeros(n)
    chosen = []
    for seed in seeds:
        fo = folds_of(S, folds, seed)
        acc = {m: 0.0 for m in methods}
        for f in range(folds):
            train_s = [s[o != f] for s, o in zip(S, fo)]
            train_d = [d[o != f] for d, o in zip(D, fo)]
            lam_f = lam
            if lam_grid is not None:
                lam_f = best_lambda(train_s, train_d, shape, lam_grid)[0]
                chosen.append(lam_f)
            us = [undistort(s, shape, lam_f) for s in train_s]
            ud = [undistort(d, shape, lam_f) for d in train_d]
            for m in methods:
                H, _ = fit(us, ud, m)
                errs = []
                for k in range(n):
                    held = fo[k] == f
                    e = squared_transfer(H[k], S[k][held], D[k][held], shape, lam_f) / 2
                    sse[m][k] += e.sum()
                    errs.append(e)
                acc[m] += math.sqrt(np.mean(np.concatenate(errs))) / folds
            for k in range(n):
                count[k] += np.sum(fo[k] == f)
        for m in methods:
            scene[m].append(acc[m])
    plane = {m: np.sqrt(sse[m] / count) for m in methods}
    plane["lambda"] = chosen
    return scene, plane


def lambda_costs(S, D, shape, grid):
    """Per lambda of the grid: the BUNDLE fit on the undistorted points, its cost (18) measured
    in the original pixels with the weights 1 / sigma_i^2 of lambda = 0 held fixed. (The module's
    own (18) re-estimates sigma_i from the DLT at every lambda and so rewards a lambda that makes
    every plane's DLT worse.)"""
    _, r0 = fit(S, D, "BUNDLE")
    w = 1 / np.array(r0.sigmas) ** 2
    costs = []
    for g in grid:
        H, _ = fit([undistort(s, shape, g) for s in S], [undistort(d, shape, g) for d in D],
                   "BUNDLE")
        costs.append(sum(w[k] * squared_transfer(H[k], S[k], D[k], shape, g).sum()
                         for k in range(len(S))))
    return np.array(costs)


def best_lambda(S, D, shape, grid):
    costs = lambda_costs(S, D, shape, grid)
    return float(grid[int(np.argmin(costs))]), costs


def gains(scene, method):
    """Per seed: 100 (RMS_method / RMS_DLT - 1); mean and standard deviation."""
    g = 100 * (np.array(scene[method]) / np.array(scene["DLT"]) - 1)
    return g.mean(), g.std(ddof=1) if len(g) > 1 else 0.0


def verdict(mean, sd):
    if mean < -max(1.0, 2 * sd):
        return "wins"
    if mean > max(1.0, 2 * sd):
        return "loses"
    return "tie"


def epipolar_split(H, s, d, epipole):
    """Mean squared residual of x' - Hx along the epipolar line through Hx and across it."""
    p = cv.perspectiveTransform(s.reshape(-1, 1, 2), H).reshape(-1, 2)
    r = d - p
    u = epipole[:2][None, :] - epipole[2] * p
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    along = np.sum(r * u, axis=1)
    across = r[:, 0] * u[:, 1] - r[:, 1] * u[:, 0]
    return np.mean(along ** 2), np.mean(across ** 2)


# ----------------------------------------------------------------------------- tables

def md_table(header, rows):
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    for r in rows:
        print("| " + " | ".join(str(c) for c in r) + " |")
    print()


def scene_sets(args):
    out = []
    for sc in args.scenes:
        src, dst, labels, shape = load_adelaide(args.data, sc)
        if labels.max() < 2:
            continue
        out.append((sc, src, dst, labels, shape))
    return out


def table_scenes(args, sets, per_plane_rows):
    print("## 1. Hold-out gain of the joint estimates vs DLT, and model tests without hold-out\n")
    print("RANSAC %.3g px; %d-fold hold-out, %d fold assignments (seeds 1..%d); gain = RMS / "
          "RMS_DLT - 1 (mean ± sd over the assignments; positive = joint worse); verdict: "
          "|mean| > max(1 %%, 2 sd). Tests on all points: (a) SUBSPACE objective (8) (after the "
          "module's reweighting when the status has bit 16), (b) sum ΣPC of BUNDLE's "
          "planeConsistency, both vs chi^2(5n-7); AIC: joint if ΣPC < 2(5n-7); (c) largest "
          "BUNDLE planeConsistency vs chi^2_5, and how many planes exceed its 0.999 quantile.\n"
          % (args.threshold, args.folds, args.seeds, args.seeds))
    header = ["scene", "n", "points", "DLT px", "SUBSPACE", "BUNDLE", "BUNDLE verdict",
              "SUB status", "(a) obj (8)", "p", "(b) ΣPC", "dof", "p", "AIC says",
              "(c) max PC", "p", "> 20.5"]
    rows = []
    items = [(sc, ransac_planes(src, dst, lab, args.threshold), shape)
             for sc, src, dst, lab, shape in sets]
    merton = load_merton(args.data)
    if merton is not None and not args.no_merton:
        items.append(("merton1 (3D-segmented)", (merton[0], merton[1]), merton[2]))
    for sc, (S, D), shape in items:
        n = len(S)
        scene, plane = hold_out(S, D, args.folds, args.seed_list)
        gs, gb = gains(scene, "SUBSPACE"), gains(scene, "BUNDLE")
        Hd, _ = fit(S, D, "DLT")
        Hb, rb = fit(S, D, "BUNDLE")
        _, rs = fit(S, D, "SUBSPACE")
        dof = 5 * n - 7
        pc = np.array(rb.planeConsistency)
        spc = float(pc.sum())
        rows.append([sc, n, sum(len(s) for s in S), "%.3f" % np.mean(scene["DLT"]),
                     "%+.1f ± %.1f %%" % gs, "%+.1f ± %.1f %%" % gb, verdict(*gb),
                     rs.status, "%.1f" % rs.objective, fmt_p(chi2_sf(rs.objective, dof)),
                     "%.1f" % spc, dof, fmt_p(chi2_sf(spc, dof)),
                     "joint" if spc < 2 * dof else "DLT",
                     "%.1f" % pc.max(), fmt_p(chi2_sf(pc.max(), 5)),
                     int(np.sum(pc > CHI2_5_999))])
        # per plane, for table 2
        epi = np.linalg.solve(rb.normalization[1], rb.t.ravel())
        for k in range(n):
            ab, xb = epipolar_split(Hb[k], S[k], D[k], epi)
            ad, xd = epipolar_split(Hd[k], S[k], D[k], epi)
            per_plane_rows.append([sc, k + 1, len(S[k]), "%.2f" % rb.sigmas[k],
                                   "%.3f" % plane["DLT"][k], "%.3f" % plane["BUNDLE"][k],
                                   "%+.1f %%" % (100 * (plane["BUNDLE"][k] / plane["DLT"][k] - 1)),
                                   "%.1f" % pc[k], fmt_p(chi2_sf(pc[k], 5)),
                                   "%+.3f" % (ab - ad), "%+.3f" % (xb - xd)])
    md_table(header, rows)
    return rows


def table_planes(rows):
    print("## 2. Per plane (RANSAC 3 px): hold-out errors, planeConsistency, where the misfit goes"
          "\n")
    print("Δalong², Δacross²: increase (px²) of the mean squared residual x' - Hx from the DLT to"
          " BUNDLE, along the epipolar line of the BUNDLE motion and across it. Off-plane points"
          " seen by a rigid motion move along the epipolar lines only.\n")
    md_table(["scene", "plane", "points", "σ px", "DLT px", "BUNDLE px", "gain", "PC", "p(χ²₅)",
              "Δalong²", "Δacross²"], rows)
    # Summary: planes split by planeConsistency.
    pc = np.array([float(r[7]) for r in rows if not r[0].startswith("merton")])
    g = np.array([float(r[6].split()[0]) for r in rows if not r[0].startswith("merton")])
    lines = []
    for lo, hi in ((0, 5), (5, 10), (10, CHI2_5_999), (CHI2_5_999, np.inf)):
        sel = (pc >= lo) & (pc < hi)
        if sel.any():
            lines.append(["[%g, %g)" % (lo, hi), int(sel.sum()), "%+.1f %%" % np.median(g[sel]),
                          "%d / %d" % (int(np.sum(g[sel] > 0)), int(sel.sum()))])
    rank = lambda a: np.argsort(np.argsort(a))
    rho = np.corrcoef(rank(pc), rank(g))[0, 1]
    print("AdelaideRMF planes grouped by BUNDLE planeConsistency (Spearman rank correlation of PC "
          "with the per-plane gain: %.2f):\n" % rho)
    md_table(["PC range", "planes", "median gain", "planes where BUNDLE loses"], lines)


def table_thresholds(args, sets):
    print("## 3. RANSAC threshold of the per-plane inlier selection\n")
    print("BUNDLE gain vs DLT (mean over %d fold assignments) and ΣPC, per RANSAC threshold.\n"
          % args.seeds)
    header = ["scene"] + ["%g px: points, gain, ΣPC" % t for t in args.thresholds]
    rows = []
    for sc, src, dst, lab, shape in sets:
        row = [sc]
        for th in args.thresholds:
            S, D = ransac_planes(src, dst, lab, th)
            scene, _ = hold_out(S, D, args.folds, args.seed_list, ("DLT", "BUNDLE"))
            _, rb = fit(S, D, "BUNDLE")
            row.append("%d, %+.1f %%, %.0f" % (sum(len(s) for s in S), gains(scene, "BUNDLE")[0],
                                               sum(rb.planeConsistency)))
        rows.append(row)
    md_table(header, rows)


def dedup_planes(S, D):
    """Drops repeated correspondences (the same src and dst twice: SIFT keypoints detected twice
    at one location), which can fall in a training and a held-out fold at once."""
    S2, D2 = [], []
    for s, d in zip(S, D):
        idx = np.sort(np.unique(np.hstack([s, d]), axis=0, return_index=True)[1])
        S2.append(s[idx])
        D2.append(d[idx])
    return S2, D2


def table_selection(args, sets):
    print("## 4. Inlier selection and duplicates\n")
    print("RANSAC %.3g px. 'RANSAC': each plane's own RANSAC inliers (the protocol; favours the "
          "DLT); 'joint': the labelled points within %.3g px (forward) of the BUNDLE homographies "
          "fitted on the RANSAC inliers (favours the joint model); 'both': points in both sets; "
          "'dedup': RANSAC inliers without repeated correspondences. Cells: points, SUBSPACE "
          "gain / BUNDLE gain (mean over %d assignments).\n"
          % (args.threshold, args.threshold, args.seeds))
    rows = []
    for sc, src, dst, lab, shape in sets:
        S, D = ransac_planes(src, dst, lab, args.threshold)
        SJ, DJ = joint_selected_planes(src, dst, lab, args.threshold)
        SB, DB = [], []
        for s, d, sj in zip(S, D, SJ):
            keep = (s[:, None, :] == sj[None, :, :]).all(axis=2).any(axis=1)
            SB.append(s[keep])
            DB.append(d[keep])
        row = [sc, "%d" % sum(len(s) for s in S)]
        for P, Q in ((S, D), (SJ, DJ), (SB, DB), dedup_planes(S, D)):
            scene, _ = hold_out(P, Q, args.folds, args.seed_list)
            row.append("%d: %+.1f / %+.1f %%" % (sum(len(p) for p in P),
                                                  gains(scene, "SUBSPACE")[0],
                                                  gains(scene, "BUNDLE")[0]))
        rows.append(row[:1] + row[2:])
    md_table(["scene", "RANSAC", "joint", "both", "dedup"], rows)


def table_distortion(args, sets):
    print("## 5. Lens distortion: one division-model lambda shared by both views\n")
    grid = args.lambda_grid
    print("λ grid %s. 'per fold': every training fold picks λ by the BUNDLE cost (18) in "
          "original pixels, weights of λ = 0 (median of the choices shown; corner shift = "
          "displacement of an image corner, + inwards). 'global': one λ for all scenes, the "
          "minimizer of that cost summed over the scenes, on all points. Errors in original "
          "pixels; gains vs the DLT at the same λ; 'DLT Δ' = DLT error change from λ = 0.\n"
          % ", ".join("%g" % g for g in grid))
    # global lambda: the cost summed over the scenes, on all points
    planes_of = {sc: ransac_planes(src, dst, lab, args.threshold)
                 for sc, src, dst, lab, shape in sets}
    total = np.zeros(len(grid))
    for sc, src, dst, lab, shape in sets:
        S, D = planes_of[sc]
        total += lambda_costs(S, D, shape, grid)
    lam_global = float(grid[int(np.argmin(total))])
    rows = []
    for sc, src, dst, lab, shape in sets:
        S, D = planes_of[sc]
        base, _ = hold_out(S, D, args.folds, args.seed_list, ("DLT", "BUNDLE"))
        pf, pplane = hold_out(S, D, args.folds, args.seed_list, ("DLT", "BUNDLE"), shape,
                              lam_grid=grid)
        gl, _ = hold_out(S, D, args.folds, args.seed_list, ("DLT", "BUNDLE"), shape, lam_global)
        lam_med = float(np.median(pplane["lambda"]))
        _, r0 = fit(S, D, "BUNDLE")
        _, r1 = fit([undistort(s, shape, lam_med) for s in S],
                    [undistort(d, shape, lam_med) for d in D], "BUNDLE")
        dd = lambda sc_: 100 * (np.mean(sc_["DLT"]) / np.mean(base["DLT"]) - 1)
        rows.append([sc, "%+.1f %%" % gains(base, "BUNDLE")[0],
                     "%+.3f (%+.1f px)" % (lam_med, corner_shift(shape, lam_med)),
                     "%+.1f %%" % dd(pf), "%+.1f %%" % gains(pf, "BUNDLE")[0],
                     "%.0f → %.0f" % (sum(r0.planeConsistency), sum(r1.planeConsistency)),
                     "%+.1f %%" % dd(gl), "%+.1f %%" % gains(gl, "BUNDLE")[0]])
    print("Global λ = %+.3f (summed cost %.0f at λ = 0, %.0f at λ = %+.3f).\n"
          % (lam_global, total[list(grid).index(0.0)] if 0.0 in list(grid) else float("nan"),
             total.min(), lam_global))
    md_table(["scene", "BUNDLE gain, λ = 0", "per-fold λ (corner shift)", "DLT Δ",
              "BUNDLE gain", "ΣPC λ=0 → λ", "global λ: DLT Δ", "BUNDLE gain"], rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(HERE, "..", "data"))
    ap.add_argument("--scenes", default=",".join(SCENES),
                    help="comma-separated AdelaideRMF scenes (those with < 2 planes are skipped)")
    ap.add_argument("--threshold", type=float, default=3.0, help="RANSAC threshold (px)")
    ap.add_argument("--thresholds", default="3,2,1.5,1", help="thresholds of table 3")
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--seeds", type=int, default=5, help="random fold assignments (seeds 1..N)")
    ap.add_argument("--lambdas", default="-0.06:0.08:0.01",
                    help="lambda grid of table 5, start:stop:step (stop included)")
    ap.add_argument("--tables", default="1,2,3,4,5")
    ap.add_argument("--no-merton", action="store_true", help="leave Merton College I out")
    args = ap.parse_args()
    args.scenes = [s for s in args.scenes.split(",") if s]
    args.thresholds = [float(t) for t in args.thresholds.split(",")]
    args.seed_list = list(range(1, args.seeds + 1))
    a, b, c = (float(x) for x in args.lambdas.split(":"))
    args.lambda_grid = [round(v, 6) for v in np.arange(a, b + c / 2, c)]
    if 0.0 not in args.lambda_grid:
        args.lambda_grid = sorted(args.lambda_grid + [0.0])
    tables = set(int(t) for t in args.tables.split(","))
    t0 = time.time()
    sets = scene_sets(args)
    print("# Validity of the shared-motion model on AdelaideRMF\n")
    if tables & {1, 2}:
        plane_rows = []
        table_scenes(args, sets, plane_rows)
        if 2 in tables:
            table_planes(plane_rows)
    if 3 in tables:
        table_thresholds(args, sets)
    if 4 in tables:
        table_selection(args, sets)
    if 5 in tables:
        table_distortion(args, sets)
    print("(%.0f s)" % (time.time() - t0))


if __name__ == "__main__":
    main()
