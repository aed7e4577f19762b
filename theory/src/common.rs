//! Building blocks of the theories: conditions with sound verdicts, the model-bound entries of a
//! report, Lyapunov certificates of linear error systems.

use super::Context;
use crate::checks::{BoundEntry, Condition, LmiEntry, LmiKind, Relation};
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use armgen_certify::bounds::{Bound, ThetaRange};
use armgen_certify::lmi::lyapunov::certify_lyapunov;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{Gains, Shape};
use armgen_gen::model::{Arm, JointKind};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// `lhs <rel> rhs` between exactly known numbers (gains and their functions, computed in
/// floating point and compared with a relative slack of 1e-12 so rounding cannot flip a verdict
/// into PASS).
pub fn exact(name: &str, source: &str, lhs: f64, rel: Relation, rhs: f64) -> Condition {
    let slack = 1e-12 * lhs.abs().max(rhs.abs());
    let margin = match rel {
        Relation::Lt | Relation::Le => rhs - lhs,
        Relation::Gt | Relation::Ge => lhs - rhs,
    };
    let verdict = if !(lhs.is_finite() && rhs.is_finite()) {
        Verdict::Inconclusive
    } else if margin > slack || (matches!(rel, Relation::Le | Relation::Ge) && margin >= 0.0) {
        Verdict::Pass
    } else if margin < -slack || (matches!(rel, Relation::Lt | Relation::Gt) && margin <= 0.0) {
        Verdict::Fail
    } else {
        Verdict::Inconclusive
    };
    Condition {
        id: None,
        role: crate::checks::Role::Check,
        gain: None,
        name: name.into(),
        source: source.into(),
        lhs,
        rhs,
        relation: rel,
        margin,
        verdict,
        note: (verdict == Verdict::Inconclusive).then(|| {
            if lhs.is_finite() && rhs.is_finite() {
                "the two sides agree to rounding; the condition is not decided".into()
            } else {
                "a side could not be computed as a finite number; the condition is not decided"
                    .into()
            }
        }),
    }
}

/// `lhs <rel> rhs` where each side is only known to lie in an interval `[lo, hi]` (from certified
/// bounds). PASS if it holds for every value in the intervals, FAIL if it holds for none, else
/// INCONCLUSIVE. The shown sides are the worst case for the condition.
pub fn enclosed(
    name: &str,
    source: &str,
    lhs: [f64; 2],
    rel: Relation,
    rhs: [f64; 2],
) -> Condition {
    let (worst, best) = match rel {
        Relation::Lt | Relation::Le => ((lhs[1], rhs[0]), (lhs[0], rhs[1])),
        Relation::Gt | Relation::Ge => ((lhs[0], rhs[1]), (lhs[1], rhs[0])),
    };
    let mut c = exact(name, source, worst.0, rel, worst.1);
    if c.verdict == Verdict::Fail {
        let b = exact(name, source, best.0, rel, best.1);
        if b.verdict != Verdict::Fail {
            c.verdict = Verdict::Inconclusive;
            c.note = Some(format!(
                "fails with the conservative ends of the certified bounds but holds with the \
                 other ends ({} {} {}); tighten the bounds (or the region) to decide",
                crate::format::fmt_num(best.0),
                rel.symbol(),
                crate::format::fmt_num(best.1)
            ));
        }
    }
    c
}

/// One input validation per sign-constrained gain: its smallest entry (smallest eigenvalue for a
/// matrix) > 0. These rows cannot fail in a report (non-positive gains are refused before the
/// theory runs), so they are [`crate::checks::Role::Input`] rows and do not count as checks.
pub fn positive_gains(
    gains: &Gains,
    spec: &armgen_gen::controllers::ControllerSpec,
    source: &str,
    n: usize,
) -> Vec<Condition> {
    spec.gains
        .iter()
        .filter(|g| g.sign == armgen_gen::controllers::Sign::Positive)
        .map(|g| {
            let (what, v) = match g.shape {
                Shape::Matrix => (
                    "λ_min",
                    gains.matrix(g.name, n).symmetric_eigenvalues().min(),
                ),
                Shape::Scalar => ("", gains.scalar(g.name)),
                _ => (
                    "min",
                    gains
                        .diagonal(g.name)
                        .into_iter()
                        .fold(f64::INFINITY, f64::min),
                ),
            };
            let lhs = if what.is_empty() {
                g.symbol.to_string()
            } else {
                format!("{what} {}", g.symbol)
            };
            exact(&format!("{lhs} > 0"), source, v, Relation::Gt, 0.0)
                .decided_by(g.name)
                .input()
        })
        .collect()
}

