//! spong-vidyasagar: with the example gains the report is PASS on two_link; the simulated closed
//! loop (generated plant 5 % heavier than the model, zero initial error, compensator at rest)
//! keeps sup‖e‖∞ below the certified bound γ_e h*, and the loop signal η = ë + v measured along
//! the run (ë by forward differences over each step, v the command the controller applied in it)
//! stays below h* (the small-gain fixed point); a slow pole a gives FAIL at the loop-gain
//! condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, spong_vidyasagar, Context};

/// One sample: t, e, ė and the v applied over [t, t + dt].
type Sample = (f64, [f64; 2], [f64; 2], [f64; 2]);

#[test]
fn spong_vidyasagar() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("spong-vidyasagar").unwrap();
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "spong-vidyasagar", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    for c in &r.conditions {
        eprintln!("{:?} {} {} {}", c.verdict, c.name, c.lhs, c.rhs);
    }
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("spong-vidyasagar").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let (h_star, bound) = spong_vidyasagar::error_bound(&ctx, &g).unwrap();

    let sc = th.scenario(&p.arm);
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::spong_vidyasagar::SpongVidyasagar::new(
        a::controllers::spong_vidyasagar::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    // (t, e, ė, v applied over [t, t + dt]).
    let mut run: Vec<Sample> = Vec::new();
    simulate::run(&plant, &mut c, &sc, |s, c| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        run.push((s.t, [e[0], e[1]], [ed[0], ed[1]], [c.v[0], c.v[1]]));
    })
    .expect("the closed loop runs to the end");
    let e_sup = run
        .iter()
        .map(|(_, e, _, _)| e[0].abs().max(e[1].abs()))
        .fold(0.0f64, f64::max);
    eprintln!("sup ‖e‖∞ = {e_sup}, bound {bound}");
    assert!(e_sup <= bound, "{e_sup} > {bound}");
    assert!(e_sup > 1e-5, "the model error should be visible: {e_sup}");

    // The compensator really is the lead C(s): v responds to e (v(0) = y1 e(0) = 0 here, later not).
    let v_sup = run
        .iter()
        .map(|r| r.3[0].abs().max(r.3[1].abs()))
        .fold(0.0f64, f64::max);
    assert!(v_sup > 0.0);

    // η = ë + v: the mean of ë over [t_k, t_k+1] from ė, plus the held v_k.
    let mut eta_sup = 0.0f64;
    for w in run.windows(2) {
        let dt = w[1].0 - w[0].0;
        for i in 0..2 {
            let edd = (w[1].2[i] - w[0].2[i]) / dt;
            eta_sup = eta_sup.max((edd + w[0].3[i]).abs());
        }
    }
    eprintln!("sup ‖η‖∞ measured = {eta_sup}, h* = {h_star}");
    assert!(eta_sup <= h_star, "{eta_sup} > {h_star}");
    assert!(eta_sup > 1e-3, "η should be visible: {eta_sup}");

    let slow = controllers::gains::input(&[
        ("a", GainValue::Scalar(2.0)),
        ("c", GainValue::Scalar(20.0)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "spong-vidyasagar", Some(&slow)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let failed: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    eprintln!("{failed:?}");
    assert!(
        failed.iter().any(|n| n.starts_with("b = √nβγ_v")),
        "{failed:?}"
    );
}
