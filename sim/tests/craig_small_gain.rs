//! craig-small-gain: with the example gains the report is PASS on two_link; the simulated closed
//! loop (generated plant 5 % heavier than the model, zero initial error) keeps sup‖e‖∞ below the
//! certified bound γ_e h*, and the loop signal η = ë + K_v ė + K_p e measured along the run stays
//! below h* (the small-gain fixed point); weak gains give FAIL at the small-gain condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, craig_small_gain, small_gain, Context};

#[test]
fn craig_small_gain() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("craig-small-gain").unwrap();
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "craig-small-gain", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("craig-small-gain").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let bound = craig_small_gain::error_bound(&ctx, &g).unwrap();
    let (kp, kv) = (g.diagonal("kp"), g.diagonal("kv"));
    let (lg, _) = small_gain::loop_gains(&kp, &kv).unwrap();
    let h_star = bound / lg.e[1];

    let sc = th.scenario(&p.arm);
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::craig_small_gain::CraigSmallGain::new(
        a::controllers::craig_small_gain::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut run: Vec<(f64, [f64; 2], [f64; 2])> = Vec::new();
    simulate::run(&plant, &mut c, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        run.push((s.t, [e[0], e[1]], [ed[0], ed[1]]));
    })
    .expect("the closed loop runs to the end");
    let e_sup = run
        .iter()
        .map(|(_, e, _)| e[0].abs().max(e[1].abs()))
        .fold(0.0f64, f64::max);
    eprintln!("sup ‖e‖∞ = {e_sup}, bound {bound}");
    assert!(e_sup <= bound, "{e_sup} > {bound}");
    assert!(e_sup > 1e-5, "the model error should be visible: {e_sup}");

    // η = ë + K_v ė + K_p e, with ë by central differences of ė (1 ms samples).
    let mut eta_sup = 0.0f64;
    for w in run.windows(3) {
        let dt = w[2].0 - w[0].0;
        for i in 0..2 {
            let edd = (w[2].2[i] - w[0].2[i]) / dt;
            let eta = edd + kv[i] * w[1].2[i] + kp[i] * w[1].1[i];
            eta_sup = eta_sup.max(eta.abs());
        }
    }
    eprintln!("sup ‖η‖∞ measured = {eta_sup}, h* = {h_star}");
    assert!(eta_sup <= h_star, "{eta_sup} > {h_star}");

    let weak = controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(8.0)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "craig-small-gain", Some(&weak)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let failed: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        failed.iter().any(|n| n.starts_with("√n β γ_K < 1")),
        "{failed:?}"
    );
}
