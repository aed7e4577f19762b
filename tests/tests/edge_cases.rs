//! Numerical edge cases of the description → derivation → evaluation path: masses from 1e-6 to
//! 1e4 kg, near-singular and ill-conditioned inertia, a 20-link chain, zero gravity, joints at
//! their limits. Each arm is written as a TOML description (so the readers' validation runs),
//! derived and generated with gen's library API, and evaluated at states including the joint
//! limits; everything must be finite and agree with the independent numeric RNEA/CRBA oracle
//! (`armgen_tests::oracle`), or the description must be refused with one located diagnostic.
//!
//! Tolerance: normwise relative, `|x − x_oracle|∞ ≤ RTOL · max(|x_oracle|∞, floor)`. Both sides
//! evaluate the same sums of products in different orders, so each entry's rounding error is
//! bounded by about (number of terms) · ε · Σ|terms|; measured normwise, Σ|terms| stays within a
//! small multiple of the largest entry for these arms, and even the 20-link chain has a few
//! thousand terms per entry: ≈ 5e3 · 2.2e-16 ≈ 1e-12 = `RTOL` (measured: at most 2e-15, see the
//! printed errors). A modelling error (a wrong sign, a missing term, a dropped small inertia) is
//! far larger: `the_tolerance_catches_a_small_error` sees a 1e-9 relative change of one mass.
//! Ill-conditioned inertia is measured normwise too: an entry of M of order 1e-9 next to entries
//! of order 1 is only checked to 1e-12 absolute, which is all floating point promises. The
//! rigid-body part τ − F is compared on its own scale, so that friction (≈ 0.1 N·m) does not hide
//! errors in the dynamics of 1e-6 kg links.

use armgen_gen::model::Arm;
use armgen_gen::sym::eval::Env;
use armgen_tests::oracle::NumericModel;
use nalgebra::DMatrix;
use std::time::Instant;

const RTOL: f64 = 1e-12;

/// One link of a test chain.
#[derive(Clone)]
struct Link {
    mass: f64,
    /// `inertia = { … }` (about the centre of mass), or `None` for a point mass.
    inertia: Option<[f64; 3]>,
    prismatic: bool,
    /// Viscous friction coefficient; Coulomb friction is half of it.
    friction: f64,
}

fn link(mass: f64, moments: [f64; 3]) -> Link {
    Link {
        mass,
        inertia: Some(moments),
        prismatic: false,
        friction: 0.1,
    }
}

/// A spatial chain in standard DH with alternating twists, a centre of mass off the joint axes,
/// friction, position limits, and the first link's mass uncertain (so the regressor has a column).
fn chain_toml(links: &[Link], gravity: [f64; 3]) -> String {
    let mut s = format!(
        "name = \"edge\"\ngravity = [{:?}, {:?}, {:?}]\nkinematics = \"dh\"\n",
        gravity[0], gravity[1], gravity[2]
    );
    for (i, l) in links.iter().enumerate() {
        let alpha = if i % 2 == 0 {
            std::f64::consts::FRAC_PI_2
        } else {
            -0.7
        };
        let (ty, limits) = if l.prismatic {
            ("prismatic", "{ lower = -0.5, upper = 0.8 }")
        } else {
            ("revolute", "{ lower = -2.0, upper = 2.5 }")
        };
        let mass = if i == 0 {
            format!(
                "{{ nominal = {:?}, min = {:?}, max = {:?} }}",
                l.mass,
                0.5 * l.mass,
                1.5 * l.mass
            )
        } else {
            format!("{:?}", l.mass)
        };
        let inertia = match l.inertia {
            None => "\"point\"".to_string(),
            Some([a, b, c]) => format!("{{ ixx = {a:?}, iyy = {b:?}, izz = {c:?}, ixy = 0.0 }}"),
        };
        s.push_str(&format!(
            "\n[[link]]\nname = \"l{i}\"\njoint = \"j{i}\"\ntype = \"{ty}\"\n\
             dh = {{ a = 0.3, alpha = {alpha:?}, d = 0.1, theta = 0.2 }}\nmass = {mass}\n\
             com = [0.1, 0.02, -0.05]\ninertia = {inertia}\nlimits = {limits}\n\
             friction = {{ viscous = {:?}, coulomb = {:?} }}\n",
            l.friction,
            0.5 * l.friction
        ));
    }
    s
}

