//! Desired trajectories: the book's sinusoids (the two-link examples of Lewis et al. (2004): q_d1 = g1 sin(2πt/T),
//! q_d2 = g2 cos(2πt/T)) generalised to n joints, and constant set points. Derivatives are
//! analytic up to the fourth (flexible-joint backstepping needs them).

use armgen_gen::model::Arm;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// A desired joint trajectory.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Trajectory {
    /// q_d,i(t) = offset_i + amplitude_i · sin(2πt/period + phase_i).
    Sinusoid {
        /// Amplitudes, rad (or m).
        amplitude: Vec<f64>,
        /// Offsets, rad (or m).
        offset: Vec<f64>,
        /// Phases, rad.
        phase: Vec<f64>,
        /// Period T, s.
        period: f64,
    },
    /// A constant q_d (regulation); all derivatives zero.
    SetPoint {
        /// The set point, rad (or m).
        q: Vec<f64>,
    },
}

impl Trajectory {
    /// The book's trajectory for `arm`: period 2 s, joint i a sine (even i) or cosine (odd i),
    /// amplitude the largest that respects the region's trajectory bounds (|q_d|, |q̇_d|, |q̈_d|),
    /// at most 1 rad; centred in the joint box.
    pub fn book(arm: &Arm) -> Trajectory {
        let n = arm.dof();
        let period = 2.0;
        let w = 2.0 * PI / period;
        let tb = &arm.region.trajectory;
        let mut amplitude = Vec::with_capacity(n);
        let mut offset = Vec::with_capacity(n);
        for i in 0..n {
            let [lo, hi] = arm.region.q[i];
            let (centre, half) = match &tb.q {
                Some(b) => (0.5 * (b[i][0] + b[i][1]), 0.5 * (b[i][1] - b[i][0])),
                None => (0.5 * (lo + hi), 0.25 * (hi - lo)),
            };
            let mut a = half.min(1.0);
            if let Some(qd) = &tb.qd {
                a = a.min(qd[i] / w);
            }
            if let Some(qdd) = &tb.qdd {
                a = a.min(qdd[i] / (w * w));
            }
            amplitude.push(a.max(0.0));
            offset.push(if centre.is_finite() { centre } else { 0.0 });
        }
        let phase = (0..n)
            .map(|i| if i % 2 == 0 { 0.0 } else { FRAC_PI_2 })
            .collect();
        Trajectory::Sinusoid {
            amplitude,
            offset,
            phase,
            period,
        }
    }

    /// Joint `i` at time `t` (s): [q_d, q̇_d, q̈_d, q⃛_d, q_d⁽⁴⁾].
    pub fn joint(&self, i: usize, t: f64) -> [f64; 5] {
        match self {
            Trajectory::Sinusoid {
                amplitude,
                offset,
                phase,
                period,
            } => {
                let w = 2.0 * PI / period;
                let (s, c) = (w * t + phase[i]).sin_cos();
                let a = amplitude[i];
                [
                    offset[i] + a * s,
                    a * w * c,
                    -a * w * w * s,
                    -a * w.powi(3) * c,
                    a * w.powi(4) * s,
                ]
            }
            Trajectory::SetPoint { q } => [q[i], 0.0, 0.0, 0.0, 0.0],
        }
    }

    /// The period, s (`None` for a set point).
    pub fn period(&self) -> Option<f64> {
        match self {
            Trajectory::Sinusoid { period, .. } => Some(*period),
            Trajectory::SetPoint { .. } => None,
        }
    }

    /// Per joint: sup |q_d − offset| is not needed; this gives (sup |q_d|, sup |q̇_d|, sup |q̈_d|).
    pub fn sup_norms(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        match self {
            Trajectory::Sinusoid {
                amplitude,
                offset,
                period,
                ..
            } => {
                let w = 2.0 * PI / period;
                (
                    amplitude
                        .iter()
                        .zip(offset)
                        .map(|(a, o)| o.abs() + a)
                        .collect(),
                    amplitude.iter().map(|a| a * w).collect(),
                    amplitude.iter().map(|a| a * w * w).collect(),
                )
            }
            Trajectory::SetPoint { q } => (
                q.iter().map(|x| x.abs()).collect(),
                vec![0.0; q.len()],
                vec![0.0; q.len()],
            ),
        }
    }

    /// Per joint: sup |q⃛_d| (jerk), rad/s³.
    pub fn sup_jerk(&self) -> Vec<f64> {
        match self {
            Trajectory::Sinusoid {
                amplitude, period, ..
            } => {
                let w = 2.0 * PI / period;
                amplitude.iter().map(|a| a * w.powi(3)).collect()
            }
            Trajectory::SetPoint { q } => vec![0.0; q.len()],
        }
    }

    /// One line for reports.
    pub fn describe(&self) -> String {
        match self {
            Trajectory::Sinusoid {
                amplitude,
                offset,
                phase,
                period,
            } => {
                let terms: Vec<String> = (0..amplitude.len())
                    .map(|i| {
                        let f = if phase[i] == 0.0 { "sin" } else { "cos" };
                        let o = if offset[i] == 0.0 {
                            String::new()
                        } else {
                            format!("{} + ", fmt(offset[i]))
                        };
                        format!("{o}{} {f}(2πt/{})", fmt(amplitude[i]), fmt(*period))
                    })
                    .collect();
                format!("q_d = [{}]", terms.join(", "))
            }
            Trajectory::SetPoint { q } => format!(
                "constant set point q_d = [{}]",
                q.iter().map(|x| fmt(*x)).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

fn fmt(x: f64) -> String {
    crate::format::fmt_num(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_central_differences() {
        let tr = Trajectory::Sinusoid {
            amplitude: vec![1.0, 0.3],
            offset: vec![0.0, 0.2],
            phase: vec![0.0, FRAC_PI_2],
            period: 2.0,
        };
        let h = 1e-5;
        for &t in &[0.0, 0.37, 1.9] {
            for i in 0..2 {
                let d = tr.joint(i, t);
                let p = tr.joint(i, t + h);
                let m = tr.joint(i, t - h);
                for k in 0..4 {
                    let fd = (p[k] - m[k]) / (2.0 * h);
                    let tol = 1e-8 * 10f64.powi(k as i32);
                    assert!(
                        (fd - d[k + 1]).abs() < tol,
                        "joint {i}, derivative {}",
                        k + 1
                    );
                }
            }
        }
        // The book's two-link trajectory: [sin(πt), cos(πt)].
        assert!((tr.joint(0, 0.25)[0] - (PI * 0.25).sin()).abs() < 1e-15);
        assert!((tr.joint(1, 0.25)[0] - (0.2 + 0.3 * (PI * 0.25).cos())).abs() < 1e-15);
    }
}
