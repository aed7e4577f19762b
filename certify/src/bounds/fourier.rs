//! Canonical trigonometric-polynomial forms of expressions, for tight enclosures on wide boxes.
//!
//! Why: the natural interval extension of the nested expressions a recursive Newton–Euler
//! derivation produces overestimates badly once the box is wider than a few tenths of a radian
//! (every occurrence of sin qᵢ, cos qᵢ is treated as independent, and the errors compound through
//! the nesting; on a PUMA 560 mass matrix the enclosure width grows ~10× per 3× box growth). The
//! mean-value form only helps on small boxes. So each expression is expanded, once, into the
//! canonical form
//!
//! `f(q, x) = Σₜ cₜ · xᵃ⁽ᵗ⁾ · φₜ(k⁽ᵗ⁾·q)`,   φ ∈ {cos, sin},  k ∈ ℤⁿ with its first non-zero entry > 0,
//!
//! where x are the non-trigonometric variables (θ, q̇, prismatic q, …) with exponents a. Products
//! are reduced with the product-to-sum identities, so identities such as sin² + cos² = 1 cancel
//! exactly and a joint the expression does not really depend on drops out. Over a box, each term
//! is enclosed tightly: `k·q` is a linear form, so `[φ(k·q)]` is the exact range of φ on the interval
//! of `k·q`, and the monomial's variables are independent. Only the sum over terms loses
//! correlation. The derivative is a form of the same kind (∂/∂qᵢ cos(k·q) = −kᵢ sin(k·q)) and reuses
//! the same ranges, which gives tight derivative enclosures for the mean-value form as well.
//!
//! Rigor: coefficients are intervals, computed from the graph's constants with outward rounding,
//! so the exact real coefficients lie inside them (induction over the DAG: sums and products of
//! enclosures enclose, and the trigonometric identities are exact). Expressions containing
//! `sign(·)` have no such form; they, and expressions whose expansion exceeds the size limits, use
//! only the tape.

use super::interval::Interval;
use armgen_gen::sym::{Ex, Graph, Node, Var};
use std::collections::HashMap;

/// Most terms of any one intermediate form before the expansion gives up (then the expression is
/// enclosed by the tape alone).
const MAX_TERMS: usize = 20_000;
/// Most term products over the whole expansion (a time budget for pathological graphs).
const MAX_WORK: usize = 200_000_000;
/// Joints with sin/cos atoms and other variables that fit the packed keys (4 bits each).
const MAX_SLOTS: usize = 16;

/// A packed term key: bits 0..64 harmonic k (4 bits per trig slot, k + 8), bits 64..128 the
/// exponents of the polynomial variables (4 bits per slot); the sine/cosine kind is separate.
type Key = (u64, u64, bool);

fn k_get(packed: u64, slot: usize) -> i32 {
    ((packed >> (4 * slot)) & 0xf) as i32 - 8
}

fn k_pack(k: &[i32]) -> Option<u64> {
    let mut p = 0u64;
    for (slot, &v) in k.iter().enumerate() {
        if !(-8..=7).contains(&v) {
            return None;
        }
        p |= ((v + 8) as u64) << (4 * slot);
    }
    Some(p)
}

/// Terms that merge when point variables are folded: (harmonic, sine?, remaining monomial).
type MergeKey = (u32, bool, Vec<(usize, u32)>);

/// Coefficients of one form: term key → coefficient enclosure.
type Form = HashMap<Key, Interval>;

/// Working state of the expansion.
struct Expander {
    trig_slots: usize,
    poly_slots: usize,
    zero_k: u64,
    work: usize,
}

impl Expander {
    fn unpack_k(&self, p: u64) -> Vec<i32> {
        (0..self.trig_slots).map(|s| k_get(p, s)).collect()
    }

    /// Canonical sign of a harmonic: first non-zero entry positive. Returns (k, flipped).
    fn canonical(&self, k: &mut [i32]) -> bool {
        match k.iter().find(|&&v| v != 0) {
            Some(&v) if v < 0 => {
                k.iter_mut().for_each(|v| *v = -*v);
                true
            }
            _ => false,
        }
    }

