//! Enclosures of `F = M⁻¹D` over a box, from enclosures of M (n×n) and D (n×m).
//!
//! The model-error constants are norms of `M̂(q)⁻¹D(q, θ)` (D = ΔM, ΔG or the Christoffel
//! tensor of ΔC). `M⁻¹` has no expression the canonical forms could expand, so F is enclosed by
//! interval linear algebra on the enclosures of M and D that [`super::eval::Tape::enclose`] gives,
//! and the result is an [`Enclosure`] of F like any other: the norm objective then bounds it
//! with the same vertex machinery (see [`super::matrix`]).
//!
//! **Inverse.** For every A in an interval matrix `[A]`, with C ≈ `mid[A]⁻¹` (any float matrix) and
//! `E = I − C[A]` in interval arithmetic: if `e = ‖E‖_∞ < 1` then A is nonsingular and
//! `A⁻¹ = (I − E)⁻¹C = C + EC + E²(I − E)⁻¹C`, whose last term has every entry at most
//! `e²‖C‖_∞/(1 − e)` in magnitude (an entry is at most its row sum). So
//! `A⁻¹ ∈ C + [E]C + [−t, t]`, t = e²‖C‖_∞/(1 − e): second order in the width of `[A]`.
//!
//! **Over a box.** `[F] = [M⁻¹][D]`; at the centre the same with the thin centre enclosures;
//! `∂F/∂xₖ = M⁻¹(∂D/∂xₖ − (∂M/∂xₖ)F)`, enclosed over the box from `[M⁻¹]`, `[F]` and the
//! derivative enclosures; and the mean-value form `F(c) + Σₖ [∂F/∂xₖ]·[−rₖ, rₖ]` is intersected
//! with `[F]`, as for expressions. All of it is outward-rounded interval arithmetic, so the
//! enclosures hold for the exact F of the exact M and D.

use super::eval::Enclosure;
use super::interval::Interval;
use nalgebra::DMatrix;

/// Product of an r×k and a k×c interval matrix (row-major).
pub fn mat_mul(a: &[Interval], b: &[Interval], r: usize, k: usize, c: usize) -> Vec<Interval> {
    let mut out = vec![Interval::ZERO; r * c];
    for i in 0..r {
        for p in 0..k {
            let aip = a[i * k + p];
            if aip == Interval::ZERO {
                continue;
            }
            for j in 0..c {
                out[i * c + j] += aip * b[p * c + j];
            }
        }
    }
    out
}

/// An enclosure of `{A⁻¹ : A ∈ [A]}` for an n×n interval matrix (see the module docs), or
/// `None` when `‖I − C[A]‖_∞ < 1` cannot be shown (some member may be singular).
pub fn inverse(a: &[Interval], n: usize) -> Option<Vec<Interval>> {
    if a.iter().any(|x| !x.is_bounded()) {
        return None;
    }
    let mid = DMatrix::from_row_slice(n, n, &a.iter().map(|x| x.mid()).collect::<Vec<_>>());
    let c_f = mid.try_inverse()?;
    let c: Vec<Interval> = (0..n * n)
        .map(|e| Interval::point(c_f[(e / n, e % n)]))
        .collect();
    let ca = mat_mul(&c, a, n, n, n);
    let e_m: Vec<Interval> = ca
        .iter()
        .enumerate()
        .map(|(idx, &x)| {
            if idx / n == idx % n {
                Interval::ONE - x
            } else {
                -x
            }
        })
        .collect();
    let row_norm = |m: &[Interval]| {
        (0..n)
            .map(|i| Interval::sum((0..n).map(|j| Interval::point(m[i * n + j].mag()))).hi())
            .fold(0.0, f64::max)
    };
    let e = row_norm(&e_m);
    // NaN fails too.
    if e.is_nan() || e >= 1.0 {
        return None;
    }
    let t = (Interval::point(e).sqr() * Interval::point(row_norm(&c))
        / (Interval::ONE - Interval::point(e)))
    .hi();
    let ec = mat_mul(&e_m, &c, n, n, n);
    Some(
        c.iter()
            .zip(&ec)
            .map(|(&x, &y)| x + y + Interval::symmetric(t))
            .collect(),
    )
}

