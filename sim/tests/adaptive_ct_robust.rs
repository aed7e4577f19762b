//! Adaptive computed torque (Craig, Hsu, Sastry) and the adaptive robust controller (Table 7.3.1
//! type): report verdicts, the simulated closed loops against the theorems' conclusions, the
//! Lyapunov functions along the simulated trajectories, and FAIL cases naming the broken condition.

use armgen::nalgebra::SVector;
use armgen::Dynamics;
use armgen_arms::two_link as tl;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{GainInput, GainValue, Gains};
use armgen_sim::friction::WithFriction;
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, adaptive_ct, adaptive_robust, Context, Theory};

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

fn print_conditions(r: &armgen_reports::render::Report) {
    for c in &r.conditions {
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
    for l in &r.lmis {
        eprintln!("{:?} LMI {} value {:?}", l.verdict, l.name, l.value);
    }
}

fn failed(r: &armgen_reports::render::Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect()
}

// ---------------------------------------------------------------- adaptive computed torque

#[test]
fn adaptive_ct_pass_converges_and_lyapunov_decreases() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("adaptive-ct").unwrap();
    let gi = th.default_gains(&p.arm);
    let report = suite::report(&p, &ctx, "adaptive-ct", Some(&gi)).unwrap();
    print_conditions(&report);
    assert_eq!(
        report.theorem_verdict(),
        Verdict::Pass,
        "{:#?}",
        report.conditions
    );

    let gains = resolve(th, &p, &gi);
    let sc = th.scenario(&p.arm);
    let theta = V2::from_fn(|i, _| sc.theta_plant[i]);
    let plant = tl::Model { theta };
    let mut c = tl::controllers::adaptive_ct::AdaptiveCt::new(
        tl::controllers::adaptive_ct::Gains::from_fn(|n, i, j| gains.get(n, i, j)),
        V2::from_fn(|i, _| sc.theta_hat[i]),
    );
    let g = |n: &str| V2::from_fn(|i, _| gains.get(n, i, i));
    let (kp, kv, psi, gam) = (g("kp"), g("kv"), g("psi"), g("gamma"));
    let (tmin, tmax) = (V2::from(tl::THETA_MIN), V2::from(tl::THETA_MAX));
    let mut prev_hat = V2::from_fn(|i, _| sc.theta_hat[i]);
    // (t, V, xᵀQx, perturbation of V̇ from the differenced q̈, ‖e‖, cross term 2E₁ᵀM̂⁻¹Wθ̃)
    let mut rows: Vec<(f64, f64, f64, f64, f64, f64)> = Vec::new();
    // (‖M̂⁻¹E₁‖, τ) for the zero-order-hold allowance.
    let mut held: Vec<(f64, V2)> = Vec::new();
    let mut dmax: f64 = 0.0;
    let mut in_box = true;
    simulate::run(&plant, &mut c, &sc, |s, ctl| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        let mut v = 0.0;
        let mut xqx = 0.0;
        for i in 0..2 {
            let pm = adaptive_ct::kyp_p(kp[i], kv[i], psi[i]);
            let qm = adaptive_ct::kyp_q(kp[i], kv[i], psi[i]);
            v += pm[0][0] * e[i] * e[i] + 2.0 * pm[0][1] * e[i] * ed[i] + pm[1][1] * ed[i] * ed[i];
            xqx += qm[0] * e[i] * e[i] + qm[1] * ed[i] * ed[i];
        }
        let tt = theta - prev_hat;
        v += tt.component_div(&gam).dot(&tt);
        // The update at this step used θ̂ = prev_hat and q̈̂ = ctl.qdd_hat; the true q̈ at t_k
        // under the held command. Extra term of V̇: −2E₁ᵀM̂⁻¹(M(θ) − M(θ̂))(q̈̂ − q̈).
        let qdd = plant
            .forward_dynamics(&s.state.q, &s.state.qd, &(s.tau - s.tau_d))
            .unwrap();
        let cross = {
            let e1 = ed + psi.component_mul(&e);
            let mh = tl::mass_matrix(&s.state.q, &prev_hat);
            let y = mh.cholesky().unwrap().solve(&e1);
            held.push((y.norm(), *s.tau));
            2.0 * y.dot(&(tl::regressor(&s.state.q, &s.state.qd, &qdd) * tt))
        };
        let pert = if s.t > 0.0 {
            let dq = ctl.qdd_hat - qdd;
            dmax = dmax.max(dq.norm());
            let e1 = ed + psi.component_mul(&e);
            let mh = tl::mass_matrix(&s.state.q, &prev_hat);
            let m = tl::mass_matrix(&s.state.q, &theta);
            let y = mh.cholesky().unwrap().solve(&e1);
            -2.0 * y.dot(&((m - mh) * dq))
        } else {
            0.0
        };
        // The explicit Euler step of θ̂ adds ΔᵀΓ⁻¹Δ ≥ 0 (Δ = θ̂(t_k+1) − θ̂(t_k)) to the θ̃ part of V
        // beyond the continuous-time −2θ̃ᵀΓ⁻¹θ̂̇ dt: an O(dt²) discretisation term, large in the
        // first steps where θ̂ moves fast; it is accounted for exactly.
        let step = ctl.theta_hat - prev_hat;
        let euler = step.component_div(&gam).dot(&step);
        rows.push((s.t, v, xqx, pert + euler / sc.dt, e.norm(), cross));
        prev_hat = ctl.theta_hat;
        in_box &= (0..2).all(|i| prev_hat[i] >= tmin[i] && prev_hat[i] <= tmax[i]);
    })
    .unwrap();
    assert!(in_box, "θ̂ left the parameter box");
    let dt = sc.dt;
    let mut worst: f64 = f64::NEG_INFINITY;
    let mut worst_t = 0.0;
    // The first step makes no update (no previous velocity sample for q̈̂), so over [0, dt] the
    // cross term 2E₁ᵀM̂⁻¹Wθ̃ is not cancelled: the inequality is checked from the first update on.
    for (k, w) in rows.windows(2).enumerate().skip(1) {
        let (_, v0, d0, p0, _, c0) = w[0];
        let (_, v1, d1, p1, _, c1) = w[1];
        // V(t_k+1) − V(t_k) ≤ ∫(−xᵀQx + pert) dt + tol; the update uses step k's data, so the
        // perturbation of the step is p1 (its update lands at t_k+1): take the larger of both.
        let slack = (v1 - v0) + 0.5 * (d0 + d1) * dt - p0.max(p1).max(0.0) * dt;
        // Tolerance: the Euler update cancels the cross term 2E₁ᵀM̂⁻¹Wθ̃ at the left end of the
        // step, the plant integrates it over the step: the difference of the two quadrature
        // rules, ½dt·|c(t_k+1) − c(t_k)| (O(dt²)); the command is held over the step while the
        // law's would move, which adds at most 2‖M̂⁻¹E₁‖·½‖τ(t_k+1) − τ(t_k)‖·dt (O(dt²)); plus
        // 1e-5·V + 1e-8 (absolute integration tolerance; at the end V ~ 1e-5 and its steps ~ 1e-9).
        let (ny, tau0) = held[k];
        let zoh = ny * (held[k + 1].1 - tau0).norm() * dt;
        let s = slack - 0.5 * dt * (c1 - c0).abs() - zoh - 1e-5 * v0.max(1e-12) - 1e-8;
        if s > worst {
            worst = s;
            worst_t = w[0].0;
        }
    }
    let last = rows
        .iter()
        .filter(|r| r.0 >= sc.duration - 2.0)
        .map(|r| r.4)
        .fold(0.0, f64::max);
    let first = rows
        .iter()
        .filter(|r| r.0 < 2.0)
        .map(|r| r.4)
        .fold(0.0, f64::max);
    eprintln!(
        "adaptive-ct two_link: Lyapunov slack {worst} at t = {worst_t}, sup‖q̈̂ − q̈‖ {dmax}; max ‖e‖ first period {first}, last period {last}; θ̂ {prev_hat:?} (θ {theta:?})"
    );
    assert!(worst <= 0.0, "V̇ ≤ −xᵀQx + perturbation violated by {worst}");
    assert!(last < 1e-3, "final tracking error {last}");
    assert!(last < 0.05 * first, "no convergence: {first} → {last}");
}

