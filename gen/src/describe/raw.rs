//! The format-independent description both front ends (TOML, URDF) produce, the per-value checks
//! they share, and the builder that turns it into a validated [`model::Arm`].
//!
//! Front ends check what they can see locally (types, finiteness, signs, ranges, inertia tensors);
//! [`build`] checks what needs the whole arm (names, parents, loops, sizes, actuators, region),
//! merges fixed joints and numbers the uncertain parameters.

use std::cell::RefCell;
use std::collections::HashMap;

use crate::diag::Diagnostic;
use crate::model::{
    self, Affine, Arm, Body, Elasticity, InertialParams, JointKind, Motor, Param, ParamKind, Pose,
    Region, TrajectoryBounds, Warning, WarningKind, INERTIAL_NAMES,
};

use super::{MAX_DOF, MAX_LINKS};

/// Byte range in the source text.
pub(crate) type Span = (usize, usize);

/// The file being read: for building diagnostics, and the warnings collected so far.
#[derive(Clone, Copy)]
pub(crate) struct Ctx<'a> {
    pub file: &'a str,
    pub src: &'a str,
    pub warnings: &'a RefCell<Vec<Warning>>,
    /// A second file read together with the first (a TOML overlay of a URDF): spans at or after
    /// its `base` are offsets into it, shifted by `base`, so one span type locates both files.
    pub second: Option<SecondFile<'a>>,
}

/// The second file of a [`Ctx`].
#[derive(Clone, Copy)]
pub(crate) struct SecondFile<'a> {
    pub file: &'a str,
    pub src: &'a str,
    /// Spans `≥ base` belong to this file; `base` exceeds the first file's length.
    pub base: usize,
}

impl Ctx<'_> {
    pub fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        match self.second {
            Some(s) if span.0 >= s.base => Diagnostic::at(
                s.file,
                s.src,
                (span.0 - s.base, span.1.saturating_sub(s.base)),
                message,
            ),
            _ => Diagnostic::at(self.file, self.src, span, message),
        }
    }

    /// The 1-based line of `span` in whichever file it belongs to.
    pub fn line(&self, span: Span) -> usize {
        self.err(span, "").location.map_or(1, |l| l.line)
    }

    /// Records a located warning (kept in [`Arm::warnings`]).
    pub fn warn(
        &self,
        kind: WarningKind,
        span: Span,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        self.warnings.borrow_mut().push(Warning {
            kind,
            diagnostic: self.err(span, message).help(help),
        });
    }
}

/// A number that is either known (`range == None`) or uncertain with `[min, max]`.
#[derive(Clone, Debug)]
pub(crate) struct Uq {
    pub nominal: f64,
    pub range: Option<(f64, f64)>,
    /// The whole value.
    pub span: Span,
}

/// One of the ten standard parameters declared as an independent uncertain parameter.
#[derive(Clone, Debug)]
pub(crate) struct StdUq {
    /// Index into [`INERTIAL_NAMES`].
    pub which: usize,
    /// `None`: the value computed from mass, CoM and inertia.
    pub nominal: Option<f64>,
    pub min: f64,
    pub max: f64,
    /// Key (TOML) or element (URDF).
    pub span: Span,
    pub nominal_span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RawKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl RawKind {
    pub fn joint_kind(self) -> Option<JointKind> {
        match self {
            RawKind::Revolute | RawKind::Continuous => Some(JointKind::Revolute),
            RawKind::Prismatic => Some(JointKind::Prismatic),
            RawKind::Fixed => None,
        }
    }
}

/// Mass, CoM and inertia of one link, in the link frame.
#[derive(Clone, Debug)]
pub(crate) struct RawInertial {
    pub mass: Uq,
    /// Centre of mass in the link frame, m.
    pub com: [f64; 3],
    /// Inertia tensor about the CoM in link axes (already checked); `None` = point mass.
    pub inertia_c: Option<[[f64; 3]; 3]>,
    /// Independent uncertain standard parameters.
    pub uncertain: Vec<StdUq>,
}

/// One link and the joint that moves it.
#[derive(Clone, Debug)]
pub(crate) struct RawLink {
    pub name: String,
    pub name_span: Span,
    pub joint_name: String,
    pub joint_span: Span,
    pub kind: RawKind,
    /// Parent link name and where it was written; `None` = the base.
    pub parent: Option<(String, Span)>,
    /// For fixed joints `pre` is the whole fixed transform and `post` the identity.
    pub pre: Pose,
    pub axis: [f64; 3],
    pub post: Pose,
    pub offset: f64,
    pub limits: Option<[f64; 2]>,
    pub velocity: Option<f64>,
    pub effort: Option<f64>,
    /// `None`: massless (a URDF link without `<inertial>`).
    pub inertial: Option<RawInertial>,
    pub viscous: Option<Uq>,
    pub coulomb: Option<Uq>,
    /// Reflected rotor inertia J_m·G², kg·m² (kg for prismatic).
    pub armature: Option<Uq>,
    pub motor: Option<(Motor, Span)>,
    pub elasticity: Option<(Elasticity, Span)>,
    /// A point-mass payload carried by this link (an overlay's `[payload]`).
    pub payload: Option<RawPayload>,
    /// The link as a whole (`[[link]]` header, `<link>` / `<joint>` element).
    pub span: Span,
}

/// A point mass of uncertain mass and position carried by a link, in the link frame.
#[derive(Clone, Debug)]
pub(crate) struct RawPayload {
    /// Mass range `[min, max]`, kg, 0 ≤ min ≤ max, max > 0 (min = max: known).
    pub mass: [f64; 2],
    /// Centre-of-mass box in the link frame, `[min, max]` per axis, m (min = max: known).
    pub com: [[f64; 2]; 3],
    /// Nominal mass, kg, and centre of mass, m, inside the ranges.
    pub nominal_mass: f64,
    pub nominal_com: [f64; 3],
    /// The `[payload]` table.
    pub span: Span,
}

/// A per-joint setting of the region: one value for all joints, a list in joint order, or by name.
#[derive(Clone, Debug)]
pub(crate) enum PerJoint<T> {
    All(T),
    List(Vec<(T, Span)>),
    ByName(Vec<(String, Span, T)>),
}

#[derive(Clone, Debug)]
pub(crate) struct Spec<T> {
    pub value: PerJoint<T>,
    /// The whole setting, and how the user spelled it (e.g. "`[region] q`").
    pub span: Span,
    pub label: String,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct RawRegion {
    pub q: Option<Spec<[f64; 2]>>,
    pub qd: Option<Spec<f64>>,
    pub traj_q: Option<Spec<[f64; 2]>>,
    pub traj_qd: Option<Spec<f64>>,
    pub traj_qdd: Option<Spec<f64>>,
}

#[derive(Clone, Debug)]
pub(crate) struct RawArm {
    pub name: String,
    pub description: String,
    pub gravity: [f64; 3],
    /// `control_period`, s, checked ([`check_period`]).
    pub control_period: Option<f64>,
    /// `control_velocity`, `control_delay` ([`check_velocity`], [`check_delay`]).
    pub sampling: crate::model::Sampling,
    pub links: Vec<RawLink>,
    pub region: RawRegion,
    /// Where to point "no moving joint" and similar whole-arm errors.
    pub span: Span,
}

// ------------------------------------------------------------------------------------------------
// Shared per-value checks.

/// `control_period` itself, or a diagnostic at `span` with the fix.
pub(crate) fn check_period(ctx: &Ctx, t: f64, span: Span) -> Result<f64, Diagnostic> {
    use crate::model::{MAX_CONTROL_PERIOD as MAX_PERIOD, MIN_CONTROL_PERIOD as MIN_PERIOD};
    if (MIN_PERIOD..=MAX_PERIOD).contains(&t) {
        return Ok(t);
    }
    Err(ctx
        .err(
            span,
            format!("`control_period` is {t:e} s: it must be between {MIN_PERIOD:e} and {MAX_PERIOD} s"),
        )
        .help("give the controller's sample period in seconds, e.g. `control_period = 0.001` for 1 kHz"))
}

/// `control_velocity` itself, or a diagnostic at `span` with the fix.
pub(crate) fn check_velocity(
    ctx: &Ctx,
    s: &str,
    span: Span,
) -> Result<crate::model::Velocity, Diagnostic> {
    s.parse().map_err(|_| {
        ctx.err(span, format!("`control_velocity` is `{s}`: it is `measured` or `difference`"))
            .help("write `control_velocity = \"measured\"` (q̇ measured) or `\"difference\"` (the backward difference of the sampled q)")
    })
}

/// `control_delay` itself (0 or 1 control periods), or a diagnostic at `span` with the fix.
pub(crate) fn check_delay(ctx: &Ctx, d: f64, span: Span) -> Result<bool, Diagnostic> {
    if d == 0.0 || d == 1.0 {
        return Ok(d == 1.0);
    }
    Err(ctx
        .err(span, format!("`control_delay` is {d}: armgen models a delay of 0 or 1 control periods"))
        .help("write `control_delay = 1` for a one-period computation delay, `0` (the default) for none"))
}

/// The largest magnitude a quantity may have in a description (see [`MAX_MAGNITUDE`] and the
/// other limits in `describe`): beyond it the products the derivation forms (m·c², sums over a
/// chain) could overflow to ±∞ and give NaN. Every number read is checked against
/// [`Limit::ANY`]; lengths, masses and gravity have tighter, physical limits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limit {
    pub max: f64,
    /// E.g. "a length"; in messages.
    pub quantity: &'static str,
    /// SI unit, e.g. "m"; empty for any number.
    pub unit: &'static str,
}

impl Limit {
    pub const ANY: Limit = Limit {
        max: super::MAX_MAGNITUDE,
        quantity: "a number",
        unit: "",
    };
    pub const LENGTH: Limit = Limit {
        max: super::MAX_LENGTH,
        quantity: "a length",
        unit: " m",
    };
    pub const MASS: Limit = Limit {
        max: super::MAX_MASS,
        quantity: "a mass",
        unit: " kg",
    };
    pub const GRAVITY: Limit = Limit {
        max: super::MAX_GRAVITY,
        quantity: "a gravity component",
        unit: " m/s²",
    };

