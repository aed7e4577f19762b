//! The baseline controllers (computed torque, PD + gravity) and Slotine-Li on the book's
//! two-link arm: the report's verdict with the example gains, and the simulated closed loop of
//! the generated code against what each theorem concludes, including its Lyapunov function
//! evaluated along the trajectory.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as arm;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::gains::input;
use armgen_gen::controllers::{GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared, SuiteError};
use armgen_theory::{self as theory, computed_torque, Context};

fn prepared() -> Prepared {
    Prepared::bundled(BundledArm::find("two_link").unwrap())
}

fn gains(slug: &str, ctx: &Context<'_>) -> Gains {
    let th = theory::theory(slug).unwrap();
    Gains::resolve(th.spec(), 2, 2, &th.default_gains_for(ctx)).unwrap()
}

fn theta(v: &[f64]) -> SVector<f64, 2> {
    SVector::from_column_slice(v)
}

#[test]
fn computed_torque_converges_inside_the_certified_envelope() {
    let p = prepared();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "computed-torque", None).unwrap();
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", r.conditions);
    let g = gains("computed-torque", &ctx);
    let (kp, kv) = (g.diagonal("kp"), g.diagonal("kv"));
    let (k, rate) = computed_torque::envelope(&kp, &kv).unwrap();
    // Independent check of the certified rate: the slowest pole of s² + kv s + kp, here a double
    // root at −10, bounds the true decay; the Lyapunov rate is more conservative.
    assert!(rate > 0.0 && rate < 10.0, "rate {rate}");
    let th = theory::theory("computed-torque").unwrap();
    let sc = th.scenario(&p.arm);
    let mut c = arm::controllers::ComputedTorque::new(
        arm::controllers::computed_torque::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        theta(&sc.theta_hat),
    );
    let plant = arm::Model {
        theta: theta(&sc.theta_plant),
    };
    let mut x0 = None;
    let mut worst: f64 = 0.0;
    let mut last = f64::NAN;
    simulate::run(&plant, &mut c, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        let x = (e.norm_squared() + ed.norm_squared()).sqrt();
        let x0 = *x0.get_or_insert(x);
        // ‖x(t)‖ ≤ k‖x(0)‖e^(−rate t); the 1 ms zero-order hold adds an O(dt) perturbation.
        let bound = k * x0 * (-rate * s.t).exp() + 1e-4;
        worst = worst.max(x / bound);
        last = e.norm();
    })
    .unwrap();
    assert!(worst <= 1.0, "envelope exceeded by factor {worst}");
    // The 1 ms zero-order hold leaves a residual of order dt·sup|q⃛_d| (≈ 5e-4 rad here); with
    // a continuous controller the error would decay to zero.
    assert!(last < 1e-3, "final error {last}");
}

#[test]
fn computed_torque_refuses_a_non_positive_gain_and_names_it() {
    let p = prepared();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let g = input(&[
        ("kp", GainValue::Scalar(100.0)),
        ("kv", GainValue::Vector(vec![20.0, 0.0])),
    ]);
    match suite::report(&p, &ctx, "computed-torque", Some(&g)) {
        Err(SuiteError::Gains(errs)) => {
            assert_eq!(errs.len(), 1);
            assert!(errs[0].message.contains("gain `kv`"), "{}", errs[0].message);
            assert!(
                errs[0].message.contains("entry 2 is 0"),
                "{}",
                errs[0].message
            );
        }
        other => panic!(
            "expected a gain error, got {:?}",
            other.map(|r| r.verdict())
        ),
    }
}

