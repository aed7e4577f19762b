//! Catalogue II controllers (DCAL, ...): report verdicts, simulated closed loops against the
//! theorems' conclusions, Lyapunov functions along the simulated trajectories, FAIL cases.

use armgen::nalgebra::{SMatrix, SVector};
use armgen::Controller;
use armgen_arms::two_link as tl;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainInput, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, Context, Theory};

type V2 = SVector<f64, 2>;

fn two_link() -> Prepared {
    Prepared::bundled(BundledArm::find("two_link").unwrap())
}

fn resolve(th: &dyn Theory, p: &Prepared, g: &GainInput) -> Gains {
    Gains::resolve(th.spec(), p.arm.dof(), p.arm.params.len(), g).unwrap()
}

fn with(base: &GainInput, name: &str, v: GainValue) -> GainInput {
    let mut g = base.clone();
    g.insert(name.to_string(), (v, None));
    g
}

// ---------------------------------------------------------------- DCAL

#[test]
fn dcal_pass_converges_and_lyapunov_decreases() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("dcal").unwrap();
    let gi = th.default_gains(&p.arm);
    let report = suite::report(&p, &ctx, "dcal", Some(&gi)).unwrap();
    for c in &report.conditions {
        eprintln!(
            "{:?} {} | {} {} {} margin {}",
            c.verdict,
            c.name,
            c.lhs,
            c.relation.symbol(),
            c.rhs,
            c.margin
        );
    }
    assert_eq!(
        report.theorem_verdict(),
        Verdict::Pass,
        "{:#?}",
        report.conditions
    );

    let gains = resolve(th, &p, &gi);
    // The theorem is continuous-time; at the default 1 ms period the sampled loop is unstable
    // (T·K_v/μ1 ≈ 13, the report's implementation check FAILs), so the theorem's claims are
    // checked on a loop sampled at 0.1 ms.
    let sc = at_period(th.scenario(&p.arm), 1e-4);
    let an = theory::dcal::analyse(&ctx, &gains, &sc).unwrap();
    assert!(an.alpha > 0.0 && an.beta > 0.0);
    assert!(
        an.y0 < an.radius,
        "initial condition inside the covered region"
    );
    let [z1, z2, z3, z4] = an.zeta.zeta.map(|z| z.hi());

    let theta = V2::from_fn(|i, _| sc.theta_plant[i]);
    let plant = tl::Model { theta };
    let lookup = |name: &str, i: usize, j: usize| gains.get(name, i, j);
    let mut c = tl::controllers::dcal::Dcal::new(
        tl::controllers::dcal::Gains::from_fn(lookup),
        V2::from_fn(|i, _| sc.theta_hat[i]),
    );
    let kp = V2::from_fn(|i, _| gains.get("kp", i, i));
    let ginv = V2::from_fn(|i, _| 1.0 / gains.get("gamma", i, i));
    let mut prev_hat = V2::from_fn(|i, _| sc.theta_hat[i]);
    // (t, V, α‖e‖² + β‖r‖², ‖e‖)
    let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut chi_ratio: f64 = 0.0;
    simulate::run(&plant, &mut c, &sc, |s, ctl| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        let r = ed + e;
        let m = tl::mass_matrix(&s.state.q, &theta);
        let tt = theta - prev_hat;
        let v = 0.5 * (r.transpose() * m * r)[0]
            + 0.5 * e.component_mul(&kp).dot(&e)
            + 0.5 * tt.component_mul(&ginv).dot(&tt);
        rows.push((
            s.t,
            v,
            an.alpha * e.norm_squared() + an.beta * r.norm_squared(),
            e.norm(),
        ));
        prev_hat = ctl.theta_hat;
        // χ = M(q)(q̈_d + ė) + C(q, q̇)(q̇_d + e) + G(q) − Y_d θ against its certified bound.
        let chi = m * (s.desired.qdd + ed)
            + tl::coriolis_matrix(&s.state.q, &s.state.qd, &theta) * (s.desired.qd + e)
            + tl::gravity(&s.state.q, &theta)
            - tl::regressor(&s.desired.q, &s.desired.qd, &s.desired.qdd) * theta;
        let (ne, nr) = (e.norm(), r.norm());
        let bound = z1 * ne + z2 * ne * ne + z3 * nr + z4 * nr * ne;
        if bound > 1e-9 {
            chi_ratio = chi_ratio.max(chi.norm() / bound);
        }
    })
    .unwrap();
    assert!(
        chi_ratio <= 1.0,
        "‖χ‖ exceeds its certified bound (7.2.41): ratio {chi_ratio}"
    );

    let dt = sc.dt;
    let mut worst: f64 = f64::NEG_INFINITY;
    for w in rows.windows(2) {
        let (_, v0, d0, _) = w[0];
        let (_, v1, d1, _) = w[1];
        let slack = (v1 - v0) + 0.5 * (d0 + d1) * dt;
        worst = worst.max(slack - 1e-6 * v0.max(1e-12));
    }
    assert!(worst <= 1e-9, "V̇ ≤ −α‖e‖² − β‖r‖² violated by {worst}");
    let e_max = rows.iter().map(|r| r.3).fold(0.0, f64::max);
    let e_final = rows.last().unwrap().3;
    let last_period = rows
        .iter()
        .filter(|r| r.0 >= sc.duration - 2.0)
        .map(|r| r.3)
        .fold(0.0, f64::max);
    eprintln!(
        "dcal two_link: alpha {} beta {} radius {} y0 {} chi ratio {chi_ratio}; max ‖e‖ {e_max}, final {e_final}, last period {last_period}; theta_hat {:?}",
        an.alpha, an.beta, an.radius, an.y0, prev_hat
    );
    assert!(e_max <= 1.01 * (an.lambda2.hi() / an.lambda1.lo()).sqrt() * an.y0);
    assert!(last_period < 1e-3, "final tracking error {last_period}");
}

