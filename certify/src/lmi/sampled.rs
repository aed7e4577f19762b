//! The sampled error loop of a joint-space law run by a digital controller, and a quadratic
//! certificate of its stability robust to the inertia the loop sees.
//!
//! Model. The controller samples x = [e; ė] (e = q_d − q, N joints) every T seconds and holds its
//! command; over one period the inertia is frozen and the law's model terms cancel the plant's,
//! so the error acceleration is constant over the period:
//!
//! ë = −(I + Δ₁) K_m x_k − W K_t x_k,
//!
//! where `K_m` (N × 2N) is the feedback the law applies through its inertia model M̂ (computed-
//! torque designs: M̂(K_p e + K_v ė)), `K_t` (N × 2N) the feedback applied as torque (PD designs:
//! K_p e + K_v ė), W = M(q)⁻¹, symmetric with its spectrum in [w_lo, w_hi] = [1/μ2, 1/μ1], and
//! Δ₁ = M⁻¹M̂ − I the model's error, ‖Δ₁‖ ≤ β (β = 0: the model is exact). With the acceleration
//! held, x_{k+1} = A0 x_k − B a_k, A0 = [[I, T I], [0, I]], B = [T²/2 I; T I].
//!
//! Certificate. With W = w0 I + Δ₂, ‖Δ₂‖ ≤ r (w0, r the centre and radius of [w_lo, w_hi]), the
//! loop is x⁺ = A_c x − B p₁ − B p₂, p₁ = Δ₁K_m x, p₂ = Δ₂K_t x, A_c = A0 − B(K_m + w0 K_t). A
//! P ≻ 0 and λ₁, λ₂ ≥ 0 with
//!
//! Hᵀ P H − diag(P, 0, 0) + λ₁ diag(β² K_mᵀK_m, −I, 0) + λ₂ diag(r² K_tᵀK_t, 0, −I) ≺ 0,
//! H = [A_c, −B, −B],
//!
//! (the S-procedure on ‖p₁‖ ≤ β‖K_m x‖, ‖p₂‖ ≤ r‖K_t x‖) makes V = xᵀPx decrease at every sample
//! for every such Δ₁, Δ₂, also when they change from sample to sample: the frozen loop is
//! quadratically stable over the whole inertia range. It says nothing of what the model leaves
//! out (the change of M and of the model terms within a period, Coriolis terms, saturations,
//! estimates that move); the caller states that.
//!
//! The state is scaled to z = [e; T ė] before solving (same eigenvalues, better conditioning at
//! small T); P is reported in those coordinates.
//!
//! Implementation models ([`Sampling`]). With ė estimated by the backward difference, the law
//! sees x̂_k = [e_k; (e_k − e_{k−1})/T] and the state gains e_{k−1}; with a one-period delay, the
//! command held over [t_k, t_{k+1}) is the one computed from x̂_{k−1}, and the state gains that
//! stored estimate. In the augmented state ξ the loop is ξ⁺ = A_ξ ξ − B_ξ a_k with a_k built from
//! S_a ξ (the estimate the applied command uses) instead of x_k, so the same certificate applies
//! with H = [A_ξ − B_ξ(K_m + w0 K_t)S_a, −B_ξ, −B_ξ] and K_m S_a, K_t S_a in the S-procedure; P
//! is then over ξ.

use super::linalg::{eigenvalues, rows, sym_min_eig};
use super::problem::{AffineMat, Lmi, LmiProblem, SolveOptions, SolverStatus};
use super::LmiError;
use crate::verdict::Verdict;
use armgen_gen::model::{Sampling, Velocity};
use nalgebra::DMatrix;

/// The margin asked of the decrease matrix, −decrease ⪰ this·I (P ⪰ I fixes the scale).
const DECREASE_MARGIN: f64 = 1e-6;