    /// Adds `c · φ(k·q) · mono` to `out`, canonicalising k.
    fn push(
        &self,
        out: &mut Form,
        mut k: Vec<i32>,
        is_sin: bool,
        mono: u64,
        c: Interval,
    ) -> Option<()> {
        let flipped = self.canonical(&mut k);
        let zero = k.iter().all(|&v| v == 0);
        if zero && is_sin {
            return Some(()); // sin 0 = 0
        }
        // cos(−x) = cos x, sin(−x) = −sin x.
        let c = if flipped && is_sin { -c } else { c };
        let key = (k_pack(&k)?, mono, is_sin && !zero);
        let e = out.entry(key).or_insert(Interval::ZERO);
        *e += c;
        Some(())
    }

    fn add_mono(&self, a: u64, b: u64) -> Option<u64> {
        let mut out = 0u64;
        for s in 0..self.poly_slots {
            let e = ((a >> (4 * s)) & 0xf) + ((b >> (4 * s)) & 0xf);
            if e > 15 {
                return None;
            }
            out |= e << (4 * s);
        }
        Some(out)
    }

    fn mul(&mut self, a: &Form, b: &Form) -> Option<Form> {
        self.work += a.len() * b.len();
        if self.work > MAX_WORK {
            return None;
        }
        let mut out = Form::new();
        let half = Interval::point(0.5);
        for (&(ka, ma, sa), &ca) in a {
            let va = self.unpack_k(ka);
            for (&(kb, mb, sb), &cb) in b {
                let vb = self.unpack_k(kb);
                let mono = self.add_mono(ma, mb)?;
                let c = ca * cb;
                if ka == self.zero_k || kb == self.zero_k {
                    // A constant factor (cos 0 = 1): no product-to-sum needed.
                    let (k, s) = if ka == self.zero_k {
                        (vb, sb)
                    } else {
                        (va.clone(), sa)
                    };
                    self.push(&mut out, k, s, mono, c)?;
                    continue;
                }
                let c = c * half;
                let sum: Vec<i32> = va.iter().zip(&vb).map(|(x, y)| x + y).collect();
                let diff: Vec<i32> = va.iter().zip(&vb).map(|(x, y)| x - y).collect();
                match (sa, sb) {
                    // cos A cos B = ½[cos(A−B) + cos(A+B)]
                    (false, false) => {
                        self.push(&mut out, diff, false, mono, c)?;
                        self.push(&mut out, sum, false, mono, c)?;
                    }
                    // sin A sin B = ½[cos(A−B) − cos(A+B)]
                    (true, true) => {
                        self.push(&mut out, diff, false, mono, c)?;
                        self.push(&mut out, sum, false, mono, -c)?;
                    }
                    // sin A cos B = ½[sin(A+B) + sin(A−B)]
                    (true, false) => {
                        self.push(&mut out, sum, true, mono, c)?;
                        self.push(&mut out, diff, true, mono, c)?;
                    }
                    // cos A sin B = ½[sin(A+B) − sin(A−B)]
                    (false, true) => {
                        self.push(&mut out, sum, true, mono, c)?;
                        self.push(&mut out, diff, true, mono, -c)?;
                    }
                }
            }
        }
        (out.len() <= MAX_TERMS).then_some(out)
    }
}

/// One term of a compiled form.
#[derive(Clone, Copy, Debug)]
struct Term {
    coef: Interval,
    /// Index into [`Forms::harmonics`].
    harmonic: u32,
    is_sin: bool,
    /// Index into [`Forms::monos`].
    mono: u32,
}

/// The compiled canonical forms of a tape's outputs (see the module docs).
#[derive(Clone, Debug)]
pub struct Forms {
    /// Per output: its terms, or `None` when it has no form.
    outputs: Vec<Option<Vec<Term>>>,
    /// Distinct harmonics: sparse (dimension, k) lists.
    harmonics: Vec<Vec<(usize, i32)>>,
    /// Distinct monomials: sparse (dimension, exponent) lists.
    monos: Vec<Vec<(usize, u32)>>,
    /// Number of box dimensions.
    dims: usize,
    /// Per output: value and gradient enclosures of removed negligible terms (see
    /// [`Forms::specialize`]), valid on every sub-box of the box they were computed on.
    remainders: Vec<Option<(Interval, Vec<Interval>)>>,
    /// Per output: the earlier output with the same expression, whose enclosure it reuses (the
    /// two triangles of a symmetric matrix); its own term list is then empty.
    alias: Vec<Option<usize>>,
}