#[test]
fn dcal_small_kp_fails_naming_the_kp_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("dcal").unwrap();
    let gi = with(&th.default_gains(&p.arm), "kp", GainValue::Scalar(5.0));
    let report = suite::report(&p, &ctx, "dcal", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    let failed: Vec<_> = report
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .collect();
    assert_eq!(failed.len(), 1, "{failed:#?}");
    assert_eq!(failed[0].name, theory::dcal::KP_CONDITION);
    // The library function gives the same condition with both sides and the margin.
    let conds = theory::dcal::dcal_conditions(&ctx, &resolve(th, &p, &gi));
    let c = conds
        .iter()
        .find(|c| c.name == theory::dcal::KP_CONDITION)
        .unwrap();
    assert_eq!(c.verdict, Verdict::Fail);
    assert_eq!(c.lhs, 5.0);
    assert!(c.rhs > 5.0 && (c.margin - (c.lhs - c.rhs)).abs() < 1e-9 && c.margin < 0.0);
}

#[test]
fn dcal_small_kv_fails_naming_the_kv_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("dcal").unwrap();
    let gi = with(&th.default_gains(&p.arm), "kv", GainValue::Scalar(20.0));
    let report = suite::report(&p, &ctx, "dcal", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    let failed: Vec<_> = report
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(failed, vec![theory::dcal::KV_CONDITION]);
}

#[test]
fn dcal_precomputed_regressor_gives_the_same_torques() {
    let p = two_link();
    let th = theory::theory("dcal").unwrap();
    let gains = resolve(th, &p, &th.default_gains(&p.arm));
    let sc = th.scenario(&p.arm);
    let g = tl::controllers::dcal::Gains::from_fn(|n, i, j| gains.get(n, i, j));
    let hat = V2::from_fn(|i, _| sc.theta_hat[i]);
    let (mut online, mut table) = (
        tl::controllers::dcal::Dcal::new(g, hat),
        tl::controllers::dcal::Dcal::new(g, hat),
    );
    // Off-line: Y_d and τ₀ tabulated over one period before the run.
    let dt = 1e-3;
    let samples: Vec<(SMatrix<f64, 2, 2>, V2)> = (0..2000)
        .map(|k| {
            tl::controllers::dcal::Dcal::desired_regressor(&simulate::desired(
                &sc.trajectory,
                k as f64 * dt,
            ))
        })
        .collect();
    for k in 0..4000usize {
        let t = k as f64 * dt;
        let d = simulate::desired::<2>(&sc.trajectory, t);
        let state = armgen::State {
            q: d.q + V2::new(0.01 * (t * 3.0).sin(), -0.02),
            qd: d.qd * 0.9,
        };
        let a = online.step(t, dt, &state, &d);
        let (y, t0) = &samples[k % 2000];
        let b = table.step_with_regressor(dt, &state, &d, y, t0);
        assert!(
            (a - b).norm() <= 1e-9 * (1.0 + a.norm()),
            "t = {t}: {a} vs {b}"
        );
    }
    assert!((online.theta_hat - table.theta_hat).norm() < 1e-9);
    let _ = controllers::find("dcal").unwrap();
}

// ---------------------------------------------------------------- RCL

const S: usize = theory::rcl::MEMORY_SLOTS;