fn parse(src: &str) -> Arm {
    armgen_gen::describe::parse_toml("edge.toml", src).unwrap_or_else(|d| panic!("{d}\n{src}"))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// Normwise relative difference of `got` from `want`, against `floor` when `want` is ~0.
fn rel(got: &[f64], want: &[f64], floor: f64) -> f64 {
    assert_eq!(got.len(), want.len());
    let d = got
        .iter()
        .zip(want)
        .fold(0.0f64, |a, (g, w)| a.max((g - w).abs()));
    d / max_abs(want).max(floor)
}

/// States: all joints at their lower limits, at their upper limits, alternating, mid-range, with
/// velocities and accelerations of mixed signs.
fn states(arm: &Arm) -> Vec<Env> {
    let n = arm.dof();
    let lim: Vec<[f64; 2]> = arm
        .bodies
        .iter()
        .map(|b| b.limits.expect("test chains have limits"))
        .collect();
    let picks: [fn(usize, [f64; 2]) -> f64; 4] = [
        |_, l| l[0],
        |_, l| l[1],
        |i, l| l[i % 2],
        |i, l| l[0] + (l[1] - l[0]) * ((i as f64 * 0.37) % 1.0),
    ];
    picks
        .iter()
        .enumerate()
        .map(|(k, pick)| {
            let mut env = Env::zeros(n, arm.params.len());
            for i in 0..n {
                env.q[i] = pick(i, lim[i]);
                env.qd[i] = [1.5, -0.7, 0.0, 2.0][(i + k) % 4];
                env.qdd[i] = [-2.0, 0.5, 3.0, -1.0][(i + 2 * k) % 4];
            }
            env.theta = arm.theta_nominal();
            env
        })
        .collect()
}

/// Largest normwise relative errors of (τ, τ − F, M, G, C q̇, Y θ + τ₀) against the oracle, over
/// [`states`]; panics on any non-finite value.
fn compare(arm: &Arm, what: &str) -> [f64; 6] {
    let n = arm.dof();
    let g = armgen_gen::generate::generate(arm, "armgen generate edge.toml -o out");
    assert!(
        g.files
            .iter()
            .all(|f| !f.contents.contains("NaN") && !f.contents.contains("inf")),
        "{what}: the generated code has a non-finite constant"
    );
    let d = &g.dynamics;
    let mut worst = [0.0f64; 6];
    for env in states(arm) {
        let tau = d.graph.eval_all(&d.inverse_dynamics, &env);
        let m = d.graph.eval_all(&d.mass_matrix, &env);
        let grav = d.graph.eval_all(&d.gravity, &env);
        let c = d.graph.eval_all(&d.coriolis, &env);
        let y = d.graph.eval_all(&d.regressor, &env);
        let t0 = d.graph.eval_all(&d.known_torque, &env);
        let fr = d.graph.eval_all(&d.friction, &env);
        for (name, v) in [("τ", &tau), ("M", &m), ("G", &grav), ("C", &c), ("Y", &y)] {
            assert!(
                v.iter().all(|x| x.is_finite()),
                "{what}: {name} is not finite at q = {:?}: {v:?}",
                env.q
            );
        }
        let mut oracle = NumericModel::new(arm, &env.theta);
        let mut t_or = vec![0.0; n];
        oracle.rnea(&env.q, &env.qd, &env.qdd, &mut t_or);
        let mut f_or = vec![0.0; n];
        oracle.friction(&env.qd, &mut f_or);
        let want_tau: Vec<f64> = t_or.iter().zip(&f_or).map(|(a, b)| a + b).collect();
        let mut m_or = DMatrix::zeros(n, n);
        oracle.crba(&env.q, &mut m_or);
        let want_m: Vec<f64> = (0..n * n).map(|k| m_or[(k / n, k % n)]).collect();
        let mut g_or = vec![0.0; n];
        oracle.gravity_torque(&env.q, &mut g_or);
        let mut cv_or = vec![0.0; n];
        oracle.coriolis_vector(&env.q, &env.qd, &mut cv_or);
        let cv: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| c[i * n + j] * env.qd[j]).sum())
            .collect();
        let p = arm.params.len();
        let yt: Vec<f64> = (0..n)
            .map(|i| (0..p).map(|j| y[i * p + j] * env.theta[j]).sum::<f64>() + t0[i])
            .collect();
        // Floor: the size of the rigid-body torque (gravity and Coriolis are parts of it and
        // may vanish on their own).
        let floor = max_abs(&t_or).max(f64::MIN_POSITIVE);
        let rigid: Vec<f64> = tau.iter().zip(&fr).map(|(t, f)| t - f).collect();
        let errs = [
            rel(&tau, &want_tau, f64::MIN_POSITIVE),
            rel(&rigid, &t_or, floor),
            rel(&m, &want_m, f64::MIN_POSITIVE),
            rel(&grav, &g_or, floor),
            rel(&cv, &cv_or, floor),
            rel(&yt, &tau, max_abs(&tau).max(f64::MIN_POSITIVE)),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
    }
    let shown: Vec<String> = worst.iter().map(|e| format!("{e:.1e}")).collect();
    eprintln!(
        "{what}: relative errors τ, τ−F, M, G, C·q̇, Yθ+τ₀ = {}",
        shown.join(", ")
    );
    for (name, e) in ["τ", "τ − F", "M", "G", "C·q̇", "Yθ+τ₀"].iter().zip(worst) {
        assert!(
            e <= RTOL,
            "{what}: {name} differs from the oracle by {e:e} (relative)"
        );
    }
    worst
}