#[test]
fn pd_gravity_regulates_and_its_lyapunov_function_never_increases() {
    let p = prepared();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "pd-gravity", None).unwrap();
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", r.conditions);
    let g = gains("pd-gravity", &ctx);
    let th = theory::theory("pd-gravity").unwrap();
    let sc = th.scenario(&p.arm);
    let kp = SVector::<f64, 2>::from_column_slice(&g.diagonal("kp"));
    let mut c = arm::controllers::PdGravity::new(
        arm::controllers::pd_gravity::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        theta(&sc.theta_hat),
    );
    let th_plant = theta(&sc.theta_plant);
    let plant = arm::Model { theta: th_plant };
    // V = ½q̇ᵀM(q)q̇ + ½eᵀK_p e along the simulated trajectory: non-increasing up to the
    // integration error, and strictly decreasing overall.
    let mut v_prev = f64::NAN;
    let mut v0 = f64::NAN;
    let mut rise: f64 = 0.0;
    let mut last_e = f64::NAN;
    simulate::run(&plant, &mut c, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let m = arm::mass_matrix(&s.state.q, &th_plant);
        let v = 0.5 * s.state.qd.dot(&(m * s.state.qd)) + 0.5 * e.dot(&kp.component_mul(&e));
        if v0.is_nan() {
            v0 = v;
        }
        if v_prev.is_finite() {
            rise = rise.max(v - v_prev);
        }
        v_prev = v;
        last_e = e.norm();
    })
    .unwrap();
    assert!(rise <= 1e-6 * v0, "V rose by {rise} (V(0) = {v0})");
    assert!(v_prev < 1e-6 * v0, "V(T)/V(0) = {}", v_prev / v0);
    assert!(last_e < 1e-3, "final error {last_e}");
}

#[test]
fn slotine_li_tracks_learns_and_obeys_vdot_le_minus_rkvr() {
    let p = prepared();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "slotine-li", None).unwrap();
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", r.conditions);
    assert!(r.certificates.contains("Parameter convergence: expected"));
    let g = gains("slotine-li", &ctx);
    let th = theory::theory("slotine-li").unwrap();
    // A finer step than the report's 1 ms, so that the zero-order hold's effect on V̇ is small
    // against the decrease the theorem gives.
    let mut sc = th.scenario(&p.arm);
    sc.dt = 2e-4;
    let lam = SVector::<f64, 2>::from_column_slice(&g.diagonal("lambda"));
    let kv = SVector::<f64, 2>::from_column_slice(&g.diagonal("kv"));
    let gamma = SVector::<f64, 2>::from_column_slice(&g.diagonal("gamma"));
    let th_true = theta(&sc.theta_plant);
    let plant = arm::Model { theta: th_true };
    let mut c = arm::controllers::SlotineLi::new(
        arm::controllers::slotine_li::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        theta(&sc.theta_hat),
    );
    // V = ½rᵀMr + ½θ̃ᵀΓ⁻¹θ̃ with θ̂ as the controller used it over each step. The controller has
    // already advanced θ̂ when the observer runs, so V is evaluated with the estimate before the
    // step (kept from the previous call).
    let mut th_before = theta(&sc.theta_hat);
    let mut delta = SVector::<f64, 2>::zeros();
    let mut tau_prev = SVector::<f64, 2>::zeros();
    let mut u_prev = SVector::<f64, 2>::zeros();
    let mut prev: Option<(f64, f64)> = None; // (V, rᵀK_v r) at the previous step
    let mut worst: f64 = 0.0;
    let mut v0 = f64::NAN;
    let mut last_e = f64::NAN;
    simulate::run(&plant, &mut c, &sc, |s, c| {
        let e = s.desired.q - s.state.q;
        let r = (s.desired.qd - s.state.qd) + lam.component_mul(&e);
        let m = arm::mass_matrix(&s.state.q, &th_true);
        let tt = th_true - th_before;
        let v = 0.5 * r.dot(&(m * r)) + 0.5 * tt.dot(&tt.component_div(&gamma));
        let w = r.dot(&kv.component_mul(&r));
        if let Some((vp, wp)) = prev {
            // V(t+dt) − V(t) ≤ −∫ rᵀK_v r (trapezoid); the Euler update of θ̂ and the
            // zero-order hold make the discrete loop differ by O(dt²) per step.
            // The explicit Euler update of θ̂ adds exactly ½Δθ̂ᵀΓ⁻¹Δθ̂ ≥ 0 per step to the
            // parameter part of V (the discrete counterpart of the cancelled cross term).
            let euler = 0.5 * delta.dot(&delta.component_div(&gamma));
            let excess = (v - vp) + 0.5 * sc.dt * (w + wp) - euler;
            // Sampling: the torque and the update Y_slᵀr are held over the step while r, q move,
            // so V̇ differs from −rᵀK_v r by rᵀ(τ_k − τ(t)) + θ̃ᵀ(Y_slᵀr(t) − Y_slᵀr_k), about
            // half the change over one step each on average: allow the whole change, plus 1 %
            // of the decrease and rounding.
            let u = delta.component_div(&gamma) / sc.dt; // Y_slᵀr at the previous sample
            let hold = r.norm() * (s.tau - tau_prev).norm() * sc.dt
                + (tt.dot(&(u - u_prev))).abs() * sc.dt;
            let allowed = hold + 0.01 * 0.5 * sc.dt * (w + wp) + 1e-12 * v0;
            worst = worst.max(excess / allowed);
        } else {
            v0 = v;
        }
        prev = Some((v, w));
        tau_prev = *s.tau;
        u_prev = delta.component_div(&gamma) / sc.dt;
        delta = c.theta_hat - th_before;
        th_before = c.theta_hat;
        last_e = e.norm();
    })
    .unwrap();
    assert!(
        worst <= 1.0,
        "V̇ ≤ −rᵀK_v r violated: {worst} × the allowance (V(0) = {v0})"
    );
    assert!(last_e < 1e-3, "final tracking error {last_e}");
    let rel = (c.theta_hat - th_true).norm() / th_true.norm();
    assert!(rel < 1e-3, "θ̂ = {:?} vs θ = {:?}", c.theta_hat, th_true);
}