#[test]
fn rcl_pass_learns_and_lyapunov_functional_decreases() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("rcl").unwrap();
    let gi = th.default_gains(&p.arm);
    let report = suite::report(&p, &ctx, "rcl", Some(&gi)).unwrap();
    for c in &report.conditions {
        eprintln!(
            "{:?} {} | {} {} {} margin {}",
            c.verdict,
            c.name,
            c.lhs,
            c.relation.symbol(),
            c.rhs,
            c.margin
        );
    }
    assert_eq!(
        report.theorem_verdict(),
        Verdict::Pass,
        "{:#?}",
        report.conditions
    );
    let gains = resolve(th, &p, &gi);
    // As for DCAL, on a loop sampled fast enough: 0.2 ms, one memory slot per sample (the
    // learning law's discrete form stores one sample per slot).
    let sc = at_period(th.scenario(&p.arm), 2.0 / theory::rcl::MEMORY_SLOTS as f64);
    let an = theory::rcl::analyse(&ctx, &gains, &sc).unwrap();
    let theta = V2::from_fn(|i, _| sc.theta_plant[i]);
    let plant = tl::Model { theta };
    let mut c = Box::new(tl::controllers::rcl::Rcl::<S>::new(
        tl::controllers::rcl::Gains::from_fn(|n, i, j| gains.get(n, i, j)),
        theta,
    ));
    let kp = V2::from_fn(|i, _| gains.get("kp", i, i));
    let kl = gains.scalar("kl");
    let dt = sc.dt;
    // ‖ũ‖² over the last period (ring), ũ = u_d − û; before t = 0, û = 0 so ũ = u_d (periodic).
    let ud_at = |t: f64| {
        let d = simulate::desired::<2>(&sc.trajectory, t);
        tl::inverse_dynamics(&d.q, &d.qd, &d.qdd, &theta)
    };
    let mut ring: Vec<f64> = (0..S)
        .map(|k| ud_at(k as f64 * dt).norm_squared())
        .collect();
    let mut integral: f64 = ring.iter().sum::<f64>() * dt;
    let mut k = 0usize;
    // (t, V, α‖e‖² + β‖r‖², ‖e‖)
    let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
    simulate::run(&plant, c.as_mut(), &sc, |s, ctl| {
        let e = s.desired.q - s.state.q;
        let r = s.desired.qd - s.state.qd + e;
        let m = tl::mass_matrix(&s.state.q, &theta);
        let v = 0.5 * (r.transpose() * m * r)[0]
            + 0.5 * e.component_mul(&kp).dot(&e)
            + integral / (2.0 * kl);
        rows.push((
            s.t,
            v,
            an.alpha * e.norm_squared() + an.beta * r.norm_squared(),
            e.norm(),
        ));
        // Advance the functional's window with ũ(t_k) (the memory just written).
        let ut = (ud_at(s.t) - ctl.learned(s.t)).norm_squared();
        let slot = k % S;
        integral += (ut - ring[slot]) * dt;
        ring[slot] = ut;
        k += 1;
    })
    .unwrap();
    let mut worst: f64 = f64::NEG_INFINITY;
    for w in rows.windows(2) {
        let (_, v0, d0, _) = w[0];
        let (_, v1, d1, _) = w[1];
        // Tolerance: the functional's integral term is a rectangle rule over the steps (error
        // O(dt²) per step, ~1e-5 here), plus 1e-4·V for the zero-order hold.
        worst = worst.max((v1 - v0) + 0.5 * (d0 + d1) * dt - 1e-4 * v0 - 1e-5);
    }
    let period = 2.0;
    let max_in = |m: f64| {
        rows.iter()
            .filter(|r| r.0 >= m * period && r.0 < (m + 1.0) * period)
            .map(|r| r.3)
            .fold(0.0, f64::max)
    };
    let (first, second, last) = (max_in(0.0), max_in(1.0), max_in(14.0));
    eprintln!(
        "rcl two_link: alpha {} beta {} V0 {} e_sup {} | Lyapunov slack {worst} | max ‖e‖ period 1 {first}, 2 {second}, 15 {last}",
        an.alpha, an.beta, an.v0, an.e_sup
    );
    assert!(worst <= 0.0, "V̇ ≤ −α‖e‖² − β‖r‖² violated by {worst}");
    assert!(
        rows.iter().all(|r| r.3 <= an.e_sup),
        "‖e‖ exceeds sup‖e‖ bound"
    );
    assert!(last < 0.2 * second, "no learning: {second} → {last}");
    assert!(last < 1e-2, "final tracking error {last}");
}

#[test]
fn rcl_low_saturation_fails_naming_the_saturation_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("rcl").unwrap();
    let gi = with(
        &th.default_gains(&p.arm),
        "beta",
        GainValue::Vector(vec![60.0, 30.0]),
    );
    let report = suite::report(&p, &ctx, "rcl", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    let failed: Vec<_> = report
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect();
    assert_eq!(failed.len(), 2, "{failed:?}");
    assert!(failed
        .iter()
        .all(|n| n.starts_with(theory::rcl::SAT_CONDITION)));
}

#[test]
fn rcl_small_kv_fails_naming_the_kv_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("rcl").unwrap();
    let gi = with(&th.default_gains(&p.arm), "kv", GainValue::Scalar(10.0));
    let report = suite::report(&p, &ctx, "rcl", Some(&gi)).unwrap();
    let failed: Vec<_> = report
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(failed, vec![theory::rcl::KV_CONDITION]);
}

/// `sc` sampled at `period` s (these tests check the continuous-time theorems on a loop fast
/// enough for them).
fn at_period(mut sc: theory::scenario::Scenario, period: f64) -> theory::scenario::Scenario {
    sc.dt = period;
    sc.record_every = theory::scenario::record_every(sc.duration, sc.dt);
    sc
}
