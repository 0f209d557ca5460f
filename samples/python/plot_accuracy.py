#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""The accuracy figures of doc/experiments.md, drawn with matplotlib from accuracy_table's CSV.

The layout of Chen & Suter 2009, Figs. 2-3: one panel per noise level sigma, the noise ratio r
on the abscissa, the error index (20) of every variant on the ordinate; one figure for the noisy
plane and one for the other planes, each with the means (as the paper) and with the medians.
Means carry 95 % intervals (1.96 standard errors), medians the 95 % distribution-free interval
of the median (order statistics n/2 -/+ 0.98 sqrt(n)). The ordinate of the means stops at twice
the largest median of the panel: a small plane's DLT under strong noise fails by hundreds of pixels now and
then, and its mean would flatten every other curve; a clipped mean is drawn at the top edge
with an open marker.

    scripts/plot_accuracy.sh --csv=errors.csv --out=doc/images/sect511_3planes \
        --title="Sect. 5.1.1, 3 planes"

writes <out>_noisy.png, <out>_others.png, <out>_noisy_median.png and <out>_others_median.png.
"""

import argparse
import csv
import math
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# accuracy_table's variants, in its order: the paper's colour per estimator family, dashed for
# objective (17).
STYLES = {
    "DLT": ("black", "-", "o"),
    "proposed (SUBSPACE)": ("tab:red", "-", "s"),
    "BA-DLT-0": ("tab:orange", "-", "^"),
    "BA-DLT-1": ("tab:orange", "--", "^"),
    "BA-pro-0 (BUNDLE)": ("tab:green", "-", "D"),
    "BA-pro-1": ("tab:green", "--", "D"),
    "BA-GT-0": ("tab:gray", "-", "v"),
    "BA-GT-1": ("tab:gray", "--", "v"),
    "ML": ("tab:purple", "-", "x"),
}


def read(path):
    """The CSV rows of accuracy_table (planes,sigma,ratio,variant,seed,plane,error) and the plane
    count."""
    rows = list(csv.DictReader(open(path, newline="")))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    planes = int(rows[0]["planes"])
    return rows, planes


def mean_interval(x):
    m = sum(x) / len(x)
    if len(x) < 2:
        return m, m, m
    sd = math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1))
    half = 1.96 * sd / math.sqrt(len(x))
    return m, m - half, m + half


def median_interval(x):
    s = sorted(x)
    n = len(s)
    med = s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])
    lo = max(0, int(math.floor(n / 2 - 0.98 * math.sqrt(n))))
    hi = min(n - 1, int(math.ceil(n / 2 + 0.98 * math.sqrt(n))))
    return med, s[lo], s[hi]


def figure(groups, sigmas, ratios, variants, which, use_median, title, path):
    fig, axes = plt.subplots(1, len(sigmas), figsize=(3.2 * len(sigmas) + 1.8, 3.4),
                             squeeze=False, constrained_layout=True)
    for ax, sigma in zip(axes[0], sigmas):
        intervals = [median_interval(groups[(sigma, r, v, which)])
                     for r in ratios for v in variants if groups.get((sigma, r, v, which))]
        if not intervals:
            top = 1
        elif use_median:
            top = 1.05 * max(i[2] for i in intervals)
        else:
            top = 2 * max(i[0] for i in intervals)
        for v in variants:
            colour, dash, marker = STYLES.get(v, ("tab:blue", ":", "."))
            xs, ys, lo, hi, clipped = [], [], [], [], []
            for r in ratios:
                e = groups.get((sigma, r, v, which))
                if not e:
                    continue
                c, a, b = (median_interval if use_median else mean_interval)(e)
                xs.append(r)
                ys.append(min(c, top))
                lo.append(min(c, top) - min(a, top))
                hi.append(min(b, top) - min(c, top))
                clipped.append(c > top)
            if not xs:
                continue
            ax.errorbar(xs, ys, yerr=[lo, hi], color=colour, linestyle=dash, marker=marker,
                        markersize=4, linewidth=1.2, capsize=2, label=v,
                        markerfacecolor=colour)
            cx = [x for x, c in zip(xs, clipped) if c]
            if cx:
                ax.plot(cx, [top] * len(cx), linestyle="none", marker=marker, markersize=7,
                        markerfacecolor="white", color=colour)
        ax.set_title(f"σ = {sigma:g} px", fontsize=10)
        ax.set_xlabel("noise ratio r")
        ax.set_xticks(ratios)
        ax.set_ylim(0, top * 1.03)
        ax.grid(True, linewidth=0.4, alpha=0.5)
    axes[0][0].set_ylabel(("median" if use_median else "mean") + " error index (20), px")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True, help="accuracy_table --csv output")
    ap.add_argument("--out", required=True, help="prefix of the four PNG files")
    ap.add_argument("--title", default="", help="figure title (default: from the CSV)")
    ap.add_argument("--noisy-plane", type=int, default=0,
                    help="the noisy plane, as numbered in the CSV (default: the last)")
    args = ap.parse_args()
    rows, planes = read(args.csv)
    noisy = args.noisy_plane or planes
    groups = defaultdict(list)
    sigmas, ratios, variants = [], [], []
    for row in rows:
        s, r, v = float(row["sigma"]), float(row["ratio"]), row["variant"]
        for lst, x in ((sigmas, s), (ratios, r), (variants, v)):
            if x not in lst:
                lst.append(x)
        groups[(s, r, v, int(row["plane"]) == noisy)].append(float(row["error"]))
    sigmas.sort()
    ratios.sort()
    title = args.title or f"{planes} planes"
    for which in (True, False):
        for use_median in (False, True):
            path = args.out + ("_noisy" if which else "_others") + \
                ("_median.png" if use_median else ".png")
            part = f"plane {noisy}, r times noisier" if which else f"the other {planes - 1} planes"
            figure(groups, sigmas, ratios, variants, which, use_median,
                   f"{title}: {part}, {'median' if use_median else 'mean'} error index (20)",
                   path)
            print("wrote", path)


if __name__ == "__main__":
    main()
