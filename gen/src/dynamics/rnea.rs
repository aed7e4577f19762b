//! Symbolic recursive Newton-Euler over the kinematic tree, and forward kinematics.
//!
//! Bodies are re-expressed in their *joint frames* (the frame after `pre · motion(q)`), where the
//! joint axis passes through the origin: the constant `post` transform of each body is folded into
//! its inertial parameters and into its children's `pre`. The recursion is Craig's, with the
//! inertia about the frame origin and the first moment h = m·c, so every force is linear in the
//! ten standard parameters (and so affine in θ). Gravity enters as a base acceleration −g.

use crate::model::{Affine, Arm, JointKind, Pose};
use crate::sym::{Ex, Graph, Var};

/// A symbolic 3-vector.
pub type V3 = [Ex; 3];
/// A symbolic 3×3 matrix, row-major.
pub type M3 = [[Ex; 3]; 3];

/// Small vector algebra on symbolic 3-vectors and matrices.
pub(crate) struct Alg<'g> {
    pub g: &'g mut Graph,
}

impl Alg<'_> {
    pub fn c(&mut self, x: f64) -> Ex {
        self.g.constant(x)
    }
    pub fn cv(&mut self, v: [f64; 3]) -> V3 {
        [self.c(v[0]), self.c(v[1]), self.c(v[2])]
    }
    pub fn cm(&mut self, m: [[f64; 3]; 3]) -> M3 {
        [self.cv(m[0]), self.cv(m[1]), self.cv(m[2])]
    }
    pub fn zero3(&mut self) -> V3 {
        let z = self.g.zero();
        [z; 3]
    }
    pub fn add(&mut self, a: V3, b: V3) -> V3 {
        [
            self.g.add(a[0], b[0]),
            self.g.add(a[1], b[1]),
            self.g.add(a[2], b[2]),
        ]
    }
    pub fn scale(&mut self, k: Ex, a: V3) -> V3 {
        [
            self.g.mul(k, a[0]),
            self.g.mul(k, a[1]),
            self.g.mul(k, a[2]),
        ]
    }
    pub fn dot(&mut self, a: V3, b: V3) -> Ex {
        let t: Vec<Ex> = (0..3).map(|i| self.g.mul(a[i], b[i])).collect();
        self.g.sum(t)
    }
    pub fn cross(&mut self, a: V3, b: V3) -> V3 {
        let mut out = [a[0]; 3];
        for (i, o) in out.iter_mut().enumerate() {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let l = self.g.mul(a[j], b[k]);
            let r = self.g.mul(a[k], b[j]);
            *o = self.g.sub(l, r);
        }
        out
    }
    /// m · v.
    pub fn mv(&mut self, m: &M3, v: V3) -> V3 {
        [self.dot(m[0], v), self.dot(m[1], v), self.dot(m[2], v)]
    }
    /// mᵀ · v.
    pub fn mtv(&mut self, m: &M3, v: V3) -> V3 {
        let cols = [
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ];
        [
            self.dot(cols[0], v),
            self.dot(cols[1], v),
            self.dot(cols[2], v),
        ]
    }
    /// a · b.
    pub fn mm(&mut self, a: &M3, b: &M3) -> M3 {
        let bt = [
            [b[0][0], b[1][0], b[2][0]],
            [b[0][1], b[1][1], b[2][1]],
            [b[0][2], b[1][2], b[2][2]],
        ];
        let mut out = *a;
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] = self.dot(a[i], bt[j]);
            }
        }
        out
    }
    /// An affine quantity as an expression in θ.
    pub fn affine(&mut self, a: &Affine) -> Ex {
        let mut acc = self.c(a.constant);
        for (&j, &k) in &a.coeffs {
            let th = self.g.var(Var::Theta(j as u16));
            let kc = self.c(k);
            let t = self.g.mul(kc, th);
            acc = self.g.add(acc, t);
        }
        acc
    }
}

/// Inertial parameters of one body about its joint-frame origin, in joint-frame axes, as
/// expressions: mass, first moment h = m·c, and the symmetric inertia tensor.
#[derive(Clone, Copy, Debug)]
pub struct SymInertia {
    /// Mass, kg.
    pub m: Ex,
    /// First moment m·c, kg·m.
    pub h: V3,
    /// Inertia about the origin, kg·m², tensor entries.
    pub i: M3,
}

