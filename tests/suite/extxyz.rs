//! Issue 15 items 1–3: the snapshot frames, read the way ASE's extended-XYZ
//! reader (`ase.io.extxyz`, 3.30) reads them.
//!
//! `AseFrame::parse` follows ASE's `_read_xyz_frame`: the comment line is
//! `key=value` pairs (a value in double quotes may hold spaces); `Lattice`
//! is nine numbers, three cell vectors one after another; `pbc` three
//! T/F; `Properties` is `name:type:columns` triplets, and ASE renames only
//! `pos` → positions, `species` → symbols, `Z` → numbers, `charge` →
//! charges; every other column becomes `atoms.arrays[name]` unchanged.
//! `Atoms.get_velocities()` is `arrays["momenta"] / masses`, masses from
//! `arrays["masses"]` (else the element's mass: 1 for the dummy `X`), and
//! zero when there is no `momenta` array: this is the bug of item 1 (a
//! `velo` column gave zero velocities in ASE).
use granular_annulus::md::observables::snapshots::{
    PROPERTIES, frame, frame_meta, frame_with, last_frame,
};
use granular_annulus::md::observables::{ObservableKind, PlanSpec, Region, RunPlan, run_md};
use granular_annulus::md::{Domain, MdConfig};
use std::collections::BTreeMap;

/// One frame as ASE holds it.
#[derive(Debug)]
struct AseFrame {
    /// `atoms.info`: the comment line's keys (Lattice, pbc, Properties removed).
    info: BTreeMap<String, String>,
    /// Cell vectors (rows).
    cell: [[f64; 3]; 3],
    pbc: [bool; 3],
    symbols: Vec<String>,
    positions: Vec<[f64; 3]>,
    /// Every other column, by ASE's name, as numbers.
    arrays: BTreeMap<String, Vec<Vec<f64>>>,
}

/// ASE's comment-line tokenizer: `key=value` or `key="a b c"`.
fn key_values(line: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut rest = line.trim();
    while !rest.is_empty() {
        let eq = rest.find('=').expect("key=value");
        let key = rest[..eq].trim().to_string();
        assert!(!key.contains(' '), "bare word before {key:?}");
        let after = &rest[eq + 1..];
        let (value, tail) = if let Some(q) = after.strip_prefix('"') {
            let end = q.find('"').expect("closing quote");
            (q[..end].to_string(), &q[end + 1..])
        } else {
            let end = after.find(' ').unwrap_or(after.len());
            (after[..end].to_string(), &after[end..])
        };
        assert!(out.insert(key.clone(), value).is_none(), "{key} twice");
        rest = tail.trim_start();
    }
    out
}

impl AseFrame {
    fn parse(text: &str) -> Self {
        let mut lines = text.lines();
        let n: usize = lines.next().unwrap().trim().parse().unwrap();
        let mut info = key_values(lines.next().unwrap());
        let lattice: Vec<f64> = info
            .remove("Lattice")
            .expect("Lattice")
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(lattice.len(), 9);
        let mut cell = [[0.0; 3]; 3];
        for (k, x) in lattice.iter().enumerate() {
            cell[k / 3][k % 3] = *x;
        }
        let pbc_text = info.remove("pbc").expect("pbc");
        let pbc_v: Vec<bool> = pbc_text.split(' ').map(|x| x == "T").collect();
        assert_eq!(pbc_v.len(), 3);
        let props = info.remove("Properties").expect("Properties");
        let fields: Vec<&str> = props.split(':').collect();
        assert_eq!(fields.len() % 3, 0, "{props}");
        let cols: Vec<(String, &str, usize)> = fields
            .chunks(3)
            .map(|c| {
                let ase = match c[0] {
                    "pos" => "positions",
                    "species" => "symbols",
                    "Z" => "numbers",
                    "charge" => "charges",
                    other => other,
                };
                assert!(["R", "I", "S", "L"].contains(&c[1]), "type {}", c[1]);
                (ase.to_string(), c[1], c[2].parse().unwrap())
            })
            .collect();
        let width: usize = cols.iter().map(|c| c.2).sum();
        let mut symbols = Vec::new();
        let mut positions = Vec::new();
        let mut arrays: BTreeMap<String, Vec<Vec<f64>>> = BTreeMap::new();
        for _ in 0..n {
            let words: Vec<&str> = lines
                .next()
                .expect("a row per atom")
                .split_whitespace()
                .collect();
            assert_eq!(words.len(), width, "row width");
            let mut at = 0;
            for (name, ty, c) in &cols {
                let w = &words[at..at + c];
                at += c;
                match (name.as_str(), *ty) {
                    ("symbols", "S") => symbols.push(w[0].to_string()),
                    ("positions", "R") => {
                        assert_eq!(*c, 3, "ASE needs three position columns");
                        positions.push([0, 1, 2].map(|k| w[k].parse::<f64>().unwrap()));
                    }
                    (_, "I") => {
                        let v = w.iter().map(|x| x.parse::<i64>().unwrap() as f64).collect();
                        arrays.entry(name.clone()).or_default().push(v);
                    }
                    (_, "R") => {
                        let v = w.iter().map(|x| x.parse::<f64>().unwrap()).collect();
                        arrays.entry(name.clone()).or_default().push(v);
                    }
                    other => panic!("column {other:?}"),
                }
            }
        }
        AseFrame {
            info,
            cell,
            pbc: [pbc_v[0], pbc_v[1], pbc_v[2]],
            symbols,
            positions,
            arrays,
        }
    }

