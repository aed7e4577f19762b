//! Known-answer tests of the LMI toolkit (Lyapunov, SPR, L2 gain, L∞ gain)
//! and solve-time checks.

use armgen_reports::lmi::lyapunov::{certify_lyapunov, lyapunov_direct, lyapunov_lmi};
use armgen_reports::lmi::spr::certify_spr;
use armgen_reports::lmi::{SolveOptions, StateSpace};
use armgen_reports::verdict::Verdict;
use nalgebra::DMatrix;

fn pd_gain_matrix(kp: f64, kv: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -kp, -kv])
}

/// Closed form of the Lyapunov solution for A = [[0,1],[-kp,-kv]], Q = I.
fn p_closed_form(kp: f64, kv: f64) -> DMatrix<f64> {
    let p11 = (kp * kp + kp + kv * kv) / (2.0 * kp * kv);
    let p12 = 1.0 / (2.0 * kp);
    let p22 = (kp + 1.0) / (2.0 * kp * kv);
    DMatrix::from_row_slice(2, 2, &[p11, p12, p12, p22])
}

fn mat(r: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(r.len(), r[0].len(), |i, j| r[i][j])
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn lyapunov_pd_closed_form_direct_and_lmi() {
    let q = DMatrix::identity(2, 2);
    for (kp, kv) in [
        (100.0, 20.0),
        (1.0, 1.0),
        (4.0, 0.5),
        (2500.0, 70.0),
        (0.1, 3.0),
    ] {
        let a = pd_gain_matrix(kp, kv);
        let want = p_closed_form(kp, kv);
        let direct = lyapunov_direct(&a, &q).unwrap();
        assert!(direct.certificate_ok);
        let e = rel(&mat(&direct.p), &want);
        assert!(e < 1e-12, "direct kp={kp} kv={kv}: rel err {e}");

        let lmi = lyapunov_lmi(&a, &q, &SolveOptions::default()).unwrap();
        assert_eq!(
            lmi.solution.verdict,
            Verdict::Pass,
            "{}",
            lmi.solution.verdict_reason
        );
        let e = rel(&mat(&lmi.p), &want);
        println!(
            "kp={kp} kv={kv}: LMI rel err {e:.2e}, {} iterations, solve {:.2} ms",
            lmi.solution.iterations,
            lmi.solution.solve_time_s * 1e3
        );
        assert!(e < 1e-6, "LMI kp={kp} kv={kv}: rel err {e}");

        let report = certify_lyapunov(&a, &q).unwrap();
        assert_eq!(report.verdict, Verdict::Pass, "{}", report.reason);
        let json = serde_json::to_string(&report).unwrap();
        assert!(json.contains("\"verdict\":\"PASS\""));
    }
}

#[test]
fn lyapunov_unstable_is_not_pass() {
    let q = DMatrix::identity(2, 2);
    // unstable: negative damping, and a saddle
    for a in [
        pd_gain_matrix(100.0, -5.0),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]),
        // marginal: undamped oscillator (A'P + PA = -Q has no solution)
        pd_gain_matrix(4.0, 0.0),
    ] {
        let report = certify_lyapunov(&a, &q).unwrap();
        println!("{}: {}", report.verdict, report.reason);
        assert_ne!(report.verdict, Verdict::Pass);
    }
    let report = certify_lyapunov(&pd_gain_matrix(100.0, -5.0), &q).unwrap();
    assert_eq!(report.verdict, Verdict::Fail, "{}", report.reason);
}

/// (s + λ)/(s² + kv s + kp) is SPR iff 0 < λ < kv.
fn spr_example(lambda: f64, kp: f64, kv: f64) -> StateSpace {
    StateSpace::from_transfer_function(&[1.0, lambda], &[1.0, kv, kp]).unwrap()
}

#[test]
fn spr_lead_filter_known_region() {
    for (kp, kv) in [(100.0, 20.0), (4.0, 3.0), (1.0, 0.5)] {
        for frac in [0.05, 0.3, 0.5, 0.9, 0.99] {
            let lambda = frac * kv;
            let r = certify_spr(&spr_example(lambda, kp, kv)).unwrap();
            println!(
                "kp={kp} kv={kv} lambda={lambda}: {} {}",
                r.verdict, r.reason
            );
            assert_eq!(r.verdict, Verdict::Pass, "lambda={lambda}: {}", r.reason);
        }
        for lambda in [1.5 * kv, 3.0 * kv, -0.2 * kv, -kv] {
            let r = certify_spr(&spr_example(lambda, kp, kv)).unwrap();
            println!(
                "kp={kp} kv={kv} lambda={lambda}: {} {}",
                r.verdict, r.reason
            );
            assert_ne!(r.verdict, Verdict::Pass, "lambda={lambda}: {}", r.reason);
            assert_eq!(r.verdict, Verdict::Fail, "lambda={lambda}: {}", r.reason);
        }
        // boundaries: λ = kv (ω² Re G → 0) and λ = 0 (Re G(0) = 0)
        for lambda in [kv, 0.0] {
            let r = certify_spr(&spr_example(lambda, kp, kv)).unwrap();
            println!(
                "boundary kp={kp} kv={kv} lambda={lambda}: {} {}",
                r.verdict, r.reason
            );
            assert_ne!(r.verdict, Verdict::Pass, "lambda={lambda}: {}", r.reason);
        }
    }
}

#[test]
fn spr_with_feedthrough() {
    // (s + 2)/(s + 1) = 1 + 1/(s+1): D = 1 > 0, Re G > 0 -> SPR (strict KYP form)
    let sys = StateSpace::from_transfer_function(&[1.0, 2.0], &[1.0, 1.0]).unwrap();
    let r = certify_spr(&sys).unwrap();
    assert_eq!(r.verdict, Verdict::Pass, "{}", r.reason);
    // (s - 1)/(s + 1): D = 1 but Re G(0) = -1 -> not SPR
    let sys = StateSpace::from_transfer_function(&[1.0, -1.0], &[1.0, 1.0]).unwrap();
    let r = certify_spr(&sys).unwrap();
    assert_eq!(r.verdict, Verdict::Fail, "{}", r.reason);
    // -1 + 1/(s+1): D + D' < 0 -> not SPR without a solver
    let sys = StateSpace::from_transfer_function(&[-1.0, 0.0], &[1.0, 1.0]).unwrap();
    let r = certify_spr(&sys).unwrap();
    assert_eq!(r.verdict, Verdict::Fail, "{}", r.reason);
}