fn six(mass: f64, moments: [f64; 3]) -> Vec<Link> {
    let mut links = vec![link(mass, moments); 6];
    links[3].prismatic = true;
    links
}

#[test]
fn tiny_masses_1e_minus_6_kg() {
    // Friction to scale (1e-7 N·m·s/rad): with 0.1 the rigid-body torques of 1e-6 kg links would
    // be a 1e-5 fraction of τ, and τ − F would lose those digits to rounding.
    let mut links = six(1e-6, [1e-8, 2e-8, 1.5e-8]);
    for l in &mut links {
        l.friction = 1e-7;
    }
    let arm = parse(&chain_toml(&links, [0.0, 0.0, -9.81]));
    compare(&arm, "masses 1e-6 kg");
}

#[test]
fn heavy_masses_1e4_kg() {
    let arm = parse(&chain_toml(
        &six(1e4, [100.0, 200.0, 150.0]),
        [0.0, 0.0, -9.81],
    ));
    compare(&arm, "masses 1e4 kg");
}

/// Masses 1e-6 and 1e4 kg in one arm (a ratio of 1e10).
#[test]
fn mixed_masses_1e_minus_6_and_1e4_kg() {
    let mut links = six(1.0, [0.01, 0.02, 0.015]);
    for (i, l) in links.iter_mut().enumerate() {
        let k = if i % 2 == 0 { 1e4 } else { 1e-6 };
        l.mass *= k;
        l.inertia = l.inertia.map(|m| m.map(|x| x * k));
    }
    compare(
        &parse(&chain_toml(&links, [0.0, 0.0, -9.81])),
        "masses 1e-6 and 1e4 kg",
    );
}

/// The dynamics are linear in the inertial parameters: scaling every mass and inertia by 1e-6
/// (or 1e4) scales τ by that factor (to rounding). A truth independent of both the pipeline and
/// the oracle. Without friction, so that τ is all rigid-body torque.
#[test]
fn the_dynamics_scale_with_the_masses() {
    let mut base = six(1.0, [0.01, 0.02, 0.015]);
    for l in &mut base {
        l.friction = 0.0;
    }
    let eval = |k: f64| -> Vec<Vec<f64>> {
        let links: Vec<Link> = base
            .iter()
            .map(|l| Link {
                mass: l.mass * k,
                inertia: l.inertia.map(|m| m.map(|x| x * k)),
                ..l.clone()
            })
            .collect();
        let arm = parse(&chain_toml(&links, [0.0, 0.0, -9.81]));
        let d = armgen_gen::dynamics::derive(&arm);
        states(&arm)
            .iter()
            .map(|env| d.graph.eval_all(&d.inverse_dynamics, env))
            .collect()
    };
    let one = eval(1.0);
    for k in [1e-6, 1e4] {
        for (a, b) in eval(k).iter().zip(&one) {
            let scaled: Vec<f64> = b.iter().map(|x| x * k).collect();
            let e = rel(a, &scaled, f64::MIN_POSITIVE);
            assert!(e <= RTOL, "scale {k}: τ is off by {e:e} (relative)");
        }
    }
}

/// Principal moments 1e-9 kg·m² with mass 1 kg: near-singular inertia (almost a point mass).
#[test]
fn near_singular_inertia_1e_minus_9() {
    let arm = parse(&chain_toml(
        &six(1.0, [1e-9, 1e-9, 1e-9]),
        [0.0, 0.0, -9.81],
    ));
    compare(&arm, "principal moments 1e-9");
}