/// Enclosures of the outputs with forms over a box: values and gradients (`outputs × dims`);
/// `None` entries have no form.
pub struct FormEnclosure {
    /// Per output: enclosure of its value over the box.
    pub values: Vec<Option<Interval>>,
    /// Per output: enclosures of its partial derivatives, one per box dimension.
    pub grads: Vec<Option<Vec<Interval>>>,
}

impl Forms {
    /// Expands `outputs`; `dims` is the tape's dimension list (every variable the outputs use).
    pub fn new(graph: &Graph, outputs: &[Ex], dims: &[Var]) -> Forms {
        let dim_of: HashMap<Var, usize> = dims.iter().enumerate().map(|(k, &v)| (v, k)).collect();
        let order = graph.reachable(outputs);
        // Slots: joints whose sin/cos appear are trigonometric; every variable node is polynomial.
        let mut trig_joint: Vec<u16> = Vec::new();
        let mut poly_var: Vec<Var> = Vec::new();
        for &e in &order {
            match graph.node(e) {
                Node::Sin(i) | Node::Cos(i) if !trig_joint.contains(&i) => trig_joint.push(i),
                Node::Var(v) if !poly_var.contains(&v) => poly_var.push(v),
                _ => {}
            }
        }
        trig_joint.sort();
        poly_var.sort();
        let none = Forms {
            outputs: vec![None; outputs.len()],
            harmonics: Vec::new(),
            monos: Vec::new(),
            dims: dims.len(),
            remainders: vec![None; outputs.len()],
            alias: vec![None; outputs.len()],
        };
        if trig_joint.len() > MAX_SLOTS || poly_var.len() > MAX_SLOTS {
            return none;
        }
        let zero_k = k_pack(&vec![0; trig_joint.len()]).expect("zero harmonic packs");
        let mut ex = Expander {
            trig_slots: trig_joint.len(),
            poly_slots: poly_var.len(),
            zero_k,
            work: 0,
        };
        let mut form: HashMap<Ex, Option<Form>> = HashMap::new();
        let one = |c: Interval| Form::from([((zero_k, 0u64, false), c)]);
        for &e in &order {
            let f = match graph.node(e) {
                Node::Const(bits) => Some(one(Interval::point(f64::from_bits(bits)))),
                Node::Var(v) => {
                    let slot = poly_var.iter().position(|&w| w == v).expect("slot");
                    Some(Form::from([(
                        (zero_k, 1u64 << (4 * slot), false),
                        Interval::ONE,
                    )]))
                }
                Node::Sin(i) | Node::Cos(i) => {
                    let slot = trig_joint.iter().position(|&j| j == i).expect("slot");
                    let mut k = vec![0; trig_joint.len()];
                    k[slot] = 1;
                    let is_sin = matches!(graph.node(e), Node::Sin(_));
                    Some(Form::from([(
                        (k_pack(&k).expect("unit harmonic packs"), 0u64, is_sin),
                        Interval::ONE,
                    )]))
                }
                Node::Add(a, b) => match (&form[&a], &form[&b]) {
                    (Some(fa), Some(fb)) => {
                        let mut out = fa.clone();
                        for (k, &c) in fb {
                            *out.entry(*k).or_insert(Interval::ZERO) += c;
                        }
                        (out.len() <= MAX_TERMS).then_some(out)
                    }
                    _ => None,
                },
                Node::Mul(a, b) => match (&form[&a], &form[&b]) {
                    (Some(fa), Some(fb)) => ex.mul(fa, fb),
                    _ => None,
                },
                Node::Neg(a) => form[&a]
                    .as_ref()
                    .map(|fa| fa.iter().map(|(k, &c)| (*k, -c)).collect()),
                Node::Sign(_) => None,
            };
            form.insert(e, f);
            if ex.work > MAX_WORK {
                return none;
            }
        }
        // Compile: distinct harmonics and monomials, dropping terms whose coefficient is exactly 0.
        let mut harm_index: HashMap<u64, u32> = HashMap::new();
        let mut mono_index: HashMap<u64, u32> = HashMap::new();
        let mut harmonics = Vec::new();
        let mut monos = Vec::new();
        let mut compiled = Vec::with_capacity(outputs.len());
        let mut first: HashMap<Ex, usize> = HashMap::new();
        let mut alias = Vec::with_capacity(outputs.len());
        for (i, e) in outputs.iter().enumerate() {
            let Some(f) = &form[e] else {
                compiled.push(None);
                alias.push(None);
                continue;
            };
            let earlier = *first.entry(*e).or_insert(i);
            if earlier != i {
                compiled.push(Some(Vec::new()));
                alias.push(Some(earlier));
                continue;
            }
            alias.push(None);
            let mut keys: Vec<(&Key, &Interval)> =
                f.iter().filter(|(_, c)| **c != Interval::ZERO).collect();
            keys.sort_by_key(|(k, _)| **k);
            let mut terms = Vec::with_capacity(keys.len());
            for (&(kp, mp, is_sin), &coef) in keys {
                let h = *harm_index.entry(kp).or_insert_with(|| {
                    harmonics.push(
                        (0..trig_joint.len())
                            .filter_map(|s| {
                                let k = k_get(kp, s);
                                (k != 0).then(|| (dim_of[&Var::Q(trig_joint[s])], k))
                            })
                            .collect(),
                    );
                    (harmonics.len() - 1) as u32
                });
                let m = *mono_index.entry(mp).or_insert_with(|| {
                    monos.push(
                        (0..poly_var.len())
                            .filter_map(|s| {
                                let a = ((mp >> (4 * s)) & 0xf) as u32;
                                (a != 0).then(|| (dim_of[&poly_var[s]], a))
                            })
                            .collect(),
                    );
                    (monos.len() - 1) as u32
                });
                terms.push(Term {
                    coef,
                    harmonic: h,
                    is_sin,
                    mono: m,
                });
            }
            compiled.push(Some(terms));
        }
        let remainders = vec![None; compiled.len()];
        Forms {
            outputs: compiled,
            harmonics,
            monos,
            dims: dims.len(),
            remainders,
            alias,
        }
    }