    /// `atoms.get_velocities()`.
    fn velocities(&self) -> Vec<[f64; 3]> {
        let Some(p) = self.arrays.get("momenta") else {
            return vec![[0.0; 3]; self.positions.len()];
        };
        p.iter()
            .enumerate()
            .map(|(i, p)| {
                let m = match self.arrays.get("masses") {
                    Some(m) => m[i][0],
                    None => {
                        assert_eq!(self.symbols[i], "X");
                        1.0
                    }
                };
                [p[0] / m, p[1] / m, p[2] / m]
            })
            .collect()
    }

    /// `atoms.get_scaled_positions(wrap=False)` for an orthogonal cell.
    fn scaled(&self, i: usize) -> [f64; 3] {
        [0, 1, 2].map(|k| self.positions[i][k] / self.cell[k][k])
    }
}

#[test]
fn ase_gets_velocities_radii_ids_and_all_disks_inside_the_cell() {
    let region = Region::Annulus {
        r_int: 5.0,
        r_ext: 12.5,
    };
    let pos = [[6.0, 0.1], [-12.0, 0.0], [0.3, -11.75], [8.0, -8.0]];
    let vel = [[0.3, -0.1], [-1e-17, 2.5], [4.0, 0.0], [-0.5, -0.25]];
    let a = AseFrame::parse(&frame(region, 3.5, &pos, &vel));
    assert_eq!(a.symbols, vec!["X"; 4]);
    assert_eq!(a.pbc, [false, false, false]);
    assert_eq!(
        a.cell,
        [[25.0, 0.0, 0.0], [0.0, 25.0, 0.0], [0.0, 0.0, 1.0]]
    );
    assert_eq!(a.info["centre"], "12.5 12.5 0");
    assert_eq!(a.info["Time"], "3.5");
    assert_eq!(a.info["dimensions"], "2");
    for i in 0..pos.len() {
        // Inside the cell, which starts at 0 (ASE has no origin).
        let s = a.scaled(i);
        assert!(
            (0.0..1.0).contains(&s[0]) && (0.0..1.0).contains(&s[1]),
            "{s:?}"
        );
        assert_eq!(s[2], 0.0);
        // The shift by R_ext = 12.5, to round-off of the sum.
        approx::assert_abs_diff_eq!(a.positions[i][0] - 12.5, pos[i][0], epsilon = 1e-14);
        approx::assert_abs_diff_eq!(a.positions[i][1] - 12.5, pos[i][1], epsilon = 1e-14);
        assert_eq!(a.velocities()[i], [vel[i][0], vel[i][1], 0.0]);
        // OVITO's columns carry the same numbers.
        assert_eq!(a.arrays["velo"][i], vec![vel[i][0], vel[i][1], 0.0]);
        assert_eq!(a.arrays["radius"][i], vec![0.5]);
        assert_eq!(a.arrays["id"][i], vec![i as f64]);
    }
    // A frame without `momenta` gives ASE zero velocities: the test sees it.
    let velo_only = frame(region, 0.0, &pos, &vel).replace(
        PROPERTIES,
        "species:S:1:id:I:1:pos:R:3:velo:R:3:velo2:R:3:masses:R:1:radius:R:1",
    );
    assert!(
        AseFrame::parse(&velo_only)
            .velocities()
            .iter()
            .all(|v| *v == [0.0; 3])
    );
}

