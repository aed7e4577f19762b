//! Tests of the chapter-5 robust controllers: passive-spr (Theorem 5.3-1, derived after Ortega &
//! Spong) and the small-gain designs. For each: the default gains PASS on two_link and the
//! simulated closed loop does what the theorem concludes; the theorem's Lyapunov inequality holds
//! along the simulated trajectory; gains that break a condition give FAIL naming it.

use armgen::{Desired, State};
use armgen_arms::two_link as arm;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainInput, GainValue, Gains};
use armgen_reports::render::Report;
use armgen_sim::simulate::{self, Scenario};
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, passive_spr, Context};
use nalgebra::{DMatrix, SVector};

type V2 = SVector<f64, 2>;

fn prepared() -> Prepared {
    Prepared::bundled(BundledArm::find("two_link").expect("bundled two_link"))
}

fn report_for(p: &Prepared, slug: &str, gains: Option<&GainInput>) -> Report {
    let ctx = Context::new(&p.arm, &p.dynamics);
    suite::report(p, &ctx, slug, gains).expect("report")
}

fn resolved(p: &Prepared, slug: &str, input: &GainInput) -> Gains {
    let spec = controllers::find(slug).expect("spec");
    Gains::resolve(spec, p.arm.dof(), p.arm.params.len(), input).expect("gains")
}

fn vec2(v: &[f64]) -> V2 {
    V2::from_fn(|i, _| v[i])
}

/// One recorded sample of a passive-spr run.
struct Sample {
    t: f64,
    q: V2,
    r: V2,
    /// Filter state at t (before the step).
    xf: V2,
    /// w = Y_sl(θ − θ̂) + τ_d at t.
    w: V2,
    e: V2,
}

fn run_passive(gains: &Gains, sc: &Scenario) -> Vec<Sample> {
    let lookup = |name: &str, i: usize, j: usize| gains.get(name, i, j);
    let mut c = arm::controllers::passive_spr::PassiveSpr::new(
        arm::controllers::passive_spr::Gains::from_fn(lookup),
        vec2(&sc.theta_hat),
    );
    let plant = arm::Model {
        theta: vec2(&sc.theta_plant),
    };
    let dtheta = vec2(&sc.theta_plant) - vec2(&sc.theta_hat);
    let lambda = vec2(&gains.diagonal("lambda"));
    let mut prev_filter = V2::zeros();
    let mut out = Vec::new();
    simulate::run(&plant, &mut c, sc, |s, c| {
        let (st, d): (&State<2>, &Desired<2>) = (s.state, s.desired);
        let e = d.q - st.q;
        let ed = d.qd - st.qd;
        let r = ed + lambda.component_mul(&e);
        let qr_d = d.qd + lambda.component_mul(&e);
        let qr_dd = d.qdd + lambda.component_mul(&ed);
        let y = arm::regressor_sl(&st.q, &st.qd, &qr_d, &qr_dd);
        let w = y * dtheta + s.tau_d;
        out.push(Sample {
            t: s.t,
            q: st.q,
            r,
            xf: prev_filter,
            w,
            e,
        });
        prev_filter = c.filter;
    })
    .expect("simulation runs");
    out
}

