//! The closed loop as a digital controller runs it: the controller is sampled at its control
//! period T and its command is held over the period (zero-order hold); between samples the plant
//! is integrated by an error-controlled Runge–Kutta method, so the plant's accuracy does not depend
//! on T. Every simulation of armgen (the reports, `armgen simulate`, the generated crates' example,
//! the actuated and flexible plants) runs this one kernel.
//!
//! The plant state is `K` joint vectors (`[q, q̇]` for a rigid arm; motor currents or motor angles
//! and speeds are further vectors). The caller supplies two closures:
//!
//! * `sample(k, t, x)`: the controller at sample `k`, time `t = k·T` (s), plant state `x`; returns
//!   the command held over [t, t + T) (the caller records what it wants there), or `None` to end
//!   the run there (a caller's own stop rule: [`StopCause::Halted`]);
//! * `plant(t, x, u)`: ẋ under the held command `u` at time `t` (disturbances that vary in time
//!   enter here), `None` where the plant is undefined (a mass matrix that is not positive definite).
//!
//! Written here rather than taken from an ODE crate: the kernel must be `no_std` and allocation-free,
//! and restart at every sample with the new command, which the crates (`ode_solvers`, `diffsol`) do
//! not offer.

use crate::Vector;

/// What the controller is given and when its command acts, as the caller's `sample` closure
/// applies it: the implementation model the reports verify. `State::qd` is q̇ measured or the
/// backward difference (q(t_k) − q(t_{k−1}))/T; with `delay` the command computed at t_k is held
/// over [t_{k+1}, t_{k+2}). Before t = 0 the arm is taken to move at q̇(0) (q(t_{−1}) =
/// q(0) − T q̇(0), so the first difference is q̇(0)) and the first command acts at once: the
/// certificates of the reports start the same way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler<const N: usize> {
    period: f64,
    difference: bool,
    delay: bool,
    q_prev: Vector<N>,
    stored: Option<Vector<N>>,
}

impl<const N: usize> Sampler<N> {
    /// A sampler at period `period` s starting from `q0`, `qd0`; `difference`: q̇ from the
    /// backward difference; `delay`: a one-period computation delay.
    pub fn new(
        period: f64,
        difference: bool,
        delay: bool,
        q0: &Vector<N>,
        qd0: &Vector<N>,
    ) -> Self {
        Sampler {
            period,
            difference,
            delay,
            q_prev: q0 - qd0 * period,
            stored: None,
        }
    }

    /// The state the controller is given at a sample whose plant state is `q`, `qd` (call once
    /// per sample, in order).
    pub fn measure(&mut self, q: &Vector<N>, qd: &Vector<N>) -> crate::State<N> {
        let qd = if self.difference {
            (q - self.q_prev) / self.period
        } else {
            *qd
        };
        self.q_prev = *q;
        crate::State { q: *q, qd }
    }

    /// The command held over this period given the one the controller just computed: that one,
    /// or the previous one with the delay (the first acts at once).
    pub fn apply(&mut self, computed: Vector<N>) -> Vector<N> {
        if self.delay {
            self.stored.replace(computed).unwrap_or(computed)
        } else {
            computed
        }
    }
}

/// How the loop runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopOptions {
    /// Control period T, s: the controller runs at t = k·T and its command is held.
    pub period: f64,
    /// Number of periods; the controller runs `periods + 1` times (the last sample only records).
    pub periods: usize,
    /// Relative local error tolerance of the plant integration.
    pub rtol: f64,
    /// Absolute local error tolerance, in the state's units (rad, rad/s, A, …).
    pub atol: f64,
    /// A state entry larger than this in magnitude counts as divergence.
    pub divergence: f64,
}

impl LoopOptions {
    /// The loop over `duration` s at period `period` s (duration rounded to whole periods), with
    /// tolerances 1e-9 (relative) and 1e-10 (absolute) and divergence at |x| > 1e6.
    pub fn new(period: f64, duration: f64) -> LoopOptions {
        LoopOptions {
            period,
            periods: libm::round(duration / period) as usize,
            rtol: 1e-9,
            atol: 1e-10,
            divergence: 1e6,
        }
    }
}