    /// Whether any output has a form.
    pub fn any(&self) -> bool {
        self.outputs.iter().any(|o| o.is_some())
    }

    /// Number of terms of output `i` (0 without a form).
    pub fn terms(&self, i: usize) -> usize {
        let i = self.alias[i].unwrap_or(i);
        self.outputs[i].as_ref().map_or(0, |t| t.len())
    }

    /// The trigonometric and monomial ranges over box `x`, shared by all terms.
    fn ranges(&self, x: &[Interval]) -> (Vec<(Interval, Interval)>, Vec<Interval>) {
        let trig = self
            .harmonics
            .iter()
            .map(|h| {
                let phase = Interval::sum(h.iter().map(|&(dim, k)| x[dim].scale(k as f64)));
                (phase.cos(), phase.sin())
            })
            .collect();
        let mono = self
            .monos
            .iter()
            .map(|m| {
                m.iter()
                    .fold(Interval::ONE, |acc, &(dim, e)| acc * pow(x[dim], e))
            })
            .collect();
        (trig, mono)
    }

    /// Adds term `t`'s value and gradient over box `x` to `v`, `g`.
    fn add_term(
        &self,
        t: &Term,
        x: &[Interval],
        trig: &[(Interval, Interval)],
        mono: &[Interval],
        v: &mut Interval,
        g: &mut [Interval],
    ) {
        let (c, s) = trig[t.harmonic as usize];
        let phi = if t.is_sin { s } else { c };
        let cm = t.coef * mono[t.mono as usize];
        *v += cm * phi;
        // ∂/∂qᵢ: cos(k·q) → −kᵢ sin(k·q), sin(k·q) → kᵢ cos(k·q).
        let dphi = if t.is_sin { c } else { -s };
        let cmd = cm * dphi;
        for &(dim, k) in &self.harmonics[t.harmonic as usize] {
            g[dim] += cmd.scale(k as f64);
        }
        // ∂/∂xⱼ of the monomial: aⱼ xⱼ^(aⱼ−1) Π_{l≠j} x_l^(a_l).
        let mvars = &self.monos[t.mono as usize];
        if !mvars.is_empty() {
            let cphi = t.coef * phi;
            for (j, &(dim, e)) in mvars.iter().enumerate() {
                let rest = mvars
                    .iter()
                    .enumerate()
                    .fold(Interval::ONE, |acc, (l, &(dl, el))| {
                        acc * pow(x[dl], if l == j { el - 1 } else { el })
                    });
                g[dim] += cphi * rest.scale(e as f64);
            }
        }
    }

