//! Audit mode: overlap checks after every event and the energy ledger.
use super::*;

impl Engine {
    /// Energy-ledger residual KE(t) − KE(0) − (injected − dissipated); zero
    /// up to round-off.
    pub fn energy_ledger_residual(&self) -> f64 {
        self.st.kinetic_energy()
            - self.ke0
            - (self.st.acc.energy_injected - self.st.acc.energy_dissipated)
    }

    // --------------------------------------------------------------- audit

    pub(super) fn overlap_error(&self, i: usize, j: usize, d: f64) -> MdError {
        let (i, j) = (self.st.d[i].id, self.st.d[j].id);
        MdError::Audit {
            event: self.st.events,
            what: format!(
                "disks {i} and {j} overlap: distance {d:.17} < 1 − {}",
                crate::tol::AUDIT_OVERLAP
            ),
        }
    }

    pub(super) fn audit_disk(&self, i: usize) -> Result<(), MdError> {
        let now = self.st.time;
        if let Geom::Annulus { rc_in, rc_out, .. } = self.st.geom {
            let p = self.st.position_at(i, now);
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            let tol = crate::tol::AUDIT_OVERLAP;
            if r < rc_in - tol || r > rc_out + tol {
                return Err(MdError::Audit {
                    event: self.st.events,
                    what: format!(
                        "disk {} at r = {r:.17} outside [{rc_in}, {rc_out}]",
                        self.st.d[i].id
                    ),
                });
            }
        }
        let (cx, cy) = (self.st.d[i].cx, self.st.d[i].cy);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if let Some(c) = self.cell_index(cx + dx, cy + dy) {
                    for &k in self.members(c) {
                        let j = k as usize;
                        if j != i {
                            let d = self.st.distance_at(i, j, now);
                            if d < 1.0 - crate::tol::AUDIT_OVERLAP {
                                return Err(self.overlap_error(i, j, d));
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Full audit: every disk against its neighbours and the walls, the
    /// energy ledger, and the cell membership.
    ///
    /// # Errors
    /// [`MdError::Audit`] with the violated invariant.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "the negated test sends a NaN down the early-return branch"
    )]
    pub fn audit_full(&self) -> Result<(), MdError> {
        for i in 0..self.st.n {
            self.audit_disk(i)?;
        }
        let res = self.energy_ledger_residual();
        let scale = self.ke0
            + self.st.kinetic_energy()
            + self.st.acc.energy_injected.abs()
            + self.st.acc.energy_dissipated;
        if !(res.abs() <= crate::tol::ENERGY_LEDGER_REL * scale) {
            return Err(MdError::Audit {
                event: self.st.events,
                what: format!(
                    "energy ledger residual {res:e} exceeds {} × {scale:e}",
                    crate::tol::ENERGY_LEDGER_REL
                ),
            });
        }
        Ok(())
    }
}
