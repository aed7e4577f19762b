//! Closed-loop simulation of arms whose actuators have dynamics of their own: the rigid links
//! driven by armature-controlled DC motors (RLED) or through elastic joints (RLFJ), with an
//! [`armgen::ActuatedController`].
//!
//! Plants (the rigid part is the generated [`armgen::Dynamics`], the actuators diagonal):
//!
//! * RLED: M(q)q̈ + C q̇ + G + F + τ_d = K_T I, L İ + R I + K_B q̇ = u_E (state q, q̇, I);
//! * RLFJ: M(q)q̈ + C q̇ + G + F + τ_d = K(q_m − q), J q̈_m + B q̇_m + K(q_m − q) = τ
//!   (state q, q̇, q_m, q̇_m).
//!
//! Same loop as [`crate::simulate::run`] ([`armgen::closed_loop`]): the controller at the period
//! `dt`, its command held, the whole state integrated with error control in between.

use crate::simulate::{desired, outside, sampler, Recorder, SimFailure, Step};
use armgen::closed_loop::{self, LoopOptions};
use armgen::{ActuatedController, Desired, Dynamics, State, Vector};
use armgen_gen::model::Region;
use armgen_reports::render::Simulation;
use armgen_theory::scenario::Scenario;

/// An arm driven by DC motors (RLED).
#[derive(Clone, Copy, Debug)]
pub struct MotorPlant<D, const N: usize> {
    /// The rigid links.
    pub rigid: D,
    /// Armature inductance L, H.
    pub inductance: Vector<N>,
    /// Armature resistance R, Ω.
    pub resistance: Vector<N>,
    /// Back-EMF constant K_B, V·s/rad.
    pub back_emf: Vector<N>,
    /// Torque constant K_T, N·m/A.
    pub torque_constant: Vector<N>,
}

/// An arm with elastic joints (RLFJ).
#[derive(Clone, Copy, Debug)]
pub struct FlexiblePlant<D, const N: usize> {
    /// The rigid links.
    pub rigid: D,
    /// Joint stiffness K, N·m/rad.
    pub stiffness: Vector<N>,
    /// Rotor inertia J, kg·m².
    pub rotor_inertia: Vector<N>,
    /// Motor damping B, N·m·s/rad.
    pub damping: Vector<N>,
}

/// One step as an observer sees it.
pub struct ActuatedStep<'a, const N: usize, A> {
    /// Time, s.
    pub t: f64,
    /// Link state at `t`.
    pub state: &'a State<N>,
    /// Actuator state at `t` (currents, or motor positions and velocities).
    pub actuator: &'a A,
    /// Desired sample at `t`.
    pub desired: &'a Desired<N>,
    /// Command held over [t, t + T) (voltages, or motor torques).
    pub u: &'a Vector<N>,
    /// Disturbance at `t` (link side).
    pub tau_d: &'a Vector<N>,
}

type Deriv<'a, const N: usize, const K: usize> =
    dyn Fn(&[Vector<N>; K], &Vector<N>, &Vector<N>) -> Option<[Vector<N>; K]> + 'a;

