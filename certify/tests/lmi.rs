//! Known-answer tests of the LMI toolkit (Lyapunov, SPR, L2 gain, L∞ gain)
//! and solve-time checks.

use armgen_certify::lmi::lyapunov::{certify_lyapunov, lyapunov_direct, lyapunov_lmi};
use armgen_certify::lmi::spr::certify_spr;
use armgen_certify::lmi::{SolveOptions, StateSpace};
use armgen_certify::verdict::Verdict;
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

fn second_order(zeta: f64, w: f64) -> StateSpace {
    StateSpace::from_transfer_function(&[1.0], &[1.0, 2.0 * zeta * w, w * w]).unwrap()
}

#[test]
fn hinf_second_order_resonance() {
    use armgen_certify::lmi::l2gain::certify_l2_gain;
    for (zeta, w) in [
        (0.05f64, 1.0f64),
        (0.1, 10.0),
        (0.3, 2.0),
        (0.5, 0.5),
        (0.7, 30.0),
        (0.01, 5.0),
    ] {
        let truth = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * w * w);
        let r = certify_l2_gain(&second_order(zeta, w)).unwrap();
        println!(
            "zeta={zeta} w={w}: truth {truth:.12e}, certified {:?}, sweep {:.12e}, {} stage-2 \
             attempts; {}",
            r.gamma_certified, r.sweep.lower_bound, r.stage2_attempts, r.reason
        );
        assert_eq!(r.verdict, Verdict::Pass, "{}", r.reason);
        let g = r.gamma_certified.unwrap();
        assert!(
            g >= truth * (1.0 - 1e-6),
            "certified {g} below truth {truth}"
        );
        assert!(
            g <= truth * (1.0 + 1e-6),
            "certified {g} not within 1e-6 of {truth}"
        );
        assert!(r.sweep.lower_bound <= truth * (1.0 + 1e-12));
        assert!(
            r.sweep.lower_bound >= truth * (1.0 - 1e-9),
            "sweep {}",
            r.sweep.lower_bound
        );
    }
}

#[test]
fn hinf_bound_below_truth_is_not_pass() {
    use armgen_certify::lmi::l2gain::certify_l2_gain_below;
    let (zeta, w) = (0.1f64, 3.0f64);
    let truth = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * w * w);
    let sys = second_order(zeta, w);
    let above = certify_l2_gain_below(&sys, truth * 1.01).unwrap();
    assert_eq!(above.verdict, Verdict::Pass, "{}", above.reason);
    for f in [0.99, 0.9, 0.5] {
        let r = certify_l2_gain_below(&sys, truth * f).unwrap();
        println!("gamma = {f} x truth: {} {}", r.verdict, r.reason);
        assert_eq!(r.verdict, Verdict::Fail, "{}", r.reason);
    }
    // within rounding of the true norm: must not pass
    let r = certify_l2_gain_below(&sys, truth).unwrap();
    assert_ne!(r.verdict, Verdict::Pass, "{}", r.reason);
    // unstable system: no finite gain certificate
    let unstable = StateSpace::from_transfer_function(&[1.0], &[1.0, -0.5, 4.0]).unwrap();
    let r = armgen_certify::lmi::l2gain::certify_l2_gain(&unstable).unwrap();
    assert_ne!(r.verdict, Verdict::Pass);
    let r = certify_l2_gain_below(&unstable, 100.0).unwrap();
    assert_ne!(r.verdict, Verdict::Pass, "{}", r.reason);
}

#[test]
fn linf_known_l1_norms() {
    use armgen_certify::lmi::linf::linf_gain;
    for w in [0.5, 1.0, 3.0, 20.0] {
        // 1/(s+w)^2: h = t e^{-wt} >= 0, L1 = 1/w^2
        let sys = StateSpace::from_transfer_function(&[1.0], &[1.0, 2.0 * w, w * w]).unwrap();
        let r = linf_gain(&sys).unwrap();
        let truth = 1.0 / (w * w);
        println!(
            "1/(s+{w})^2: [{:.15e}, {:.15e}] truth {truth:.15e} width {:.2e}, simple {:.4e}, \
             leaves {}",
            r.lower,
            r.upper,
            r.relative_width.unwrap(),
            r.simple_upper_bound,
            r.entries[0].leaves
        );
        assert!(r.lower <= truth && truth <= r.upper);
        assert!(r.relative_width.unwrap() < 1e-6);
        assert!(r.simple_upper_bound >= truth);

        // s/(s+w)^2: h = (1 - wt) e^{-wt}, L1 = 2/(e w)
        let sys = StateSpace::from_transfer_function(&[1.0, 0.0], &[1.0, 2.0 * w, w * w]).unwrap();
        let r = linf_gain(&sys).unwrap();
        let truth = 2.0 / (std::f64::consts::E * w);
        println!(
            "s/(s+{w})^2: [{:.15e}, {:.15e}] truth {truth:.15e} width {:.2e}, leaves {}, \
             flagged {}",
            r.lower,
            r.upper,
            r.relative_width.unwrap(),
            r.entries[0].leaves,
            r.entries[0].flagged_leaves
        );
        assert!(r.lower <= truth && truth <= r.upper);
        assert!(r.relative_width.unwrap() < 1e-6);
    }
    // unstable: no certificate
    let sys = StateSpace::from_transfer_function(&[1.0], &[1.0, -1.0]).unwrap();
    assert!(linf_gain(&sys).is_err());
}