/// A report entry for a certified bound.
pub fn bound_entry(b: &Bound, description: &str) -> BoundEntry {
    let certified = b.certified;
    BoundEntry {
        certified: (certified[0].is_finite() || certified[1].is_finite()).then_some(certified),
        sampled: Some(b.sampled),
        method: format!(
            "{} ({} boxes, gap {}{})",
            b.method,
            b.boxes_explored,
            crate::format::fmt_num(b.gap),
            if b.converged {
                ""
            } else {
                ", budget reached before the requested gap"
            }
        ),
        description: Some(description.into()),
    }
}

/// Certified enclosures of (μ1, μ2).
pub type MuBounds = ([f64; 2], [f64; 2]);

/// The condition μ1 > 0 (M(q) uniformly positive definite over the region, for θ as given),
/// with the bounds it used; `None` for the condition if the bounds could not be computed (then
/// an INCONCLUSIVE condition saying why).
pub fn mass_matrix_bounds(
    ctx: &Context<'_>,
    theta: ThetaRange,
    source: &str,
    bounds: &mut BTreeMap<String, BoundEntry>,
) -> (Condition, Option<MuBounds>) {
    let which = match theta {
        ThetaRange::Nominal => "θ nominal",
        ThetaRange::Uncertain => "every θ in its range",
    };
    match ctx.bounds(theta) {
        Ok(mb) => {
            bounds.insert(
                "mu1".into(),
                bound_entry(
                    &mb.mu1,
                    &format!("inf λ_min(M(q)) over the region, {which}, kg·m²"),
                ),
            );
            bounds.insert(
                "mu2".into(),
                bound_entry(
                    &mb.mu2,
                    &format!("sup λ_max(M(q)) over the region, {which}, kg·m²"),
                ),
            );
            let c = enclosed(
                "μ1 > 0 (M(q) uniformly positive definite)",
                source,
                mb.mu1.certified,
                Relation::Gt,
                [0.0, 0.0],
            );
            (c, Some((mb.mu1.certified, mb.mu2.certified)))
        }
        Err(why) => {
            let mut c = exact(
                "μ1 > 0 (M(q) uniformly positive definite)",
                source,
                f64::NAN,
                Relation::Gt,
                0.0,
            );
            c.note = Some(format!("the model bounds could not be computed: {why}"));
            (c, None)
        }
    }
}

/// The error system of a decoupled linear loop ë + K_v ė + K_p e = w: A = [[0, I], [−K_p, −K_v]]
/// (2n × 2n) for diagonal gains.
pub fn pd_error_system(kp: &[f64], kv: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        a[(n + i, i)] = -kp[i];
        a[(n + i, n + i)] = -kv[i];
    }
    a
}