    /// Whether output `i` has a form.
    pub fn has(&self, i: usize) -> bool {
        self.outputs[i].is_some()
    }

    /// The forms specialised to sub-boxes of `root`: polynomial variables that are points in
    /// `root` (θ at its nominal value, say) are folded into the coefficients and equal terms
    /// merged; terms whose size over `root` is below 10⁻¹⁵ of the output's (rounding residue of
    /// cancelled identities, such as a joint the expression does not really depend on) are
    /// removed and their value and gradient over `root` kept as a remainder interval, which is
    /// added to every enclosure (so the result stays rigorous on every sub-box).
    pub fn specialize(&self, root: &[Interval]) -> Forms {
        let (trig, _) = self.ranges(root);
        let mut monos: Vec<Vec<(usize, u32)>> = Vec::new();
        let mut mono_index: HashMap<Vec<(usize, u32)>, u32> = HashMap::new();
        let mut outputs = Vec::with_capacity(self.outputs.len());
        let mut remainders = Vec::with_capacity(self.outputs.len());
        for out in &self.outputs {
            let Some(terms) = out else {
                outputs.push(None);
                remainders.push(None);
                continue;
            };
            // Fold point variables.
            let mut merged: HashMap<MergeKey, Interval> = HashMap::new();
            for t in terms {
                let mut coef = t.coef;
                let mut kept = Vec::new();
                for &(dim, e) in &self.monos[t.mono as usize] {
                    if root[dim].width() == 0.0 {
                        coef = coef * pow(root[dim], e);
                    } else {
                        kept.push((dim, e));
                    }
                }
                *merged
                    .entry((t.harmonic, t.is_sin, kept))
                    .or_insert(Interval::ZERO) += coef;
            }
            let mut new_terms: Vec<Term> = merged
                .into_iter()
                .filter(|(_, c)| *c != Interval::ZERO)
                .map(|((harmonic, is_sin, m), coef)| {
                    let idx = *mono_index.entry(m.clone()).or_insert_with(|| {
                        monos.push(m);
                        (monos.len() - 1) as u32
                    });
                    Term {
                        coef,
                        harmonic,
                        is_sin,
                        mono: idx,
                    }
                })
                .collect();
            // Deterministic order (hash maps are not).
            new_terms.sort_by(|a, b| {
                (a.harmonic, a.is_sin, &monos[a.mono as usize]).cmp(&(
                    b.harmonic,
                    b.is_sin,
                    &monos[b.mono as usize],
                ))
            });
            outputs.push(Some(new_terms));
            remainders.push(None);
        }
        let mut f = Forms {
            outputs,
            harmonics: self.harmonics.clone(),
            monos,
            dims: self.dims,
            remainders,
            alias: self.alias.clone(),
        };
        // Move negligible terms into the remainder.
        let (_, mono) = f.ranges(root);
        for i in 0..f.outputs.len() {
            let Some(terms) = f.outputs[i].take() else {
                continue;
            };
            let size = |t: &Term| t.coef.mag() * mono[t.mono as usize].mag();
            let total: f64 = terms.iter().map(size).sum();
            let (small, big): (Vec<Term>, Vec<Term>) =
                terms.into_iter().partition(|t| size(t) <= 1e-15 * total);
            let mut v = Interval::ZERO;
            let mut g = vec![Interval::ZERO; f.dims];
            for t in &small {
                f.add_term(t, root, &trig, &mono, &mut v, &mut g);
            }
            f.outputs[i] = Some(big);
            f.remainders[i] = (!small.is_empty()).then_some((v, g));
        }
        // Drop the harmonics no term uses any more: each costs two sin/cos ranges per box.
        let mut used = vec![u32::MAX; f.harmonics.len()];
        let mut harmonics = Vec::new();
        for terms in f.outputs.iter_mut().flatten() {
            for t in terms.iter_mut() {
                let h = t.harmonic as usize;
                if used[h] == u32::MAX {
                    used[h] = harmonics.len() as u32;
                    harmonics.push(f.harmonics[h].clone());
                }
                t.harmonic = used[h];
            }
        }
        f.harmonics = harmonics;
        f
    }