/// The arm re-expressed in joint frames, as the recursion needs it.
pub(crate) struct JointFrames {
    /// Constant transform parent joint frame → this joint frame before motion.
    pub fixed: Vec<Pose>,
    /// Inertia about each joint-frame origin, as the ten affine parameters.
    pub inertia: Vec<[Affine; 10]>,
}

/// Re-expresses the ten parameters `[m, h, I]` given in frame B in frame A, where `a_X_b` maps
/// B coordinates to A coordinates: h' = R h + m t, I' = R I Rᵀ − m `[t]×[t]×` − `[t]×[Rh]×` − `[Rh]×[t]×`.
pub fn transform_inertia(a_x_b: &Pose, p: &[Affine; 10]) -> [Affine; 10] {
    let r = a_x_b.rot;
    let t = a_x_b.trans;
    let m = &p[0];
    let h = [&p[1], &p[2], &p[3]];
    let idx = |i: usize, j: usize| match (i.min(j), i.max(j)) {
        (0, 0) => 4,
        (0, 1) => 5,
        (1, 1) => 6,
        (0, 2) => 7,
        (1, 2) => 8,
        _ => 9,
    };
    // R h (affine).
    let rh: Vec<Affine> = (0..3)
        .map(|i| (0..3).fold(Affine::known(0.0), |acc, k| acc.add(&h[k].scale(r[i][k]))))
        .collect();
    let h_new: Vec<Affine> = (0..3).map(|i| rh[i].add(&m.scale(t[i]))).collect();
    // R I Rᵀ.
    let mut out_i = vec![vec![Affine::known(0.0); 3]; 3];
    for (i, row) in out_i.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            let mut acc = Affine::known(0.0);
            for k in 0..3 {
                for l in 0..3 {
                    acc = acc.add(&p[idx(k, l)].scale(r[i][k] * r[j][l]));
                }
            }
            *cell = acc;
        }
    }
    // −[a]×[b]× = (a·b) I − b aᵀ for the parallel-axis terms.
    let skew_term = |a: [f64; 3], b: &[Affine], i: usize, j: usize| -> Affine {
        let mut acc = Affine::known(0.0);
        if i == j {
            for k in 0..3 {
                acc = acc.add(&b[k].scale(a[k]));
            }
        }
        acc.add(&b[i].scale(-a[j]))
    };
    let mt: Vec<Affine> = (0..3).map(|k| m.scale(t[k])).collect();
    for (i, row) in out_i.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            // −m[t]×[t]× = (t·(m t)) I − (m t) tᵀ, then the two cross terms with R h.
            let a = skew_term(t, &mt, i, j);
            let b = skew_term(t, &rh, i, j);
            let c = skew_term(t, &rh, j, i);
            *cell = cell.add(&a).add(&b).add(&c);
        }
    }
    [
        m.clone(),
        h_new[0].clone(),
        h_new[1].clone(),
        h_new[2].clone(),
        out_i[0][0].clone(),
        out_i[0][1].clone(),
        out_i[1][1].clone(),
        out_i[0][2].clone(),
        out_i[1][2].clone(),
        out_i[2][2].clone(),
    ]
}

impl JointFrames {
    pub fn new(arm: &Arm) -> JointFrames {
        let fixed = arm
            .bodies
            .iter()
            .map(|b| match b.parent {
                Some(p) => arm.bodies[p].post.compose(&b.pre),
                None => b.pre,
            })
            .collect();
        let inertia = arm
            .bodies
            .iter()
            .map(|b| transform_inertia(&b.post, &b.inertia))
            .collect();
        JointFrames { fixed, inertia }
    }
}

/// Per-body symbolic kinematic quantities.
pub(crate) struct Link {
    /// Rotation joint frame → parent joint frame (`pre · joint`).
    pub rot: M3,
    /// The constant part of `rot` (the fixed transform's rotation).
    pub pre: M3,
    /// The moving part of `rot`: rotation by qᵢ about the axis (identity for prismatic joints).
    pub joint: M3,
    /// Joint-frame origin in parent joint-frame coordinates.
    pub trans: V3,
    /// Joint axis in the joint frame (constant).
    pub axis: V3,
}

