#!/usr/bin/env python3
"""Redraw a report figure from the CSV written beside its SVG, with
matplotlib (optional: the Rust suite never calls this).

    python3 ci/plot.py target/ci/report_plots/md_profile_fig1_quick__profile.csv [-o fig.pdf]
    python3 ci/plot.py golden/figures/fig8_points.csv      # Fig. 8 from its three tables
    python3 ci/plot.py --fig8 golden/figures [-o fig8.pdf]  # the same

Reads the crate's CSV dialect (src/table.rs): `pandas.read_csv(path)`
with no arguments; the title, the axes (with their units; "(log axis)"
marks a log scale) and the provenance are in the sidecar `NAME.csv.json`
("meta": plot, title, x, y). Report plot data has the columns
`series,style,<x>,<y>,error [unit]` (`style` is `points` or `line`).
Files of the first dialect (`#` lines with the same keys, last column
`error`) are still read. The figure uses the report's look: Okabe-Ito
colours without yellow, one marker and one dash per series, error bars,
legend outside the axes. Default output: the CSV's name with `.pdf`.

Fig. 8 (`fig8_points.csv`, `fig8_lines.csv`, `fig8_binodal.csv` of
`validate figures`) is drawn as `validate figures` draws it: the MD grid
points by their P_1 class, the hydrostatic lines (k = 1 marginal
borders, spinodal, 2-D binodal) and the MD binodal estimate.

Tables that are neither (e.g. `paper_fig8_quick__points.csv`) are
refused with a message; load those with `pandas.read_csv(path)`.
"""
import argparse
import json
import math
import os
import re
import sys

PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#56B4E9", "#E69F00", "#000000"]
MARKERS = ["o", "s", "^", "D", "x"]
DASHES = ["-", "--", ":", (0, (3.5, 2.5))]


def read(path):
    """(meta, DataFrame) of a table: meta from the sidecar, or from the
    `#` lines of a first-dialect file."""
    import pandas as pd

    side = path + ".json"
    if os.path.exists(side):
        with open(side, encoding="utf-8") as f:
            meta = json.load(f).get("meta", {})
        meta = {k: v if isinstance(v, str) else json.dumps(v) for k, v in meta.items()}
        return meta, pd.read_csv(path)
    meta = {}
    with open(path, encoding="ascii") as f:
        for line in f:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].partition(":")
            meta[key.strip()] = value.strip()
    return meta, pd.read_csv(path, comment="#" if meta else None)


def key(name):
    """A column's name without its unit: `f_low [1]` -> `f_low`."""
    return re.sub(r"\s*\[[^\]]*\]", "", name).strip()


def column(df, name):
    """The column `name`, with or without its unit."""
    for c in df.columns:
        if key(c) == name:
            return df[c]
    sys.exit(f"no column {name!r} (columns {list(df.columns)})")


def is_plot_data(cols):
    return (
        len(cols) == 5
        and cols[:2] == ["series", "style"]
        and (cols[4] == "error" or cols[4].startswith("error ["))
    )


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_plot(path, meta, df, out):
    plt = pyplot()
    cols = list(df.columns)
    xcol, ycol, ecol = cols[2], cols[3], cols[4]
    fig, ax = plt.subplots(figsize=(7.2, 4.8), layout="constrained")
    for k, (label, g) in enumerate(df.groupby("series", sort=False)):
        colour = PALETTE[k % len(PALETTE)]
        if (g["style"] == "points").all():
            err = g[ecol] if g[ecol].notna().any() else None
            ax.errorbar(g[xcol], g[ycol], yerr=err, fmt=MARKERS[k % len(MARKERS)],
                        mfc="none", color=colour, capsize=3, ms=5, label=label)
        else:
            ax.plot(g[xcol], g[ycol], linestyle=DASHES[k % len(DASHES)], color=colour, lw=1.8, label=label)
    x_meta, y_meta = meta.get("x", xcol), meta.get("y", ycol)
    if "(log axis)" in x_meta:
        ax.set_xscale("log")
    if "(log axis)" in y_meta:
        ax.set_yscale("log")
    ax.set_xlabel(x_meta.replace(" (log axis)", ""))
    ax.set_ylabel(y_meta.replace(" (log axis)", ""))
    ax.set_title(meta.get("title", ""), fontsize=11)
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    fig.savefig(out)