/// The sampled error loop: period, feedback and the uncertainty the certificate covers.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledErrorLoop {
    /// Control period T, s.
    pub period: f64,
    /// Feedback through the law's inertia model, N × 2N, acting on [e; ė] (1/s², 1/s).
    pub k_model: DMatrix<f64>,
    /// Feedback applied as torque, N × 2N (N·m/rad, N·m·s/rad).
    pub k_torque: DMatrix<f64>,
    /// Bound β ≥ 0 on ‖M⁻¹M̂ − I‖ (0: exact model).
    pub beta: f64,
    /// Range [1/μ2, 1/μ1] of the spectrum of M(q)⁻¹ over the region, 1/(kg·m²).
    pub w_range: [f64; 2],
    /// How ė is obtained and when the command acts.
    pub sampling: Sampling,
}

/// What the certificate search found.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledCertificate {
    /// PASS: P and the λs re-check; INCONCLUSIVE otherwise (an infeasible search is not evidence
    /// of instability: the certificate is only sufficient).
    pub verdict: Verdict,
    /// P (over ξ: 2N × 2N for q̇ measured and no delay, in the scaled state [e; T ė]), when found.
    pub p: Option<Vec<Vec<f64>>>,
    /// λ₁, λ₂ (0 for a block that is absent).
    pub lambdas: [f64; 2],
    /// λ_min(P) and λ_min of minus the decrease matrix, recomputed from P and the λs by a dense
    /// eigenvalue routine, not taken from the solver.
    pub min_eigs: [f64; 2],
    /// The re-check's tolerance on those eigenvalues (relative to the matrices' scale).
    pub tolerance: f64,
    /// One sentence: the solver status and the re-check.
    pub note: String,
}

impl SampledErrorLoop {
    fn n(&self) -> usize {
        self.k_model.nrows()
    }

    fn check(&self) -> Result<(), LmiError> {
        let n = self.n();
        if self.k_torque.nrows() != n
            || self.k_model.ncols() != 2 * n
            || self.k_torque.ncols() != 2 * n
        {
            return Err(LmiError::Dimension(format!(
                "the feedback matrices must be N × 2N, found {}×{} and {}×{}",
                self.k_model.nrows(),
                self.k_model.ncols(),
                self.k_torque.nrows(),
                self.k_torque.ncols()
            )));
        }
        let finite = self
            .k_model
            .iter()
            .chain(self.k_torque.iter())
            .all(|x| x.is_finite())
            && [self.period, self.beta, self.w_range[0], self.w_range[1]]
                .iter()
                .all(|x| x.is_finite());
        if !finite || self.period <= 0.0 || self.beta < 0.0 || self.w_range[0] > self.w_range[1] {
            return Err(LmiError::NonFinite("the sampled error loop".into()));
        }
        Ok(())
    }

    /// The dimension of ξ.
    fn dim(&self) -> usize {
        let n = self.n();
        let mut d = 2 * n;
        if self.sampling.velocity == Velocity::Difference {
            d += n;
        }
        if self.sampling.delay {
            d += 2 * n;
        }
        d
    }