/// The motion of each joint as symbolic transforms (sin/cos atoms for revolute joints).
pub(crate) fn links(alg: &mut Alg, arm: &Arm, frames: &JointFrames) -> Vec<Link> {
    arm.bodies
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let fixed = &frames.fixed[i];
            let axis = alg.cv(b.axis);
            let pre_rot = alg.cm(fixed.rot);
            let pre_trans = alg.cv(fixed.trans);
            match b.kind {
                JointKind::Revolute => {
                    // cos(q + off), sin(q + off) expanded on the atoms.
                    let (so, co) = crate::model::snapped_sin_cos(b.offset);
                    let (s, c) = (alg.g.sin_q(i as u16), alg.g.cos_q(i as u16));
                    let (cco, sso, sco, cso) = (alg.c(co), alg.c(so), alg.c(co), alg.c(so));
                    let cc = alg.g.mul(c, cco);
                    let ss = alg.g.mul(s, sso);
                    let cos = alg.g.sub(cc, ss);
                    let sc = alg.g.mul(s, sco);
                    let cs = alg.g.mul(c, cso);
                    let sin = alg.g.add(sc, cs);
                    let rm = rodrigues(alg, b.axis, sin, cos);
                    Link {
                        rot: alg.mm(&pre_rot, &rm),
                        pre: pre_rot,
                        joint: rm,
                        trans: pre_trans,
                        axis,
                    }
                }
                JointKind::Prismatic => {
                    let q = alg.g.var(Var::Q(i as u16));
                    let off = alg.c(b.offset);
                    let d = alg.g.add(q, off);
                    let along = alg.scale(d, axis);
                    let moved = alg.mv(&pre_rot, along);
                    let identity = alg.cm([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
                    Link {
                        rot: pre_rot,
                        pre: pre_rot,
                        joint: identity,
                        trans: alg.add(pre_trans, moved),
                        axis,
                    }
                }
            }
        })
        .collect()
}

/// Rotation by the angle with sine `s` and cosine `c` about the unit axis `k`:
/// R_ij = k_i k_j + (δ_ij − k_i k_j) c + [k]×_ij s, written so constant entries fold.
fn rodrigues(alg: &mut Alg, k: [f64; 3], s: Ex, c: Ex) -> M3 {
    let skew = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let mut r = [[s; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let outer = k[i] * k[j];
            let delta = if i == j { 1.0 } else { 0.0 };
            let k0 = alg.c(outer);
            let kc = alg.c(delta - outer);
            let ks = alg.c(skew[i][j]);
            let tc = alg.g.mul(kc, c);
            let ts = alg.g.mul(ks, s);
            let t = alg.g.add(k0, tc);
            r[i][j] = alg.g.add(t, ts);
        }
    }
    r
}

/// Symbolic inertias in joint frames.
pub(crate) fn inertias(alg: &mut Alg, frames: &JointFrames) -> Vec<SymInertia> {
    frames
        .inertia
        .iter()
        .map(|p| {
            let e: Vec<Ex> = p.iter().map(|a| alg.affine(a)).collect();
            SymInertia {
                m: e[0],
                h: [e[1], e[2], e[3]],
                i: [[e[4], e[5], e[7]], [e[5], e[6], e[8]], [e[7], e[8], e[9]]],
            }
        })
        .collect()
}