#[test]
fn adaptive_ct_psi_above_kv_fails_naming_the_spr_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("adaptive-ct").unwrap();
    let gi = with(&th.default_gains(&p.arm), "psi", GainValue::Scalar(25.0));
    let report = suite::report(&p, &ctx, "adaptive-ct", Some(&gi)).unwrap();
    print_conditions(&report);
    assert_eq!(report.verdict(), Verdict::Fail);
    assert_eq!(failed(&report), vec![adaptive_ct::SPR_HIGH.to_string()]);
    let spr = report
        .lmis
        .iter()
        .find(|l| l.name.starts_with("SPR"))
        .unwrap();
    assert_eq!(spr.verdict, Verdict::Fail, "{spr:#?}");
}

#[test]
fn adaptive_ct_negative_psi_fails_naming_the_lower_spr_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("adaptive-ct").unwrap();
    let gi = with(&th.default_gains(&p.arm), "psi", GainValue::Scalar(-1.0));
    let report = suite::report(&p, &ctx, "adaptive-ct", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    assert_eq!(failed(&report), vec![adaptive_ct::SPR_LOW.to_string()]);
}

// ---------------------------------------------------------------- adaptive robust

#[test]
fn adaptive_robust_pass_converges_and_lyapunov_decreases() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("adaptive-robust").unwrap();
    let gi = th.default_gains(&p.arm);
    let report = suite::report(&p, &ctx, "adaptive-robust", Some(&gi)).unwrap();
    print_conditions(&report);
    assert_eq!(
        report.theorem_verdict(),
        Verdict::Pass,
        "{:#?}",
        report.conditions
    );

    let gains = resolve(th, &p, &gi);
    let sc = th.scenario(&p.arm);
    let d = adaptive_robust::deltas(&ctx, &gains, &sc).unwrap();
    assert!(d.global);
    let delta = SVector::<f64, 3>::from(d.delta);
    let theta = V2::from_fn(|i, _| sc.theta_plant[i]);
    let (fv, fc) = adaptive_robust::plant_friction(2);
    let plant = WithFriction::<_, 2>::new(tl::Model { theta }, &fv, &fc);
    let mut c = tl::controllers::adaptive_robust::AdaptiveRobust::new(
        tl::controllers::adaptive_robust::Gains::from_fn(|n, i, j| gains.get(n, i, j)),
        V2::from_fn(|i, _| sc.theta_hat[i]),
    );
    let kv = V2::from_fn(|i, _| gains.get("kv", i, i));
    let lam = V2::from_fn(|i, _| gains.get("lambda", i, i));
    let (gamma, keps) = (gains.scalar("gamma"), gains.scalar("keps"));
    let mut prev_delta = SVector::<f64, 3>::zeros();
    let mut prev_eps = gains.scalar("eps0");
    // (t, V, rᵀK_v r, ‖e‖)
    let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
    // (‖r‖, τ) for the zero-order-hold allowance.
    let mut held: Vec<(f64, V2)> = Vec::new();
    let mut chi_ratio: f64 = 0.0;
    simulate::run(&plant, &mut c, &sc, |s, ctl| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        let r = ed + lam.component_mul(&e);
        let m = tl::mass_matrix(&s.state.q, &theta);
        let dd = delta - prev_delta;
        let v =
            0.5 * (r.transpose() * m * r)[0] + dd.norm_squared() / (2.0 * gamma) + prev_eps / keps;
        rows.push((s.t, v, r.component_mul(&kv).dot(&r), e.norm()));
        held.push((r.norm(), *s.tau));
        prev_delta = ctl.delta_hat;
        prev_eps = ctl.eps;
        // χ = M(q̈_d + Λė) + C(q, q̇)(q̇_d + Λe) + G + F + τ_d against Sᵀδ.
        let chi = m * (s.desired.qdd + lam.component_mul(&ed))
            + tl::coriolis_matrix(&s.state.q, &s.state.qd, &theta)
                * (s.desired.qd + lam.component_mul(&e))
            + tl::gravity(&s.state.q, &theta)
            + plant.friction(&s.state.qd)
            + s.tau_d;
        let nx = (e.norm_squared() + ed.norm_squared()).sqrt();
        chi_ratio = chi_ratio.max(chi.norm() / (delta[0] + delta[1] * nx + delta[2] * nx * nx));
    })
    .unwrap();
    let dt = sc.dt;
    let mut worst: f64 = f64::NEG_INFINITY;
    for (k, w) in rows.windows(2).enumerate() {
        let (_, v0, d0, _) = w[0];
        let (_, v1, d1, _) = w[1];
        // Tolerance: 1e-9·V (V is dominated by the constant-size (1/2γ)‖δ − δ̂‖², whose rounding
        // is ~1e-16·V); ½dt·|rᵀK_v r(t_k+1) − rᵀK_v r(t_k)| (trapezoid rule); and the command
        // held over the step while the law's would move: rᵀ(τ(t) − τ(t_k)) ≤ ‖r‖‖Δτ‖, at most
        // max‖r‖·‖τ(t_k+1) − τ(t_k)‖·dt over the step (O(dt²) while v_R is smooth; with ε → 0 it
        // is a switch, and this is what the sampled loop's chattering costs).
        let zoh = held[k].0.max(held[k + 1].0) * (held[k + 1].1 - held[k].1).norm() * dt;
        worst = worst.max(
            (v1 - v0) + 0.5 * (d0 + d1) * dt
                - 1e-9 * v0.max(1e-12)
                - 0.5 * dt * (d1 - d0).abs()
                - zoh,
        );
    }
    let max_in = |a: f64, b: f64| {
        rows.iter()
            .filter(|r| r.0 >= a && r.0 < b)
            .map(|r| r.3)
            .fold(0.0, f64::max)
    };
    let (first, last) = (
        max_in(0.0, 2.0),
        max_in(sc.duration - 2.0, sc.duration + 1.0),
    );
    eprintln!(
        "adaptive-robust two_link: δ {:?}, sup ‖χ‖/Sᵀδ {chi_ratio}; Lyapunov slack {worst}; max ‖e‖ first period {first}, last period {last}; δ̂ {prev_delta:?}, ε {prev_eps}",
        d.delta
    );
    assert!(
        chi_ratio <= 1.0,
        "‖χ‖ exceeds its certified bound: {chi_ratio}"
    );
    assert!(worst <= 0.0, "V̇ ≤ −rᵀK_v r violated by {worst}");
    // The conclusion is asymptotic and the convergence slow (δ̂ must grow to the size of ‖χ‖):
    // over 20 s the error must shrink by 4× and keep shrinking period over period at the end.
    let mid = max_in(sc.duration - 6.0, sc.duration - 4.0);
    assert!(last < 0.25 * first, "no convergence: {first} → {last}");
    assert!(last < mid, "not decreasing at the end: {mid} → {last}");
    assert!(last < 0.1, "final tracking error {last}");
}

#[test]
fn adaptive_robust_without_eps_decay_fails_naming_the_decay_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("adaptive-robust").unwrap();
    let gi = with(&th.default_gains(&p.arm), "keps", GainValue::Scalar(0.0));
    let report = suite::report(&p, &ctx, "adaptive-robust", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    assert_eq!(
        failed(&report),
        vec![adaptive_robust::KEPS_CONDITION.to_string()]
    );
}