    /// A_ξ, B_ξ and the feedback matrices on ξ (K_m S_a, K_t S_a) in the state whose velocity
    /// block is s·ė (s = T: the scaled state; s = 1: the plain one). ξ = [e; sė; e_{k−1} (the
    /// difference); the stored estimate [ê; sê̇] (the delay)], returned in the coordinates ζ of
    /// deviations below (the same eigenvalues).
    fn augmented(&self, s: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let t = self.period;
        let d = self.dim();
        let diff = self.sampling.velocity == Velocity::Difference;
        let prev = 2 * n;
        let mem = if diff { 3 * n } else { 2 * n };
        let mut a = DMatrix::zeros(d, d);
        let mut b = DMatrix::zeros(d, n);
        // The estimate [ê; sê̇] on ξ.
        let mut est = DMatrix::zeros(2 * n, d);
        for i in 0..n {
            a[(i, i)] = 1.0;
            a[(i, n + i)] = t / s;
            a[(n + i, n + i)] = 1.0;
            b[(i, i)] = 0.5 * t * t;
            b[(n + i, i)] = s * t;
            est[(i, i)] = 1.0;
            if diff {
                est[(n + i, i)] = s / t;
                est[(n + i, prev + i)] = -s / t;
                a[(prev + i, i)] = 1.0;
            } else {
                est[(n + i, n + i)] = 1.0;
            }
        }
        let applied = if self.sampling.delay {
            a.view_mut((mem, 0), (2 * n, d)).copy_from(&est);
            let mut sa = DMatrix::zeros(2 * n, d);
            sa.view_mut((0, mem), (2 * n, 2 * n))
                .copy_from(&DMatrix::identity(2 * n, 2 * n));
            sa
        } else {
            est
        };
        // The memory as deviations: δ = e − e_{k−1} and the stored estimate minus [e; sė]. The
        // loop is the same (ξ = C ζ, a similarity), but the states are no longer nearly equal,
        // which the solver needs at small T.
        let mut c = DMatrix::identity(d, d);
        let mut c_inv = DMatrix::identity(d, d);
        for i in 0..n {
            if diff {
                c[(prev + i, i)] = 1.0;
                c[(prev + i, prev + i)] = -1.0;
                c_inv[(prev + i, i)] = 1.0;
                c_inv[(prev + i, prev + i)] = -1.0;
            }
            if self.sampling.delay {
                for j in [i, n + i] {
                    c[(mem + j, j)] = 1.0;
                    c_inv[(mem + j, j)] = -1.0;
                }
            }
        }
        // a = K x̂ = K_e ê + (K_ė / s)(s ê̇).
        let on = |k: &DMatrix<f64>| {
            let mut kz = k.clone();
            for j in n..2 * n {
                for i in 0..n {
                    kz[(i, j)] /= s;
                }
            }
            kz * &applied * &c
        };
        (
            &c_inv * a * &c,
            &c_inv * b,
            on(&self.k_model),
            on(&self.k_torque),
        )
    }

    /// The one-period map of the frozen loop with the model exact and M(q)⁻¹ = `w` (N × N), in
    /// the unscaled state ξ ([e; ė] for q̇ measured and no delay).
    pub fn frozen_map(&self, w: &DMatrix<f64>) -> DMatrix<f64> {
        let (a, b, km, kt) = self.augmented(1.0);
        a - b * (km + w * kt)
    }

    /// The spectral radius of [`SampledErrorLoop::frozen_map`] at `w` (NaN if the eigenvalue
    /// routine does not converge).
    pub fn frozen_radius(&self, w: &DMatrix<f64>) -> f64 {
        eigenvalues(&self.frozen_map(w))
            .iter()
            .map(|z| z[0].hypot(z[1]))
            .fold(0.0, f64::max)
    }

