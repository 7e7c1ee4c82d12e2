#!/usr/bin/env python3
"""Check that CSV tables are in the crate's one dialect (src/table.rs,
issue 26 item 2), as a pandas user meets them (optional: the Rust suite
never calls this; it is not part of .ci/run).

    python3 ci/check_csv.py                      # golden/ and golden/figures/
    python3 ci/check_csv.py out/ run.csv [-r]    # these folders and files only
    python3 ci/check_csv.py --golden out/        # both

Every `*.csv` of a folder (with `-r`: of its subfolders too) is loaded
with `pandas.read_csv(path)` and no arguments, and fails if
* it has a line starting with `#` (provenance belongs in the sidecar);
* pandas cannot parse it, or a column name is not ASCII;
* a number column (numeric dtype, not boolean, not all empty) has no
  unit `[...]` in its name (`r [d]`, `k [1]` for a pure number); a
  long-format table with a text column named `unit` (one unit per row,
  e.g. `md run --csv`'s `scalars.csv`) is exempt, and counted;
* a column whose values are all integral has a value written with `.0`;
* its sidecar `NAME.csv.json` is missing, is not JSON, has no `meta`
  object, or lists other `columns` than the header.
Prints one line per failing file and a summary; exit code 1 if any
file fails, 2 if there is no CSV at all.
"""
import argparse
import glob
import json
import math
import os
import re
import sys
import warnings

DEFAULT = ["golden", "golden/figures"]
UNIT = re.compile(r"\[[^\]]*\]")


def files_of(paths, recursive):
    out = []
    for p in paths:
        if os.path.isdir(p):
            pattern = os.path.join(p, "**", "*.csv") if recursive else os.path.join(p, "*.csv")
            out.extend(sorted(glob.glob(pattern, recursive=recursive)))
        elif os.path.isfile(p):
            out.append(p)
        else:
            print(f"{p}: no such file or folder", file=sys.stderr)
    return list(dict.fromkeys(out))


def integral(v):
    try:
        x = float(v)
    except ValueError:
        return False
    return math.isfinite(x) and x == int(x)


def check(path):
    """The problems of one file as (kind, message) (empty: in the
    dialect), and notes."""
    import pandas as pd

    problems, notes = [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    hashes = [i + 1 for i, line in enumerate(text.splitlines()) if line.startswith("#")]
    if hashes:
        problems.append(("`#` line", f"`#` line(s) at line {hashes[0]}" + (f" (+{len(hashes) - 1})" if len(hashes) > 1 else "")))
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            df = pd.read_csv(path)
        for w in caught:
            notes.append("pandas: " + str(w.message).split(".")[0])
        raw = pd.read_csv(path, dtype=str, keep_default_na=False)
    except Exception as e:  # noqa: BLE001 -- any parse failure is the finding
        problems.append(("pandas.read_csv fails", "pandas.read_csv fails: " + " ".join(str(e).split())))
        return problems, notes
    cols = [str(c) for c in df.columns]
    per_row_units = "unit" in cols and not pd.api.types.is_numeric_dtype(df["unit"])
    for c in cols:
        if not c.isascii():
            problems.append(("non-ASCII column name", f"column {c!r}: not ASCII"))
        s = df[c]
        if pd.api.types.is_bool_dtype(s) or not pd.api.types.is_numeric_dtype(s) or s.isna().all():
            continue
        if not UNIT.search(c):
            if per_row_units:
                notes.append(f"column {c!r}: unit per row (column `unit`)")
            else:
                problems.append(("number column without a unit", f"number column {c!r}: no unit [..] in its name"))
        fields = [v for v in raw[c] if v != ""]
        if fields and all(integral(v) for v in fields):
            bad = [v for v in fields if v.endswith(".0")]
            if bad:
                problems.append(("integral column written with .0", f"integral column {c!r} written with .0 ({bad[0]!r})"))
    side = path + ".json"
    if not os.path.exists(side):
        problems.append(("no sidecar", "no sidecar " + os.path.basename(side)))
    else:
        try:
            with open(side, encoding="utf-8") as f:
                j = json.load(f)
        except (OSError, ValueError) as e:
            problems.append(("sidecar unparsable", f"sidecar {os.path.basename(side)} unparsable: {e}"))
        else:
            if not isinstance(j, dict) or not isinstance(j.get("meta"), dict):
                problems.append(("sidecar without meta", "sidecar has no `meta` object"))
            elif j.get("columns") is not None and list(j["columns"]) != cols:
                problems.append(("sidecar columns differ", "sidecar `columns` differ from the header"))
    return problems, notes


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", help="folders and CSV files (default: golden/ and golden/figures/)")
    ap.add_argument("--golden", action="store_true", help="check golden/ and golden/figures/ as well")
    ap.add_argument("-r", "--recursive", action="store_true", help="also the CSVs in subfolders")
    ap.add_argument("-v", "--verbose", action="store_true", help="one line per file, notes included")
    a = ap.parse_args()
    paths = a.paths or DEFAULT
    if a.golden and a.paths:
        paths = DEFAULT + a.paths
    files = files_of(paths, a.recursive)
    if not files:
        print(f"no CSV in {' '.join(paths)}")
        return 2
    failed, kinds, noted = 0, {}, 0
    for p in files:
        problems, notes = check(p)
        noted += bool(notes)
        if problems:
            failed += 1
            print(f"FAIL {p}: " + "; ".join(m for _, m in problems))
            for k in dict.fromkeys(k for k, _ in problems):
                kinds[k] = kinds.get(k, 0) + 1
        elif a.verbose:
            print(f"ok   {p}" + (": " + "; ".join(notes) if notes else ""))
    print(f"{len(files) - failed} of {len(files)} CSV files in the dialect, {failed} failing"
          + (f" ({noted} with units per row)" if noted else ""))
    for k, n in sorted(kinds.items(), key=lambda x: -x[1]):
        print(f"  {n:4d} file(s): {k}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