def runs(omega, values):
    """Consecutive (Omega, f) pieces of a line, broken where f is missing."""
    out, cur = [], []
    for o, v in zip(omega, values):
        if v is None or (isinstance(v, float) and math.isnan(v)):
            if cur:
                out.append(cur)
            cur = []
        else:
            cur.append((o, v))
    if cur:
        out.append(cur)
    return out


# Line kinds of fig8_lines.csv as phase.rs draws them: colour, dash, width, label.
LINE_LOOK = {
    "spinodal": (PALETTE[0], "--", 2.0, "spinodal f_1(Omega), f_2(Omega) (dP/df = 0)"),
    "marginal": ("#000000", "-", 2.0, "hydrostatic k = 1 instability borders f_min(Omega), f_max(Omega)"),
    "binodal": (PALETTE[2], "-", 3.0, "hydrostatic binodal (2-D: fold or marginal point)"),
}

# P_1 classes of fig8_points.csv: label, colour, marker, filled.
CLASS_LOOK = {
    "phase_separated": ("MD phase separated (P_1 maximum away from 0)", PALETTE[1], "o", True),
    "annular": ("MD annular (P_1 maximum at 0)", PALETTE[1], "o", False),
    "uncertain": ("MD uncertain (seeds disagree)", "#000000", "x", False),
    "failed": ("MD failed (no P_1)", "#787878", "^", True),
}


def draw_fig8(folder, out):
    pts_meta, pts = read(os.path.join(folder, "fig8_points.csv"))
    _, lines = read(os.path.join(folder, "fig8_lines.csv"))
    _, binodal = read(os.path.join(folder, "fig8_binodal.csv"))
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.2, 5.4), layout="constrained")
    kinds = column(lines, "line")
    for kind in dict.fromkeys(kinds):
        g = lines[kinds == kind].sort_values(by=[c for c in lines.columns if key(c) == "omega"][0])
        colour, dash, width, label = LINE_LOOK.get(kind, ("#000000", "-", 1.5, kind))
        first = True
        for side in ("f_low", "f_high"):
            for run in runs(list(column(g, "omega")), list(column(g, side))):
                xs, ys = zip(*run)
                ax.plot(xs, ys, linestyle=dash, color=colour, lw=width / 1.5,
                        label=label if first else None, marker="_" if len(run) == 1 else None)
                first = False
    first = True
    for side in ("f_low", "f_high"):
        o, f = column(binodal, "omega"), column(binodal, side)
        ok = f.notna()
        if ok.sum() >= 2:
            ax.plot(o[ok], f[ok], linestyle=":", color=PALETTE[3], lw=2.5 / 1.5,
                    label="estimated binodal (MD)" if first else None)
            first = False
    classes = column(pts, "classification")
    for cls, (label, colour, marker, filled) in CLASS_LOOK.items():
        g = pts[classes == cls]
        if len(g) == 0:
            continue
        ax.scatter(column(g, "omega"), column(g, "f"), marker=marker, s=30,
                   facecolors=colour if filled or marker == "x" else "none",
                   edgecolors=colour if marker != "x" else None, linewidths=1.5, label=label)
    ax.set_xlabel("Omega = R_ext/R_int [1]")
    ax.set_ylabel("area fraction f [1]")
    ax.set_title("Fig. 8: Omega-f phase diagram, Lambda = 81.09 (main setting)", fontsize=11)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", ncols=1, fontsize=8, frameon=False)
    fig.savefig(out)
    return pts_meta


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="?", help="report plot data, or fig8_points.csv")
    ap.add_argument("--fig8", metavar="DIR", help="draw Fig. 8 from DIR/fig8_{points,lines,binodal}.csv")
    ap.add_argument("-o", "--out", help="output file (any matplotlib format)")
    a = ap.parse_args()
    if a.fig8 is None and a.csv is None:
        ap.error("give a CSV or --fig8 DIR")
    if a.fig8 is None and os.path.basename(a.csv) == "fig8_points.csv":
        a.fig8 = os.path.dirname(a.csv) or "."
    if a.fig8 is not None:
        out = a.out or os.path.join(a.fig8, "fig8.pdf")
        draw_fig8(a.fig8, out)
        print(out)
        return
    meta, df = read(a.csv)
    cols = list(df.columns)
    if not is_plot_data(cols):
        sys.exit(f"{a.csv}: not report plot data (columns {cols}); read it with pandas.read_csv(path)")
    out = a.out or a.csv.rsplit(".", 1)[0] + ".pdf"
    draw_plot(a.csv, meta, df, out)
    print(out)


if __name__ == "__main__":
    main()