    /// `x` itself, or a diagnostic at `span` naming `what`, the limit and the fix.
    pub fn check(self, ctx: &Ctx, x: f64, span: Span, what: &str) -> Result<f64, Diagnostic> {
        if x.abs() <= self.max {
            return Ok(x);
        }
        Err(ctx
            .err(
                span,
                format!(
                    "{what} is too large ({x:e}): {} may be at most {:e}{} in magnitude",
                    self.quantity, self.max, self.unit
                ),
            )
            .help(format!(
                "check the value and its unit (SI{}); larger magnitudes would overflow the \
                 dynamics (see the limits in docs/description-format.md)",
                if self.unit.is_empty() {
                    String::new()
                } else {
                    format!(":{}", self.unit)
                }
            )))
    }

    /// Checks the nominal value and the range of an uncertain quantity.
    pub fn check_uq(
        self,
        ctx: &Ctx,
        uq: &Uq,
        spans: [Span; 3],
        what: &str,
    ) -> Result<(), Diagnostic> {
        self.check(ctx, uq.nominal, spans[0], what)?;
        if let Some((min, max)) = uq.range {
            self.check(ctx, min, spans[1], &format!("the `min` of {what}"))?;
            self.check(ctx, max, spans[2], &format!("the `max` of {what}"))?;
        }
        Ok(())
    }
}

/// Checks an uncertain/known quantity: finite (by the front end), sign, and range.
/// `what` is e.g. "mass of link `elbow`"; `strict` requires > 0 (mass), else ≥ 0 (friction).
pub(crate) fn check_uq(
    ctx: &Ctx,
    uq: &Uq,
    what: &str,
    strict: bool,
    spans: [Span; 3],
) -> Result<(), Diagnostic> {
    let unit_hint = if strict {
        "a positive value"
    } else {
        "a value ≥ 0"
    };
    let bad = |v: f64| if strict { v <= 0.0 } else { v < 0.0 };
    if bad(uq.nominal) {
        let word = if uq.nominal == 0.0 {
            "zero"
        } else {
            "negative"
        };
        return Err(ctx
            .err(spans[0], format!("the {what} is {word} ({})", uq.nominal))
            .help(format!("write {unit_hint} in SI units")));
    }
    if let Some((min, max)) = uq.range {
        if min > max {
            return Err(ctx
                .err(spans[1], format!("the range of the {what} is empty: `min` = {min} is greater than `max` = {max}"))
                .help("write `min` ≤ `nominal` ≤ `max`"));
        }
        if bad(min) {
            return Err(ctx
                .err(
                    spans[1],
                    format!("the range of the {what} reaches {min}, which is not physical"),
                )
                .help(format!("the whole range must be {unit_hint}; raise `min`")));
        }
        if uq.nominal < min || uq.nominal > max {
            return Err(ctx
                .err(
                    spans[0],
                    format!(
                        "the nominal {what} ({}) is outside its range [{min}, {max}]",
                        uq.nominal
                    ),
                )
                .help("write `min` ≤ `nominal` ≤ `max`"));
        }
    }
    Ok(())
}

/// Checks a link mass: the nominal value ≥ 0 (0 is a massless frame: a tool flange, a sensor or
/// camera frame), an uncertain range strictly positive. Negative masses are refused.
pub(crate) fn check_mass(
    ctx: &Ctx,
    uq: &Uq,
    what: &str,
    spans: [Span; 3],
) -> Result<(), Diagnostic> {
    if uq.nominal < 0.0 {
        return Err(ctx
            .err(spans[0], format!("the {what} is negative ({})", uq.nominal))
            .help("write a mass ≥ 0 in kg (0 for a massless frame)"));
    }
    check_uq(ctx, uq, what, uq.range.is_some(), spans)
}

/// Negative principal moments down to this fraction of the trace are rounding (a tensor written
/// with a few digits, or computed from a CAD model) and load with a warning; below it the tensor
/// is refused.
pub(crate) const NEGATIVE_MOMENT_TOLERANCE: f64 = 1e-9;

/// Checks an inertia tensor about the CoM. All zeros means a point mass (`None`).
///
/// Refused: a principal moment below −[`NEGATIVE_MOMENT_TOLERANCE`]·trace (not positive
/// semidefinite). Loaded with a located warning: a slightly negative principal moment (rounding),
/// and a violation of the triangle inequality I1 + I2 ≥ I3 beyond a relative 1e-6 of the trace
/// (the message says by how much). Zero principal moments (rods, discs) are physical limits and
/// load silently.
pub(crate) fn check_inertia(
    ctx: &Ctx,
    link: &str,
    inertia: [[f64; 3]; 3],
    span: Span,
) -> Result<Option<[[f64; 3]; 3]>, Diagnostic> {
    if inertia.iter().flatten().all(|&v| v == 0.0) {
        return Ok(None);
    }
    let m = nalgebra::Matrix3::from_fn(|i, j| inertia[i][j]);
    let mut e: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    let trace = e.iter().map(|v| v.abs()).sum::<f64>();
    let g = |v: f64| format!("{v:.5e}").parse::<f64>().unwrap_or(v);
    let fmt = |e: &[f64]| format!("{}, {}, {}", g(e[0]), g(e[1]), g(e[2]));
    if e[0] < -NEGATIVE_MOMENT_TOLERANCE * trace {
        return Err(ctx
            .err(span, format!("the inertia of link `{link}` is not positive definite (principal moments {})", fmt(&e)))
            .help(
                "the inertia about the centre of mass needs three non-negative principal moments; check the signs of \
                 `ixy`, `ixz`, `iyz` (they are tensor entries, −∫xy dm, as in URDF), or use `inertia = \"point\"`",
            ));
    }
    if e[0] < 0.0 {
        ctx.warn(
            WarningKind::InconsistentInertia,
            span,
            format!(
                "the inertia of link `{link}` has a negative principal moment {} kg·m² (principal moments {}); \
                 it is within rounding ({NEGATIVE_MOMENT_TOLERANCE:e} of the trace) and is kept as written",
                g(e[0]),
                fmt(&e)
            ),
            "a rigid body's principal moments are ≥ 0; round the tensor to a consistent one if this is not intended",
        );
    }
    let deficit = e[2] - (e[0] + e[1]);
    if deficit > 1e-6 * trace {
        ctx.warn(
            WarningKind::InconsistentInertia,
            span,
            format!(
                "the inertia of link `{link}` violates the triangle inequality: principal moments {} have \
                 I1 + I2 < I3 by {} kg·m² ({}% of I3); it is kept as written",
                fmt(&e),
                g(deficit),
                g(100.0 * deficit / e[2])
            ),
            "no rigid body has one principal moment larger than the sum of the other two; the dynamics are \
             computed with the tensor as given, but identification and physical-consistency arguments do not \
             hold for it; `--strict` refuses it",
        );
    }
    Ok(Some(inertia))
}

/// Checks a per-field positive (or non-negative) number.
pub(crate) fn check_sign(
    ctx: &Ctx,
    v: f64,
    span: Span,
    what: &str,
    strict: bool,
) -> Result<(), Diagnostic> {
    if (strict && v <= 0.0) || v < 0.0 {
        let need = if strict { "> 0" } else { "≥ 0" };
        return Err(ctx
            .err(span, format!("`{what}` must be {need}, found {v}"))
            .help(format!("write a value {need} in SI units")));
    }
    Ok(())
}

/// The closest of `candidates` to `name`, if reasonably close.
pub(crate) fn closest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = levenshtein(&name.to_lowercase(), &c.to_lowercase());
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    let (d, c) = best?;
    (d <= (name.chars().count().max(c.chars().count()) / 3).max(2)).then_some(c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// "did you mean `x`?" or a list of what exists.
pub(crate) fn suggest(name: &str, candidates: &[&str], what: &str) -> String {
    match closest(name, candidates.iter().copied()) {
        Some(c) => format!("did you mean `{c}`?"),
        None if candidates.is_empty() => format!("there are no {what}s"),
        None => {
            let list: Vec<String> = candidates
                .iter()
                .take(12)
                .map(|c| format!("`{c}`"))
                .collect();
            let more = if candidates.len() > 12 { ", …" } else { "" };
            format!("the {what}s are {}{more}", list.join(", "))
        }
    }
}

// ------------------------------------------------------------------------------------------------
// Kinematic building blocks.

pub(crate) fn translation_z(d: f64) -> Pose {
    Pose::translation(0.0, 0.0, d)
}

pub(crate) fn translation_x(a: f64) -> Pose {
    Pose::translation(a, 0.0, 0.0)
}

// ------------------------------------------------------------------------------------------------
// Inertial parameters.

/// Tensor entry (row, col) of each of the six inertia parameters, in [`INERTIAL_NAMES`] order 4..10.
const TENSOR_INDEX: [(usize, usize); 6] = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];

fn tensor_param(i: usize, j: usize) -> usize {
    4 + TENSOR_INDEX
        .iter()
        .position(|&(a, b)| (a, b) == (i.min(j), i.max(j)))
        .expect("3×3 index")
}

/// The ten parameters about the link-frame origin for mass `m` (known or θ), CoM `c`, CoM inertia `ic`:
/// m, h = m c, I_o = I_c + m (‖c‖² 1 − c cᵀ).
fn standard_params(mass: &Affine, c: [f64; 3], ic: [[f64; 3]; 3]) -> InertialParams {
    let c2 = c.iter().map(|v| v * v).sum::<f64>();
    let mut p: InertialParams = Default::default();
    p[0] = mass.clone();
    for k in 0..3 {
        p[1 + k] = mass.scale(c[k]);
    }
    for (n, &(i, j)) in TENSOR_INDEX.iter().enumerate() {
        let s = if i == j {
            c2 - c[i] * c[j]
        } else {
            -c[i] * c[j]
        };
        p[4 + n] = Affine::known(ic[i][j]).add(&mass.scale(s));
    }
    p
}

/// Expresses a body's ten parameters in another frame: `pose` maps the body frame into the new
/// frame. m' = m, h' = R h + m p, I' = R I Rᵀ + m(‖p‖² 1 − p pᵀ) + 2 (pᵀ R h) 1 − p (R h)ᵀ − (R h) pᵀ.
pub(crate) fn transform_params(params: &InertialParams, pose: &Pose) -> InertialParams {
    let r = pose.rot;
    let p = pose.trans;
    let m = &params[0];
    let h = [&params[1], &params[2], &params[3]];
    let tensor = |i: usize, j: usize| &params[tensor_param(i, j)];
    // R h
    let rh: Vec<Affine> = (0..3)
        .map(|i| (0..3).fold(Affine::known(0.0), |acc, k| acc.add(&h[k].scale(r[i][k]))))
        .collect();
    let p2 = p.iter().map(|v| v * v).sum::<f64>();
    let ph = (0..3).fold(Affine::known(0.0), |acc, k| acc.add(&rh[k].scale(p[k])));
    let mut out: InertialParams = Default::default();
    out[0] = m.clone();
    for i in 0..3 {
        out[1 + i] = rh[i].add(&m.scale(p[i]));
    }
    for (n, &(i, j)) in TENSOR_INDEX.iter().enumerate() {
        // (R I Rᵀ)_ij = Σ_kl R_ik I_kl R_jl
        let mut v = Affine::known(0.0);
        for k in 0..3 {
            for l in 0..3 {
                let coeff = r[i][k] * r[j][l];
                if coeff != 0.0 {
                    v = v.add(&tensor(k, l).scale(coeff));
                }
            }
        }
        let delta = if i == j { 1.0 } else { 0.0 };
        v = v.add(&m.scale(delta * p2 - p[i] * p[j]));
        v = v.add(&ph.scale(2.0 * delta));
        v = v.add(&rh[j].scale(-p[i]));
        v = v.add(&rh[i].scale(-p[j]));
        out[4 + n] = v;
    }
    for a in out.iter_mut() {
        a.coeffs.retain(|_, c| *c != 0.0);
    }
    out
}

/// The ten standard parameters of a point mass `m` at `c` (link frame), in [`INERTIAL_NAMES`]
/// order: m, m·c, m(‖c‖² 1 − c cᵀ) (kg, kg·m, kg·m²).
pub(crate) fn point_mass(m: f64, c: [f64; 3]) -> [f64; 10] {
    let [x, y, z] = c;
    [
        m,
        m * x,
        m * y,
        m * z,
        m * (y * y + z * z),
        -m * x * y,
        m * (x * x + z * z),
        -m * x * z,
        -m * y * z,
        m * (x * x + y * y),
    ]
}

/// The payload's ten standard parameters in its link's frame, pushing its uncertain parameters.
///
/// A known centre of mass makes the parameters `m · point_mass(1, c)`: one parameter (the mass,
/// if uncertain), exact. A box of centres makes each of the ten standard parameters its own
/// parameter, ranging over the smallest interval that holds its value for every mass and centre
/// in the ranges: the point masses are inside that box of θ, so bounds over it hold for every one
/// of them (they also cover some non-physical combinations; the price of staying affine in θ).
fn payload_params(
    pl: &RawPayload,
    body: usize,
    prefix: &str,
    params: &mut Vec<Param>,
) -> InertialParams {
    let mut push = |which: usize, nominal: f64, min: f64, max: f64| -> Affine {
        params.push(Param {
            name: format!("{prefix}_{}", INERTIAL_NAMES[which]),
            kind: ParamKind::Payload { body, which },
            nominal,
            min,
            max,
        });
        Affine::param(params.len() - 1, 1.0)
    };
    let [m0, m1] = pl.mass;
    if pl.com.iter().all(|[lo, hi]| lo == hi) {
        let c = [pl.com[0][0], pl.com[1][0], pl.com[2][0]];
        let mass = if m0 == m1 {
            Affine::known(m0)
        } else {
            push(0, pl.nominal_mass, m0, m1)
        };
        return standard_params(&mass, c, [[0.0; 3]; 3]);
    }
    let nominal = point_mass(pl.nominal_mass, pl.nominal_com);
    // Every entry but the diagonal moments is multilinear in (m, c_x, c_y, c_z): its extremes over
    // the box are at corners. The diagonal moments m(c_j² + c_k²) (m ≥ 0) take their extremes at
    // the smallest and largest squares of each interval, which need not be corners.
    let mut lo = [f64::INFINITY; 10];
    let mut hi = [f64::NEG_INFINITY; 10];
    for corner in 0..16 {
        let m = pl.mass[corner & 1];
        let c = [
            pl.com[0][(corner >> 1) & 1],
            pl.com[1][(corner >> 2) & 1],
            pl.com[2][(corner >> 3) & 1],
        ];
        for (k, v) in point_mass(m, c).into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    let sq = |[a, b]: [f64; 2]| -> [f64; 2] {
        let min = if a <= 0.0 && b >= 0.0 {
            0.0
        } else {
            (a * a).min(b * b)
        };
        [min, (a * a).max(b * b)]
    };
    let s = pl.com.map(sq);
    for (k, (j, l)) in [(4, (1, 2)), (6, (0, 2)), (9, (0, 1))] {
        lo[k] = m0 * (s[j][0] + s[l][0]);
        hi[k] = m1 * (s[j][1] + s[l][1]);
    }
    let mut out: InertialParams = Default::default();
    for k in 0..10 {
        out[k] = if lo[k] == hi[k] {
            Affine::known(lo[k])
        } else {
            push(k, nominal[k].clamp(lo[k], hi[k]), lo[k], hi[k])
        };
    }
    out
}

fn zero_params() -> InertialParams {
    Default::default()
}

fn add_params(a: &InertialParams, b: &InertialParams) -> InertialParams {
    let mut out = a.clone();
    for (o, x) in out.iter_mut().zip(b) {
        *o = o.add(x);
    }
    out
}

// ------------------------------------------------------------------------------------------------
// The builder.

/// Turns a raw description into a validated arm.
pub(crate) fn build(ctx: &Ctx, raw: RawArm, source_label: &str) -> Result<Arm, Diagnostic> {
    let links = &raw.links;
    check_size(ctx, links)?;

    // Names: unique, and unique as identifiers.
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    let mut by_ident: HashMap<String, usize> = HashMap::new();
    for (i, l) in links.iter().enumerate() {
        if let Some(&first) = by_name.get(l.name.as_str()) {
            let at = model_line(ctx, links[first].name_span);
            return Err(ctx
                .err(l.name_span, format!("duplicate link name `{}`", l.name))
                .help(format!(
                    "the first link named `{}` is at line {at}; give every link its own name",
                    l.name
                )));
        }
        by_name.insert(&l.name, i);
        let id = model::ident(&l.name);
        if let Some(&first) = by_ident.get(&id) {
            return Err(ctx
                .err(
                    l.name_span,
                    format!(
                        "link names `{}` and `{}` both become the identifier `{id}`",
                        links[first].name, l.name
                    ),
                )
                .help("rename one of them so that they differ in letters or digits"));
        }
        by_ident.insert(id, i);
    }
    let mut joints: HashMap<&str, usize> = HashMap::new();
    let mut joint_idents: HashMap<String, usize> = HashMap::new();
    for (i, l) in links.iter().enumerate() {
        if let Some(&first) = joints.get(l.joint_name.as_str()) {
            let at = model_line(ctx, links[first].joint_span);
            return Err(ctx
                .err(l.joint_span, format!("duplicate joint name `{}`", l.joint_name))
                .help(format!(
                    "the first joint named `{}` (moving link `{}`) is at line {at}; give every joint its own name",
                    l.joint_name, links[first].name
                )));
        }
        joints.insert(&l.joint_name, i);
        let id = model::ident(&l.joint_name);
        if let Some(&first) = joint_idents.get(&id) {
            return Err(ctx
                .err(
                    l.joint_span,
                    format!(
                        "joint names `{}` and `{}` both become the identifier `{id}`",
                        links[first].joint_name, l.joint_name
                    ),
                )
                .help("rename one of them so that they differ in letters or digits"));
        }
        joint_idents.insert(id, i);
    }

    // Parents.
    let mut parent: Vec<Option<usize>> = Vec::with_capacity(links.len());
    for l in links {
        match &l.parent {
            None => parent.push(None),
            Some((p, span)) => match by_name.get(p.as_str()) {
                Some(&j) => parent.push(Some(j)),
                None => {
                    let names: Vec<&str> = links.iter().map(|l| l.name.as_str()).collect();
                    return Err(ctx
                        .err(
                            *span,
                            format!("link `{}` names a parent `{p}` that does not exist", l.name),
                        )
                        .help(suggest(p, &names, "link")));
                }
            },
        }
    }
    let order = topological_order(ctx, links, &parent)?;

    let dof = links.iter().filter(|l| l.kind != RawKind::Fixed).count();
    if dof == 0 {
        return Err(ctx
            .err(raw.span, "the arm has no moving joint")
            .help("give at least one link a `revolute`, `continuous` or `prismatic` joint"));
    }

    // Frames: body_of[i] = moving body that link i belongs to (None = base); to_body[i] maps
    // link i's frame into that body's frame.
    let mut body_of: Vec<Option<usize>> = vec![None; links.len()];
    let mut to_body: Vec<Pose> = vec![Pose::IDENTITY; links.len()];
    let mut bodies: Vec<Body> = Vec::with_capacity(dof);
    let mut params: Vec<Param> = Vec::new();
    let mut merged: Vec<InertialParams> = Vec::with_capacity(dof);
    let mut motors: Vec<Option<(Motor, Span)>> = Vec::new();
    let mut elastic: Vec<Option<(Elasticity, Span)>> = Vec::new();
    let mut body_link: Vec<usize> = Vec::new();

    for &i in &order {
        let l = &links[i];
        let (pbody, ppose) = match parent[i] {
            None => (None, Pose::IDENTITY),
            Some(p) => (body_of[p], to_body[p]),
        };
        let this_body = match l.kind.joint_kind() {
            Some(kind) => {
                let b = bodies.len();
                bodies.push(Body {
                    name: l.name.clone(),
                    joint_name: l.joint_name.clone(),
                    parent: pbody,
                    kind,
                    pre: ppose.compose(&l.pre),
                    axis: l.axis,
                    post: l.post,
                    offset: l.offset,
                    inertia: zero_params(),
                    viscous: Affine::known(0.0),
                    coulomb: Affine::known(0.0),
                    armature: Affine::known(0.0),
                    limits: l.limits,
                    speed_limit: l.velocity,
                    effort_limit: l.effort,
                });
                merged.push(zero_params());
                motors.push(l.motor.clone());
                elastic.push(l.elasticity.clone());
                body_link.push(i);
                body_of[i] = Some(b);
                to_body[i] = Pose::IDENTITY;
                Some(b)
            }
            None => {
                for (what, uq) in [
                    ("`viscous` friction", &l.viscous),
                    ("`coulomb` friction", &l.coulomb),
                    ("an `armature`", &l.armature),
                ] {
                    if let Some(uq) = uq {
                        return Err(ctx
                            .err(
                                uq.span,
                                format!(
                                    "link `{}` has a fixed joint, which cannot have {what}",
                                    l.name
                                ),
                            )
                            .help("remove it, or make the joint `revolute` or `prismatic`"));
                    }
                }
                if let Some((_, s)) = &l.motor {
                    return Err(ctx
                        .err(
                            *s,
                            format!(
                                "link `{}` has a fixed joint, which cannot have a `motor`",
                                l.name
                            ),
                        )
                        .help("put the motor on a moving joint"));
                }
                if let Some((_, s)) = &l.elasticity {
                    return Err(ctx
                        .err(
                            *s,
                            format!(
                                "link `{}` has a fixed joint, which cannot have `elasticity`",
                                l.name
                            ),
                        )
                        .help("put the elasticity on a moving joint"));
                }
                body_of[i] = pbody;
                to_body[i] = ppose.compose(&l.pre);
                pbody
            }
        };

        // Inertial parameters of this link, in its own frame.
        if let Some(inertial) = &l.inertial {
            if inertial.mass.nominal == 0.0
                && inertial.mass.range.is_none()
                && inertial.inertia_c.is_some()
            {
                {
                    ctx.warn(
                        WarningKind::MasslessInertia,
                        inertial.mass.span,
                        format!(
                            "link `{}` has mass 0 but a non-zero rotational inertia; the inertia is kept as written",
                            l.name
                        ),
                        "a massless frame usually has a zero inertia too; write all zeros (or remove the \
                         inertial) if the link is only a frame",
                    );
                }
            }
            let lid = model::ident(&l.name);
            let has_uncertain = inertial.mass.range.is_some() || !inertial.uncertain.is_empty();
            if this_body.is_none() && has_uncertain {
                return Err(ctx
                    .err(
                        inertial.uncertain.first().map_or(inertial.mass.span, |u| u.span),
                        format!(
                            "link `{}` is fixed to the base, so its uncertain parameters cannot affect the dynamics",
                            l.name
                        ),
                    )
                    .help("make its inertial parameters known (plain numbers), or attach it to a moving link"));
            }
            let mass = match inertial.mass.range {
                None => Affine::known(inertial.mass.nominal),
                Some((min, max)) => {
                    params.push(Param {
                        name: format!("{lid}_m"),
                        kind: ParamKind::Mass {
                            body: this_body.unwrap_or(0),
                        },
                        nominal: inertial.mass.nominal,
                        min,
                        max,
                    });
                    Affine::param(params.len() - 1, 1.0)
                }
            };
            let ic = inertial.inertia_c.unwrap_or([[0.0; 3]; 3]);
            let mut p = standard_params(&mass, inertial.com, ic);
            let mut uncertain = inertial.uncertain.clone();
            uncertain.sort_by_key(|u| u.which);
            for u in &uncertain {
                let computed = p[u.which].constant;
                let nominal = u.nominal.unwrap_or(computed);
                let what = format!("`{}` of link `{}`", INERTIAL_NAMES[u.which], l.name);
                if u.min > u.max {
                    return Err(ctx
                        .err(
                            u.span,
                            format!(
                                "the range of {what} is empty: `min` = {} > `max` = {}",
                                u.min, u.max
                            ),
                        )
                        .help("write `min` ≤ `nominal` ≤ `max`"));
                }
                if nominal < u.min || nominal > u.max {
                    let origin = if u.nominal.is_some() {
                        "nominal"
                    } else {
                        "value computed from mass, com and inertia"
                    };
                    return Err(ctx
                        .err(
                            u.nominal_span,
                            format!(
                                "the {origin} of {what} ({nominal}) is outside its range [{}, {}]",
                                u.min, u.max
                            ),
                        )
                        .help("write `min` ≤ `nominal` ≤ `max`"));
                }
                if u.which == 0 && u.min <= 0.0 {
                    return Err(ctx
                        .err(
                            u.span,
                            format!(
                                "the range of {what} reaches {}, which is not physical",
                                u.min
                            ),
                        )
                        .help("a mass range must be positive; raise `min`"));
                }
                params.push(Param {
                    name: format!("{lid}_{}", INERTIAL_NAMES[u.which]),
                    kind: ParamKind::Inertial {
                        body: this_body.unwrap_or(0),
                        which: u.which,
                    },
                    nominal,
                    min: u.min,
                    max: u.max,
                });
                p[u.which] = Affine::param(params.len() - 1, 1.0);
            }
            if let Some(b) = this_body {
                let moved = transform_params(&p, &to_body[i]);
                merged[b] = add_params(&merged[b], &moved);
            }
        }

        if let Some(pl) = &l.payload {
            let Some(b) = this_body else {
                return Err(ctx
                    .err(
                        pl.span,
                        format!(
                            "the payload is at link `{}`, which is fixed to the base, so it cannot affect the dynamics",
                            l.name
                        ),
                    )
                    .help("put the payload at a link the joints move (the tool flange, e.g. `tool0`)"));
            };
            let prefix = if by_ident.contains_key("payload") {
                format!("payload_at_{}", model::ident(&l.name))
            } else {
                "payload".to_string()
            };
            let p = payload_params(pl, b, &prefix, &mut params);
            merged[b] = add_params(&merged[b], &transform_params(&p, &to_body[i]));
        }

        // Friction and armature (moving joints only, checked above).
        if let Some(b) = this_body.filter(|_| l.kind != RawKind::Fixed) {
            let jid = model::ident(&l.joint_name);
            for (suffix, uq) in [("fv", &l.viscous), ("fc", &l.coulomb), ("ia", &l.armature)] {
                let Some(uq) = uq else { continue };
                let kind = match suffix {
                    "fv" => ParamKind::Viscous { joint: b },
                    "fc" => ParamKind::Coulomb { joint: b },
                    _ => ParamKind::Armature { joint: b },
                };
                let value = match uq.range {
                    None => Affine::known(uq.nominal),
                    Some((min, max)) => {
                        params.push(Param {
                            name: format!("{jid}_{suffix}"),
                            kind: kind.clone(),
                            nominal: uq.nominal,
                            min,
                            max,
                        });
                        Affine::param(params.len() - 1, 1.0)
                    }
                };
                let slot = match kind {
                    ParamKind::Viscous { .. } => &mut bodies[b].viscous,
                    ParamKind::Coulomb { .. } => &mut bodies[b].coulomb,
                    _ => &mut bodies[b].armature,
                };
                *slot = value;
            }
        }
    }
    for (b, p) in merged.into_iter().enumerate() {
        // Safety net behind the per-value limits: the merged parameters (products of masses and
        // lengths) must be finite, or the derivation would produce NaN.
        let finite = p
            .iter()
            .all(|a| a.constant.is_finite() && a.coeffs.values().all(|c| c.is_finite()));
        if !finite {
            let l = &links[body_link[b]];
            return Err(ctx
                .err(
                    l.span,
                    format!(
                        "the inertial parameters of link `{}` overflow (a product of its mass and lengths is not finite)",
                        l.name
                    ),
                )
                .help("check the mass, `com` and inertia values and their units (kg, m, kg·m²)"));
        }
        bodies[b].inertia = p;
    }

    check_every_joint_moves_inertia(ctx, links, &body_link, &bodies)?;

    let motors = all_or_none(ctx, links, &body_link, motors, "a `motor`", "`motor`")?;
    let elasticity = all_or_none(
        ctx,
        links,
        &body_link,
        elastic,
        "an `elasticity`",
        "`elasticity`",
    )?;
    let region = build_region(ctx, links, &body_link, &bodies, &raw.region)?;

    let mut arm = Arm {
        name: model::ident(&raw.name),
        source: source_label.to_string(),
        description: raw.description,
        gravity: raw.gravity,
        bodies,
        params,
        motors,
        elasticity,
        region,
        control_period: raw.control_period,
        sampling: raw.sampling,
        warnings: Vec::new(),
    };
    if let Some((b, q, lambda)) = super::mass_check::first_singular_sample(&arm) {
        let l = &links[body_link[b]];
        let qs: Vec<String> = q.iter().map(|v| format!("{v:.4}")).collect();
        ctx.warn(
            WarningKind::SingularMassMatrix,
            l.span,
            format!(
                "the mass matrix M(q) is not positive definite at q = [{}] (smallest eigenvalue {lambda:.3e}); \
                 joint `{}` contributes most to the null direction",
                qs.join(", "),
                l.joint_name
            ),
            format!(
                "the bodies that joint `{}` moves have no inertia about its axis (e.g. point masses on the axis); \
                 give them an inertia tensor, add armature to the joint, or make the joint fixed",
                l.joint_name
            ),
        );
    }
    let mut warnings = ctx.warnings.take();
    warnings.sort_by_key(|w| w.diagnostic.span.map_or(usize::MAX, |s| s.0));
    arm.warnings = warnings;
    Ok(arm)
}

/// Refuses a moving joint whose subtree (its body and every body below it) has no inertial
/// parameter at all and whose joint has no armature: its column of M would be zero, so M would be
/// singular at every configuration and forward dynamics undefined.
fn check_every_joint_moves_inertia(
    ctx: &Ctx,
    links: &[RawLink],
    body_link: &[usize],
    bodies: &[Body],
) -> Result<(), Diagnostic> {
    let n = bodies.len();
    let has_inertia = |b: usize| {
        bodies[b]
            .inertia
            .iter()
            .any(|a| a.constant != 0.0 || a.coeffs.values().any(|c| *c != 0.0))
    };
    // Bodies are in topological order: accumulate children into parents from the leaves up.
    let mut subtree: Vec<bool> = (0..n).map(has_inertia).collect();
    for b in (0..n).rev() {
        if let Some(p) = bodies[b].parent {
            subtree[p] |= subtree[b];
        }
    }
    for b in 0..n {
        let armature = &bodies[b].armature;
        let has_armature = armature.constant != 0.0 || !armature.coeffs.is_empty();
        if !subtree[b] && !has_armature {
            let l = &links[body_link[b]];
            let carried: Vec<String> = links
                .iter()
                .enumerate()
                .filter(|(i, _)| {
                    let mut cur = Some(*i);
                    // Walk up to see whether link i is l or below it (by link names, within the file).
                    for _ in 0..links.len() {
                        match cur {
                            Some(c) if c == body_link[b] => return true,
                            Some(c) => {
                                cur = links[c]
                                    .parent
                                    .as_ref()
                                    .and_then(|(p, _)| links.iter().position(|x| x.name == *p))
                            }
                            None => return false,
                        }
                    }
                    false
                })
                .map(|(_, x)| format!("`{}`", x.name))
                .take(8)
                .collect();
            return Err(ctx
                .err(
                    l.span,
                    format!(
                        "joint `{}` moves no mass or inertia (the links it carries, {}, are massless) and has no \
                         armature, so the mass matrix M would be singular",
                        l.joint_name,
                        carried.join(", ")
                    ),
                )
                .help(format!(
                    "lock the joint (make it `fixed`), give a link it carries a mass and inertia, or add armature \
                     to joint `{}` (`armature = 0.01` in TOML, `<armature joint=\"{}\" value=\"0.01\"/>` in \
                     URDF's `<armgen>`)",
                    l.joint_name, l.joint_name
                )));
        }
    }
    Ok(())
}

fn model_line(ctx: &Ctx, span: Span) -> usize {
    ctx.line(span)
}

/// The size limits: at most [`MAX_LINKS`] links and [`MAX_DOF`] moving joints.
pub(crate) fn check_size(ctx: &Ctx, links: &[RawLink]) -> Result<(), Diagnostic> {
    if links.len() > MAX_LINKS {
        return Err(too_many_links(ctx, links[MAX_LINKS].span, links.len()));
    }
    let mut moving = 0;
    for l in links {
        if l.kind != RawKind::Fixed {
            moving += 1;
            if moving > MAX_DOF {
                return Err(too_many_dof(ctx, l.span));
            }
        }
    }
    Ok(())
}

pub(crate) fn too_many_links(ctx: &Ctx, span: Span, count: usize) -> Diagnostic {
    ctx.err(
        span,
        format!("too many links: the description has {count}, the limit is {MAX_LINKS}"),
    )
    .help(format!(
        "armgen generates code for arms of up to {MAX_LINKS} links and {MAX_DOF} moving joints"
    ))
}

pub(crate) fn too_many_dof(ctx: &Ctx, span: Span) -> Diagnostic {
    ctx.err(
        span,
        format!(
            "too many moving joints: this is number {}, the limit is {MAX_DOF}",
            MAX_DOF + 1
        ),
    )
    .help(format!(
        "armgen generates code for arms of up to {MAX_DOF} degrees of freedom"
    ))
}

/// Kahn's algorithm, always taking the earliest link in file order whose parent is placed.
fn topological_order(
    ctx: &Ctx,
    links: &[RawLink],
    parent: &[Option<usize>],
) -> Result<Vec<usize>, Diagnostic> {
    let n = links.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut ready = std::collections::BinaryHeap::new();
    for (i, p) in parent.iter().enumerate() {
        match p {
            None => ready.push(std::cmp::Reverse(i)),
            Some(p) => children[*p].push(i),
        }
    }
    let mut order = Vec::with_capacity(n);
    while let Some(std::cmp::Reverse(i)) = ready.pop() {
        order.push(i);
        for &c in &children[i] {
            ready.push(std::cmp::Reverse(c));
        }
    }
    if order.len() < n {
        let mut placed = vec![false; n];
        for &i in &order {
            placed[i] = true;
        }
        // Walk up from the first unplaced link until a link repeats: that is the loop.
        let start = (0..n).find(|&i| !placed[i]).expect("an unplaced link");
        let mut seen = vec![usize::MAX; n];
        let mut path = Vec::new();
        let mut cur = start;
        while seen[cur] == usize::MAX {
            seen[cur] = path.len();
            path.push(cur);
            cur = parent[cur].expect("unplaced links have parents");
        }
        let cycle = &path[seen[cur]..];
        let names: Vec<String> = cycle
            .iter()
            .rev()
            .chain(std::iter::once(&cycle[cycle.len() - 1]))
            .map(|&i| format!("`{}`", links[i].name))
            .collect();
        let first = *cycle.iter().min().expect("non-empty cycle");
        let span = links[first]
            .parent
            .as_ref()
            .map_or(links[first].span, |p| p.1);
        return Err(ctx
            .err(span, format!("closed kinematic loop: {}", names.join(" → ")))
            .help("armgen handles serial chains and trees; every chain of parents must end at the base"));
    }
    Ok(order)
}

fn all_or_none<T: Clone>(
    ctx: &Ctx,
    links: &[RawLink],
    body_link: &[usize],
    items: Vec<Option<(T, Span)>>,
    what: &str,
    key: &str,
) -> Result<Option<Vec<T>>, Diagnostic> {
    let Some(with) = items.iter().position(Option::is_some) else {
        return Ok(None);
    };
    if let Some(without) = items.iter().position(Option::is_none) {
        let wl = &links[body_link[with]];
        let wol = &links[body_link[without]];
        return Err(ctx
            .err(
                wol.span,
                format!(
                    "link `{}` has no {key}, but link `{}` has one",
                    wol.name, wl.name
                ),
            )
            .help(format!("give every moving joint {what} block, or none")));
    }
    Ok(Some(
        items.into_iter().map(|m| m.expect("checked").0).collect(),
    ))
}

/// Resolves a per-joint setting into one optional value per body.
fn resolve<T: Clone>(
    ctx: &Ctx,
    links: &[RawLink],
    body_link: &[usize],
    spec: &Spec<T>,
) -> Result<Vec<Option<(T, Span)>>, Diagnostic> {
    let dof = body_link.len();
    match &spec.value {
        PerJoint::All(v) => Ok(vec![Some((v.clone(), spec.span)); dof]),
        PerJoint::List(items) => {
            if items.len() != dof {
                let names: Vec<String> = body_link
                    .iter()
                    .map(|&i| format!("`{}`", links[i].joint_name))
                    .collect();
                return Err(ctx
                    .err(
                        spec.span,
                        format!(
                            "{} has {} entries, but the arm has {dof} moving joints",
                            spec.label,
                            items.len()
                        ),
                    )
                    .help(format!(
                        "give one entry per moving joint, in this order: {}",
                        names.join(", ")
                    )));
            }
            Ok(items.iter().map(|(v, s)| Some((v.clone(), *s))).collect())
        }
        PerJoint::ByName(items) => {
            let mut out = vec![None; dof];
            for (name, span, v) in items {
                match body_link.iter().position(|&i| links[i].joint_name == *name) {
                    Some(b) => {
                        if out[b].is_some() {
                            return Err(ctx
                                .err(*span, format!("{} gives joint `{name}` twice", spec.label))
                                .help("give each joint once"));
                        }
                        out[b] = Some((v.clone(), *span));
                    }
                    None => {
                        if links.iter().any(|l| l.joint_name == *name) {
                            return Err(ctx
                                .err(*span, format!("joint `{name}` in {} is fixed", spec.label))
                                .help("only moving joints have a region; remove this entry"));
                        }
                        let names: Vec<&str> = body_link
                            .iter()
                            .map(|&i| links[i].joint_name.as_str())
                            .collect();
                        return Err(ctx
                            .err(
                                *span,
                                format!(
                                    "{} names a joint `{name}` that does not exist",
                                    spec.label
                                ),
                            )
                            .help(suggest(name, &names, "moving joint")));
                    }
                }
            }
            Ok(out)
        }
    }
}

/// Default speed bound when neither a velocity limit nor `[region] qd` is given.
pub const DEFAULT_SPEED_REVOLUTE: f64 = 2.0 * std::f64::consts::PI;
/// Default speed bound for prismatic joints, m/s.
pub const DEFAULT_SPEED_PRISMATIC: f64 = 1.0;

fn build_region(
    ctx: &Ctx,
    links: &[RawLink],
    body_link: &[usize],
    bodies: &[Body],
    raw: &RawRegion,
) -> Result<Region, Diagnostic> {
    let dof = bodies.len();
    let q_given = match &raw.q {
        Some(s) => resolve(ctx, links, body_link, s)?,
        None => vec![None; dof],
    };
    let qd_given = match &raw.qd {
        Some(s) => resolve(ctx, links, body_link, s)?,
        None => vec![None; dof],
    };
    let mut q = Vec::with_capacity(dof);
    let mut qd = Vec::with_capacity(dof);
    for b in 0..dof {
        let l = &links[body_link[b]];
        q.push(match (&q_given[b], l.limits, l.kind) {
            (Some((v, _)), _, _) => *v,
            (None, Some(lim), _) => lim,
            (None, None, RawKind::Prismatic) => {
                return Err(ctx
                    .err(
                        l.span,
                        format!(
                            "prismatic joint `{}` has no position limits and no region",
                            l.joint_name
                        ),
                    )
                    .help("give the joint `lower`/`upper` limits, or its travel in `[region] q`"));
            }
            (None, None, _) => [-std::f64::consts::PI, std::f64::consts::PI],
        });
        qd.push(match (&qd_given[b], l.velocity, l.kind) {
            (Some((v, _)), _, _) => *v,
            (None, Some(v), _) => v,
            (None, None, RawKind::Prismatic) => DEFAULT_SPEED_PRISMATIC,
            (None, None, _) => DEFAULT_SPEED_REVOLUTE,
        });
    }

    let complete = |spec: &Option<Spec<f64>>| -> Result<Option<Vec<f64>>, Diagnostic> {
        let Some(s) = spec else { return Ok(None) };
        let got = resolve(ctx, links, body_link, s)?;
        let mut out = Vec::with_capacity(dof);
        for (b, g) in got.into_iter().enumerate() {
            match g {
                Some((v, _)) => out.push(v),
                None => {
                    return Err(ctx
                        .err(
                            s.span,
                            format!(
                                "{} has no bound for joint `{}`",
                                s.label, links[body_link[b]].joint_name
                            ),
                        )
                        .help("give a bound for every moving joint"))
                }
            }
        }
        Ok(Some(out))
    };
    let traj_q = match &raw.traj_q {
        None => None,
        Some(s) => {
            let got = resolve(ctx, links, body_link, s)?;
            let mut out = Vec::with_capacity(dof);
            for (b, g) in got.into_iter().enumerate() {
                let l = &links[body_link[b]];
                let Some((v, span)) = g else {
                    return Err(ctx
                        .err(
                            s.span,
                            format!("{} has no bound for joint `{}`", s.label, l.joint_name),
                        )
                        .help("give a bound for every moving joint"));
                };
                if v[0] < q[b][0] || v[1] > q[b][1] {
                    return Err(ctx
                        .err(
                            span,
                            format!(
                                "the desired trajectory of joint `{}` ([{}, {}]) leaves the region [{}, {}]",
                                l.joint_name, v[0], v[1], q[b][0], q[b][1]
                            ),
                        )
                        .help("the region must contain the desired trajectory; widen `[region] q` or the limits"));
                }
                out.push(v);
            }
            Some(out)
        }
    };
    Ok(Region {
        q,
        qd,
        trajectory: TrajectoryBounds {
            q: traj_q,
            qd: complete(&raw.traj_qd)?,
            qdd: complete(&raw.traj_qdd)?,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point_mass_params(m: f64, c: [f64; 3]) -> InertialParams {
        standard_params(&Affine::known(m), c, [[0.0; 3]; 3])
    }

    #[test]
    fn transform_matches_direct_point_mass() {
        let c = [0.3, -0.2, 0.5];
        let pose = Pose::from_xyz_rpy([0.1, 0.7, -0.4], [0.4, -1.1, 2.0]);
        let moved = transform_params(&point_mass_params(2.0, c), &pose);
        let mut c2 = pose.trans;
        for (i, ci) in c2.iter_mut().enumerate() {
            *ci += (0..3).map(|k| pose.rot[i][k] * c[k]).sum::<f64>();
        }
        let direct = point_mass_params(2.0, c2);
        for k in 0..10 {
            assert!(
                (moved[k].constant - direct[k].constant).abs() < 1e-12,
                "{k}: {:?} {:?}",
                moved[k],
                direct[k]
            );
        }
    }

    #[test]
    fn transform_keeps_affine_structure() {
        let mass = Affine::param(0, 1.0);
        let ic = [[0.1, 0.01, 0.0], [0.01, 0.2, 0.0], [0.0, 0.0, 0.25]];
        let c = [0.1, 0.2, 0.3];
        let p = standard_params(&mass, c, ic);
        let pose = Pose::from_xyz_rpy([0.5, 0.0, 0.2], [0.0, 0.3, 0.9]);
        let moved = transform_params(&p, &pose);
        for theta in [0.5, 2.0] {
            let known = transform_params(&standard_params(&Affine::known(theta), c, ic), &pose);
            for k in 0..10 {
                assert!((moved[k].eval(&[theta]) - known[k].constant).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn closest_names() {
        assert_eq!(closest("lnk2", ["link1", "link2", "base"]), Some("link2"));
        assert_eq!(closest("zzzzzz", ["link1", "link2"]), None);
    }
}