#[test]
fn linf_oscillatory_and_feedthrough() {
    use armgen_certify::lmi::linf::linf_gain;
    // lightly damped: many sign changes; the L1 norm is at least the H∞ norm
    let (zeta, w) = (0.05f64, 4.0f64);
    let sys = second_order(zeta, w);
    let r = linf_gain(&sys).unwrap();
    let hinf = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * w * w);
    println!(
        "oscillator: [{:.12e}, {:.12e}], width {:.2e}, flagged leaves {}",
        r.lower,
        r.upper,
        r.relative_width.unwrap(),
        r.entries[0].flagged_leaves
    );
    assert!(r.lower >= hinf);
    assert!(r.relative_width.unwrap() < 1e-6);
    // 2 + 1/(s+1)^2: D adds |D| = 2
    let sys = StateSpace::from_transfer_function(&[2.0, 4.0, 3.0], &[1.0, 2.0, 1.0]).unwrap();
    let r = linf_gain(&sys).unwrap();
    assert!(
        r.lower <= 3.0 && 3.0 <= r.upper,
        "[{}, {}]",
        r.lower,
        r.upper
    );
    let (v, _) = r.check_below(3.1);
    assert_eq!(v, Verdict::Pass);
    let (v, _) = r.check_below(2.9);
    assert_eq!(v, Verdict::Fail);
}

/// A 14-state, 7-input, 7-output mechanical system `M q̈ + Kv q̇ + Kp q = u`,
/// `y = q̇` or `y = q`, with a coupled (tridiagonal) inertia matrix — the
/// size of a 7-DoF arm's linearisation.
fn arm_like(n_dof: usize, siso: bool) -> StateSpace {
    let mut m = DMatrix::<f64>::identity(n_dof, n_dof) * 2.0;
    for i in 0..n_dof - 1 {
        m[(i, i + 1)] = 0.4;
        m[(i + 1, i)] = 0.4;
    }
    let minv = m.try_inverse().unwrap();
    let kp = DMatrix::from_fn(n_dof, n_dof, |i, j| {
        if i == j {
            100.0 + 30.0 * i as f64
        } else {
            0.0
        }
    });
    let kv = DMatrix::from_fn(n_dof, n_dof, |i, j| {
        if i == j {
            20.0 + 2.0 * i as f64
        } else {
            0.0
        }
    });
    let n = 2 * n_dof;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, n_dof), (n_dof, n_dof))
        .copy_from(&DMatrix::identity(n_dof, n_dof));
    a.view_mut((n_dof, 0), (n_dof, n_dof))
        .copy_from(&(-&minv * &kp));
    a.view_mut((n_dof, n_dof), (n_dof, n_dof))
        .copy_from(&(-&minv * &kv));
    let mut b = DMatrix::zeros(n, n_dof);
    b.view_mut((n_dof, 0), (n_dof, n_dof)).copy_from(&minv);
    let mut c = DMatrix::zeros(n_dof, n);
    c.view_mut((0, 0), (n_dof, n_dof))
        .copy_from(&DMatrix::identity(n_dof, n_dof));
    if siso {
        let b1 = b.columns(0, 1).into_owned();
        let c1 = c.rows(n_dof - 1, 1).into_owned();
        return StateSpace::new(a, b1, c1, DMatrix::zeros(1, 1)).unwrap();
    }
    StateSpace::new(a, b, c, DMatrix::zeros(n_dof, n_dof)).unwrap()
}

/// Generous bound for one LMI solve, so that a loaded CI machine does not
/// fail spuriously; the requirement (100 ms per 14-state LMI in release) is
/// measured and printed by `cargo test --release -p armgen-certify`.
const SOLVE_BOUND_S: f64 = if cfg!(debug_assertions) { 5.0 } else { 1.0 };

/// Repetitions per timed solve; the minimum is reported because the test
/// machine is shared (the minimum approximates an unloaded run, the maximum
/// shows the contention).
const TIMING_REPS: usize = 3;