#[test]
fn box_frames_keep_the_engine_coordinates_and_periodic_flags() {
    let region = Region::PeriodicBox { side: 10.0 };
    let pos = [[0.0, 9.5], [3.25, 4.0]];
    let vel = [[1.0, 2.0], [-3.0, 0.5]];
    let a = AseFrame::parse(&frame(region, 1.0, &pos, &vel));
    assert_eq!(a.pbc, [true, true, false]);
    assert_eq!(a.info["centre"], "0 0 0");
    assert_eq!(a.positions[1], [3.25, 4.0, 0.0]);
    assert_eq!(a.velocities()[1], [-3.0, 0.5, 0.0]);
}

/// A real run: the header names the geometry, μ, μ_w, the setting and the
/// seed, the disks lie inside the cell between the walls, and the frame
/// reads back into engine coordinates.
#[test]
fn run_frames_carry_the_run_description() {
    let dir = std::env::temp_dir().join(format!("ga-extxyz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xyz = dir.join("run.xyz");
    let mut cfg = MdConfig::new(
        Domain::swapped_setting(5.0, 2.5, 1.0, Some(0.8)),
        60,
        0.9,
        11,
    )
    .expect("valid config");
    cfg = cfg.with_progress(false);
    let plan = RunPlan::new(
        PlanSpec {
            warmup_cpp: 10.0,
            cpp: 40.0,
            sample_every_cpp: 5.0,
            observe: ObservableKind::parse_list("snapshots").unwrap(),
            snapshots: Some(xyz.clone()),
            snapshot_every: 3,
            ..PlanSpec::default()
        },
        &cfg,
    )
    .expect("valid plan");
    run_md(&cfg, &plan).unwrap();
    let text = std::fs::read_to_string(&xyz).unwrap();
    let last = last_frame(&text).unwrap();
    let a = AseFrame::parse(&last.text);
    let want = [
        ("R_int", "5"),
        ("R_ext", "12.5"),
        ("Omega", "2.5"),
        ("N", "60"),
        ("mu", "0.9"),
        ("mu_w", "0.8"),
        ("setting", "swapped"),
        ("inner_wall", "inelastic"),
        ("outer_wall", "thermal"),
        ("T_w", "1"),
        ("seed", "11"),
        ("geometry", "annulus"),
    ];
    for (k, v) in want {
        assert_eq!(a.info.get(k).map(String::as_str), Some(v), "{k}");
    }
    assert!(text.lines().nth(1).unwrap().ends_with(&frame_meta(&cfg)));
    assert_eq!(a.positions.len(), 60);
    for (i, p) in a.positions.iter().enumerate() {
        let s = a.scaled(i);
        assert!((0.0..1.0).contains(&s[0]) && (0.0..1.0).contains(&s[1]));
        let r = (p[0] - 12.5).hypot(p[1] - 12.5);
        assert!(
            (5.5 - 1e-9..=12.0 + 1e-9).contains(&r),
            "disk {i} at r = {r}"
        );
        approx::assert_relative_eq!(
            last.positions[i][0],
            p[0] - 12.5,
            max_relative = 1e-15,
            epsilon = 1e-14
        );
    }
    let ids: Vec<f64> = a.arrays["id"].iter().map(|v| v[0]).collect();
    assert_eq!(ids, (0..60).map(f64::from).collect::<Vec<_>>());
    assert!(a.velocities().iter().any(|v| v[0] != 0.0));
    // frame_with with the same meta reproduces the frame's header line.
    let again = frame_with(
        Region::of(cfg.domain()),
        &frame_meta(&cfg),
        last.time,
        &last.positions,
        &vec![[0.0, 0.0]; 60],
    );
    assert_eq!(again.lines().nth(1), text.lines().rev().nth(60));
    std::fs::remove_dir_all(&dir).unwrap();
}
