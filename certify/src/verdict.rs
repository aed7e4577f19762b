//! The three-valued outcome of every check that goes into a verification report.
//!
//! A report is read by control engineers who will act on it, so the verdict is
//! deliberately asymmetric: claiming a property is much more expensive than
//! declining to claim it.
//!
//! * [`Verdict::Pass`] is given **only** when a certificate (e.g. a Lyapunov or
//!   KYP matrix `P`) was produced *and re-checked independently of the solver
//!   that produced it* — the certificate is rebuilt at the returned point and
//!   its eigenvalues are recomputed with nalgebra against a stated tolerance.
//!   A solver saying "solved" is never enough on its own.
//! * [`Verdict::Fail`] of a theorem's condition means that a *sufficient* condition
//!   is violated with certified numbers (or, for an LMI, that the solver certified
//!   infeasibility or a clearly negative margin): the property is **not
//!   certified** by this theorem. It is not evidence that the closed loop is
//!   unstable — a sufficient condition can fail for a stable loop. Only rows of
//!   evidence from an implementation or a simulation (role `evidence`) say
//!   "unstable". Every report states which of the two its FAIL is.
//! * [`Verdict::Inconclusive`] covers everything else: reduced-accuracy solver
//!   exits, iteration limits, numerical errors, boundary cases that are decided
//!   only at the level of rounding, and any disagreement between the solver and
//!   the independent cross-check.

#![warn(missing_docs)]

use serde::Serialize;
use std::fmt;

/// Outcome of one verification check.
///
/// Serialises (serde) as the upper-case strings `"PASS"`, `"FAIL"` and
/// `"INCONCLUSIVE"`, which is also what [`fmt::Display`] prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Verdict {
    /// The property holds: a certificate exists and was re-checked
    /// independently of the solver that produced it.
    #[serde(rename = "PASS")]
    Pass,
    /// Not certified: a sufficient condition of the theorem is violated with
    /// certified numbers, or an LMI is certified infeasible (for evidence rows:
    /// the implementation is unstable).
    #[serde(rename = "FAIL")]
    Fail,
    /// Neither of the above could be established; the report must say why.
    #[serde(rename = "INCONCLUSIVE")]
    Inconclusive,
}

impl Verdict {
    /// The serialised/display form: `"PASS"`, `"FAIL"` or `"INCONCLUSIVE"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Inconclusive => "INCONCLUSIVE",
        }
    }

    /// `true` only for [`Verdict::Pass`].
    pub fn is_pass(self) -> bool {
        self == Verdict::Pass
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serialises_upper_case() {
        assert_eq!(serde_json::to_string(&Verdict::Pass).unwrap(), "\"PASS\"");
        assert_eq!(serde_json::to_string(&Verdict::Fail).unwrap(), "\"FAIL\"");
        assert_eq!(
            serde_json::to_string(&Verdict::Inconclusive).unwrap(),
            "\"INCONCLUSIVE\""
        );
        assert_eq!(Verdict::Inconclusive.to_string(), "INCONCLUSIVE");
    }
}