    /// Dimensions in which every output is jointly affine: polynomial variables (never inside a
    /// sine or cosine) of degree ≤ 1 in every term, no two of them in one term (so the outputs are
    /// affine in all of them together, e.g. M = M₀ + Σ θⱼ Mⱼ). Empty unless every output has a form.
    pub fn affine_dims(&self) -> Vec<usize> {
        if self.outputs.iter().any(|o| o.is_none()) {
            return Vec::new();
        }
        let trig: Vec<usize> = self.harmonics.iter().flatten().map(|&(d, _)| d).collect();
        let mut cand: Vec<usize> = self.monos.iter().flatten().map(|&(d, _)| d).collect();
        cand.sort();
        cand.dedup();
        cand.retain(|d| {
            !trig.contains(d)
                && self
                    .monos
                    .iter()
                    .flatten()
                    .all(|&(dd, e)| dd != *d || e <= 1)
        });
        let mut chosen: Vec<usize> = Vec::new();
        for d in cand {
            let clash = self.monos.iter().any(|m| {
                m.iter().any(|&(x, _)| x == d) && m.iter().any(|&(x, _)| chosen.contains(&x))
            });
            if !clash {
                chosen.push(d);
            }
        }
        chosen
    }

    /// Total number of terms and of distinct harmonics (a cost measure).
    pub fn size(&self) -> (usize, usize) {
        (
            self.outputs.iter().flatten().map(|t| t.len()).sum(),
            self.harmonics.len(),
        )
    }

    /// Values and gradients of the outputs with forms over box `x`.
    pub fn enclose(&self, x: &[Interval]) -> FormEnclosure {
        let d = self.dims;
        let (trig, mono) = self.ranges(x);
        let mut values = Vec::with_capacity(self.outputs.len());
        let mut grads: Vec<Option<Vec<Interval>>> = Vec::with_capacity(self.outputs.len());
        for (i, (out, rem)) in self.outputs.iter().zip(&self.remainders).enumerate() {
            if let Some(j) = self.alias[i] {
                values.push(values[j]);
                grads.push(grads[j].clone());
                continue;
            }
            let Some(terms) = out else {
                values.push(None);
                grads.push(None);
                continue;
            };
            let mut v = Interval::ZERO;
            let mut g = vec![Interval::ZERO; d];
            for t in terms {
                self.add_term(t, x, &trig, &mono, &mut v, &mut g);
            }
            if let Some((rv, rg)) = rem {
                v += *rv;
                for (a, &b) in g.iter_mut().zip(rg) {
                    *a += b;
                }
            }
            values.push(Some(v));
            grads.push(Some(g));
        }
        FormEnclosure { values, grads }
    }
}

