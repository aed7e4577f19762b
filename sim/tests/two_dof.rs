//! two-dof: with the example gains the report is PASS on two_link; the simulated generated closed
//! loop (plant 5 % heavier than the model, starting at rest at q_d(0)) keeps sup‖e_f‖∞ below the
//! certified γ_e h*; the controller's prefilter output q_f agrees with an independent fine
//! integration of K1 driven by q_d (the tracking response K1 alone predicts); at a set point the
//! integral action removes the constant gravity model error (e_f → 0) where the PD design of
//! craig-small-gain keeps an offset; k_i > k_p k_v gives FAIL at the Routh condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::trajectory::Trajectory;
use armgen_theory::{self as theory, two_dof, Context};

type Ctl = a::controllers::two_dof::TwoDof;

fn controller(g: &Gains, theta_hat: &[f64]) -> Ctl {
    Ctl::new(
        a::controllers::two_dof::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| theta_hat[i]),
    )
}

/// The prefilter ω²/(s² + 2ζωs + ω²) from rest at q_d(0), driven by the continuous q_d, by RK4
/// with 100 substeps per millisecond: q_f,i at t = k·1 ms.
fn reference_filter(traj: &Trajectory, i: usize, w: f64, z: f64, steps: usize) -> Vec<f64> {
    let h = 1e-5;
    let f = |t: f64, x: f64, v: f64| w * w * (traj.joint(i, t)[0] - x) - 2.0 * z * w * v;
    let (mut x, mut v) = (traj.joint(i, 0.0)[0], 0.0);
    let mut out = vec![x];
    for k in 0..steps * 100 {
        let t = k as f64 * h;
        let (k1x, k1v) = (v, f(t, x, v));
        let (k2x, k2v) = (
            v + 0.5 * h * k1v,
            f(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v),
        );
        let (k3x, k3v) = (
            v + 0.5 * h * k2v,
            f(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v),
        );
        let (k4x, k4v) = (v + h * k3v, f(t + h, x + h * k3x, v + h * k3v));
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if (k + 1) % 100 == 0 {
            out.push(x);
        }
    }
    out
}

#[test]
fn two_dof() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("two-dof").unwrap();
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "two-dof", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("two-dof").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let (bound, _) = two_dof::error_bound(&ctx, &g).unwrap();
    let sc = th.scenario(&p.arm);
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = controller(&g, &sc.theta_hat);
    // Observed after the controller's step at t_k: its q_f is already q_f(t_{k+1}).
    let mut qf_next: Vec<[f64; 2]> = Vec::new();
    let mut q: Vec<[f64; 2]> = Vec::new();
    let mut e_track = 0.0f64;
    simulate::run(&plant, &mut c, &sc, |s, c| {
        qf_next.push([c.qf[0], c.qf[1]]);
        q.push([s.state.q[0], s.state.q[1]]);
        let e = s.desired.q - s.state.q;
        e_track = e_track.max(e[0].abs().max(e[1].abs()));
    })
    .expect("the closed loop runs to the end");
    let mut ef_sup = 0.0f64;
    for k in 1..q.len() {
        for i in 0..2 {
            ef_sup = ef_sup.max((qf_next[k - 1][i] - q[k][i]).abs());
        }
    }
    eprintln!("sup ‖e_f‖∞ = {ef_sup}, bound {bound}; sup ‖q_d − q‖∞ = {e_track}");
    assert!(ef_sup <= bound, "{ef_sup} > {bound}");
    assert!(ef_sup > 1e-6, "the model error should be visible: {ef_sup}");

    // q_f is K1's response to q_d (independent of the plant): against a fine integration.
    let steps = q.len() - 1;
    let (wf, zf) = (g.get("wf", 0, 0), g.get("zf", 0, 0));
    for i in 0..2 {
        let want = reference_filter(&sc.trajectory, i, wf, zf, steps);
        // qf_next[k] is the controller's q_f(t_{k+1}).
        let dev = qf_next
            .iter()
            .zip(&want[1..])
            .map(|(got, w)| (got[i] - w).abs())
            .fold(0.0f64, f64::max);
        eprintln!("joint {}: sup |q_f − K1 q_d| = {dev}", i + 1);
        assert!(dev < 1e-5, "joint {}: {dev}", i + 1);
    }

    let unstable = controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(60.0)),
        ("ki", GainValue::Scalar(30000.0)),
        ("wf", GainValue::Scalar(10.0)),
        ("zf", GainValue::Scalar(1.0)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "two-dof", Some(&unstable)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let failed: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert!(failed.iter().any(|n| n.starts_with("Routh")), "{failed:?}");
}

#[test]
fn integral_action_removes_the_constant_gravity_error() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let th = theory::theory("two-dof").unwrap();
    let spec = controllers::find("two-dof").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &th.default_gains(&p.arm)).unwrap();
    let mut sc = th.scenario(&p.arm);
    let set = vec![0.5, 0.3];
    sc.trajectory = Trajectory::SetPoint { q: set.clone() };
    sc.q0 = set.clone();
    sc.qd0 = vec![0.0, 0.0];
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = controller(&g, &sc.theta_hat);
    let mut last = [0.0f64; 2];
    let mut early = 0.0f64;
    simulate::run(&plant, &mut c, &sc, |s, c| {
        let e = [c.qf[0] - s.state.q[0], c.qf[1] - s.state.q[1]];
        if (s.t - 0.5).abs() < 1e-9 {
            early = e[0].abs().max(e[1].abs());
        }
        last = e;
    })
    .unwrap();
    // The PD design with the same model error: a constant offset K_p e = η at rest.
    let cs = controllers::find("craig-small-gain").unwrap();
    let gp = Gains::resolve(
        cs,
        2,
        p.arm.params.len(),
        &controllers::gains::input(&[
            ("kp", GainValue::Scalar(400.0)),
            ("kv", GainValue::Scalar(60.0)),
            ("theta_error", GainValue::Scalar(0.05)),
        ]),
    )
    .unwrap();
    let mut pd = a::controllers::craig_small_gain::CraigSmallGain::new(
        a::controllers::craig_small_gain::Gains::from_fn(|n, i, j| gp.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut pd_last = 0.0f64;
    simulate::run(&plant, &mut pd, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        pd_last = e[0].abs().max(e[1].abs());
    })
    .unwrap();
    let ef_last = last[0].abs().max(last[1].abs());
    eprintln!("PID: |e_f(0.5 s)| = {early}, |e_f(10 s)| = {ef_last}; PD: |e(10 s)| = {pd_last}");
    assert!(
        early > 1e-4,
        "the gravity error should move the arm first: {early}"
    );
    assert!(ef_last < 1e-8, "{ef_last}");
    assert!(pd_last > 1e-3, "{pd_last}");
}