/// The enclosure of `F = M⁻¹D` (n×m, row-major) from `enc`, an enclosure of the n² entries of M
/// followed by the n·m entries of D; `None` where M cannot be shown nonsingular on the box.
pub fn inverse_product(enc: &Enclosure, n: usize, m: usize) -> Option<Enclosure> {
    let nn = n * n;
    let d = enc.radius.len();
    let x_box = inverse(&enc.best[..nn], n)?;
    let f_box = mat_mul(&x_box, &enc.best[nn..nn + n * m], n, n, m);
    let x_c = inverse(&enc.at_centre[..nn], n)?;
    let f_c = mat_mul(&x_c, &enc.at_centre[nn..nn + n * m], n, n, m);
    let mut grad = Vec::new();
    if !enc.grad.is_empty() {
        grad = vec![Interval::ZERO; n * m * d];
        for k in 0..d {
            if enc.radius[k] <= 0.0 {
                continue;
            }
            let dm: Vec<Interval> = (0..nn).map(|i| enc.grad[i * d + k]).collect();
            let dd: Vec<Interval> = (0..n * m).map(|i| enc.grad[(nn + i) * d + k]).collect();
            let dmf = mat_mul(&dm, &f_box, n, n, m);
            let rhs: Vec<Interval> = dd.iter().zip(&dmf).map(|(&a, &b)| a - b).collect();
            for (i, g) in mat_mul(&x_box, &rhs, n, n, m).into_iter().enumerate() {
                grad[i * d + k] = g;
            }
        }
    }
    let best = (0..n * m)
        .map(|i| {
            if grad.is_empty() {
                return f_box[i];
            }
            let mut mv = f_c[i];
            for k in 0..d {
                if enc.radius[k] > 0.0 {
                    mv += grad[i * d + k] * Interval::symmetric(enc.radius[k]);
                }
            }
            f_box[i].meet(mv)
        })
        .collect();
    Some(Enclosure {
        naive: f_box,
        at_centre: f_c,
        grad,
        centre: enc.centre.clone(),
        radius: enc.radius.clone(),
        best,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every member's inverse (nalgebra, in f64) lies in the enclosure, up to the f64 error
        /// of that reference inverse.
        #[test]
        fn inverse_encloses_members(
            entries in proptest::collection::vec((-1.0..1.0f64, 0.0..0.02f64, 0.0..=1.0f64), 9),
        ) {
            let n = 3;
            // Diagonally dominant centres, so that the members are well conditioned.
            let a: Vec<Interval> = entries
                .iter()
                .enumerate()
                .map(|(e, &(c, r, _))| {
                    let c = if e / n == e % n { c + 4.0 } else { c };
                    Interval::new(c - r, c + r)
                })
                .collect();
            let x = inverse(&a, n).expect("well conditioned");
            let member: Vec<f64> = a
                .iter()
                .zip(&entries)
                .map(|(iv, &(_, _, t))| iv.lo() + t * (iv.hi() - iv.lo()))
                .collect();
            let inv = DMatrix::from_row_slice(n, n, &member).try_inverse().unwrap();
            for e in 0..n * n {
                let v = inv[(e / n, e % n)];
                prop_assert!(x[e].lo() - 1e-12 <= v && v <= x[e].hi() + 1e-12, "{e}: {v} ∉ {}", x[e]);
            }
        }
    }

    #[test]
    fn singular_members_are_refused() {
        let a = [
            Interval::new(0.9, 1.1),
            Interval::ONE,
            Interval::ONE,
            Interval::ONE,
        ];
        assert!(inverse(&a, 2).is_none());
    }

    #[test]
    fn point_inverse_is_tight() {
        let a: Vec<Interval> = [4.0, 1.0, 2.0, 3.0].map(Interval::point).to_vec();
        let x = inverse(&a, 2).unwrap();
        let exact = [0.3, -0.1, -0.2, 0.4];
        for (iv, v) in x.iter().zip(exact) {
            assert!(
                iv.lo() <= v && v <= iv.hi() && iv.width() < 1e-14,
                "{iv} vs {v}"
            );
        }
    }
}
