//! Campion-Bastin (1989) adaptive computed torque with projection: the report verdict, the rigid
//! closed loop against the theorem (x → 0), V1 = xᵀRx + p̃ᵀΣ⁻¹p̃ along the simulated trajectory,
//! a FAIL case, and the flexible model (6)-(7) at μ = μ*.

use armgen::nalgebra::{SMatrix, SVector};
use armgen::Dynamics;
use armgen_arms::two_link as tl;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{GainInput, GainValue, Gains};
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_sim::{flexible, simulate};
use armgen_theory::campion_bastin::{self as cbt, CampionBastin};
use armgen_theory::{self as theory, Context, Theory};
use tl::controllers::campion_bastin as cb;

type V2 = SVector<f64, 2>;

fn two_link() -> Prepared {
    Prepared::bundled(BundledArm::find("two_link").unwrap())
}

fn resolve(p: &Prepared, g: &GainInput) -> Gains {
    Gains::resolve(CampionBastin.spec(), p.arm.dof(), p.arm.params.len(), g).unwrap()
}

/// Final-error tolerance of the rigid run: max |eᵢ| over the last period (2 s of 20 s), rad.
const FINAL_TOL: f64 = 2e-3;

#[test]
fn rigid_pass_tracks_and_v1_decreases() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("campion-bastin").unwrap();
    let gi = th.default_gains(&p.arm);
    let report = suite::report(&p, &ctx, "campion-bastin", Some(&gi)).unwrap();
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

    let gains = resolve(&p, &gi);
    let sc = th.scenario(&p.arm);
    let an = cbt::analysis(&ctx, &gains, &sc).unwrap();
    let theta = V2::from_fn(|i, _| sc.theta_plant[i]);
    let plant = tl::Model { theta };
    let mut c = cb::CampionBastin::new(
        cb::Gains::from_fn(|n: &str, i: usize, j: usize| gains.get(n, i, j)),
        V2::from_fn(|i, _| sc.theta_hat[i]),
    );
    let sigma: Vec<f64> = gains.diagonal("sigma");
    let (r1, r2) = c.r1_r2();
    let mut prev_hat = c.theta_hat;
    // (t, V1, α1‖x‖², |approximation term|, Euler term of the step that led here)
    let mut rows: Vec<(f64, f64, f64, f64, f64)> = Vec::new();
    let mut euler = 0.0;
    let mut tail_err: f64 = 0.0;
    let mut max_x: f64 = 0.0;
    simulate::run(&plant, &mut c, &sc, |s, ctl| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        let x = [e[0], e[1], ed[0], ed[1]];
        let pt = theta - prev_hat;
        let v = cbt::v1(&an.r, &x, pt.as_slice(), &sigma);
        // The q̈-approximation term of V̇1: 2 p̃ᵀ(Φ − Φ̂)ᵀ(R1 e + R2 ė), Φ with the true q̈ under the
        // applied command, Φ̂ with the controller's difference quotient.
        let qdd_true = plant
            .forward_dynamics(&s.state.q, &s.state.qd, s.tau)
            .unwrap();
        let m = tl::mass_matrix(&s.state.q, &prev_hat);
        let ch = m.cholesky().unwrap();
        let phi: SMatrix<f64, 2, 2> = ch.solve(&tl::regressor(&s.state.q, &s.state.qd, &qdd_true));
        let phi_hat: SMatrix<f64, 2, 2> =
            ch.solve(&tl::regressor(&s.state.q, &s.state.qd, &ctl.qdd_used));
        let sv = r1.component_mul(&e) + r2.component_mul(&ed);
        let approx = (2.0 * pt.transpose() * (phi - phi_hat).transpose() * sv)[0].abs();
        let xn2: f64 = x.iter().map(|a| a * a).sum();
        max_x = max_x.max(xn2.sqrt());
        rows.push((s.t, v, an.alpha1 * xn2, approx, euler));
        if s.t >= sc.duration - 2.0 {
            tail_err = tail_err.max(e.amax());
        }
        // Projection keeps p̂ in the box.
        for (k, par) in p.arm.params.iter().enumerate() {
            assert!(ctl.theta_hat[k] >= par.min - 1e-12 && ctl.theta_hat[k] <= par.max + 1e-12);
        }
        let dp = ctl.theta_hat - prev_hat;
        euler = dp.iter().zip(&sigma).map(|(d, s)| d * d / s).sum::<f64>();
        prev_hat = ctl.theta_hat;
    })
    .unwrap();
    eprintln!(
        "rigid: tail max|e| = {tail_err:e} rad, sup ‖x‖ = {max_x} (X̄ = {})",
        an.x_bar
    );
    assert!(tail_err < FINAL_TOL, "final error {tail_err} ≥ {FINAL_TOL}");
    assert!(max_x <= an.x_bar, "sup ‖x‖ = {max_x} > X̄ = {}", an.x_bar);
    // V1(t_{k+1}) − V1(t_k) ≤ ∫(−α1‖x‖² + |approx|) dt + tol (trapezoid), tol for the ZOH/Euler
    // discretisation (zero-order hold, RK4): 1e-5 · V1(0) per step.
    let dt = sc.dt;
    let tol = 1e-5 * rows[0].1;
    let mut worst: f64 = f64::NEG_INFINITY;
    let mut plain_worst: f64 = f64::NEG_INFINITY;
    for w in rows.windows(2) {
        let (a, b) = (w[0], w[1]);
        // + the explicit-Euler term Δp̂ᵀΣ⁻¹Δp̂ of the adaptation step.
        let bound = 0.5 * dt * ((-a.2 + a.3) + (-b.2 + b.3)) + b.4;
        worst = worst.max((b.1 - a.1) - bound);
        plain_worst = plain_worst.max(b.1 - a.1);
    }
    eprintln!(
        "V1(0) = {}, V1(end) = {}, worst excess over the bound {worst:e} (tol {tol:e}), worst raw increase {plain_worst:e}",
        rows[0].1,
        rows.last().unwrap().1
    );
    assert!(worst <= tol, "V1 increment exceeds its bound by {worst}");
    assert!(rows.last().unwrap().1 < rows[0].1);
}

