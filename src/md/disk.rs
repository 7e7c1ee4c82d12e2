//! The per-disk dynamical record shared by the pair kernel, the collision
//! rule and the state (its own file, so that `kernel` does not depend on
//! `state`).

/// One disk's dynamical record: everything the pair-time kernel and the
/// collision rule read, in one 64-byte cache line (array of structs, so a
/// neighbour costs one line, not six), and in the line's last 8 bytes the
/// engine's cell of the disk.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Disk {
    /// Position at the disk's own last-update time `t`.
    pub x: f64,
    /// Position at the disk's own last-update time `t`.
    pub y: f64,
    /// Velocity.
    pub vx: f64,
    /// Velocity.
    pub vy: f64,
    /// Own last-update time of the disk.
    pub t: f64,
    /// Time of the disk's last collision (TC model); −∞ if none.
    pub t_last: f64,
    /// Event counter (bumped at every velocity change).
    pub count: u32,
    /// External id of the disk (its index in the initial state, the
    /// checkpoint, the sample view and every tie word). The fast engine
    /// stores disks in a spatial order of its own; every event order and
    /// every sum uses this id, so results do not depend on that order.
    pub id: u32,
    /// Column of the cell the fast engine tracks the disk in (its own
    /// bookkeeping in the record's spare bytes; unused by the oracle).
    pub cx: i32,
    /// Row of that cell.
    pub cy: i32,
}