/// `x^e` enclosed (squares tight).
fn pow(iv: Interval, e: u32) -> Interval {
    match e {
        0 => Interval::ONE,
        1 => iv,
        2 => iv.sqr(),
        _ => {
            let mut p = iv;
            for _ in 1..e {
                p = p * iv;
            }
            p
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::eval::Tape;
    use proptest::prelude::*;

    /// f = θ·(s0² + c0²) + c0·c1 − s0·s1 + 2·s1·c1·θ² − q̇0·c1 (= θ + cos(q0 + q1) + θ² sin 2q1 − q̇0 c1).
    fn sample() -> (Graph, Ex) {
        let mut g = Graph::new();
        let (s0, c0, s1, c1) = (g.sin_q(0), g.cos_q(0), g.sin_q(1), g.cos_q(1));
        let th = g.var(Var::Theta(0));
        let qd = g.var(Var::Qd(0));
        let s00 = g.mul(s0, s0);
        let c00 = g.mul(c0, c0);
        // Built so that the sym folding does not see the identity.
        let a = g.mul(th, s00);
        let b = g.mul(c00, th);
        let t1 = g.add(a, b);
        let cc = g.mul(c0, c1);
        let ss = g.mul(s0, s1);
        let t2 = g.sub(cc, ss);
        let two = g.constant(2.0);
        let sc = g.mul(s1, c1);
        let th2 = g.mul(th, th);
        let t3 = g.mul(sc, th2);
        let t3 = g.mul(two, t3);
        let t4 = g.mul(qd, c1);
        let f = g.add(t1, t2);
        let f = g.add(f, t3);
        let f = g.sub(f, t4);
        (g, f)
    }

    #[test]
    fn identities_cancel_in_the_form() {
        let (g, f) = sample();
        let tape = Tape::new(&g, &[f]);
        let forms = Forms::new(&g, &[f], tape.dims());
        // On the whole torus the form is much tighter than the natural extension.
        let b = [
            Interval::new(-3.2, 3.2),
            Interval::new(-3.2, 3.2),
            Interval::new(-1.0, 1.0),
            Interval::new(0.5, 1.0),
        ];
        // θ, cos(q0 + q1), θ² sin 2q1, q̇0 cos q1: four terms once the rounding residue of the
        // cancelled identities (coefficients like ±3e-16) is moved to the remainder.
        let before = forms.terms(0);
        let forms = forms.specialize(&b);
        assert_eq!(forms.terms(0), 4, "{forms:?}");
        assert!(before > 4);
        let enc = forms.enclose(&b);
        let v = enc.values[0].unwrap();
        let naive = tape.eval(&b)[0];
        assert!(v.width() < naive.width(), "{v} vs {naive}");
        // Exact range: θ + [−1, 1] + θ²[−1, 1] + [−1, 1] over θ ∈ [0.5, 1]: [−2.5, 4].
        assert!(v.lo() >= -2.5 - 1e-12 && v.hi() <= 4.0 + 1e-12, "{v}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn form_encloses_values_and_derivatives(
            c in proptest::collection::vec((-4.0..4.0f64, 0.0..2.0f64, 0.0..=1.0f64), 4)
        ) {
            let (g, f) = sample();
            let tape = Tape::new(&g, &[f]);
            let forms = Forms::new(&g, &[f], tape.dims());
            let b: Vec<Interval> = c.iter().map(|&(a, w, _)| Interval::new(a, a + w)).collect();
            let x: Vec<f64> = c.iter().zip(&b).map(|(&(_, _, t), iv)| (iv.lo() + t * (iv.hi() - iv.lo())).clamp(iv.lo(), iv.hi())).collect();
            let enc = forms.enclose(&b);
            let v = tape.eval_f64(&x)[0];
            prop_assert!(enc.values[0].unwrap().contains(v));
            let grad = enc.grads[0].as_ref().unwrap();
            for k in 0..4 {
                let h = 1e-6;
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[k] += h;
                xm[k] -= h;
                let fd = (tape.eval_f64(&xp)[0] - tape.eval_f64(&xm)[0]) / (2.0 * h);
                if b[k].contains(xp[k]) && b[k].contains(xm[k]) {
                    prop_assert!(grad[k].lo() - 1e-5 <= fd && fd <= grad[k].hi() + 1e-5, "dim {}: {} ∌ {}", k, grad[k], fd);
                }
            }
        }
    }

    #[test]
    fn sign_has_no_form() {
        let mut g = Graph::new();
        let x = g.var(Var::Qd(0));
        let s = g.sign(x);
        let c = g.cos_q(0);
        let e = g.mul(s, c);
        let tape = Tape::new(&g, &[e, c]);
        let forms = Forms::new(&g, &[e, c], tape.dims());
        assert!(forms.outputs[0].is_none() && forms.outputs[1].is_some());
    }
}