/// JSON values equal up to a relative 1e-9 (absolute 1e-12) on numbers. Debug and release builds of the same
/// code agree on the reports' numbers only to the last few bits (see docs/reliability.md), and the
/// checked-in reports are written by the release demo.
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            // Relative 1e-9, absolute 1e-12 (differences like q_d − q cancel to ~1e-8).
            (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-12
        }
        (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_json(x, y)),
        (Object(x), Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

#[test]
fn checked_in_reports_are_fresh() {
    // The demo writes reports/out/two_link; a stale checked-in report names the command. With
    // ARMGEN_WRITE_REPORTS=1 this test writes the reports (and the index) it computes instead of
    // comparing, in the test profile (the demo's release build gives the same files up to the
    // last bits of the JSON, which the comparison tolerates).
    let p = prepared();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../reports/out");
    if std::env::var_os("ARMGEN_WRITE_REPORTS").is_some() {
        let reports: Vec<_> = theory::all()
            .into_iter()
            .filter(|t| t.spec().applies_to(&p.arm))
            .map(|th| suite::report(&p, &ctx, th.spec().slug, None).unwrap())
            .collect();
        for f in armgen_reports::report::output_files(&out, "two_link", &reports) {
            let path = out.join(&f.path);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, f.contents).unwrap();
        }
        return;
    }
    for th in theory::all()
        .into_iter()
        .filter(|t| t.spec().applies_to(&p.arm))
    {
        let mut r = suite::report(&p, &ctx, th.spec().slug, None).unwrap();
        r.timing = None;
        for (path, contents) in armgen_reports::render::report_files(&r) {
            let on_disk = std::fs::read_to_string(out.join(&path)).unwrap_or_default();
            let fresh = match path.extension().and_then(|e| e.to_str()) {
                Some("json") => serde_json::from_str(&on_disk).is_ok_and(|d: serde_json::Value| {
                    same_json(&d, &serde_json::from_str(&contents).unwrap())
                }),
                // Plots are drawn from the same numbers; pixel coordinates absorb the last bits.
                _ => on_disk == contents,
            };
            assert!(
                fresh,
                "reports/out/{} is stale: run `cargo run --release` (the demo) to regenerate it \
                 (or `ARMGEN_WRITE_REPORTS=1 cargo test --workspace --test baselines \
                 checked_in_reports_are_fresh`)",
                path.display()
            );
        }
    }
}