    /// Searches the quadratic certificate (see the module text) with clarabel and re-checks it.
    pub fn certify(&self) -> Result<SampledCertificate, LmiError> {
        self.check()?;
        let n = self.n();
        let d = self.dim();
        let (a0, b, km, kt) = self.augmented(self.period);
        let w0 = 0.5 * (self.w_range[0] + self.w_range[1]);
        let r = 0.5 * (self.w_range[1] - self.w_range[0]);
        let ac = &a0 - &b * (&km + &kt * w0);
        let use1 = self.beta > 0.0 && km.iter().any(|x| *x != 0.0);
        let use2 = r > 0.0 && kt.iter().any(|x| *x != 0.0);
        let blocks: Vec<usize> = [use1, use2].iter().filter(|u| **u).map(|_| n).collect();
        let m = d + blocks.iter().sum::<usize>();
        // H = [A_c, −B, −B] over the blocks in use.
        let mut h = DMatrix::zeros(d, m);
        h.view_mut((0, 0), (d, d)).copy_from(&ac);
        for k in 0..blocks.len() {
            h.view_mut((0, d + k * n), (d, n)).copy_from(&(-&b));
        }
        let embed = |x: &DMatrix<f64>, at: usize| {
            let mut e = DMatrix::zeros(m, m);
            e.view_mut((at, at), (x.nrows(), x.ncols())).copy_from(x);
            e
        };
        let mut s1 = DMatrix::zeros(m, m);
        let mut s2 = DMatrix::zeros(m, m);
        let mut at = d;
        if use1 {
            s1 = embed(&(km.transpose() * &km * (self.beta * self.beta)), 0)
                - embed(&DMatrix::identity(n, n), at);
            at += n;
        }
        if use2 {
            s2 = embed(&(kt.transpose() * &kt * (r * r)), 0) - embed(&DMatrix::identity(n, n), at);
        }
        let decrease = |p: &DMatrix<f64>, l1: f64, l2: f64| -> DMatrix<f64> {
            h.transpose() * p * &h - embed(p, 0) + &s1 * l1 + &s2 * l2
        };

        let mut prob = LmiProblem::new();
        let p = prob.sym_var("P", d);
        let l1 = prob.scalar_var("lambda1");
        let l2 = prob.scalar_var("lambda2");
        let pe = p.expr();
        // P ⪰ I fixes the scale (the conditions are homogeneous in (P, λ)).
        prob.add_lmi(Lmi::strict_with_bound(
            "P - I > 0",
            pe.clone(),
            AffineMat::identity(d),
        ))?;
        let mut f = pe.congruence(&h.transpose()) - embed_expr(&pe, m);
        if use1 {
            f = f + l1.times(&s1);
            prob.add_lmi(Lmi::nonstrict("lambda1 >= 0", l1.expr()))?;
        }
        if use2 {
            f = f + l2.times(&s2);
            prob.add_lmi(Lmi::nonstrict("lambda2 >= 0", l2.expr()))?;
        }
        // A margin far above rounding: the conditions are homogeneous, so the solver scales P
        // (≥ I) to reach it whenever the strict LMI is feasible.
        prob.add_lmi(Lmi::strict("decrease < 0", -f, DECREASE_MARGIN))?;
        prob.minimize(pe.trace())?;
        let sol = prob.solve_with(&SolveOptions::default())?;
        let solved = matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        if !solved {
            return Ok(SampledCertificate {
                verdict: Verdict::Inconclusive,
                p: None,
                lambdas: [0.0; 2],
                min_eigs: [f64::NAN; 2],
                tolerance: f64::NAN,
                note: format!(
                    "no certificate: the solver ended with status {:?} (not evidence of instability: \
                     the certificate is only sufficient)",
                    sol.status
                ),
            });
        }
        // Independent re-check: rebuild both matrices from P and the λs and take their
        // eigenvalues with a dense routine.
        let pm = sol.sym_value(&p);
        let lam = [
            if use1 {
                sol.scalar_value(&l1).max(0.0)
            } else {
                0.0
            },
            if use2 {
                sol.scalar_value(&l2).max(0.0)
            } else {
                0.0
            },
        ];
        let dm = decrease(&pm, lam[0], lam[1]);
        let dm = (&dm + dm.transpose()) * 0.5;
        let min_p = sym_min_eig(&pm);
        let min_d = sym_min_eig(&(-&dm));
        // Rounding in forming HᵀPH and the eigenvalues: a few units of 1e-16 per entry and term.
        let scale = pm.norm().max(dm.norm()).max(1.0);
        let tolerance = 1e-13 * scale * m as f64;
        let ok = min_p > tolerance && min_d > tolerance;
        Ok(SampledCertificate {
            verdict: if ok {
                Verdict::Pass
            } else {
                Verdict::Inconclusive
            },
            p: Some(rows(&pm)),
            lambdas: lam,
            min_eigs: [min_p, min_d],
            tolerance,
            note: if ok {
                format!(
                    "certificate found ({:?}) and re-checked: λ_min(P) = {min_p:.3e}, λ_min(−decrease) = \
                     {min_d:.3e} > {tolerance:.1e}",
                    sol.status
                )
            } else {
                format!(
                    "the solver's point does not re-check (λ_min(P) = {min_p:.3e}, λ_min(−decrease) = \
                     {min_d:.3e}, tolerance {tolerance:.1e}): no certificate"
                )
            },
        })
    }
}