/// CPU time of the calling thread in seconds (Linux `CLOCK_THREAD_CPUTIME_ID`;
/// NaN elsewhere). Unlike wall time it is insensitive to other processes
/// competing for the (shared, 2-core) test machine.
fn thread_cpu_s() -> f64 {
    #[cfg(target_os = "linux")]
    {
        #[repr(C)]
        struct Timespec {
            tv_sec: i64,
            tv_nsec: i64,
        }
        extern "C" {
            fn clock_gettime(clk: i32, tp: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut t = Timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: glibc's clock_gettime writes one timespec to a valid pointer.
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0 {
            return t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9;
        }
    }
    f64::NAN
}

fn min_max(v: &[f64]) -> (f64, f64) {
    (
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn timing_14_states() {
    use armgen_certify::lmi::l2gain::certify_l2_gain;
    let sys = arm_like(7, false);
    let q = DMatrix::identity(14, 14);

    let mut times = Vec::new();
    let mut cpu = Vec::new();
    for _ in 0..TIMING_REPS {
        let c0 = thread_cpu_s();
        let lyap = lyapunov_lmi(&sys.a, &q, &SolveOptions::default()).unwrap();
        cpu.push(thread_cpu_s() - c0);
        assert_eq!(
            lyap.solution.verdict,
            Verdict::Pass,
            "{}",
            lyap.solution.verdict_reason
        );
        let direct = lyapunov_direct(&sys.a, &q).unwrap();
        assert!(rel(&mat(&lyap.p), &mat(&direct.p)) < 1e-5);
        times.push(lyap.solution.total_time_s);
        if times.len() == 1 {
            println!(
                "14-state Lyapunov LMI: {} in {} iterations",
                lyap.solution.verdict, lyap.solution.iterations
            );
        }
    }
    let (lo, hi) = min_max(&times);
    println!(
        "14-state Lyapunov LMI solve: wall min {:.1} ms, max {:.1} ms over {TIMING_REPS} runs; \
         thread CPU min {:.1} ms",
        lo * 1e3,
        hi * 1e3,
        min_max(&cpu).0 * 1e3
    );
    assert!(lo < SOLVE_BOUND_S);

    for (label, s) in [("SISO", arm_like(7, true)), ("7x7 MIMO", sys.clone())] {
        let mut t1 = Vec::new();
        let mut t2 = Vec::new();
        let mut stage2_solves = 0;
        let mut wall = Vec::new();
        let mut cpu = Vec::new();
        for rep in 0..TIMING_REPS {
            let t0 = std::time::Instant::now();
            let c0 = thread_cpu_s();
            let r = certify_l2_gain(&s).unwrap();
            cpu.push(thread_cpu_s() - c0);
            wall.push(t0.elapsed().as_secs_f64());
            assert_eq!(r.verdict, Verdict::Pass, "{}", r.reason);
            let s1 = r.stage1.as_ref().unwrap();
            let s2 = r.stage2.as_ref().unwrap();
            t1.push(s1.total_time_s);
            t2.push(s2.total_time_s);
            stage2_solves = r.stage2_attempts;
            if rep == 0 {
                println!(
                    "14-state BRL ({label}): {} gamma_cert {:?}, sweep lower bound {:.10e}; \
                     stage 1 {} it, stage 2 {} it, {} stage-2 solves",
                    r.verdict,
                    r.gamma_certified,
                    r.sweep.lower_bound,
                    s1.iterations,
                    s2.iterations,
                    r.stage2_attempts
                );
            }
        }
        let ((a1, b1), (a2, b2), (aw, bw)) = (min_max(&t1), min_max(&t2), min_max(&wall));
        println!(
            "14-state BRL ({label}) solve times: stage 1 min {:.1} / max {:.1} ms, stage 2 min \
             {:.1} / max {:.1} ms; whole certify_l2_gain incl. sweep ({} LMI solves) wall min \
             {:.1} / max {:.1} ms, thread CPU min {:.1} ms",
            a1 * 1e3,
            b1 * 1e3,
            a2 * 1e3,
            b2 * 1e3,
            1 + stage2_solves,
            aw * 1e3,
            bw * 1e3,
            min_max(&cpu).0 * 1e3
        );
        assert!(a1 < SOLVE_BOUND_S && a2 < SOLVE_BOUND_S);

        // one BRL solve on its own (the threshold check is a single LMI)
        let mut cpu1 = Vec::new();
        let mut wall1 = Vec::new();
        for _ in 0..TIMING_REPS {
            let c0 = thread_cpu_s();
            let r = armgen_certify::lmi::l2gain::certify_l2_gain_below(&s, 1.0).unwrap();
            cpu1.push(thread_cpu_s() - c0);
            wall1.push(r.lmi.total_time_s);
        }
        println!(
            "14-state BRL ({label}) single LMI solve (certify_l2_gain_below, incl. its sweep): \
             solve wall min {:.1} ms, thread CPU min {:.1} ms",
            min_max(&wall1).0 * 1e3,
            min_max(&cpu1).0 * 1e3
        );
    }
}

#[test]
fn spr_and_linf_14_states() {
    use armgen_certify::lmi::linf::linf_gain;
    // velocity output with collocated input: (A, B, C = B'·[0 I]) is passive;
    // the SISO collocated channel q̇₁/u₁ is PR but not SPR (zero at s = 0 from
    // y = q̇: Re G(0) = 0), so it must not PASS.
    let sys = arm_like(7, true);
    let n_dof = 7;
    let mut c = DMatrix::zeros(1, 14);
    c[(0, n_dof)] = 1.0;
    let vel = StateSpace::new(sys.a.clone(), sys.b.clone(), c, DMatrix::zeros(1, 1)).unwrap();
    let r = certify_spr(&vel).unwrap();
    println!("collocated velocity: {} {}", r.verdict, r.reason);
    assert_ne!(r.verdict, Verdict::Pass);
    // adding position feedback c = λ q₁ + q̇₁ with small λ gives an SPR candidate;
    // whatever the verdict, it must agree with the frequency-domain check.
    let mut c = DMatrix::zeros(1, 14);
    c[(0, n_dof)] = 1.0;
    c[(0, 0)] = 2.0;
    let lead = StateSpace::new(sys.a.clone(), sys.b.clone(), c, DMatrix::zeros(1, 1)).unwrap();
    let r = certify_spr(&lead).unwrap();
    println!("lead: {} {}", r.verdict, r.reason);
    if r.verdict == Verdict::Pass {
        assert!(r.frequency.positive);
    }
    let t0 = std::time::Instant::now();
    let l = linf_gain(&arm_like(7, true)).unwrap();
    println!(
        "14-state L-inf: [{:.12e}, {:.12e}] width {:.2e}, {} steps, {:.1} ms",
        l.lower,
        l.upper,
        l.relative_width.unwrap(),
        l.entries[0].steps,
        t0.elapsed().as_secs_f64() * 1e3
    );
    assert!(l.relative_width.unwrap() < 1e-6);
}

#[test]
fn spr_mimo() {
    // diag((s+1)/(s^2+3s+2), (s+2)/(s^2+4s+5)): both entries SPR → PASS
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, 1.0, 0.0, 0.0, //
            -2.0, -3.0, 0.0, 0.0, //
            0.0, 0.0, 0.0, 1.0, //
            0.0, 0.0, -5.0, -4.0,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    let c = DMatrix::from_row_slice(2, 4, &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0]);
    let sys = StateSpace::new(a.clone(), b.clone(), c, DMatrix::zeros(2, 2)).unwrap();
    let r = certify_spr(&sys).unwrap();
    assert_eq!(r.verdict, Verdict::Pass, "{}", r.reason);
    // CB not symmetric → no P with PB = C' → not SPR
    let c = DMatrix::from_row_slice(2, 4, &[1.0, 1.0, 0.0, 0.5, 0.0, 0.0, 2.0, 1.0]);
    let sys = StateSpace::new(a, b, c, DMatrix::zeros(2, 2)).unwrap();
    let r = certify_spr(&sys).unwrap();
    println!("asymmetric CB: {} {}", r.verdict, r.reason);
    assert_ne!(r.verdict, Verdict::Pass, "{}", r.reason);
}

#[test]
fn unstable_visible_and_hidden_modes() {
    use armgen_certify::lmi::l2gain::certify_l2_gain;
    // 1/(s - 1): visible unstable pole → no finite gain (FAIL)
    let sys = StateSpace::from_transfer_function(&[1.0], &[1.0, -1.0]).unwrap();
    assert!(sys.visible_unstable_pole().is_some());
    let r = certify_l2_gain(&sys).unwrap();
    assert_eq!(r.verdict, Verdict::Fail, "{}", r.reason);
    assert_eq!(certify_spr(&sys).unwrap().verdict, Verdict::Fail);
    // 1/(s+1) with an extra uncontrollable unstable state: G is fine, but
    // this realisation admits no certificate → INCONCLUSIVE, never FAIL
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
    let hidden = StateSpace::new(a, b, c, DMatrix::zeros(1, 1)).unwrap();
    assert!(hidden.visible_unstable_pole().is_none());
    let r = certify_l2_gain(&hidden).unwrap();
    assert_eq!(r.verdict, Verdict::Inconclusive, "{}", r.reason);
}
