#!/usr/bin/env python3
"""Redraw a report figure from the CSV written beside its SVG, with
matplotlib (optional: the Rust suite never calls this).

    python3 ci/plot.py target/ci/report_plots/md_profile_fig1_quick__profile.csv [-o fig.pdf]

Reads the crate's CSV dialect (src/table.rs): `#` lines with the title,
the axes (with their units; "(log axis)" marks a log scale) and the
provenance, then the columns `series,style,<x>,<y>,error` of the report
plots (`style` is `points` or `line`). The figure uses the report's
look: Okabe-Ito colours without yellow, one marker and one dash per
series, error bars, legend outside the axes. Default output: the CSV's
name with `.pdf`.

Tables that are not plot data (e.g. `paper_fig8_quick__points.csv`) are
refused with a message; load those with
`pandas.read_csv(path, comment="#")`.
"""
import argparse
import sys

PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#56B4E9", "#E69F00", "#000000"]
MARKERS = ["o", "s", "^", "D", "x"]
DASHES = ["-", "--", ":", (0, (3.5, 2.5))]


def read(path):
    import pandas as pd

    meta = {}
    with open(path, encoding="ascii") as f:
        for line in f:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].partition(":")
            meta[key.strip()] = value.strip()
    df = pd.read_csv(path, comment="#")
    return meta, df


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--out", help="output file (any matplotlib format)")
    a = ap.parse_args()
    meta, df = read(a.csv)
    cols = list(df.columns)
    if cols[:2] != ["series", "style"] or len(cols) != 5 or cols[4] != "error":
        sys.exit(f"{a.csv}: not report plot data (columns {cols}); read it with pandas.read_csv(path, comment='#')")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xcol, ycol = cols[2], cols[3]
    fig, ax = plt.subplots(figsize=(7.2, 4.8), layout="constrained")
    for k, (label, g) in enumerate(df.groupby("series", sort=False)):
        colour = PALETTE[k % len(PALETTE)]
        if (g["style"] == "points").all():
            err = g["error"] if g["error"].notna().any() else None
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
    out = a.out or a.csv.rsplit(".", 1)[0] + ".pdf"
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