/// `P` placed in the top-left block of an `m × m` expression.
fn embed_expr(p: &AffineMat, m: usize) -> AffineMat {
    let d = p.shape().0;
    let mut l = DMatrix::zeros(d, m);
    for i in 0..d {
        l[(i, i)] = 1.0;
    }
    p.congruence(&l.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One joint of computed torque with an exact model and a unit inertia.
    fn exact_ct(period: f64, kp: f64, kv: f64, sampling: Sampling) -> SampledErrorLoop {
        SampledErrorLoop {
            period,
            k_model: pd(1, kp, kv),
            k_torque: DMatrix::zeros(1, 2),
            beta: 0.0,
            w_range: [1.0, 1.0],
            sampling,
        }
    }

    fn pd(n: usize, kp: f64, kv: f64) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(n, 2 * n);
        for i in 0..n {
            k[(i, i)] = kp;
            k[(i, n + i)] = kv;
        }
        k
    }

    /// One joint, PD torque feedback on an inertia m: the frozen map's characteristic polynomial
    /// is z² + a1 z + a0 with a1 = −(2 − T k_v/m − T² k_p/(2m)), a0 = 1 − T k_v/m + T² k_p/(2m)
    /// (worked out by hand); Jury's test (|a0| < 1, 1 ± a1 + a0 > 0) decides its stability, and
    /// the spectral radius must agree.
    #[test]
    fn frozen_radius_matches_the_jury_test_of_the_scalar_loop() {
        for &(t, kp, kv, m) in &[
            (1e-3, 100.0, 20.0, 1.0),
            (1e-3, 200.0, 1000.0, 0.076),
            (1e-2, 100.0, 150.0, 1.0),
            (1e-2, 100.0, 250.0, 1.0),
        ] {
            let lp = SampledErrorLoop {
                period: t,
                k_model: DMatrix::zeros(1, 2),
                k_torque: pd(1, kp, kv),
                beta: 0.0,
                w_range: [1.0 / m, 1.0 / m],
                sampling: Sampling::default(),
            };
            let rho = lp.frozen_radius(&DMatrix::from_element(1, 1, 1.0 / m));
            // z² + a1 z + a0 with a1 = −(2 − T kv/m − T² kp/(2m)), a0 = 1 − T kv/m + T² kp/(2m).
            let a1 = -(2.0 - t * kv / m - t * t * kp / (2.0 * m));
            let a0 = 1.0 - t * kv / m + t * t * kp / (2.0 * m);
            let jury = a0.abs() < 1.0 && 1.0 + a1 + a0 > 0.0 && 1.0 - a1 + a0 > 0.0;
            assert_eq!(rho < 1.0, jury, "T {t} kp {kp} kv {kv} m {m}: ρ = {rho}");
        }
    }

    /// A loop that is stable for every inertia in a range gets a certificate; one whose frozen map
    /// is unstable at an inertia of the range gets none (the certificate covers the range).
    #[test]
    fn certificate_exists_exactly_where_the_range_is_stable() {
        let n = 2;
        let stable = SampledErrorLoop {
            period: 1e-3,
            k_model: DMatrix::zeros(n, 2 * n),
            k_torque: pd(n, 100.0, 20.0),
            beta: 0.0,
            w_range: [1.0 / 5.0, 1.0 / 0.5],
            sampling: Sampling::default(),
        };
        let c = stable.certify().unwrap();
        assert_eq!(c.verdict, Verdict::Pass, "{}", c.note);
        assert!(c.min_eigs[1] > c.tolerance);
        // T k_v / m = 1e-3 · 1000 / 0.076 ≈ 13 > 2 at the light end of the range: unstable there.
        let unstable = SampledErrorLoop {
            k_torque: pd(n, 200.0, 1000.0),
            w_range: [1.0 / 7.0, 1.0 / 0.076],
            ..stable.clone()
        };
        let w = DMatrix::identity(n, n) / 0.076;
        assert!(unstable.frozen_radius(&w) > 1.0);
        assert_ne!(unstable.certify().unwrap().verdict, Verdict::Pass);
    }

    /// Computed torque with an exact model: the loop is e_{k+1} = … independent of M; with a
    /// model error β the certificate must hold for every M⁻¹M̂ = I + Δ, ‖Δ‖ ≤ β, so a β at
    /// which some (1 + δ)·K already destabilises the scalar loop admits no certificate.
    #[test]
    fn model_error_bound_enters_the_certificate() {
        let (t, kp, kv) = (1e-2, 100.0, 120.0);
        let lp = exact_ct(t, kp, kv, Sampling::default());
        assert_eq!(lp.certify().unwrap().verdict, Verdict::Pass);
        // With gain factor g = 1 + δ the scalar loop is unstable once T k_v g > 2 − ...: at
        // δ = 0.8, g k_v T = 2.16 > 2 (|a0| ≥ 1).
        let g = 1.8;
        let rho = SampledErrorLoop {
            k_model: pd(1, g * kp, g * kv),
            ..lp.clone()
        }
        .frozen_radius(&DMatrix::from_element(1, 1, 1.0));
        assert!(rho > 1.0, "{rho}");
        let robust = SampledErrorLoop {
            beta: 0.8,
            ..lp.clone()
        };
        assert_ne!(robust.certify().unwrap().verdict, Verdict::Pass);
        let small = SampledErrorLoop { beta: 0.1, ..lp };
        assert_eq!(small.certify().unwrap().verdict, Verdict::Pass);
    }

    /// The augmented loops (difference, delay, both) against the per-joint loop of
    /// [`super::super::sampled_linf`], built separately: the same spectral radius, and a certificate
    /// exactly where it is inside the unit circle (by a margin), also with torque feedback on a
    /// range of inertias where the radius is taken at both ends.
    #[test]
    fn difference_and_delay_loops_are_certified_where_they_are_stable() {
        use crate::lmi::sampled_linf::SampledPd;
        let (kp, kv) = (400.0, 60.0);
        for (velocity, delay) in [
            (Velocity::Difference, false),
            (Velocity::Measured, true),
            (Velocity::Difference, true),
        ] {
            let sampling = Sampling { velocity, delay };
            let (mut passed, mut refused) = (0, 0);
            for t in [1e-3, 3e-3, 6e-3, 1e-2, 1.5e-2, 2e-2, 3e-2] {
                let lp = exact_ct(t, kp, kv, sampling);
                let rho = lp.frozen_radius(&DMatrix::from_element(1, 1, 1.0));
                let other = SampledPd::new(kp, kv, t).with(sampling).spectral_radius();
                assert!(
                    (rho - other).abs() < 1e-9,
                    "{sampling:?} T {t}: {rho} vs {other}"
                );
                let v = lp.certify().unwrap().verdict;
                if rho < 0.99 {
                    assert_eq!(v, Verdict::Pass, "{sampling:?} T {t}: ρ = {rho}");
                    passed += 1;
                } else if rho > 1.0 {
                    assert_ne!(v, Verdict::Pass, "{sampling:?} T {t}: ρ = {rho}");
                    refused += 1;
                }
            }
            assert!(
                passed >= 2 && refused >= 1,
                "{sampling:?}: {passed} certified, {refused} refused"
            );
            // Torque feedback over an inertia range: certified only if both ends are stable.
            let ranged = SampledErrorLoop {
                period: 2e-3,
                k_model: DMatrix::zeros(1, 2),
                k_torque: pd(1, 100.0, 20.0),
                beta: 0.0,
                w_range: [1.0 / 5.0, 1.0 / 0.5],
                sampling,
            };
            let ends = [0.2, 2.0].map(|w| ranged.frozen_radius(&DMatrix::from_element(1, 1, w)));
            let v = ranged.certify().unwrap().verdict;
            assert!(ends.iter().all(|r| *r < 1.0), "{sampling:?}: {ends:?}");
            let c = ranged.certify().unwrap();
            assert_eq!(v, Verdict::Pass, "{sampling:?}: {}", c.note);
        }
    }
}
