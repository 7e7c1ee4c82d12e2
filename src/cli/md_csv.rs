//! `validate md run --csv DIR`: every profile, spectrum, histogram and
//! time series of an [`MdResult`] as its own CSV in the crate's dialect
//! ([`crate::table`]: ASCII column names with the unit in brackets, the
//! provenance in the `NAME.csv.json` sidecar), plus `scalars.csv` with
//! every scalar estimate.
//!
//! Units (m = 1, d = 1, T_0 = 1, k_B = 1): lengths in d, time in
//! d (m/T_0)^(1/2), velocities in (T_0/m)^(1/2), energies and temperatures
//! in T_0, pressures in T_0/d² (2-D: force per length), densities as
//! n/n_c with n_c = 2/√3 the close-packing number density. [`units_json`]
//! says the same for the JSON result.
use crate::md::observables::{MdResult, RadialProfile, Scalar};
use crate::table::{num, render_columns};
use std::path::{Path, PathBuf};

/// Time unit.
const T: &str = "d sqrt(m/T_0)";
/// Velocity unit.
const V: &str = "sqrt(T_0/m)";
/// Pressure unit.
const P: &str = "T_0/d^2";

/// One CSV file: name and bytes.
type File = (String, crate::table::TableFile);

fn col(name: &str, unit: &str, v: impl IntoIterator<Item = Option<f64>>) -> (String, Vec<String>) {
    (format!("{name} [{unit}]"), v.into_iter().map(num).collect())
}

fn some(v: &[f64]) -> impl Iterator<Item = Option<f64>> + '_ {
    v.iter().map(|&x| Some(x))
}

fn flags(name: &str, v: &[bool]) -> (String, Vec<String>) {
    (name.to_string(), v.iter().map(|b| b.to_string()).collect())
}

/// The bin columns of a radial profile, then `value [unit]`, its error, n_eff.
fn profile_columns(p: &RadialProfile, value: &str, unit: &str) -> Vec<(String, Vec<String>)> {
    let edges = &p.r_edges;
    vec![
        col("r", "d", some(&p.r)),
        col("r/R_int", "1", some(&p.r_scaled)),
        col("r_lo", "d", edges.iter().take(p.r.len()).map(|&x| Some(x))),
        col("r_hi", "d", edges.iter().skip(1).map(|&x| Some(x))),
        col(value, unit, p.value.iter().copied()),
        col(&format!("{value}_err"), unit, p.error.iter().copied()),
        col("n_eff", "samples", p.n_eff.iter().copied()),
        flags("error_reliable", &p.reliable),
    ]
}

/// The CSV files of `r` (name → content), in a fixed order.
pub fn tables(r: &MdResult, meta: &[(&str, String)]) -> Vec<File> {
    let o = &r.observables;
    let mut t = Tables {
        meta,
        files: Vec::new(),
        scalars: Vec::new(),
    };
    if let Some(e) = &o.energy {
        energy_tables(&mut t, e);
    }
    if let Some(p) = &o.profile {
        t.add(
            "density_profile",
            "density profile n(r)/n_c per radial bin",
            profile_columns(&p.profile, "n/n_c", "1"),
        );
    }
    if let Some(x) = &o.temperature {
        temperature_tables(&mut t, x);
    }
    if let Some(p) = &o.pressure {
        pressure_tables(&mut t, p);
    }
    if let Some(s) = &o.spectrum {
        t.add(
            "spectrum",
            "azimuthal spectrum <A_k^2>/a_0^2 per mode k",
            vec![
                col("k", "1", s.k.iter().map(|&k| Some(k as f64))),
                col("<A_k^2>/a_0^2", "1", some(&s.value)),
                col("<A_k^2>/a_0^2_err", "1", some(&s.error)),
                col("n_eff", "samples", some(&s.n_eff)),
                flags("error_reliable", &s.reliable),
            ],
        );
    }
    if let Some(p) = &o.p1 {
        p1_tables(&mut t, p);
    }
    if let Some(c) = &o.com {
        com_tables(&mut t, c);
    }
    if let Some(m) = &o.mode {
        mode_tables(&mut t, m);
    }
    t.scalars_table();
    t.files
}

/// The files collected so far and the scalars for `scalars.csv`.
struct Tables<'a> {
    meta: &'a [(&'a str, String)],
    files: Vec<File>,
    scalars: Vec<(String, &'a Scalar, &'static str)>,
}

impl<'a> Tables<'a> {
    /// Add the file `name.csv` (`what` in its provenance lines).
    fn add(&mut self, name: &str, what: &str, cols: Vec<(String, Vec<String>)>) {
        let mut m = self.meta.to_vec();
        m.push(("table", what.to_string()));
        self.files
            .push((format!("{name}.csv"), render_columns(&m, &cols)));
    }

    /// Add a row of `scalars.csv`.
    fn scalar(&mut self, name: &str, s: &'a Scalar, unit: &'static str) {
        self.scalars.push((name.to_string(), s, unit));
    }