/// τ = M(q) q̈ + C(q, q̇) q̇ + g-term, for symbolic q̇, q̈ and gravity vector (no friction).
/// Pass zero expressions to drop terms (e.g. q̇ = 0 and q̈ = 0 with gravity gives G(q)).
pub(crate) fn rnea(
    alg: &mut Alg,
    arm: &Arm,
    links: &[Link],
    inertia: &[SymInertia],
    qd: &[Ex],
    qdd: &[Ex],
    gravity: [f64; 3],
) -> Vec<Ex> {
    let n = arm.dof();
    let mut w = Vec::with_capacity(n);
    let mut wd = Vec::with_capacity(n);
    let mut vd = Vec::with_capacity(n);
    let base_acc = alg.cv([-gravity[0], -gravity[1], -gravity[2]]);
    let zero = alg.zero3();
    for (i, b) in arm.bodies.iter().enumerate() {
        let l = &links[i];
        let (w_p, wd_p, vd_p) = match b.parent {
            Some(p) => (w[p], wd[p], vd[p]),
            None => (zero, zero, base_acc),
        };
        // Parent acceleration carried to this origin, then into this frame.
        let a1 = alg.cross(wd_p, l.trans);
        let wp = alg.cross(w_p, l.trans);
        let a2 = alg.cross(w_p, wp);
        let acc = alg.add(vd_p, a1);
        let acc = alg.add(acc, a2);
        let mut vd_i = alg.mtv(&l.rot, acc);
        let w_in = alg.mtv(&l.rot, w_p);
        let wd_in = alg.mtv(&l.rot, wd_p);
        let (w_i, wd_i) = match b.kind {
            JointKind::Revolute => {
                let spin = alg.scale(qd[i], l.axis);
                let w_i = alg.add(w_in, spin);
                let coupling = alg.cross(w_in, spin);
                let ax = alg.scale(qdd[i], l.axis);
                let wd_i = alg.add(wd_in, coupling);
                (w_i, alg.add(wd_i, ax))
            }
            JointKind::Prismatic => {
                let slide = alg.scale(qd[i], l.axis);
                let cor = alg.cross(w_in, slide);
                let two = alg.c(2.0);
                let cor = alg.scale(two, cor);
                let ax = alg.scale(qdd[i], l.axis);
                vd_i = alg.add(vd_i, cor);
                vd_i = alg.add(vd_i, ax);
                (w_in, wd_in)
            }
        };
        w.push(w_i);
        wd.push(wd_i);
        vd.push(vd_i);
    }
    // Body forces and moments about each origin.
    let mut f = Vec::with_capacity(n);
    let mut nm = Vec::with_capacity(n);
    for i in 0..n {
        let it = &inertia[i];
        let mv = alg.scale(it.m, vd[i]);
        let wdh = alg.cross(wd[i], it.h);
        let wh = alg.cross(w[i], it.h);
        let wwh = alg.cross(w[i], wh);
        let fi = alg.add(mv, wdh);
        f.push(alg.add(fi, wwh));
        let iwd = alg.mv(&it.i, wd[i]);
        let iw = alg.mv(&it.i, w[i]);
        let wiw = alg.cross(w[i], iw);
        let hv = alg.cross(it.h, vd[i]);
        let ni = alg.add(iwd, wiw);
        nm.push(alg.add(ni, hv));
    }
    // Backward pass: children's totals into their parents, in reverse topological order.
    let mut tau = vec![alg.g.zero(); n];
    for i in (0..n).rev() {
        tau[i] = match arm.bodies[i].kind {
            JointKind::Revolute => alg.dot(links[i].axis, nm[i]),
            JointKind::Prismatic => alg.dot(links[i].axis, f[i]),
        };
        if let Some(p) = arm.bodies[i].parent {
            let fr = alg.mv(&links[i].rot, f[i]);
            let nr = alg.mv(&links[i].rot, nm[i]);
            let pf = alg.cross(links[i].trans, fr);
            f[p] = alg.add(f[p], fr);
            let np = alg.add(nm[p], nr);
            nm[p] = alg.add(np, pf);
        }
    }
    tau
}

/// `r · s · rᵀ` for a symmetric `s`: the upper triangle only, mirrored.
fn congruence(alg: &mut Alg, r: &M3, s: &M3) -> M3 {
    let rs = alg.mm(r, s);
    let mut out = *s;
    for a in 0..3 {
        for b in a..3 {
            out[a][b] = alg.dot(rs[a], r[b]);
            out[b][a] = out[a][b];
        }
    }
    out
}

/// The inertia `it` (about the joint-frame origin of body `l`, in its axes) about the parent's
/// joint-frame origin, in the parent's axes: with h̃ = R h and t the child origin,
/// h' = h̃ + m t, I' = R I Rᵀ + m((t·t)1 − t tᵀ) + 2(t·h̃)1 − h̃ tᵀ − t h̃ᵀ.
/// R = pre · joint is applied in two stages so the constant `pre` (often a signed permutation)
/// folds, and only the joint rotation costs multiplications.
pub(crate) fn inertia_to_parent(alg: &mut Alg, l: &Link, it: &SymInertia) -> SymInertia {
    let i_joint = congruence(alg, &l.joint, &it.i);
    let i_rot = congruence(alg, &l.pre, &i_joint);
    let h_joint = alg.mv(&l.joint, it.h);
    let h_rot = alg.mv(&l.pre, h_joint);
    let t = l.trans;
    let mt = alg.scale(it.m, t);
    let h = alg.add(h_rot, mt);
    // m (t·t) + 2 (t·h̃) = t·(m t + 2 h̃) = t·(h' + h̃): one dot product for the diagonal shift.
    let hh = alg.add(h, h_rot);
    let diag = alg.dot(t, hh);
    let mut i = i_rot;
    for a in 0..3 {
        for b in a..3 {
            // m t_a t_b + h̃_a t_b + t_a h̃_b = t_a (m t_b + h̃_b) + h̃_a t_b = t_a h'_b + h̃_a t_b.
            let x = alg.g.mul(t[a], h[b]);
            let y = alg.g.mul(h_rot[a], t[b]);
            let off = alg.g.add(x, y);
            let mut e = alg.g.sub(i[a][b], off);
            if a == b {
                e = alg.g.add(e, diag);
            }
            i[a][b] = e;
            i[b][a] = e;
        }
    }
    SymInertia { m: it.m, h, i }
}

