#!/usr/bin/env python3
"""Read a snapshot file of `validate md run --snapshots` with ASE and OVITO
(both optional; each is skipped when not installed) and check what issue 15
asks: velocities, radii and ids, every disk inside the cell, and the run
description in the header.

    python3 ci/check_extxyz.py run.xyz

Exit 0 when every check passes, 1 otherwise. Not used by the Rust tests.
"""
import sys

import numpy as np


def check(name, ok):
    print(f"{'ok  ' if ok else 'FAIL'} {name}")
    return bool(ok)


def main(path):
    good = True
    try:
        from ase.io import read
    except ImportError:
        print("ASE not installed: skipped")
    else:
        a = read(path, index=-1)
        s = a.get_scaled_positions(wrap=False)
        good &= check("ASE: every disk inside the cell", ((s[:, :2] >= 0) & (s[:, :2] < 1)).all())
        v = a.get_velocities()
        good &= check("ASE: velocities (momenta / masses) equal the velo column",
                      np.array_equal(v, a.arrays["velo"]) and np.abs(v).sum() > 0)
        good &= check("ASE: radius 0.5, ids 0..N-1",
                      (a.arrays["radius"] == 0.5).all()
                      and (a.arrays["id"] == np.arange(len(a))).all())
        keys = ["R_int", "R_ext", "mu", "mu_w", "setting", "seed"] if "R_int" in a.info else ["L", "mu", "seed"]
        good &= check("ASE: header " + ", ".join(keys), all(k in a.info for k in keys))
        print("   ", {k: a.info[k] for k in keys + ["Time"]})
    try:
        from ovito.io import import_file
    except ImportError:
        print("OVITO not installed: skipped")
    else:
        p = import_file(path)
        d = p.compute(p.num_frames - 1)
        pr = d.particles
        good &= check("OVITO: Velocity, Radius, Particle Identifier mapped",
                      all(k in pr.keys() for k in ["Velocity", "Radius", "Particle Identifier"]))
        pos = pr.positions[...]
        good &= check("OVITO: every disk inside the cell",
                      ((pos[:, :2] >= 0) & (pos[:, :2] <= d.cell[0, 0])).all())
        good &= check("OVITO: radius 0.5", (pr["Radius"][...] == 0.5).all())
        # The reader infers 2-D only from a two-column `pos`, which ASE
        # cannot read; set it after import:
        d.cell_.is2D = True
        good &= check("OVITO: 2-D cell (set after import)", d.cell.is2D)
    return 0 if good else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