    /// Add `scalars.csv`: every scalar estimate.
    fn scalars_table(&mut self) {
        let scalars = &self.scalars;
        let cols = vec![
            (
                "quantity".to_string(),
                scalars.iter().map(|s| s.0.clone()).collect(),
            ),
            (
                "unit".into(),
                scalars.iter().map(|s| s.2.to_string()).collect(),
            ),
            (
                "value".into(),
                scalars.iter().map(|s| num(Some(s.1.value))).collect(),
            ),
            (
                "error".into(),
                scalars.iter().map(|s| num(Some(s.1.error))).collect(),
            ),
            (
                "n_eff [samples]".into(),
                scalars.iter().map(|s| num(Some(s.1.n_eff))).collect(),
            ),
            (
                "tau_int [samples]".into(),
                scalars.iter().map(|s| num(Some(s.1.tau_int))).collect(),
            ),
            (
                "error_reliable".into(),
                scalars.iter().map(|s| s.1.reliable.to_string()).collect(),
            ),
        ];
        self.add(
            "scalars",
            "every scalar estimate: mean, block-averaged standard error (in the unit of the row)",
            cols,
        );
    }
}

/// The kinetic-energy series.
fn energy_tables<'a>(t: &mut Tables<'a>, e: &'a crate::md::observables::energy::EnergyResult) {
    t.add(
        "energy_series",
        "kinetic energy at each sample (time series)",
        vec![
            col("t", T, some(&e.time)),
            col("cpp", "collisions per disk", some(&e.cpp)),
            col("E_kin", "T_0", some(&e.kinetic_energy)),
        ],
    );
    t.scalar("energy.mean", &e.mean, "T_0");
    t.scalar("energy.per_disk", &e.per_disk, "T_0");
}

/// The temperature profiles and velocity samples.
fn temperature_tables<'a>(
    tb: &mut Tables<'a>,
    t: &'a crate::md::observables::temperature::TemperatureResult,
) {
    for (name, prof, what) in [
        (
            "temperature_profile",
            &t.profile,
            "T(r) = (T_r + T_theta)/2",
        ),
        ("temperature_radial_profile", &t.radial_profile, "T_r(r)"),
        (
            "temperature_azimuthal_profile",
            &t.azimuthal_profile,
            "T_theta(r)",
        ),
    ] {
        if let Some(p) = prof {
            tb.add(name, what, profile_columns(p, "T", "T_0"));
        }
    }
    if !t.velocity_samples.is_empty() {
        tb.add(
            "velocity_samples",
            "subsample of lab-frame velocity components (histogram input)",
            vec![
                col("v_x", V, t.velocity_samples.iter().map(|v| Some(v[0]))),
                col("v_y", V, t.velocity_samples.iter().map(|v| Some(v[1]))),
            ],
        );
    }
    tb.scalar("temperature.global", &t.global, "T_0");
    tb.scalar("temperature.mean_vx2", &t.mean_vx2, "T_0/m");
    tb.scalar("temperature.mean_vy2", &t.mean_vy2, "T_0/m");
    if let Some(s) = &t.mean_vr2 {
        tb.scalar("temperature.mean_vr2", s, "T_0/m");
    }
    if let Some(s) = &t.mean_vt2 {
        tb.scalar("temperature.mean_vt2", s, "T_0/m");
    }
}

/// The pressure profiles.
fn pressure_tables<'a>(
    t: &mut Tables<'a>,
    p: &'a crate::md::observables::pressure::PressureResult,
) {
    if let Some(pr) = &p.profile {
        t.add(
            "pressure_profile",
            "local collisional-virial pressure P(r) per radial bin",
            profile_columns(pr, "p", P),
        );
    }
    if let Some(pr) = &p.reduced_profile {
        t.add(
            "pressure_reduced_profile",
            "local P/(n T) per radial bin",
            profile_columns(pr, "p/(nT)", "1"),
        );
    }
    if let Some(s) = &p.pressure {
        t.scalar("pressure.p", s, P);
    }
    if let Some(s) = &p.reduced {
        t.scalar("pressure.reduced", s, "1");
    }
    if let Some(s) = &p.wall_inner {
        t.scalar("pressure.wall_inner", s, P);
    }
    if let Some(s) = &p.wall_outer {
        t.scalar("pressure.wall_outer", s, P);
    }
}

/// The P_1 histogram and the A_1² series.
fn p1_tables<'a>(t: &mut Tables<'a>, p: &'a crate::md::observables::p1::P1Result) {
    t.add(
        "p1_histogram",
        "normalised histogram P_1 of A_1^2/a_0^2",
        vec![
            col("A_1^2/a_0^2", "1", some(&p.bins)),
            col(
                "bin_lo",
                "1",
                p.edges.iter().take(p.bins.len()).map(|&x| Some(x)),
            ),
            col("bin_hi", "1", p.edges.iter().skip(1).map(|&x| Some(x))),
            col("P_1", "1", some(&p.density)),
            col("P_1_err", "1", some(&p.error)),
        ],
    );
    if !p.series.is_empty() {
        t.add(
            "p1_series",
            "A_1^2/a_0^2 at each sample (time series)",
            vec![
                col("sample", "1", (0..p.series.len()).map(|i| Some(i as f64))),
                col("A_1^2/a_0^2", "1", some(&p.series)),
            ],
        );
    }
    t.scalar("p1.mean", &p.mean, "1");
}