/// Why a run stopped before its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopCause {
    /// The controller returned a command with a non-finite entry.
    CommandNotFinite,
    /// The plant's derivative is undefined (mass matrix not positive definite, state not finite).
    PlantUndefined,
    /// A state entry exceeded [`LoopOptions::divergence`] or is not finite.
    Diverged,
    /// The caller's `sample` ended the run (its own stop rule; the caller knows why).
    Halted,
    /// The integrator's step fell below 1e-12·T: the plant is too stiff for the tolerances, or
    /// escapes in finite time.
    StepTooSmall,
}

impl StopCause {
    /// One lower-case sentence for a report.
    pub fn describe(self) -> &'static str {
        match self {
            StopCause::CommandNotFinite => "the controller's command is not finite",
            StopCause::PlantUndefined => {
                "the mass matrix is not positive definite (or the state is not finite)"
            }
            StopCause::Diverged => {
                "the state is not finite or exceeds 1e6 (the closed loop diverged)"
            }
            StopCause::Halted => "the run was halted by its stop rule",
            StopCause::StepTooSmall => {
                "the plant integration's step fell below 1e-12 of the period (the state escapes)"
            }
        }
    }
}

/// A run that stopped: when and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    /// Time of the stop, s (the sample time for a bad command, else the integrator's time).
    pub t: f64,
    /// What happened.
    pub cause: StopCause,
}

/// Integration statistics of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoopStats {
    /// Accepted integrator steps.
    pub accepted: usize,
    /// Rejected integrator steps (local error above tolerance).
    pub rejected: usize,
}

/// Runs the sampled closed loop from `x0`; returns the final state and the integrator's
/// statistics, or where and why it stopped.
pub fn run<const N: usize, const K: usize>(
    x0: [Vector<N>; K],
    opts: &LoopOptions,
    mut sample: impl FnMut(usize, f64, &[Vector<N>; K]) -> Option<Vector<N>>,
    mut plant: impl FnMut(f64, &[Vector<N>; K], &Vector<N>) -> Option<[Vector<N>; K]>,
) -> Result<([Vector<N>; K], LoopStats), Stop> {
    let mut x = x0;
    let mut stats = LoopStats::default();
    let period = opts.period;
    let mut h = period;
    for k in 0..=opts.periods {
        let t = k as f64 * period;
        let u = sample(k, t, &x).ok_or(Stop {
            t,
            cause: StopCause::Halted,
        })?;
        if !u.iter().all(|v| v.is_finite()) {
            return Err(Stop {
                t,
                cause: StopCause::CommandNotFinite,
            });
        }
        if k == opts.periods {
            break;
        }
        let end = (k + 1) as f64 * period;
        x = hold(&mut plant, &u, t, end, x, &mut h, opts, &mut stats)?;
    }
    Ok((x, stats))
}

// Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, Solving ODEs I, table 5.2): nodes, stages, the
// fifth-order weights (which equal the last stage row: first same as last) and the error weights.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// b − b̂: fifth-order weights minus the embedded fourth-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Integrates the plant over [t0, t1] under the held command `u`; `h` carries the step size
/// from one period to the next.
#[allow(clippy::too_many_arguments)]
fn hold<const N: usize, const K: usize>(
    plant: &mut impl FnMut(f64, &[Vector<N>; K], &Vector<N>) -> Option<[Vector<N>; K]>,
    u: &Vector<N>,
    t0: f64,
    t1: f64,
    mut x: [Vector<N>; K],
    h: &mut f64,
    opts: &LoopOptions,
    stats: &mut LoopStats,
) -> Result<[Vector<N>; K], Stop> {
    let undefined = |t: f64| Stop {
        t,
        cause: StopCause::PlantUndefined,
    };
    let mut t = t0;
    let mut k: [[Vector<N>; K]; 7] = [[Vector::<N>::zeros(); K]; 7];
    k[0] = plant(t, &x, u).ok_or(undefined(t))?;
    let h_min = 1e-12 * opts.period;
    while t < t1 {
        let last = t + *h >= t1 - 1e-12 * opts.period;
        let step = if last { t1 - t } else { *h };
        for s in 1..7 {
            let xs: [Vector<N>; K] = core::array::from_fn(|j| {
                let mut v = x[j];
                for (r, a) in A[s][..s].iter().enumerate() {
                    if *a != 0.0 {
                        v += k[r][j] * (step * a);
                    }
                }
                v
            });
            k[s] = plant(t + C[s] * step, &xs, u).ok_or(undefined(t))?;
        }
        // The fifth-order solution is the last stage's argument (first same as last).
        let x_new: [Vector<N>; K] = core::array::from_fn(|j| {
            let mut v = x[j];
            for (r, a) in A[6][..6].iter().enumerate() {
                if *a != 0.0 {
                    v += k[r][j] * (step * a);
                }
            }
            v
        });
        let mut err2 = 0.0;
        let mut count = 0usize;
        for j in 0..K {
            for i in 0..N {
                let e: f64 = (0..7).map(|r| E[r] * k[r][j][i]).sum::<f64>() * step;
                let scale =
                    opts.atol + opts.rtol * libm::fabs(x[j][i]).max(libm::fabs(x_new[j][i]));
                err2 += (e / scale) * (e / scale);
                count += 1;
            }
        }
        let err = libm::sqrt(err2 / count.max(1) as f64);
        if !err.is_finite() {
            return Err(Stop {
                t,
                cause: StopCause::Diverged,
            });
        }
        // Step-size control with safety factor 0.9, growth in [0.2, 5].
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * libm::pow(err, -0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            stats.accepted += 1;
            t = if last { t1 } else { t + step };
            x = x_new;
            if x.iter().any(|v| {
                v.iter()
                    .any(|c| !c.is_finite() || libm::fabs(*c) > opts.divergence)
            }) {
                return Err(Stop {
                    t,
                    cause: StopCause::Diverged,
                });
            }
            k[0] = k[6];
            // A shortened last step says nothing about the step the plant allows.
            if !last {
                *h = (step * factor).min(opts.period);
            } else {
                *h = (*h).max(step * factor).min(opts.period);
            }
        } else {
            stats.rejected += 1;
            *h = step * factor;
            if *h < h_min {
                return Err(Stop {
                    t,
                    cause: StopCause::StepTooSmall,
                });
            }
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {

    /// The difference of a motion at constant speed is that speed (from the first sample on, by
    /// the start rule); the delayed command is the previous one, the first at once.
    #[test]
    fn the_sampler_differences_positions_and_delays_commands() {
        let (t, v) = (0.01, 0.7);
        let q = |k: usize| Vector::<1>::new(0.3 + v * t * k as f64);
        let mut s = Sampler::new(t, true, true, &q(0), &Vector::<1>::new(v));
        for k in 0..5 {
            let m = s.measure(&q(k), &Vector::<1>::new(99.0));
            assert!((m.qd[0] - v).abs() < 1e-12, "{k}: {}", m.qd[0]);
            assert_eq!(m.q, q(k));
            let applied = s.apply(Vector::<1>::new(k as f64));
            assert_eq!(applied[0], k.saturating_sub(1) as f64);
        }
        let mut plain = Sampler::new(t, false, false, &q(0), &Vector::<1>::new(v));
        assert_eq!(plain.measure(&q(3), &Vector::<1>::new(99.0)).qd[0], 99.0);
        assert_eq!(plain.apply(Vector::<1>::new(4.0))[0], 4.0);
    }
    use super::*;

    /// A double integrator q̈ = u under a held command: the exact sampled solution is
    /// q_{k+1} = q_k + T q̇_k + T²/2 u_k, q̇_{k+1} = q̇_k + T u_k (a cubic-free polynomial, which a
    /// fifth-order method integrates exactly up to rounding).
    #[test]
    fn double_integrator_matches_the_zero_order_hold_solution() {
        let opts = LoopOptions::new(0.01, 1.0);
        let (kp, kv) = (30.0, 8.0);
        let mut exact = (0.3f64, -0.1f64);
        let mut worst = 0.0f64;
        let (x, _) = run::<1, 2>(
            [Vector::<1>::new(0.3), Vector::<1>::new(-0.1)],
            &opts,
            |_, _, x| {
                worst = worst.max((x[0][0] - exact.0).abs().max((x[1][0] - exact.1).abs()));
                let u = -kp * exact.0 - kv * exact.1;
                let t = opts.period;
                exact = (exact.0 + t * exact.1 + 0.5 * t * t * u, exact.1 + t * u);
                Some(Vector::<1>::new(-kp * x[0][0] - kv * x[1][0]))
            },
            |_, x, u| Some([x[1], *u]),
        )
        .unwrap();
        assert!(worst < 1e-13, "worst deviation {worst}");
        assert!(x[0][0].abs() < 1e-2);
    }

    /// ẋ = −a x + u with u held: x_{k+1} = e^{−aT} x_k + (1 − e^{−aT}) u_k / a. Stiff-ish a = 2000
    /// against T = 10 ms: the integrator must take many steps inside each period and stay accurate.
    #[test]
    fn stiff_first_order_plant_matches_its_exact_discretisation() {
        let a = 2000.0;
        let opts = LoopOptions::new(0.01, 0.5);
        let phi = (-a * opts.period).exp();
        let mut exact = 1.0f64;
        let mut worst = 0.0f64;
        let (_, stats) = run::<1, 1>(
            [Vector::<1>::new(1.0)],
            &opts,
            |k, _, x| {
                worst = worst.max((x[0][0] - exact).abs());
                let u = (k as f64 * 0.1).sin();
                exact = phi * exact + (1.0 - phi) * u / a;
                Some(Vector::<1>::new(u))
            },
            |_, x, u| Some([-x[0] * a + u]),
        )
        .unwrap();
        assert!(worst < 1e-8, "worst deviation {worst}");
        assert!(stats.accepted > 3 * opts.periods, "{stats:?}");
    }

    /// A sampled loop that is unstable at its period stops with `Diverged`: q̈ = u, u = −k q with
    /// kT² = 5 > 4 (the discrete loop's eigenvalues leave the unit circle).
    #[test]
    fn an_unstable_sampled_loop_stops_as_diverged() {
        let opts = LoopOptions::new(0.1, 200.0);
        let r = run::<1, 2>(
            [Vector::<1>::new(1.0), Vector::<1>::zeros()],
            &opts,
            |_, _, x| Some(Vector::<1>::new(-500.0 * x[0][0])),
            |_, x, u| Some([x[1], *u]),
        );
        let stop = r.unwrap_err();
        assert_eq!(stop.cause, StopCause::Diverged);
        assert!(stop.t > 0.0 && stop.t < 200.0);
    }

    /// A command that is not finite stops the run at its sample time.
    #[test]
    fn a_non_finite_command_stops_at_its_sample() {
        let opts = LoopOptions::new(0.5, 10.0);
        let r = run::<1, 1>(
            [Vector::<1>::new(1.0)],
            &opts,
            |k, _, _| Some(Vector::<1>::new(if k == 3 { f64::NAN } else { 0.0 })),
            |_, _, u| Some([*u]),
        );
        assert_eq!(
            r.unwrap_err(),
            Stop {
                t: 1.5,
                cause: StopCause::CommandNotFinite
            }
        );
    }

    /// `None` from the sample ends the run there, as `Halted`.
    #[test]
    fn a_caller_stop_rule_halts_at_its_sample() {
        let opts = LoopOptions::new(0.1, 10.0);
        let r = run::<1, 1>(
            [Vector::<1>::new(1.0)],
            &opts,
            |_, _, x| (x[0][0] < 2.0).then(|| Vector::<1>::new(1.0)),
            |_, _, u| Some([*u]),
        );
        let stop = r.unwrap_err();
        assert_eq!(stop.cause, StopCause::Halted);
        // x = 1 + t reaches 2 at t = 1: the first sample with x ≥ 2 is t = 1.0 (or 1.1 by rounding).
        assert!((stop.t - 1.0).abs() < 0.11, "{stop:?}");
    }

    /// Finite-time escape ẋ = x² from 1 (x = 1/(1 − t)): the run stops near t = 1.
    #[test]
    fn finite_time_escape_stops_near_the_blow_up() {
        let opts = LoopOptions::new(0.25, 2.0);
        let stop = run::<1, 1>(
            [Vector::<1>::new(1.0)],
            &opts,
            |_, _, _| Some(Vector::<1>::zeros()),
            |_, x, _| Some([x[0].component_mul(&x[0])]),
        )
        .unwrap_err();
        assert!(
            matches!(stop.cause, StopCause::Diverged | StopCause::StepTooSmall),
            "{stop:?}"
        );
        assert!((stop.t - 1.0).abs() < 1e-3, "{stop:?}");
    }
}
