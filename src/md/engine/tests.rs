//! Engine unit tests: storage order, record widths, regrids.
use super::*;
use crate::md::config::{Domain, WallKind, box_side_for_nu};

/// Hash and full checkpoint after `events` events, re-sorting the
/// storage order every `every` steps (`None`: never, not even the
/// periodic refresh).
fn run(cfg: &MdConfig, every: Option<u64>, events: u64) -> (u64, Checkpoint) {
    let mut e = Engine::new(cfg).expect("valid case");
    if every.is_none() {
        e.reorder_at = u64::MAX;
    }
    let mut steps = 0u64;
    while e.st.events < events {
        if let Some(k) = every
            && steps.is_multiple_of(k)
        {
            e.reorder().expect("consistent state");
            e.reorder_at = u64::MAX;
        }
        steps += 1;
        if e.step(f64::INFINITY).is_none() {
            break;
        }
    }
    (e.event_hash(), e.checkpoint())
}

#[test]
fn storage_order_never_changes_results() {
    let side = box_side_for_nu(300, 0.45).expect("valid density");
    let boxed = MdConfig::new(Domain::PeriodicBox { side }, 300, 1.0, 3).expect("valid config");
    let annulus = MdConfig::new(
        Domain::Annulus {
            r_int: 10.0,
            omega: 2.0,
            inner: WallKind::Thermal { temperature: 1.0 },
            outer: WallKind::Elastic,
        },
        200,
        0.92,
        5,
    )
    .expect("valid config");
    for cfg in [boxed, annulus] {
        let (h0, c0) = run(&cfg, None, 20_000);
        for every in [1, 7, 997] {
            let (h, c) = run(&cfg, Some(every), 20_000);
            assert_eq!(
                h, h0,
                "event hash changed with re-sorting every {every} steps"
            );
            assert!(c == c0, "state changed with re-sorting every {every} steps");
        }
    }
}

#[test]
fn every_cell_record_width_finds_every_contact() {
    // box sides giving 4-, 8- and 16-slot cell records (side 7.5 on 5
    // cells of 1.5 a side, which hold up to 6 centres; side 25 on 5 cells
    // of 5, records fitted to the occupancy); a candidate lost by the
    // gather shows up as an overlap in the audit after a few collisions
    for (side, n, cells, width) in [
        (7.5, 30, Some(5), 8),
        (12.0, 80, None, 4),
        (25.0, 200, Some(5), 16),
    ] {
        let mut cfg = MdConfig::new(Domain::PeriodicBox { side }, n, 1.0, 9).expect("valid config");
        cfg = cfg.with_audit(true);
        let mut e = Engine::new(&cfg).expect("valid case");
        if let Some(m) = cells {
            e.regrid(m);
        }
        assert_eq!(e.stride - 1, width, "side {side}");
        let run = e
            .run(Stop::Events(100_000), SampleSchedule::none(), &mut [])
            .expect("no overlap, energy conserved");
        assert!(
            run.collisions > 20_000,
            "side {side}: {} collisions",
            run.collisions
        );
        // the branch-free gather returns exactly the members of the
        // 3 × 3 block, then the padding disk
        assert_gather_finds_the_block(&e, &format!("side {side}"));
    }
}

/// The branch-free gather returns exactly the members of each disk's
/// 3 × 3 block, then the padding disk (the disk itself).
fn assert_gather_finds_the_block(e: &Engine, case: &str) {
    let mut buf = vec![0u32; e.gather_buf.len()];
    for i in 0..e.st.n {
        let cells = e.block(e.st.d[i].cx, e.st.d[i].cy);
        let len = e.gather(&cells, &mut buf, i);
        let mut got = buf[..len].to_vec();
        let mut want: Vec<u32> = cells.iter().flat_map(|&c| e.members(c).to_vec()).collect();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want, "{case}, disk {i}");
        assert_eq!(buf[len] as usize, i, "{case}, disk {i}");
    }
}

#[test]
fn wide_records_grow_and_regrids_keep_the_event_sequence() {
    // a dilute annulus gets cells several diameters wide with records
    // fitted to the occupancy; growing them (forced here down to the
    // smallest capacity) and regridding must leave the physical event
    // sequence and the audit clean
    let mut cfg = MdConfig::new(
        Domain::Annulus {
            r_int: 10.0,
            omega: 4.0,
            inner: WallKind::Thermal { temperature: 1.0 },
            outer: WallKind::Elastic,
        },
        60,
        0.92,
        4,
    )
    .expect("valid config");
    cfg = cfg.with_audit(true);
    let mut a = Engine::new(&cfg).expect("valid case");
    assert!(a.s >= 2.0, "dilute gas keeps a fine grid: s = {}", a.s);
    let mut b = a.clone();
    b.resize_records(4);
    for i in 0..b.st.n {
        b.link_growing(i);
    }
    assert_gather_finds_the_block(&b, "grown records");
    let ra = a
        .run(Stop::Events(200_000), SampleSchedule::none(), &mut [])
        .expect("audit clean");
    let rb = b
        .run(Stop::Events(200_000), SampleSchedule::none(), &mut [])
        .expect("audit clean");
    assert_eq!(ra.collisions, rb.collisions);
    assert_eq!(a.event_hash(), b.event_hash());
    assert!(ra.collisions > 5_000, "{} collisions", ra.collisions);
    // a grid forced to the finest one gives the same physics
    let mut c = Engine::new(&cfg).expect("valid case");
    c.regrid(grid::finest_cells(&c.st.geom));
    c.next_regrid = u64::MAX;
    // (6 241 cells for 60 disks: the records are a pool, and the gather
    // still returns exactly each block's members)
    assert!(c.pooled());
    assert_gather_finds_the_block(&c, "pooled records");
    for i in 0..c.st.n {
        let own = c.cell_index(c.st.d[i].cx, c.st.d[i].cy).expect("inside");
        assert!(c.members(own).contains(&(i as u32)));
    }
    // the same number of physical events (crossings differ with the grid)
    c.run_physical_events(a.physical_events());
    assert_eq!(
        c.event_hash(),
        a.event_hash(),
        "grid changed the event sequence"
    );
    c.audit_full().expect("audit clean");
}