#[test]
fn slow_adaptation_fails_the_region_condition() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let mut gi = CampionBastin.default_gains(&p.arm);
    gi.insert("sigma".into(), (GainValue::Scalar(0.5), None));
    let report = suite::report(&p, &ctx, "campion-bastin", Some(&gi)).unwrap();
    assert_eq!(report.verdict(), Verdict::Fail);
    let failed: Vec<&str> = report
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        failed.contains(&"D(c) inside the operating region: sup |q̇_d,1| + X̄ ≤ q̇_max,1"),
        "{failed:?}"
    );
}

#[test]
fn flexible_at_mu_star_stays_bounded() {
    let p = two_link();
    let ctx = Context::new(&p.arm, &p.dynamics);
    let gi = CampionBastin.default_gains(&p.arm);
    let gains = resolve(&p, &gi);
    let sc = CampionBastin.scenario(&p.arm);
    let an = cbt::analysis(&ctx, &gains, &sc).unwrap();
    for (k, b) in &an.entries {
        eprintln!("{k}: {:?} {:?} {}", b.certified, b.sampled, b.method);
    }
    assert!(an.mu_star > 0.0);
    let plant = tl::Model {
        theta: V2::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = cb::CampionBastin::new(
        cb::Gains::from_fn(|n: &str, i: usize, j: usize| gains.get(n, i, j)),
        V2::from_fn(|i, _| sc.theta_hat[i]),
    );
    // μ* is far below what an explicit simulation resolves (sub-steps ∝ 1/μ), so the run is at
    // μ = max(μ*, 10⁻⁴) over 4 s: when μ* < 10⁻⁴ this is an empirical check beyond the theorem.
    let mu = an.mu_star.max(1e-4);
    let run = flexible::run_flexible(&plant, &mut c, &sc, mu, 4.0, 2.0, |_, _, _, _| {});
    eprintln!(
        "μ* = {}, run at μ = {mu}: sup ‖x‖ = {}, X̄ = {}, tail {}",
        an.mu_star, run.max_x, an.x_bar, run.tail_err
    );
    assert!(run.failure.is_none(), "{:?}", run.failure);
    assert!(
        run.max_x <= an.x_bar,
        "sup ‖x‖ = {} > X̄ = {}",
        run.max_x,
        an.x_bar
    );
}