/// Condition number 1e9: a thin rod (moments 1e-9, 1, 1).
#[test]
fn ill_conditioned_inertia_thin_rod() {
    let arm = parse(&chain_toml(&six(1.0, [1e-9, 1.0, 1.0]), [0.0, 0.0, -9.81]));
    compare(&arm, "principal moments 1e-9, 1, 1");
}

/// A principal moment of 1e-14 of the trace is a thin rod's physical limit and loads (and its
/// dynamics equal the oracle's); a clearly negative moment (−1 % of the trace: not a rounding
/// error of a tensor written with a few digits) is refused with one located diagnostic that says
/// what is wrong and what to do.
#[test]
fn numerically_singular_inertia_loads_and_a_negative_one_is_refused_with_a_location() {
    let rod = parse(&chain_toml(&six(1.0, [1e-14, 1.0, 1.0]), [0.0, 0.0, -9.81]));
    compare(&rod, "principal moments 1e-14, 1, 1");
    let src = chain_toml(&six(1.0, [-0.02, 1.0, 1.0]), [0.0, 0.0, -9.81]);
    let d = armgen_gen::describe::parse_toml("edge.toml", &src).expect_err("negative moment");
    assert!(
        d.message
            .contains("the inertia of link `l0` is not positive definite"),
        "{d:?}"
    );
    let at = src.find("inertia = {").unwrap() + "inertia = ".len();
    assert_eq!(d.span.map(|s| s.0), Some(at), "{d:?}");
    assert!(
        d.help.as_deref().is_some_and(|h| h.contains("point")),
        "{d:?}"
    );
}

#[test]
fn zero_gravity_gives_exactly_zero_g() {
    let arm = parse(&chain_toml(&six(2.0, [0.01, 0.02, 0.015]), [0.0, 0.0, 0.0]));
    compare(&arm, "zero gravity");
    let d = armgen_gen::dynamics::derive(&arm);
    for env in states(&arm) {
        let g = d.graph.eval_all(&d.gravity, &env);
        assert!(g.iter().all(|&x| x == 0.0), "G = {g:?} without gravity");
        assert_eq!(d.graph.eval(d.potential_energy, &env), 0.0);
    }
}

/// A 20-link chain (every fourth joint prismatic): derivation time measured and printed.
#[test]
fn twenty_link_chain() {
    let mut links = vec![link(1.5, [0.01, 0.02, 0.015]); 20];
    for l in links.iter_mut().skip(3).step_by(4) {
        l.prismatic = true;
    }
    let arm = parse(&chain_toml(&links, [0.0, -9.81, 0.0]));
    assert_eq!(arm.dof(), 20);
    let started = Instant::now();
    let d = armgen_gen::dynamics::derive(&arm);
    let derive = started.elapsed();
    let started = Instant::now();
    let g = armgen_gen::generate::generate(&arm, "armgen generate edge.toml -o out");
    let generate = started.elapsed();
    let bytes: usize = g.files.iter().map(|f| f.contents.len()).sum();
    eprintln!(
        "20-link chain: derive {:.2} s, derive + emit (`generate`) {:.2} s, {} graph nodes, {bytes} bytes of code",
        derive.as_secs_f64(),
        generate.as_secs_f64(),
        d.graph.len()
    );
    compare(&arm, "20-link chain");
}

/// The tolerance is tight enough to see a small modelling error: a 1e-9 relative change of one
/// link's mass is caught.
#[test]
fn the_tolerance_catches_a_small_error() {
    let links = six(1.0, [0.01, 0.02, 0.015]);
    let arm = parse(&chain_toml(&links, [0.0, 0.0, -9.81]));
    let mut wrong = links.clone();
    wrong[4].mass *= 1.0 + 1e-9;
    let wrong = parse(&chain_toml(&wrong, [0.0, 0.0, -9.81]));
    let d = armgen_gen::dynamics::derive(&wrong);
    let env = &states(&arm)[3];
    let tau = d.graph.eval_all(&d.inverse_dynamics, env);
    let mut oracle = NumericModel::new(&arm, &env.theta);
    let n = arm.dof();
    let mut t_or = vec![0.0; n];
    oracle.rnea(&env.q, &env.qd, &env.qdd, &mut t_or);
    let mut f_or = vec![0.0; n];
    oracle.friction(&env.qd, &mut f_or);
    let want: Vec<f64> = t_or.iter().zip(&f_or).map(|(a, b)| a + b).collect();
    let e = rel(&tau, &want, f64::MIN_POSITIVE);
    assert!(e > 10.0 * RTOL, "a 1e-9 mass error gives only {e:e}");
}