/// The centre-of-mass series.
fn com_tables<'a>(t: &mut Tables<'a>, c: &'a crate::md::observables::com::ComResult) {
    t.add(
        "com_series",
        "centre of mass at each sample (time series)",
        vec![
            col("t", T, some(&c.time)),
            col("x_com", "d", some(&c.x)),
            col("y_com", "d", some(&c.y)),
        ],
    );
    t.scalar("com.radius", &c.radius, "d");
}

/// The Fourier-mode series, one row per (sample, k) (long format: a
/// pandas pivot gives one column per k).
fn mode_tables(t: &mut Tables<'_>, m: &crate::md::observables::mode::ModeResult) {
    let samples = m.time.len();
    let rows = |f: &dyn Fn(usize, usize) -> f64| -> Vec<Option<f64>> {
        (0..samples)
            .flat_map(|s| (0..m.k.len()).map(move |k| (s, k)))
            .map(|(s, k)| Some(f(s, k)))
            .collect()
    };
    t.add(
        "mode_series",
        "complex Fourier modes a_k = (1/N) sum_j exp(i k theta_j) and A_k^2/a_0^2 = 4|a_k|^2 at each sample (time series, one row per sample and k)",
        vec![
            col("t", T, rows(&|s, _| m.time[s])),
            col("k", "1", rows(&|_, k| m.k[k] as f64)),
            col("Re a_k", "1", rows(&|s, k| m.re[k][s])),
            col("Im a_k", "1", rows(&|s, k| m.im[k][s])),
            col("A_k^2/a_0^2", "1", rows(&|s, k| m.a_sq[k][s])),
        ],
    );
}

/// Write [`tables`] into `dir` (created if missing), each file atomically
/// (`-`: one after another on standard output, [`crate::io::write_in_folder`]).
/// Returns the files written.
///
/// # Errors
/// [`crate::md::observables::RunError::Io`] naming the file or folder.
pub fn write(
    dir: &Path,
    r: &MdResult,
    meta: &[(&str, String)],
) -> Result<Vec<PathBuf>, crate::md::observables::RunError> {
    let mut out = Vec::new();
    for (name, t) in tables(r, meta) {
        let path = crate::table::write_in_folder(dir, &name, &t).map_err(|source| {
            crate::md::observables::RunError::Io {
                path: dir.join(&name).display().to_string(),
                source,
            }
        })?;
        out.push(path);
    }
    Ok(out)
}

/// The unit of each value of the JSON result, by its path
/// (`observables.profile.value` → `n/n_c`), as the JSON's `units` object.
pub fn units_json() -> serde_json::Value {
    serde_json::json!({
        "convention": "m = 1, d = 1 (disk diameter), T_0 = 1 (initial temperature), k_B = 1; n_c = 2/sqrt(3) close packing",
        "time": T,
        "seconds": "s (wall clock)",
        "collisions_per_second": "1/s (wall clock)",
        "parameters.config.domain": "d (radii, side); temperature T_0",
        "parameters.plan.warmup_cpp": "collisions per disk",
        "parameters.plan.cpp": "collisions per disk",
        "observables.*.r": "d",
        "observables.*.r_edges": "d",
        "observables.*.r_scaled": "R_int",
        "observables.*.error": "same unit as the value it belongs to (one standard error, block averages)",
        "observables.*.n_eff": "samples",
        "observables.*.tau_int": "samples",
        "observables.energy": "T_0",
        "observables.energy.time": T,
        "observables.energy.cpp": "collisions per disk",
        "observables.profile.value": "n/n_c",
        "observables.profile.integral": "disks (equals N)",
        "observables.temperature": "T_0",
        "observables.temperature.mean_vx2": "T_0/m",
        "observables.temperature.velocity_samples": V,
        "observables.pressure.value": P,
        "observables.pressure.profile": P,
        "observables.pressure.reduced": "1 (p/(n T))",
        "observables.pressure.reduced_profile": "1 (p/(n T))",
        "observables.pressure.wall_inner": P,
        "observables.pressure.wall_outer": P,
        "observables.spectrum.value": "1 (<A_k^2>/a_0^2)",
        "observables.p1.bins": "1 (A_1^2/a_0^2)",
        "observables.p1.density": "1 (probability density of A_1^2/a_0^2)",
        "observables.com": "d",
        "observables.com.time": T,
        "observables.mode.time": T,
        "observables.mode.re": "1 (Re a_k)",
        "observables.mode.im": "1 (Im a_k)",
        "observables.mode.a_sq": "1 (A_k^2/a_0^2 = 4|a_k|^2)",
    })
}
