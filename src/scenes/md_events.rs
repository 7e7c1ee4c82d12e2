//! Seeded short trajectories pinned exactly by their event hash, and the
//! event-count summary of tiny seeded runs.
//!
//! Platform note (VALIDATION.md, "Event hashes on every platform"): event
//! prediction and the collision rules use only +, −, ×, ÷ and √, which
//! IEEE 754 rounds correctly on every platform; the initial velocities and
//! the thermal-wall re-emission take ln, cos and sin from `md::fmath`, one
//! pure-Rust libm on every platform. So one untagged golden hash serves
//! x86_64 and aarch64, Linux and macOS alike.
use crate::harness::{
    Check, Family, GoldenItem, Rule, Scene, SceneContext, SceneMeta, SceneOutput, Suite,
};
use crate::md::{Domain, MdConfig};

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Hashes)]
}

/// (label, domain, N, μ).
fn cases() -> Vec<(&'static str, Domain, usize, f64)> {
    use crate::md::WallKind;
    vec![
        (
            "closed elastic annulus",
            Domain::Annulus {
                r_int: 10.0,
                omega: 2.0,
                inner: WallKind::Elastic,
                outer: WallKind::Elastic,
            },
            200,
            1.0,
        ),
        (
            "periodic box ν = 0.45",
            Domain::PeriodicBox {
                side: (300.0 * std::f64::consts::FRAC_PI_4 / 0.45f64).sqrt(),
            },
            300,
            1.0,
        ),
        (
            "main setting μ = 0.92",
            Domain::main_setting(10.0, 2.0, 1.0, None),
            200,
            0.92,
        ),
        (
            "swapped setting, inelastic inner μ_w = 0.99",
            Domain::swapped_setting(10.0, 2.0, 1.0, Some(0.99)),
            200,
            0.92,
        ),
    ]
}

/// Physical events of each short trajectory.
pub const EVENTS: u64 = 20_000;

/// One tiny seeded run: (event hash, collisions, all events, TC-elastic count).
pub fn tiny_run(
    domain: Domain,
    n: usize,
    mu: f64,
    seed: u64,
    perturbation: crate::perturb::Perturbation,
) -> Result<(u64, u64, u64, u64), String> {
    let cfg = MdConfig::new(domain, n, mu, seed)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation);
    let mut e = crate::md::engine::Engine::new(&cfg).map_err(|e| e.to_string())?;
    e.run_physical_events(EVENTS);
    let tc = e.view().tc_elastic_collisions;
    Ok((e.event_hash(), e.collisions(), e.events(), tc))
}

struct Hashes;

impl Scene for Hashes {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "md_event_hashes",
            "Seeded short MD trajectories (20 000 physical events; closed elastic annulus, box, main and swapped settings) pinned exactly by their event hash (the same on every platform) and their event counts",
            &[Suite::Quick, Suite::Full],
            Family::Md,
            0.2,
        )
        .seeded(401)
        .with_parameters({
                let c: Vec<_> = cases()
                    .into_iter()
                    .map(|(l, d, n, mu)| serde_json::json!({"case": l, "domain": d, "n": n, "mu": mu}))
                    .collect();
                serde_json::json!({ "cases": c, "physical_events": EVENTS })
            })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        for (i, (label, domain, n, mu)) in cases().into_iter().enumerate() {
            let key = format!("case{i}");
            match tiny_run(
                domain,
                n,
                mu,
                crate::rng::replica_seed(401, i as u32),
                ctx.perturbation,
            ) {
                Ok((hash, coll, events, tc)) => {
                    out.golden.push(GoldenItem::Text {
                        name: key,
                        value: format!(
                            "hash {hash:016x}, {coll} collisions, {events} events, {tc} TC-elastic"
                        ),
                    });
                    out.notes.push(format!("{label}: hash {hash:016x}, {coll} collisions, {events} events, {tc} TC-elastic"));
                }
                Err(e) => out.checks.push(Check::error(label, &e, Rule::Exact)),
            }
        }
        out
    }
}