#[test]
fn calendar_layout_gives_every_internal_node_four_children() {
    use calendar::{ROOT, parent, tree_layout};
    for n in 0..200 {
        let (leaf_base, groups) = tree_layout(n);
        let slots = 4 * groups;
        // n leaves fit, with at most 2 padding leaves
        assert!(
            leaf_base + n.max(1) <= slots && slots - (leaf_base + n) <= 3,
            "n = {n}"
        );
        // the children groups of the internal nodes are groups 1 … groups − 1,
        // each once; every leaf's path ends at the root
        let children: Vec<usize> = (ROOT..leaf_base).map(|s| s - 2).collect();
        assert_eq!(children, (1..groups).collect::<Vec<_>>(), "n = {n}");
        for s in 4..slots {
            assert_eq!(parent(s) - 2, s >> 2, "n = {n}, s = {s}");
        }
    }
}

#[test]
fn calendar_nodes_are_the_min_of_their_groups() {
    let side = box_side_for_nu(301, 0.45).expect("valid density");
    let cfg = MdConfig::new(Domain::PeriodicBox { side }, 301, 1.0, 5).expect("valid config");
    let mut e = Engine::new(&cfg).expect("valid case");
    for _ in 0..5000 {
        e.step(f64::INFINITY).expect("an event is due");
    }
    let mut least = u128::MAX;
    for i in 0..e.st.n {
        assert_eq!(e.node(e.leaf_base + i), e.leaf_key(i), "leaf {i}");
        least = least.min(e.leaf_key(i));
    }
    for s in calendar::ROOT..e.leaf_base {
        let g = e.nodes[s - 2].0;
        assert_eq!(e.node(s), g.into_iter().min().unwrap(), "node {s}");
    }
    assert_eq!(e.top(), least);
}

#[test]
fn grids_between_the_pool_thresholds_stay_within_the_memory_budget() {
    let total = |e: &Engine| {
        let (per_disk, grid) = e.memory_bytes();
        per_disk + grid as f64 / e.st.n as f64
    };
    // the Ω = 4, N = 5267 paper state on cells ≈ 1.31 wide (3.4 cells per
    // disk, too few for a pool by the cells-per-disk rule): records of 4
    // member slots (no 5 centres fit below √2), 68 grid bytes per disk
    let cfg = MdConfig::new(Domain::main_setting(22.0, 4.0, 1.0, None), 5267, 0.92, 3)
        .expect("valid config");
    let mut e = Engine::new(&cfg).expect("valid case");
    let m = (grid::grid_width(&e.st.geom) / 1.313) as i32;
    assert!(grid::admissible(&e.st.geom, m));
    e.regrid(m);
    assert!((m * m) as usize <= cells::POOL_CELLS_PER_DISK * e.st.n);
    assert_eq!((e.stride, e.pooled()), (5, false));
    assert!(total(&e) <= 250.0, "{} bytes per disk", total(&e));
    assert_gather_finds_the_block(&e, "4-slot records");
    e.audit_full().expect("audit clean");
    // the benchmark's memory row counts the grid at its largest: back on
    // the finest (pooled) grid the engine holds less, its peak stays
    let coarse = e.memory_bytes().1;
    e.regrid(grid::finest_cells(&e.st.geom));
    assert!(e.pooled());
    assert!(
        e.memory_bytes().1 < coarse,
        "{} {coarse}",
        e.memory_bytes().1
    );
    assert!(
        e.peak_grid_bytes() >= coarse,
        "{} {coarse}",
        e.peak_grid_bytes()
    );
    // a uniform gas at ν = 0.1 on cells 1.5 wide (3.4 cells per disk, 8
    // slots): one record per cell would be 124 bytes per disk, so the
    // records are pooled by the bytes rule; on cells 1.95 wide (2.1 cells
    // per disk, 12 slots) 106 bytes per disk, pooled too (each pooled
    // width has its own gather, checked here)
    let side = box_side_for_nu(2000, 0.1).expect("valid density");
    let cfg = MdConfig::new(Domain::PeriodicBox { side }, 2000, 1.0, 5)
        .expect("valid config")
        .with_audit(true);
    for (s, stride) in [(1.5, 9), (1.95, 13)] {
        let mut e = Engine::new(&cfg).expect("valid case");
        let m = (side / s) as i32;
        assert!(grid::admissible(&e.st.geom, m));
        e.regrid(m);
        assert!((m * m) as usize <= cells::POOL_CELLS_PER_DISK * e.st.n);
        assert_eq!((e.stride, e.pooled()), (stride, true), "cells {s} wide");
        assert!(total(&e) <= 250.0, "{} bytes per disk", total(&e));
        assert_gather_finds_the_block(&e, &format!("pooled by bytes, cells {s} wide"));
        e.run(Stop::Events(50_000), SampleSchedule::none(), &mut [])
            .expect("audit clean");
        assert_gather_finds_the_block(&e, &format!("pooled, cells {s} wide, after a run"));
    }
}