/// The mass matrix by the composite-rigid-body algorithm (Featherstone, RBDA §6.2), row-major.
///
/// Composite inertias are accumulated tip to base as shared expressions; column j is the force
/// Ic_j S_j carried down to the base, projected on each ancestor's axis. This costs O(n²) short
/// vector steps, where ∂τ/∂q̈ of the RNEA re-propagates a unit acceleration outwards and its
/// forces back for every column. Only the upper triangle is built; the lower one is the same
/// expressions.
pub(crate) fn crba(alg: &mut Alg, arm: &Arm, links: &[Link], inertia: &[SymInertia]) -> Vec<Ex> {
    let n = arm.dof();
    let mut ic: Vec<SymInertia> = inertia.to_vec();
    for i in (0..n).rev() {
        if let Some(p) = arm.bodies[i].parent {
            let moved = inertia_to_parent(alg, &links[i], &ic[i]);
            let acc = &mut ic[p];
            let m = alg.g.add(acc.m, moved.m);
            let h = alg.add(acc.h, moved.h);
            let mut inert = acc.i;
            for (a, row) in inert.iter_mut().enumerate() {
                for (b, e) in row.iter_mut().enumerate() {
                    *e = alg.g.add(*e, moved.i[a][b]);
                }
            }
            *acc = SymInertia { m, h, i: inert };
        }
    }
    let project = |alg: &mut Alg, i: usize, f: V3, nm: V3| match arm.bodies[i].kind {
        JointKind::Revolute => alg.dot(links[i].axis, nm),
        JointKind::Prismatic => alg.dot(links[i].axis, f),
    };
    let mut m = vec![alg.g.zero(); n * n];
    for j in 0..n {
        let c = &ic[j];
        let k = links[j].axis;
        // Spatial force of unit joint-j motion on the composite body: (n, f) = (I ω + h × v,
        // m v + ω × h).
        let (mut f, mut nm) = match arm.bodies[j].kind {
            JointKind::Revolute => (alg.cross(k, c.h), alg.mv(&c.i, k)),
            JointKind::Prismatic => (alg.scale(c.m, k), alg.cross(c.h, k)),
        };
        m[j * n + j] = project(alg, j, f, nm);
        let mut i = j;
        while let Some(p) = arm.bodies[i].parent {
            let l = &links[i];
            let fj = alg.mv(&l.joint, f);
            let fr = alg.mv(&l.pre, fj);
            let nj = alg.mv(&l.joint, nm);
            let nr = alg.mv(&l.pre, nj);
            let tf = alg.cross(l.trans, fr);
            f = fr;
            nm = alg.add(nr, tf);
            i = p;
            let e = project(alg, i, f, nm);
            m[i * n + j] = e;
            m[j * n + i] = e;
        }
    }
    m
}

/// Base-frame pose of each joint frame: (rotation, origin).
pub(crate) fn forward_kinematics(alg: &mut Alg, arm: &Arm, links: &[Link]) -> Vec<(M3, V3)> {
    let mut out: Vec<(M3, V3)> = Vec::with_capacity(arm.dof());
    for (i, b) in arm.bodies.iter().enumerate() {
        let l = &links[i];
        let pose = match b.parent {
            Some(p) => {
                let (rp, tp) = out[p];
                let r = alg.mm(&rp, &l.rot);
                let t = alg.mv(&rp, l.trans);
                (r, alg.add(tp, t))
            }
            None => (l.rot, l.trans),
        };
        out.push(pose);
    }
    out
}