#[test]
fn passive_spr_default_gains_pass_and_the_error_stays_in_the_ultimate_bound() {
    let p = prepared();
    let th = theory::theory("passive-spr").unwrap();
    let rep = report_for(&p, "passive-spr", None);
    assert_eq!(
        rep.theorem_verdict(),
        Verdict::Pass,
        "{:#?}",
        rep.conditions
    );
    let spr = rep.lmis.iter().find(|l| l.name.contains("SPR")).unwrap();
    assert!(
        spr.note
            .as_deref()
            .unwrap()
            .contains("Frequency-domain cross-check"),
        "the cross-check is shown"
    );

    let gains = resolved(&p, "passive-spr", &th.default_gains(&p.arm));
    let cert = passive_spr::certify_filter(
        &gains.diagonal("kv"),
        &gains.diagonal("kf"),
        &gains.diagonal("af"),
    );
    assert_eq!(cert.verdict, Verdict::Pass);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let mb = ctx
        .bounds(armgen_certify::bounds::ThetaRange::Uncertain)
        .unwrap();
    let beta = passive_spr::ultimate_factor(
        cert.kappa,
        &cert.p,
        mb.mu1.certified[0],
        mb.mu2.certified[1],
    );

    // (a1) with model error and disturbance: UUB.
    let sc = th.scenario(&p.arm);
    assert!(
        sc.theta_plant != sc.theta_hat,
        "the scenario has model error"
    );
    let samples = run_passive(&gains, &sc);
    let wbar = samples.iter().map(|s| s.w.norm()).fold(0.0, f64::max);
    let lmin = gains
        .diagonal("lambda")
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let bound_e = beta * wbar / lmin;
    let late: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.t >= 0.5 * sc.duration)
        .collect();
    let max_e_late = late.iter().map(|s| s.e.amax()).fold(0.0, f64::max);
    let max_z_late = late
        .iter()
        .map(|s| (s.r.norm_squared() + s.xf.norm_squared()).sqrt())
        .fold(0.0, f64::max);
    let final_e = samples.last().unwrap().e.amax();
    let max_e = samples.iter().map(|s| s.e.amax()).fold(0.0, f64::max);
    eprintln!(
        "passive-spr two_link: kappa {} beta {beta} wbar {wbar} bound |e| {bound_e} \
         max |e| {max_e} late max |e| {max_e_late} final |e| {final_e} late max |z| {max_z_late}",
        cert.kappa
    );
    assert!(
        max_z_late <= beta * wbar,
        "‖(r, x_f)‖ inside β·w̄ after the transient"
    );
    assert!(
        max_e_late <= bound_e,
        "|e_i| inside βw̄/λ_i after the transient"
    );

    // (a2) exact model, no disturbance: exponential convergence.
    let mut exact = sc.clone();
    exact.theta_plant = exact.theta_hat.clone();
    exact.disturbance = vec![0.0; 2];
    exact.q0 = exact.q0.iter().map(|q| q + 0.1).collect();
    let s2 = run_passive(&gains, &exact);
    let fin = s2.last().unwrap();
    eprintln!("passive-spr exact model: final |e| {}", fin.e.amax());
    // In continuous time w = 0 and e → 0 exponentially; the digital zero-order hold (1 ms)
    // leaves an O(dt) residual along the moving trajectory, so the tolerance is 1e-3 rad
    // (1 % of the initial error).
    assert!(
        fin.e.amax() < 1e-3,
        "e → 0 with the exact model (to the ZOH residual)"
    );
    let early = s2.iter().find(|s| s.t >= 1.0).unwrap().e.amax();
    assert!(fin.e.amax() < 0.1 * early, "the error keeps decreasing");
}

#[test]
fn passive_spr_lyapunov_inequality_holds_along_the_simulation() {
    let p = prepared();
    let th = theory::theory("passive-spr").unwrap();
    let gains = resolved(&p, "passive-spr", &th.default_gains(&p.arm));
    let cert = passive_spr::certify_filter(
        &gains.diagonal("kv"),
        &gains.diagonal("kf"),
        &gains.diagonal("af"),
    );
    assert_eq!(cert.verdict, Verdict::Pass);
    let pm = cert.p.clone();
    let sc = th.scenario(&p.arm);
    let samples = run_passive(&gains, &sc);
    let theta = vec2(&sc.theta_plant);
    let v = |s: &Sample| {
        let m = arm::mass_matrix(&s.q, &theta);
        let x = DMatrix::from_column_slice(2, 1, s.xf.as_slice());
        0.5 * (s.r.transpose() * m * s.r)[(0, 0)] + 0.5 * (x.transpose() * &pm * &x)[(0, 0)]
    };
    let bound =
        |s: &Sample| -0.5 * cert.kappa * (s.r.norm_squared() + s.xf.norm_squared()) + s.r.dot(&s.w);
    let mut worst: f64 = f64::NEG_INFINITY;
    let vmax = samples.iter().map(&v).fold(0.0, f64::max);
    for k in 0..samples.len() - 1 {
        let (a, b) = (&samples[k], &samples[k + 1]);
        let dt = b.t - a.t;
        let dv = v(b) - v(a);
        let allowed = 0.5 * dt * (bound(a) + bound(b));
        worst = worst.max(dv - allowed);
    }
    // Integration tolerance: the zero-order hold, the RK4 step and the trapezoid rule perturb
    // the continuous-time inequality by O(dt²) per step; tolerance dt²·max V per step (1 s⁻²).
    let dt = sc.dt;
    let tol = dt * dt * vmax.max(1e-3);
    eprintln!("passive-spr Lyapunov: worst excess {worst}, tolerance {tol}, max V {vmax}");
    assert!(worst <= tol, "V(t_k+1) − V(t_k) ≤ ∫ bound + tol");
}

#[test]
fn passive_spr_non_spr_filter_fails_naming_spr() {
    let p = prepared();
    let bad = controllers::gains::input(&[
        ("kv", GainValue::Scalar(20.0)),
        ("kf", GainValue::Scalar(-30.0)),
        ("af", GainValue::Scalar(10.0)),
        ("lambda", GainValue::Scalar(5.0)),
    ]);
    let rep = report_for(&p, "passive-spr", Some(&bad));
    assert_eq!(rep.verdict(), Verdict::Fail);
    let spr = rep.lmis.iter().find(|l| l.name.contains("SPR")).unwrap();
    assert_eq!(spr.verdict, Verdict::Fail, "{:?}", spr.note);
    assert!(rep
        .conditions
        .iter()
        .any(|c| c.verdict == Verdict::Fail && c.name.contains("k_v,i + k_f,i > 0")));
}
