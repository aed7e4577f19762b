//! The passive controller with an SPR filter Λ_f(s) (Lewis et al. Theorem 5.3-1, after Ortega &
//! Spong 1988): the nominal Slotine-Li feedforward plus a user-chosen strictly positive real
//! filter of the filtered error, u_f = Λ_f(s) r (the filter applied to r). The robot closed loop M ṙ + C r = w − u_f is
//! passive from (w − u_f) to r; the SPR filter, certified by the KYP lemma, closes the loop
//! strictly passively, so V = ½rᵀMr + ½x_fᵀPx_f obeys V̇ ≤ −(κ/2)(‖r‖² + ‖x_f‖²) + rᵀw with the
//! model error w = Y_sl(θ − θ̂) + τ_d. The precise statement and its constants are armgen's
//! (the book's equations were not recovered).

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{LmiEntry, LmiKind, Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_certify::lmi::linalg::rows;
use armgen_certify::lmi::spr::certify_spr;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The passive-SPR theory.
pub struct PassiveSpr;

const SOURCE: &str = "armgen, derived after Ortega & Spong (1988) / Lewis et al. (2004) Thm 5.3-1";

/// Fraction of the way from θ̂ = θ_nominal to the upper end of each parameter's range at which
/// the simulated plant's θ sits (model error of the report's simulation).
pub const MODEL_ERROR: f64 = 0.5;

/// The SPR filter Λ_f(s) = diag(k_v + k_f a_f/(s + a_f)) as a state-space system
/// (ẋ_f = −a_f x_f + a_f r, u_f = k_f x_f + k_v r).
pub fn filter_system(kv: &[f64], kf: &[f64], af: &[f64]) -> Option<StateSpace> {
    let n = kv.len();
    StateSpace::new(
        DMatrix::from_fn(n, n, |i, j| if i == j { -af[i] } else { 0.0 }),
        DMatrix::from_fn(n, n, |i, j| if i == j { af[i] } else { 0.0 }),
        DMatrix::from_fn(n, n, |i, j| if i == j { kf[i] } else { 0.0 }),
        DMatrix::from_fn(n, n, |i, j| if i == j { kv[i] } else { 0.0 }),
    )
    .ok()
}

/// A re-checked KYP certificate of the filter.
#[derive(Clone, Debug)]
pub struct FilterCertificate {
    /// P ≻ 0 of the KYP LMI.
    pub p: DMatrix<f64>,
    /// κ > 0 with −K(P) ⪰ κI, K(P) = [[AᵀP + PA, PB − Cᵀ], [BᵀP − C, −(D + Dᵀ)]], computed in
    /// floating point at the returned P and reduced by a rounding allowance.
    pub kappa: f64,
    /// The report's verdict on "Λ_f is SPR".
    pub verdict: Verdict,
    /// The report entry.
    pub entry: LmiEntry,
}

/// κ = λ_min(−K(P)) minus a rounding allowance (dimension · 1e-13 · ‖K‖_F).
pub fn kyp_margin(sys: &StateSpace, p: &DMatrix<f64>) -> f64 {
    let (a, b, c, d) = (&sys.a, &sys.b, &sys.c, &sys.d);
    let n = a.nrows();
    let m = b.ncols();
    let mut k = DMatrix::zeros(n + m, n + m);
    let tl = a.transpose() * p + p * a;
    let tr = p * b - c.transpose();
    k.view_mut((0, 0), (n, n)).copy_from(&tl);
    k.view_mut((0, n), (n, m)).copy_from(&tr);
    k.view_mut((n, 0), (m, n)).copy_from(&tr.transpose());
    k.view_mut((n, n), (m, m))
        .copy_from(&(-(d + d.transpose())));
    let neg = -&k;
    let sym = (&neg + neg.transpose()) * 0.5;
    sym.symmetric_eigenvalues().min() - ((n + m) as f64) * 1e-13 * k.norm()
}

/// Certifies the filter SPR by the KYP lemma (with the frequency-domain cross-check) and returns
/// the certificate with the report entry.
pub fn certify_filter(kv: &[f64], kf: &[f64], af: &[f64]) -> FilterCertificate {
    let name = "Λ_f(s) = diag(k_v + k_f a_f/(s + a_f)) SPR (KYP lemma)";
    let empty = |note: String| LmiEntry {
        id: None,
        role: crate::checks::Role::Check,
        gain: None,
        name: name.into(),
        kind: LmiKind::Spr,
        a: None,
        b: None,
        c: None,
        d: None,
        p: None,
        value: None,
        verdict: Verdict::Inconclusive,
        min_eig: None,
        tolerance: None,
        note: Some(note),
    };
    let Some(sys) = filter_system(kv, kf, af) else {
        let entry = empty("the filter's realisation has non-finite entries".into());
        return FilterCertificate {
            p: DMatrix::zeros(0, 0),
            kappa: f64::NAN,
            verdict: Verdict::Inconclusive,
            entry,
        };
    };
    match certify_spr(&sys) {
        Ok(r) => {
            let p = r.p.as_ref().map(|p| {
                let n = p.len();
                DMatrix::from_fn(n, n, |i, j| p[i][j])
            });
            let kappa = p.as_ref().map_or(f64::NAN, |p| kyp_margin(&sys, p));
            let pmin = p
                .as_ref()
                .map(|p| p.symmetric_eigenvalues().min())
                .unwrap_or(f64::NAN);
            // PASS needs the SPR verdict and a positive re-computed margin at P.
            let verdict = if r.verdict == Verdict::Pass && !(kappa > 0.0 && pmin > 0.0) {
                Verdict::Inconclusive
            } else {
                r.verdict
            };
            let entry = LmiEntry {
                id: None,
                role: crate::checks::Role::Check,
                gain: None,
                name: name.into(),
                kind: LmiKind::Spr,
                a: Some(rows(&sys.a)),
                b: Some(rows(&sys.b)),
                c: Some(rows(&sys.c)),
                d: Some(rows(&sys.d)),
                p: r.p.clone(),
                value: p.as_ref().map(|_| kappa),
                verdict,
                min_eig: r.p_eigenvalues.as_ref().and_then(|e| e.first().copied()),
                tolerance: r.equality_residual.map(|(_, tol)| tol),
                note: Some(format!(
                    "KYP form {:?}; value = κ = λ_min(−K(P)) at the returned P (floating point, \
                     minus a rounding allowance), the decrease rate of the Lyapunov function. {} \
                     Frequency-domain cross-check: {}",
                    r.form, r.reason, r.frequency.summary
                )),
            };
            FilterCertificate {
                p: p.unwrap_or_else(|| DMatrix::zeros(0, 0)),
                kappa,
                verdict,
                entry,
            }
        }
        Err(e) => FilterCertificate {
            p: DMatrix::zeros(0, 0),
            kappa: f64::NAN,
            verdict: Verdict::Inconclusive,
            entry: empty(format!("the SPR LMI could not be set up: {e}")),
        },
    }
}

/// The ultimate-bound factor β: if ‖w(t)‖ ≤ w̄ along the motion, then ultimately
/// ‖(r, x_f)‖ ≤ β w̄, with β = (2/κ)·√(c2/c1), c1 = ½min(μ1, λ_min P), c2 = ½max(μ2, λ_max P).
pub fn ultimate_factor(kappa: f64, p: &DMatrix<f64>, mu1: f64, mu2: f64) -> f64 {
    let e = p.symmetric_eigenvalues();
    let c1 = 0.5 * mu1.min(e.min());
    let c2 = 0.5 * mu2.max(e.max());
    (2.0 / kappa) * (c2 / c1).sqrt()
}

/// The simulated plant's θ: each parameter `MODEL_ERROR` of the way from nominal to its maximum.
pub fn plant_theta(arm: &Arm) -> Vec<f64> {
    arm.params
        .iter()
        .map(|p| p.nominal + MODEL_ERROR * (p.max - p.nominal))
        .collect()
}

impl Theory for PassiveSpr {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("passive-spr").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Passive control with a user-chosen SPR filter: exponential tracking with the exact \
                   model, ultimate boundedness (and r ∈ L2 for w ∈ L2) with model error"
                .into(),
            statement: "With r = ė + Λe, q̇_r = q̇_d + Λe, q̈_r = q̈_d + Λė and τ = Y_sl(q, q̇, q̇_r, q̈_r)θ̂ \
                        + τ₀ + Λ_f(s)[r], Λ_f(s) = diag(k_v + k_f a_f/(s + a_f)) realised as \
                        ẋ_f = A_f x_f + B_f r, u_f = C_f x_f + D_f r, the closed loop is \
                        M ṙ + C r = w − u_f with w = Y_sl(θ − θ̂) + τ_d. If Λ_f is SPR with a KYP \
                        certificate P ≻ 0, −K(P) ⪰ κI (κ > 0), then V = ½rᵀM(q)r + ½x_fᵀPx_f obeys \
                        V̇ ≤ −(κ/2)(‖r‖² + ‖x_f‖²) + rᵀw. Hence (i) w = 0: r, x_f → 0 exponentially, \
                        so e, ė → 0; (ii) ‖w‖ ≤ w̄: ‖(r, x_f)‖ is ultimately ≤ βw̄, \
                        β = (2/κ)√(c2/c1), c1 = ½min(μ1, λ_min P), c2 = ½max(μ2, λ_max P), and \
                        ultimately |e_i| ≤ βw̄/λ_i; (iii) ∫‖r‖² ≤ (4/κ²)∫‖w‖² + (4/κ)V(0) (the \
                        passivity theorem's L2 conclusion), whatever θ is."
                .into(),
            source: "Derived by armgen after Ortega & Spong (1988), Automatica 25(6), and the passivity \
                     theorem (Desoer & Vidyasagar 1975); the controller structure and the SPR choice of \
                     Λ(s) follow Lewis, Dawson, Abdallah (2004), Theorem 5.3-1, whose equations were \
                     not recovered: the constants κ, β are armgen's, not the book's."
                .into(),
            derivation_link: "../../../docs/controllers/passive-spr.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The controller uses a constant model θ̂ (here the nominal θ); the plant's θ may be \
             anywhere in its range, the error enters only through w = Y_sl(θ − θ̂) + τ_d."
                .into(),
            "q, q̇ are measured; q_d, q̇_d, q̈_d are bounded.".into(),
            "M(q) is uniformly positive definite for every admissible θ (certified as μ1 > 0), so V \
             is positive definite; C is in Christoffel form (Ṁ − 2C skew-symmetric)."
                .into(),
            "The UUB conclusion (ii) takes w̄ = sup‖w‖ along the motion as given; armgen does not \
             certify w̄ (it depends on the closed-loop velocities); the tests evaluate it along the \
             simulated motion."
                .into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        if arm.dof() == 6 {
            // PUMA 560: wrist gains scaled to the small wrist inertias (with 1 ms steps a
            // larger k_v/m_ii makes the sampled loop unstable).
            let v = |x: &[f64]| GainValue::Vector(x.to_vec());
            return controllers::gains::input(&[
                ("kv", v(&[10.0, 10.0, 5.0, 0.5, 0.5, 0.05])),
                ("kf", v(&[15.0, 15.0, 7.5, 0.75, 0.75, 0.075])),
                ("af", GainValue::Scalar(10.0)),
                ("lambda", GainValue::Scalar(5.0)),
            ]);
        }
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(20.0)),
            ("kf", GainValue::Scalar(30.0)),
            ("af", GainValue::Scalar(10.0)),
            ("lambda", GainValue::Scalar(5.0)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0]).collect();
        let theta_hat = arm.theta_nominal();
        let theta_plant = plant_theta(arm);
        let off: Vec<String> = theta_plant
            .iter()
            .zip(&theta_hat)
            .zip(&arm.params)
            .map(|((p, h), par)| format!("{} {} → {}", par.name, num(*h), num(*p)))
            .collect();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0: vec![0.0; n],
            theta_plant,
            theta_hat,
            // 0.5 N·m on the first three joints, 0.05 N·m on a wrist.
            disturbance: (0..n).map(|i| if i < 3 { 0.5 } else { 0.05 }).collect(),
            disturbance_freq: 3.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % of the way from its \
                 nominal value (the controller's θ̂) to the top of its range ({}); disturbance \
                 τ_d,i = d_i sin(3t + i), d_i = 0.5 N·m (joints 1-3), 0.05 N·m (wrist). Desired trajectory {}; q(0) = q_d(0), q̇(0) = 0, \
                 filter at rest. Command held over each control period.",
                arm.name,
                num(MODEL_ERROR * 100.0),
                off.join(", "),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![needs("mu1", "μ1 > 0"), needs("spr", "Λ_f(s) = diag")]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, mub) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 3", &mut out.bounds);
        out.conditions.push(mu);
        let kv = gains.diagonal("kv");
        let kf = gains.diagonal("kf");
        let af = gains.diagonal("af");
        let lambda = gains.diagonal("lambda");
        // The per-joint necessary condition Λ_f,i(0) = k_v,i + k_f,i > 0 (the DC value of an SPR
        // function), reported beside the KYP certificate so a FAIL names it plainly.
        let dc = kv
            .iter()
            .zip(&kf)
            .map(|(v, f)| v + f)
            .fold(f64::INFINITY, f64::min);
        // k_v > 0 is checked on its own (its sign), so k_f decides.
        out.conditions.push(
            common::exact(
                "min_i Λ_f,i(0) = k_v,i + k_f,i > 0 (necessary for SPR)",
                SOURCE,
                dc,
                Relation::Gt,
                0.0,
            )
            .decided_by("kf"),
        );
        let cert = certify_filter(&kv, &kf, &af);
        // Λ_f,i(s) = k_v,i + k_f,i a_f,i/(s + a_f,i) is SPR iff k_v,i > 0 and k_v,i + k_f,i > 0:
        // with k_v > 0 checked on its own, the filter gain k_f decides.
        out.lmis.push(cert.entry.clone().decided_by("kf"));
        out.certificates = match (cert.verdict, mub) {
            (Verdict::Pass, Some((mu1, mu2))) => {
                let beta = ultimate_factor(cert.kappa, &cert.p, mu1[0], mu2[1]);
                let e = cert.p.symmetric_eigenvalues();
                let lmin = lambda.iter().copied().fold(f64::INFINITY, f64::min);
                format!(
                    "The KYP certificate P (λ_min = {}, λ_max = {}) with κ = {} gives, for \
                     V = ½rᵀM(q)r + ½x_fᵀPx_f, V̇ ≤ −{}(‖r‖² + ‖x_f‖²) + rᵀw. With the certified \
                     μ1 ≥ {} and μ2 ≤ {}: c1 = {}, c2 = {}, so (exact model, w = 0) \
                     V(t) ≤ V(0)e^(−{} t); and with ‖w‖ ≤ w̄ the state (r, x_f) ends inside the ball \
                     of radius β·w̄, β = {}, hence |e_i| ≤ {}·w̄ ultimately \
                     (λ_min(Λ) = {}). L2: ∫‖r‖² ≤ {}∫‖w‖² + {}V(0).",
                    num(e.min()),
                    num(e.max()),
                    num(cert.kappa),
                    num(cert.kappa / 2.0),
                    num(mu1[0]),
                    num(mu2[1]),
                    num(0.5 * mu1[0].min(e.min())),
                    num(0.5 * mu2[1].max(e.max())),
                    num(cert.kappa / mu2[1].max(e.max())),
                    num(beta),
                    num(beta / lmin),
                    num(lmin),
                    num(4.0 / (cert.kappa * cert.kappa)),
                    num(4.0 / cert.kappa)
                )
            }
            (Verdict::Fail, _) => "Λ_f(s) is not SPR: the passivity argument does not apply (no \
                                   Lyapunov function of the stated form)."
                .into(),
            _ => "The SPR certificate or the model bounds are not available: no conclusion.".into(),
        };
        out
    }
}
