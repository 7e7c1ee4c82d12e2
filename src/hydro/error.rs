//! Errors of the hydrostatic layer.
use crate::InvalidParameter;

/// Why a hydrostatic computation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HydroError {
    /// An input outside its allowed range (exit code 2).
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The ODE integrator gave up (step-size underflow, too many steps,
    /// stiffness detected) before reaching the end of the interval.
    #[error("ODE integration of {what} failed at r = {r}: {reason}")]
    Integration {
        /// Which problem was being integrated.
        what: String,
        /// Where it stopped.
        r: f64,
        /// The integrator's reason.
        reason: String,
    },
    /// The solution left the representable range (overflow of z or of a
    /// variational quantity) before the end of the interval.
    #[error(
        "{what} blew up at r = {r} (value {value:e}): the Cauchy problem has no finite solution on the annulus at this accuracy"
    )]
    BlowUp {
        /// Which quantity.
        what: String,
        /// Where.
        r: f64,
        /// Its last value.
        value: f64,
    },
    /// A bracketed root search found no sign change in the interval.
    #[error("no bracket for {what} in [{lo}, {hi}]")]
    NoBracket {
        /// What was sought.
        what: String,
        /// Lower end of the searched interval.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The quantity is not defined within the searched domain (e.g. a
    /// spinodal that extends beyond the densest or most dilute state).
    #[error("{what} cannot be computed: {reason}")]
    Unresolvable {
        /// What was sought.
        what: String,
        /// Why.
        reason: String,
    },
    /// An iteration did not reach the requested accuracy.
    #[error("{what} did not converge to rtol {}: {reason}", tolerance(*.rtol))]
    NoConvergence {
        /// What was sought.
        what: String,
        /// Requested relative accuracy.
        rtol: f64,
        /// Why.
        reason: String,
    },
    /// A direct numerical step failed outright (a sparse factorisation, a
    /// dense eigen-solver): no tolerance is involved.
    #[error("{what} failed: {reason}")]
    Numerical {
        /// What was computed.
        what: String,
        /// Why.
        reason: String,
    },
}

/// A tolerance as one would type it: at most three significant digits
/// (`1e-11`, `2.5e-9`), not `1.0000000000000001e-11`.
pub(crate) fn tolerance(x: f64) -> String {
    let s = format!("{x:.2e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None => s,
    }
}

impl HydroError {
    /// True when the error is the caller's input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, HydroError::Invalid(_))
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            HydroError::Invalid(p) => Some(p),
            _ => None,
        }
    }
}

/// Error for a quantity that could not be computed to the requested accuracy.
pub(crate) fn not_converged(what: &str, rtol: f64, reason: String) -> HydroError {
    HydroError::NoConvergence {
        what: what.to_string(),
        rtol,
        reason,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tolerances_print_as_typed() {
        assert_eq!(super::tolerance(1e-12), "1e-12");
        assert_eq!(super::tolerance(1.0000000000000001e-11), "1e-11");
        assert_eq!(super::tolerance(2.5e-9), "2.5e-9");
    }
}