/// A Lyapunov certificate AᵀP + PA = −Q as a report entry, and P if certified.
pub fn lyapunov(
    name: &str,
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> (LmiEntry, Option<DMatrix<f64>>) {
    let rows = |m: &DMatrix<f64>| armgen_certify::lmi::linalg::rows(m);
    match certify_lyapunov(a, q) {
        Ok(r) => {
            let p = DMatrix::from_fn(a.nrows(), a.nrows(), |i, j| r.lmi.p[i][j]);
            let min_eig = r.lmi.p_eigenvalues.first().copied();
            let tol = r.direct.as_ref().map(|d| d.tol_p);
            let entry = LmiEntry {
                id: None,
                role: crate::checks::Role::Check,
                gain: None,
                name: name.into(),
                kind: LmiKind::Lyapunov,
                a: Some(r.a.clone()),
                b: None,
                c: None,
                d: None,
                p: Some(r.lmi.p.clone()),
                value: r.lmi.decrease_eigenvalues.first().copied(),
                verdict: r.verdict,
                min_eig,
                tolerance: tol,
                note: Some(format!(
                    "Q = {}; value = λ_min(−(AᵀP + PA)) at the LMI's P. {}",
                    if q == &DMatrix::identity(q.nrows(), q.nrows()) {
                        "I".to_string()
                    } else {
                        format!("{:?}", rows(q))
                    },
                    r.reason
                )),
            };
            let p = (r.verdict == Verdict::Pass).then_some(p);
            (entry, p)
        }
        Err(e) => (
            LmiEntry {
                id: None,
                role: crate::checks::Role::Check,
                gain: None,
                name: name.into(),
                kind: LmiKind::Lyapunov,
                a: Some(rows(a)),
                b: None,
                c: None,
                d: None,
                p: None,
                value: None,
                verdict: Verdict::Inconclusive,
                min_eig: None,
                tolerance: None,
                note: Some(format!("the LMI could not be set up: {e}")),
            },
            None,
        ),
    }
}

/// The gains as the report shows them.
pub fn gain_values(gains: &Gains) -> BTreeMap<String, crate::checks::GainValue> {
    gains.values.clone()
}

/// `fmt_num` for prose.
pub fn num(x: f64) -> String {
    crate::format::fmt_num(x)
}

/// Per-joint scale factors for torque-level example gains: m_ii / max_j m_jj of the mass matrix at
/// the centre of the joint box and nominal θ, floored at 10⁻⁶. With the same relative gains, every
/// joint gets about the same closed-loop bandwidth, and the simulation at a 1 ms step stays far
/// from the stiffness limit of RK4 (|λ| dt ≲ 2.8).
pub fn inertia_scale(ctx: &Context<'_>) -> Vec<f64> {
    let d = ctx.dynamics;
    let mut env = armgen_gen::sym::eval::Env::zeros(d.n, d.p);
    for (i, [lo, hi]) in ctx.arm.region.q.iter().enumerate() {
        env.q[i] = 0.5 * (lo + hi);
    }
    env.theta = ctx.arm.theta_nominal();
    let m = d.graph.eval_all(&d.mass_matrix, &env);
    let diag: Vec<f64> = (0..d.n).map(|i| m[i * d.n + i]).collect();
    let max = diag.iter().copied().fold(0.0, f64::max);
    diag.iter().map(|x| (x / max).max(1e-6)).collect()
}

/// The spread below which [`example_scale`] keeps literature gains unscaled.
pub const SCALE_SPREAD: f64 = 0.05;

/// [`inertia_scale`] if the joint inertias differ by more than 1/[`SCALE_SPREAD`] (then equal
/// torque gains would make the light joints' loops stiff), else `None`: the literature's
/// example gains (given for arms like the book's two-link) are used as they are.
pub fn example_scale(ctx: &Context<'_>) -> Option<Vec<f64>> {
    let s = inertia_scale(ctx);
    (s.iter().copied().fold(1.0, f64::min) < SCALE_SPREAD).then_some(s)
}

/// Per-parameter scale for adaptation gains: (|θ_j| / max|θ|)², floored at 10⁻⁸, so that each
/// estimate moves at a rate proportional to its size.
pub fn parameter_scale(arm: &Arm) -> Vec<f64> {
    let th = arm.theta_nominal();
    let max = th
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    th.iter()
        .map(|x| ((x.abs() / max).powi(2)).max(1e-8))
        .collect()
}

/// `base · scale_i` per joint, as a gain value.
pub fn scaled(base: f64, scale: &[f64]) -> armgen_gen::controllers::GainValue {
    armgen_gen::controllers::GainValue::Vector(scale.iter().map(|s| base * s).collect())
}

/// x(0) = [e(0); ė(0)] of a scenario.
pub fn initial_error(sc: &Scenario) -> Vec<f64> {
    let n = sc.q0.len();
    (0..2 * n)
        .map(|k| {
            let i = k % n;
            let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
            if k < n {
                qd - sc.q0[i]
            } else {
                qdd - sc.qd0[i]
            }
        })
        .collect()
}

/// ‖x(0)‖ = ‖[e(0); ė(0)]‖ of a scenario (summed joint by joint, e and ė together).
pub fn initial_error_norm(sc: &Scenario) -> f64 {
    let n = sc.q0.len();
    (0..n)
        .map(|i| {
            let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
            (qd - sc.q0[i]).powi(2) + (qdd - sc.qd0[i]).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// Whether joint `i` is revolute with a box of a full turn (then every q is covered, by
/// periodicity, and its box does not bound D(c)).
pub fn revolute_full_turn(arm: &Arm, i: usize) -> bool {
    let [lo, hi] = arm.region.q[i];
    arm.bodies[i].kind == JointKind::Revolute && hi - lo >= 2.0 * std::f64::consts::PI - 1e-9
}

/// Whether the box of every joint spans a full turn (up to 1e-9 rad of rounding): then a
/// condition that keeps q inside the box holds trivially and no position check is needed. Joint
/// kinds are not looked at (compare [`revolute_full_turn`], which asks about one revolute joint).
pub fn every_box_full_turn(arm: &Arm) -> bool {
    arm.region
        .q
        .iter()
        .all(|[lo, hi]| hi - lo >= 2.0 * std::f64::consts::PI - 1e-9)
}

/// The room the desired trajectory leaves inside the q box at joint `i`: the smaller distance
/// from the range of q_d,i to an edge of the joint's box.
pub fn joint_room(arm: &Arm, traj: &Trajectory, i: usize) -> f64 {
    let [lo, hi] = arm.region.q[i];
    let (a, o) = match traj {
        Trajectory::Sinusoid {
            amplitude, offset, ..
        } => (amplitude[i], offset[i]),
        Trajectory::SetPoint { q } => (0.0, q[i]),
    };
    ((o - a) - lo).min(hi - (o + a))
}

/// The speed room: min over joints of q̇_max,i − sup|q̇_d,i|.
pub fn speed_room(arm: &Arm, traj: &Trajectory) -> f64 {
    let (_, vd, _) = traj.sup_norms();
    arm.region
        .qd
        .iter()
        .zip(&vd)
        .map(|(m, v)| m.abs() - v)
        .fold(f64::INFINITY, f64::min)
}

/// The room the desired trajectory leaves inside the q box: min over joints and sides of the
/// distance from the range of q_d to the box edge.
pub fn trajectory_room(arm: &Arm, traj: &Trajectory) -> f64 {
    (0..arm.dof())
        .map(|i| joint_room(arm, traj, i))
        .fold(f64::INFINITY, f64::min)
}

/// The smallest admissible ρ of a robust saturation: sup over the θ box of ‖θ − θ̂‖ (rounded up).
pub fn rho_required(arm: &Arm, theta_hat: &[f64]) -> f64 {
    let s: f64 = arm
        .params
        .iter()
        .zip(theta_hat)
        .map(|(p, &t)| {
            let d = (p.max - t).abs().max((t - p.min).abs());
            d * d
        })
        .sum();
    s.sqrt() * (1.0 + 1e-12)
}

/// Start of the name of every containment condition (see [`containment`]).
pub const CONTAINMENT: &str = "q stays in the region";

/// The room the desired trajectory leaves inside the q box on the joints whose box is not a full
/// turn of a revolute joint (on those the model is 2π-periodic and every q is covered): min over
/// those joints and both sides of the distance from the range of q_d,i to the box edge, rad (or m).
/// `None` if every joint is a full turn (constants over the box then hold for every q).
pub fn position_room(arm: &Arm, traj: &Trajectory) -> Option<f64> {
    let rooms: Vec<f64> = (0..arm.dof())
        .filter(|&i| !revolute_full_turn(arm, i))
        .map(|i| joint_room(arm, traj, i))
        .collect();
    (!rooms.is_empty()).then(|| rooms.into_iter().fold(f64::INFINITY, f64::min))
}

/// The containment condition of a theorem whose constants hold only on the region's q box:
/// `e_sup` < the room the desired trajectory leaves in the box ([`position_room`]), where
/// `e_sup` bounds sup_t ‖e(t)‖ (so every |e_i|) along the closed loop as long as it stays in the
/// box; by continuity the loop then never reaches the box's edge. `how` says where `e_sup` comes
/// from. `None` if every joint is a full turn (nothing to contain).
pub fn containment(
    arm: &Arm,
    traj: &Trajectory,
    source: &str,
    how: &str,
    e_sup: f64,
) -> Option<Condition> {
    position_room(arm, traj).map(|room| {
        let mut c = exact(
            &format!("{CONTAINMENT}: sup‖e‖ ≤ {how} < room of q_d in the q box"),
            source,
            e_sup,
            Relation::Lt,
            room,
        );
        if c.verdict == Verdict::Fail {
            c.note = Some(
                "the bound on ‖e‖ exceeds the distance from the desired trajectory to the edge of the \
                 joint box: the constants, certified on the box only, are not shown to hold along \
                 the motion"
                    .into(),
            );
        }
        c
    })
}

/// Whether some joint's box is not a full turn of a revolute joint (then constants certified over
/// the q box need a containment argument).
pub fn has_bounded_joint(arm: &Arm) -> bool {
    (0..arm.dof()).any(|i| !revolute_full_turn(arm, i))
}

/// An INCONCLUSIVE containment row for a theory that derives no bound on the motion: its
/// constants hold on the q box only, and nothing shows that q stays in it. `None` if every joint
/// is a full turn.
pub fn containment_not_shown(arm: &Arm, source: &str, why: &str) -> Option<Condition> {
    has_bounded_joint(arm).then(|| {
        let mut c = exact(
            &format!("{CONTAINMENT}: not shown"),
            source,
            f64::NAN,
            Relation::Lt,
            f64::NAN,
        );
        c.note = Some(format!(
            "the constants are certified on the region's q box only and {why}; the theorem's \
             conclusion is not reached"
        ));
        c
    })
}

/// The verified parameter set of a law that assumes its model exact: the point θ̂ of `sc`
/// ([`crate::Theory::verified_set`]).
pub fn model_point(sc: &crate::scenario::Scenario) -> Vec<[f64; 2]> {
    sc.theta_hat.iter().map(|&t| [t, t]).collect()
}
