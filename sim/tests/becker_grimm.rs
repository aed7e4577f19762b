//! becker-grimm: with the example gains the report is PASS on two_link; along the simulated closed
//! loop (generated plant 5 % heavier than the model, zero initial error, compensator at rest) the
//! running RMS of the error, ((1/T)∫₀ᵀ‖e‖²dt)^½, stays below the certified ρ_e d0/(1 − b2) at
//! every T, and so does the running RMS of η = ë + v against d0/(1 − b2); a slow pole a gives FAIL
//! at the L2 small-gain condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, becker_grimm, Context};

/// One sample: t, e, ė and the v applied over [t, t + dt].
type Sample = (f64, [f64; 2], [f64; 2], [f64; 2]);

#[test]
fn becker_grimm() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("becker-grimm").unwrap();
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "becker-grimm", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("becker-grimm").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let b = becker_grimm::rms_bound(&ctx, &g).unwrap();
    let (e_rms, eta_rms) = (b.e_rms.unwrap(), b.eta_rms.unwrap());

    let sc = th.scenario(&p.arm);
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::becker_grimm::BeckerGrimm::new(
        a::controllers::becker_grimm::Gains::from_fn(|n, i, j| g.get(n, i, j)),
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
    // Running integrals ∫‖e‖² and ∫‖η‖² (rectangle rule over each 1 ms step), checked at every T
    // from 0.1 s on.
    let (mut ie, mut ieta, mut worst_e, mut worst_eta) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for w in run.windows(2) {
        let dt = w[1].0 - w[0].0;
        let e2 = w[0].1[0].powi(2) + w[0].1[1].powi(2);
        let eta2: f64 = (0..2)
            .map(|i| ((w[1].2[i] - w[0].2[i]) / dt + w[0].3[i]).powi(2))
            .sum();
        ie += e2 * dt;
        ieta += eta2 * dt;
        let t = w[1].0;
        if t >= 0.1 {
            worst_e = worst_e.max((ie / t).sqrt());
            worst_eta = worst_eta.max((ieta / t).sqrt());
        }
    }
    eprintln!(
        "running RMS ‖e‖: max {worst_e}, bound {e_rms}; ‖η‖: max {worst_eta}, bound {eta_rms}"
    );
    assert!(worst_e <= e_rms, "{worst_e} > {e_rms}");
    assert!(worst_eta <= eta_rms, "{worst_eta} > {eta_rms}");
    assert!(
        worst_e > 1e-5,
        "the model error should be visible: {worst_e}"
    );

    let slow = controllers::gains::input(&[
        ("a", GainValue::Scalar(2.0)),
        ("c", GainValue::Scalar(20.0)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "becker-grimm", Some(&slow)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let failed: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    eprintln!("{failed:?}");
    assert!(
        failed.iter().any(|n| n.starts_with("βρ_v + d1ρ_ė < 1")),
        "{failed:?}"
    );
}
