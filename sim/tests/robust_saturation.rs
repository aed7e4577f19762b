//! The chapter 5 robust controllers of catalogue branch C (spong-saturation, ...): with the
//! default gains the report is PASS on two_link and the simulated closed loop (generated plant with
//! model error, generated controller) does what the theorem says; the theorem's Lyapunov function
//! along the simulated trajectory obeys its V̇ inequality; gains that break a condition give FAIL
//! naming that condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainInput, GainValue, Gains};
use armgen_reports::render::Report;
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, spong_saturation as sp, Context};
use nalgebra::DMatrix;

fn two_link() -> Prepared {
    Prepared::bundled(BundledArm::find("two_link").unwrap())
}

fn resolve(p: &Prepared, slug: &str, input: &GainInput) -> Gains {
    let spec = controllers::find(slug).unwrap();
    Gains::resolve(spec, p.arm.dof(), p.arm.params.len(), input).unwrap()
}

fn failing(r: &Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .chain(
            r.lmis
                .iter()
                .filter(|l| l.verdict == Verdict::Fail)
                .map(|l| l.name.clone()),
        )
        .collect()
}

/// One sample of a simulated run.
struct Sample {
    t: f64,
    q: SVector<f64, 2>,
    e: SVector<f64, 2>,
    ed: SVector<f64, 2>,
}

fn run<C: armgen::Controller<2>>(c: &mut C, sc: &simulate::Scenario) -> Vec<Sample> {
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut out = Vec::new();
    simulate::run(&plant, c, sc, |s, _| {
        out.push(Sample {
            t: s.t,
            q: s.state.q,
            e: s.desired.q - s.state.q,
            ed: s.desired.qd - s.state.qd,
        })
    })
    .expect("the closed loop runs to the end");
    out
}