/// The sampled loop ([`armgen::closed_loop`]) on a state of `K` joint vectors; `split` gives the
/// link and actuator states.
/// Like the rigid loop, the run stops where the link state leaves `region` (the state that left
/// is the last sample, with the command held up to it).
fn run_generic<const N: usize, const K: usize, C>(
    controller: &mut C,
    sc: &Scenario,
    region: Option<&Region>,
    x0: [Vector<N>; K],
    f: &Deriv<'_, N, K>,
    split: impl Fn(&[Vector<N>; K]) -> (State<N>, C::Actuator),
    mut observe: impl FnMut(&ActuatedStep<'_, N, C::Actuator>, &C),
) -> Result<(), SimFailure>
where
    C: ActuatedController<N>,
{
    let opts = LoopOptions::new(sc.dt, sc.duration);
    let tau_d = |t: f64| Vector::<N>::from_fn(|i, _| sc.tau_d(i, t));
    let mut left: Option<String> = None;
    let mut held = Vector::<N>::zeros();
    let (s0, _) = split(&x0);
    // The arm's q̇ and the command as the implementation model gives them (the actuator's
    // states are passed as measured).
    let mut sampler = sampler(sc, &s0.q, &s0.qd);
    closed_loop::run(
        x0,
        &opts,
        |_, t, x| {
            let d: Desired<N> = desired(&sc.trajectory, t);
            let (state, act) = split(x);
            if let Some(why) = region.and_then(|r| outside(r, &state.q, &state.qd)) {
                observe(
                    &ActuatedStep {
                        t,
                        state: &state,
                        actuator: &act,
                        desired: &d,
                        u: &held,
                        tau_d: &tau_d(t),
                    },
                    controller,
                );
                left = Some(why);
                return None;
            }
            let measured = sampler.measure(&state.q, &state.qd);
            let u = sampler.apply(controller.step(t, sc.dt, &measured, &act, &d));
            held = u;
            observe(
                &ActuatedStep {
                    t,
                    state: &state,
                    actuator: &act,
                    desired: &d,
                    u: &u,
                    tau_d: &tau_d(t),
                },
                controller,
            );
            Some(u)
        },
        |t, x, u| f(x, u, &tau_d(t)),
    )
    .map(|_| ())
    .map_err(|stop| SimFailure {
        t: stop.t,
        why: left
            .take()
            .unwrap_or_else(|| stop.cause.describe().to_string()),
    })
}

/// Runs an RLED closed loop from `(sc.q0, sc.qd0)` and motor currents `i0`.
pub fn run_rled<const N: usize, const P: usize, D, C>(
    plant: &MotorPlant<D, N>,
    controller: &mut C,
    sc: &Scenario,
    region: Option<&Region>,
    i0: Vector<N>,
    observe: impl FnMut(&ActuatedStep<'_, N, Vector<N>>, &C),
) -> Result<(), SimFailure>
where
    D: Dynamics<N, P>,
    C: ActuatedController<N, Actuator = Vector<N>>,
{
    let f = |x: &[Vector<N>; 3], u: &Vector<N>, tau_d: &Vector<N>| {
        let [q, qd, i] = x;
        let tau = plant.torque_constant.component_mul(i) - tau_d;
        let qdd = plant.rigid.forward_dynamics(q, qd, &tau)?;
        let di = (u - plant.resistance.component_mul(i) - plant.back_emf.component_mul(qd))
            .component_div(&plant.inductance);
        Some([*qd, qdd, di])
    };
    let x0 = [
        Vector::<N>::from_fn(|i, _| sc.q0[i]),
        Vector::<N>::from_fn(|i, _| sc.qd0[i]),
        i0,
    ];
    run_generic(
        controller,
        sc,
        region,
        x0,
        &f,
        |[q, qd, i]| (State { q: *q, qd: *qd }, *i),
        observe,
    )
}

/// Runs an RLFJ closed loop from `(sc.q0, sc.qd0)` and motor state `motor0` (q_m, q̇_m).
pub fn run_rlfj<const N: usize, const P: usize, D, C>(
    plant: &FlexiblePlant<D, N>,
    controller: &mut C,
    sc: &Scenario,
    region: Option<&Region>,
    motor0: State<N>,
    observe: impl FnMut(&ActuatedStep<'_, N, State<N>>, &C),
) -> Result<(), SimFailure>
where
    D: Dynamics<N, P>,
    C: ActuatedController<N, Actuator = State<N>>,
{
    let f = |x: &[Vector<N>; 4], u: &Vector<N>, tau_d: &Vector<N>| {
        let [q, qd, qm, qmd] = x;
        let spring = plant.stiffness.component_mul(&(qm - q));
        let qdd = plant.rigid.forward_dynamics(q, qd, &(spring - tau_d))?;
        let qmdd =
            (u - plant.damping.component_mul(qmd) - spring).component_div(&plant.rotor_inertia);
        Some([*qd, qdd, *qmd, qmdd])
    };
    let x0 = [
        Vector::<N>::from_fn(|i, _| sc.q0[i]),
        Vector::<N>::from_fn(|i, _| sc.qd0[i]),
        motor0.q,
        motor0.qd,
    ];
    run_generic(
        controller,
        sc,
        region,
        x0,
        &f,
        |[q, qd, qm, qmd]| (State { q: *q, qd: *qd }, State { q: *qm, qd: *qmd }),
        observe,
    )
}

fn recorded<const N: usize, A>(rec: &mut Recorder, s: &ActuatedStep<'_, N, A>) {
    rec.record(
        &Step {
            t: s.t,
            state: s.state,
            desired: s.desired,
            tau: s.u,
            tau_d: s.tau_d,
        },
        None,
    );
}

/// The report simulation of `rled-corrective` on the bundled `rled_one_link`: the generated
/// plant and controller, the description's motor in both, I(0) = 0, stopped where the link
/// state leaves `region`.
pub fn rled_one_link(
    slug: &str,
    lookup: impl Fn(&str, usize, usize) -> f64,
    sc: &Scenario,
    region: Option<&Region>,
) -> Option<Simulation> {
    use armgen_arms::rled_one_link as a;
    if slug != "rled-corrective" {
        return None;
    }
    let c0 = a::controllers::rled_corrective::RledCorrective::new(
        a::controllers::rled_corrective::Gains::from_fn(lookup),
        Vector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let m = c0.motors;
    let plant = MotorPlant {
        rigid: a::Model {
            theta: Vector::from_fn(|i, _| sc.theta_plant[i]),
        },
        inductance: m.inductance,
        resistance: m.resistance,
        back_emf: m.back_emf,
        torque_constant: m.torque_constant,
    };
    let mut c = c0;
    let mut rec = Recorder::new(sc.record_every, sc.described_loop());
    let out = run_rled(&plant, &mut c, sc, region, Vector::zeros(), |s, _| {
        recorded(&mut rec, s)
    });
    Some(rec.finish(&out.map(|()| None)))
}

/// The report simulation of `rlfj-corrective` on the bundled `rlfj_one_link`: the generated
/// plant and controller, the description's joint in both, q_m(0) = q(0), q̇_m(0) = q̇(0),
/// stopped where the link state leaves `region`.
pub fn rlfj_one_link(
    slug: &str,
    lookup: impl Fn(&str, usize, usize) -> f64,
    sc: &Scenario,
    region: Option<&Region>,
) -> Option<Simulation> {
    use armgen_arms::rlfj_one_link as a;
    if slug != "rlfj-corrective" {
        return None;
    }
    let c0 = a::controllers::rlfj_corrective::RlfjCorrective::new(
        a::controllers::rlfj_corrective::Gains::from_fn(lookup),
        Vector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let j = c0.joints;
    let plant = FlexiblePlant {
        rigid: a::Model {
            theta: Vector::from_fn(|i, _| sc.theta_plant[i]),
        },
        stiffness: j.stiffness,
        rotor_inertia: j.rotor_inertia,
        damping: j.damping,
    };
    let mut c = c0;
    let mut rec = Recorder::new(sc.record_every, sc.described_loop());
    let motor0 = State {
        q: Vector::from_fn(|i, _| sc.q0[i]),
        qd: Vector::from_fn(|i, _| sc.qd0[i]),
    };
    let out = run_rlfj(&plant, &mut c, sc, region, motor0, |s, _| {
        recorded(&mut rec, s)
    });
    Some(rec.finish(&out.map(|()| None)))
}