#[test]
fn spong_saturation() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("spong-saturation").unwrap();

    // (a) default gains: PASS.
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "spong-saturation", Some(&input)).unwrap();
    for c in &r.conditions {
        eprintln!(
            "{} | {} {:?} {} | {}",
            c.name, c.lhs, c.relation, c.rhs, c.verdict
        );
    }
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", failing(&r));

    // The solver's P of the frozen Lyapunov equation equals the closed form (5.3.12).
    let g = resolve(&p, "spong-saturation", &input);
    let (kv, lambda) = (g.diagonal("kv"), g.diagonal("lambda"));
    let (rho, eps) = (g.scalar("rho"), g.scalar("eps"));
    // The V̇ inequality of the continuous-time theorem, checked on a loop sampled at 0.2 ms (at
    // 1 ms the hold error alone exceeds the inequality's slack).
    let mut sc = th.scenario(&p.arm);
    sc.dt = 2e-4;
    sc.record_every = theory::scenario::record_every(sc.duration, sc.dt);
    for (q, theta) in [
        (vec![0.0, 0.0], p.arm.theta_nominal()),
        (vec![0.3, 2.0], sc.theta_plant.clone()),
        (sc.q0.clone(), sc.theta_hat.clone()),
    ] {
        let m = sp::mass_matrix_at(&ctx, &q, &theta);
        let am = sp::frozen_error_system(&m, &kv, &lambda).unwrap();
        let qm = sp::q_matrix(&kv, &lambda);
        let d = armgen_certify::lmi::lyapunov::lyapunov_direct(&am, &qm).unwrap();
        let ps = DMatrix::from_fn(4, 4, |i, j| d.p[i][j]);
        let pc = sp::closed_form_p(&m, &kv, &lambda);
        let rel = (&ps - &pc).norm() / pc.norm();
        assert!(rel < 1e-9, "solver P differs from the closed form by {rel}");
    }

    // The envelope from the certified bounds.
    let mb = ctx
        .bounds(armgen_certify::bounds::ThetaRange::Uncertain)
        .unwrap();
    let env = sp::envelope(
        &kv,
        &lambda,
        rho,
        eps,
        mb.mu1.certified[0],
        mb.mu2.certified[1],
    )
    .unwrap();

    // Simulate the generated controller against the plant with model error.
    let gains = a::controllers::spong_saturation::Gains::from_fn(|n, i, j| g.get(n, i, j));
    let mut c = a::controllers::spong_saturation::SpongSaturation::new(
        gains,
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let samples = run(&mut c, &sc);
    let theta_p: SVector<f64, 2> = SVector::from_fn(|i, _| sc.theta_plant[i]);
    let lam = SVector::<f64, 2>::from_column_slice(&lambda);
    let kvv = SVector::<f64, 2>::from_column_slice(&kv);
    let v_of = |s: &Sample| {
        let r = s.ed + lam.component_mul(&s.e);
        let m = a::mass_matrix(&s.q, &theta_p);
        0.5 * (r.transpose() * m * r)[(0, 0)]
            + s.e.dot(&lam.component_mul(&kvv).component_mul(&s.e))
    };
    let bound_rate = |s: &Sample| {
        -(s.e.dot(
            &lam.component_mul(&kvv)
                .component_mul(&lam)
                .component_mul(&s.e),
        ) + s.ed.dot(&kvv.component_mul(&s.ed)))
            + env.offset
    };
    let v: Vec<f64> = samples.iter().map(v_of).collect();
    let v0 = v[0];

    // (a) the error stays inside the envelope, and inside the ultimate bound after the transient.
    let mut max_after = 0.0f64;
    // The transient: until the envelope's decaying term is 2 % of V_∞.
    let t_transient = ((v0 / (0.02 * env.v_inf)).ln() / env.alpha).max(0.0);
    assert!(
        t_transient < sc.duration - 2.0,
        "transient {t_transient} s too long"
    );
    for s in &samples {
        let x = (s.e.norm_squared() + s.ed.norm_squared()).sqrt();
        assert!(
            x <= env.x_bound(v0, s.t) * 1.0001 + 1e-9,
            "‖x({})‖ = {x} outside the envelope {}",
            s.t,
            env.x_bound(v0, s.t)
        );
        assert!(s.e.norm() <= env.e_bound(v0, s.t) * 1.0001 + 1e-9);
        if s.t >= t_transient {
            max_after = max_after.max(s.e.norm());
            // The envelope after t_transient is within 1 % of the ultimate bound.
            assert!(
                s.e.norm() <= env.e_ultimate * 1.01,
                "‖e‖ = {} > {}",
                s.e.norm(),
                env.e_ultimate
            );
        }
    }
    assert!(env.e_bound(v0, t_transient) <= env.e_ultimate * 1.01);
    let last = samples.last().unwrap();
    eprintln!(
        "spong-saturation two_link: final ‖e‖ = {}, max ‖e‖ after {t_transient:.2} s = {}, ultimate bound ‖e‖ ≤ {}, ‖x‖ ≤ {}",
        last.e.norm(),
        max_after,
        env.e_ultimate,
        env.x_ultimate
    );

    // (b) V(t_k+1) − V(t_k) ≤ ∫ (−xᵀQx + ερ/4) dt (trapezoid) + tolerance.
    let h = sc.dt;
    let mut worst = f64::NEG_INFINITY;
    for k in 0..samples.len() - 1 {
        let dv = v[k + 1] - v[k];
        let int = 0.5 * h * (bound_rate(&samples[k]) + bound_rate(&samples[k + 1]));
        let tol = 1e-3 * h * (1.0 + bound_rate(&samples[k]).abs());
        worst = worst.max(dv - int - tol);
    }
    eprintln!("worst V̇-inequality excess: {worst}");
    assert!(worst <= 0.0, "V̇ inequality violated by {worst}");

    // (c) ρ below the parameter-error bound: FAIL naming that condition.
    let mut bad = input.clone();
    bad.insert("rho".into(), (GainValue::Scalar(0.5 * rho), None));
    let r = suite::report(&p, &ctx, "spong-saturation", Some(&bad)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    assert_eq!(
        failing(&r),
        vec!["ρ ≥ sup_θ ‖θ − θ̂‖ (parameter-error bound)".to_string()]
    );
}

#[test]
fn sliding_mode() {
    use armgen_theory::sliding_mode as sm;
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("sliding-mode").unwrap();

    // (a) default gains: PASS.
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "sliding-mode", Some(&input)).unwrap();
    for c in &r.conditions {
        eprintln!(
            "{} | {} {:?} {} | {}",
            c.name, c.lhs, c.relation, c.rhs, c.verdict
        );
    }
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", failing(&r));

    let g = resolve(&p, "sliding-mode", &input);
    let (kv, lambda, eps) = (g.diagonal("kv"), g.diagonal("lambda"), g.diagonal("eps"));
    // The V̇ inequality, checked on a loop sampled at 0.02 ms (the switching term is stiff:
    // slope k_i²/ε_i inside the boundary layer).
    let mut sc = th.scenario(&p.arm);
    sc.dt = 2e-5;
    sc.record_every = theory::scenario::record_every(sc.duration, sc.dt);
    assert!(
        sc.disturbance.iter().all(|d| *d > 0.0),
        "the scenario has a disturbance"
    );
    let mb = ctx
        .bounds(armgen_certify::bounds::ThetaRange::Uncertain)
        .unwrap();
    let env = sm::envelope(&kv, &eps, mb.mu1.certified[0], mb.mu2.certified[1]).unwrap();

    let gains = a::controllers::sliding_mode::Gains::from_fn(|n, i, j| g.get(n, i, j));
    let mut c = a::controllers::sliding_mode::SlidingMode::new(
        gains,
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let samples = run(&mut c, &sc);
    let theta_p: SVector<f64, 2> = SVector::from_fn(|i, _| sc.theta_plant[i]);
    let lam = SVector::<f64, 2>::from_column_slice(&lambda);
    let kvv = SVector::<f64, 2>::from_column_slice(&kv);
    let r_of = |s: &Sample| s.ed + lam.component_mul(&s.e);
    let v: Vec<f64> = samples
        .iter()
        .map(|s| {
            let r = r_of(s);
            0.5 * (r.transpose() * a::mass_matrix(&s.q, &theta_p) * r)[(0, 0)]
        })
        .collect();
    let v0 = v[0];
    let t_transient = ((v0 / (0.02 * env.v_inf)).ln() / env.alpha).max(0.0);
    assert!(
        t_transient < sc.duration - 3.0,
        "transient {t_transient} s too long"
    );

    // (a) ‖r‖ inside the envelope; after the transient inside 1.01 r_∞; then
    // |e_i(t)| ≤ e^{−λ_i(t−T)}|e_i(T)| + 1.01 r_∞/λ_i (ė = −Λe + r).
    let mut e_at_t: Option<SVector<f64, 2>> = None;
    let mut max_after = 0.0f64;
    for s in &samples {
        let rn = r_of(s).norm();
        assert!(
            rn <= env.r_bound(v0, s.t) * 1.0001 + 1e-9,
            "‖r({})‖ = {rn} > envelope",
            s.t
        );
        if s.t >= t_transient {
            assert!(
                rn <= env.r_ultimate * 1.01,
                "‖r({})‖ = {rn} > r_∞ = {}",
                s.t,
                env.r_ultimate
            );
            let et = *e_at_t.get_or_insert(s.e);
            for i in 0..2 {
                let bound = (-lambda[i] * (s.t - t_transient)).exp() * et[i].abs()
                    + 1.01 * env.r_ultimate / lambda[i];
                assert!(
                    s.e[i].abs() <= bound + 1e-9,
                    "|e_{i}({})| = {} > {bound}",
                    s.t,
                    s.e[i]
                );
            }
            max_after = max_after.max(s.e.norm());
        }
    }
    let last = samples.last().unwrap();
    eprintln!(
        "sliding-mode two_link: final ‖e‖ = {}, max ‖e‖ after {t_transient:.2} s = {max_after}, r_∞ = {}, |e_i| ≤ {}",
        last.e.norm(),
        env.r_ultimate,
        env.r_ultimate / lambda.iter().copied().fold(f64::INFINITY, f64::min)
    );

    // (b) V(t_k+1) − V(t_k) ≤ ∫(−rᵀK_v r + Σε/4) dt + tolerance.
    let rate = |s: &Sample| {
        let r = r_of(s);
        -r.dot(&kvv.component_mul(&r)) + env.offset
    };
    let h = sc.dt;
    let mut worst = f64::NEG_INFINITY;
    for k in 0..samples.len() - 1 {
        let dv = v[k + 1] - v[k];
        let int = 0.5 * h * (rate(&samples[k]) + rate(&samples[k + 1]));
        let tol = 1e-3 * h * (1.0 + rate(&samples[k]).abs());
        worst = worst.max(dv - int - tol);
    }
    eprintln!("worst V̇-inequality excess: {worst}");
    assert!(worst <= 0.0, "V̇ inequality violated by {worst}");

    // (c) d̄ below the disturbance amplitude: FAIL naming that condition.
    let mut bad = input.clone();
    bad.insert(
        "dbar".into(),
        (GainValue::Scalar(0.5 * sm::DISTURBANCE), None),
    );
    let r = suite::report(&p, &ctx, "sliding-mode", Some(&bad)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    assert_eq!(
        failing(&r),
        vec!["min_i (d̄_i − amplitude of τ_d,i) ≥ 0 (disturbance bound)".to_string()]
    );
}
