//! The validated arm model: a kinematic tree of moving bodies with inertial parameters that are
//! affine in the uncertain parameter vector θ.
//!
//! `describe` (TOML, DH, URDF) produces an [`Arm`]; everything downstream (`dynamics`, `emit`, the
//! verifier) reads only this. Fixed joints are already merged into their parent body here, so every
//! body has exactly one actuated joint and the body index is the joint (DOF) index.
//!
//! Frames: each body's frame is `parent_frame · pre · motion(q) · post`, where `motion` is a
//! rotation about (revolute) or translation along (prismatic) the unit `axis`, expressed in the
//! frame after `pre`. Standard DH: `pre = Tz(d)` or `Rz(θ)`, `post = Tx(a)·Rx(α)`; modified DH:
//! `pre = Rx(α)·Tx(a)·(Tz(d) | Rz(θ))`, `post = I`; URDF: `pre = origin(xyz, rpy)`, `post = I`.
//! Inertial parameters are given in the body frame.

use std::collections::BTreeMap;

/// A rigid transform: `p_parent = rot · p_child + trans` (rotation row-major, metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// 3×3 rotation matrix, row-major, from child to parent coordinates.
    pub rot: [[f64; 3]; 3],
    /// Translation of the child origin in parent coordinates, m.
    pub trans: [f64; 3],
}

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Pose = Pose {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        trans: [0.0; 3],
    };

    /// Composition `self · other` (apply `other` first, then `self`).
    pub fn compose(&self, other: &Pose) -> Pose {
        let mut rot = [[0.0; 3]; 3];
        let mut trans = self.trans;
        for (i, row) in rot.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                *cell = (0..3).map(|k| self.rot[i][k] * other.rot[k][j]).sum();
            }
            trans[i] += (0..3).map(|k| self.rot[i][k] * other.trans[k]).sum::<f64>();
        }
        Pose { rot, trans }
    }

    /// Pure translation.
    pub fn translation(x: f64, y: f64, z: f64) -> Pose {
        Pose {
            trans: [x, y, z],
            ..Pose::IDENTITY
        }
    }

    /// Rotation by `angle` (rad) about the x axis.
    pub fn rot_x(angle: f64) -> Pose {
        let (s, c) = snapped_sin_cos(angle);
        Pose {
            rot: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            trans: [0.0; 3],
        }
    }

    /// Rotation by `angle` (rad) about the z axis.
    pub fn rot_z(angle: f64) -> Pose {
        let (s, c) = snapped_sin_cos(angle);
        Pose {
            rot: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            trans: [0.0; 3],
        }
    }

    /// Rotation by `angle` (rad) about the unit `axis` (Rodrigues), without snapping: the
    /// numeric joint motion of a sampled configuration.
    pub fn rot_axis(axis: [f64; 3], angle: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        let [x, y, z] = axis;
        let t = 1.0 - c;
        Pose {
            rot: [
                [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
                [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
                [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
            ],
            trans: [0.0; 3],
        }
    }

    /// The joint motion `motion(q)` of a joint of `kind` with unit `axis` at coordinate `q`
    /// (rad or m): a rotation about, or a translation along, the axis.
    pub fn joint_motion(kind: JointKind, axis: [f64; 3], q: f64) -> Pose {
        match kind {
            JointKind::Revolute => Pose::rot_axis(axis, q),
            JointKind::Prismatic => Pose::translation(axis[0] * q, axis[1] * q, axis[2] * q),
        }
    }

    /// URDF `origin`: translation `xyz` and fixed-axis roll-pitch-yaw `rpy`, R = Rz(y)·Ry(p)·Rx(r).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
        let (sr, cr) = snapped_sin_cos(rpy[0]);
        let (sp, cp) = snapped_sin_cos(rpy[1]);
        let (sy, cy) = snapped_sin_cos(rpy[2]);
        Pose {
            rot: [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ],
            trans: xyz,
        }
    }
}

/// sin and cos with values within 1e-15 of 0 or ±1 made exact, so that the quarter turns of
/// DH tables and URDF origins (cos(π/2) = 6.1e-17 in floating point) fold away in the generated
/// code instead of leaving terms like `6.1e-17 * s2`.
pub(crate) fn snapped_sin_cos(angle: f64) -> (f64, f64) {
    let snap = |v: f64| {
        for exact in [0.0, 1.0, -1.0] {
            if (v - exact).abs() < 1e-15 {
                return exact;
            }
        }
        v
    };
    let (s, c) = angle.sin_cos();
    (snap(s), snap(c))
}

/// The kind of an actuated joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis; q in rad, τ in N·m.
    Revolute,
    /// Translation along the axis; q in m, τ in N.
    Prismatic,
}

/// A quantity affine in θ: `value = constant + Σ coeffs[j] · θ_j`.
///
/// Known quantities have no coefficients; an uncertain mass makes every inertial parameter of its
/// body affine in that mass.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Affine {
    /// The part that does not depend on θ.
    pub constant: f64,
    /// Sparse coefficients, keyed by index into [`Arm::params`]; sorted for determinism.
    pub coeffs: BTreeMap<usize, f64>,
}

impl Affine {
    /// A known constant.
    pub fn known(value: f64) -> Affine {
        Affine {
            constant: value,
            coeffs: BTreeMap::new(),
        }
    }

    /// `coeff · θ_index`.
    pub fn param(index: usize, coeff: f64) -> Affine {
        let mut coeffs = BTreeMap::new();
        coeffs.insert(index, coeff);
        Affine {
            constant: 0.0,
            coeffs,
        }
    }

    /// The value at a given θ.
    pub fn eval(&self, theta: &[f64]) -> f64 {
        self.constant + self.coeffs.iter().map(|(&j, &c)| c * theta[j]).sum::<f64>()
    }

    /// `self + other`.
    pub fn add(&self, other: &Affine) -> Affine {
        let mut out = self.clone();
        out.constant += other.constant;
        for (&j, &c) in &other.coeffs {
            *out.coeffs.entry(j).or_insert(0.0) += c;
        }
        out
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Affine {
        Affine {
            constant: self.constant * k,
            coeffs: self.coeffs.iter().map(|(&j, &c)| (j, c * k)).collect(),
        }
    }
}

/// The ten standard inertial parameters of one body, about the body frame origin, in body
/// coordinates, in the order `[m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`
/// (kg, kg·m, kg·m²). `I` is the inertia tensor about the frame origin (not the CoM).
pub type InertialParams = [Affine; 10];

/// Names of the ten standard inertial parameters, in [`InertialParams`] order.
pub const INERTIAL_NAMES: [&str; 10] = [
    "m", "mcx", "mcy", "mcz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz",
];

/// One moving body and the actuated joint that connects it to its parent.
#[derive(Clone, Debug)]
pub struct Body {
    /// Body (link) name as written in the description.
    pub name: String,
    /// Joint name as written in the description (free text; see [`ident`]).
    pub joint_name: String,
    /// Index of the parent body, or `None` for the fixed base.
    pub parent: Option<usize>,
    /// Joint kind.
    pub kind: JointKind,
    /// Constant transform from the parent body frame to the joint frame.
    pub pre: Pose,
    /// Unit joint axis in the joint frame.
    pub axis: [f64; 3],
    /// Constant transform from the moved joint frame to the body frame.
    pub post: Pose,
    /// Joint position offset: the motion is by `q + offset` (rad or m).
    pub offset: f64,
    /// Inertial parameters in the body frame (fixed children already merged).
    pub inertia: InertialParams,
    /// Viscous friction coefficient, N·m·s/rad (or N·s/m).
    pub viscous: Affine,
    /// Coulomb friction level, N·m (or N): F_c · sign(q̇).
    pub coulomb: Affine,
    /// Armature: the rotor inertia reflected to the joint, J_m·G² (kg·m², or kg for a prismatic
    /// joint), added to M_ii; the rotor's gyroscopic coupling is neglected, as in Pinocchio's
    /// `armature` and MuJoCo's.
    pub armature: Affine,
    /// Joint position limits `[min, max]` (rad or m); `None` for continuous joints.
    pub limits: Option<[f64; 2]>,
    /// Speed limit |q̇| ≤ this (rad/s or m/s), if given.
    pub speed_limit: Option<f64>,
    /// Effort limit |τ| ≤ this, if given.
    pub effort_limit: Option<f64>,
}

/// What an uncertain parameter physically is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// The mass of a body (its CoM and CoM-inertia held at their known values).
    Mass {
        /// Body index (0-based, description order).
        body: usize,
    },
    /// One of the ten standard inertial parameters of a body (index into [`INERTIAL_NAMES`]).
    Inertial {
        /// Body index (0-based, description order).
        body: usize,
        /// Index into [`INERTIAL_NAMES`].
        which: usize,
    },
    /// Viscous friction of a joint.
    Viscous {
        /// Joint index (0-based).
        joint: usize,
    },
    /// Coulomb friction of a joint.
    Coulomb {
        /// Joint index (0-based).
        joint: usize,
    },
    /// Armature (reflected rotor inertia) of a joint.
    Armature {
        /// Joint index (0-based).
        joint: usize,
    },
    /// One of the ten standard inertial parameters of a point-mass payload (an overlay's
    /// `[payload]`), in the frame of the link that carries it; with a known centre of mass the
    /// payload has one parameter, its mass (`which` = 0), scaling all ten.
    Payload {
        /// Body index (0-based) of the body the link belongs to.
        body: usize,
        /// Index into [`INERTIAL_NAMES`].
        which: usize,
    },
}

/// One entry of the uncertain parameter vector θ.
#[derive(Clone, Debug)]
pub struct Param {
    /// Stable identifier, e.g. `link1_m` or `joint2_fv`; a valid Rust identifier.
    pub name: String,
    /// What it is.
    pub kind: ParamKind,
    /// Nominal value (SI).
    pub nominal: f64,
    /// Lower bound of the range.
    pub min: f64,
    /// Upper bound of the range.
    pub max: f64,
}

/// Armature-controlled DC motor driving one joint (RLED model): L İ + R I + K_B q̇ = u_E,
/// torque K_T·I at the joint (after the gear).
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// Armature inductance L, H.
    pub inductance: f64,
    /// Armature resistance R, Ω.
    pub resistance: f64,
    /// Back-EMF constant K_B, V·s/rad (referred to the joint).
    pub back_emf: f64,
    /// Torque constant K_T, N·m/A (referred to the joint).
    pub torque_constant: f64,
    /// Gear ratio (motor turns per joint turn); already included in K_B and K_T.
    pub gear_ratio: f64,
}

/// Elastic transmission of one joint (RLFJ model): link torque K (q_m − q);
/// rotor J q̈_m + B q̇_m + K (q_m − q) = τ.
#[derive(Clone, Debug, PartialEq)]
pub struct Elasticity {
    /// Joint stiffness K, N·m/rad.
    pub stiffness: f64,
    /// Rotor inertia J (referred to the link side), kg·m².
    pub rotor_inertia: f64,
    /// Motor viscous damping B, N·m·s/rad.
    pub damping: f64,
}

/// Bounds of the desired trajectory, per joint (used by the theorems' bounding constants).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrajectoryBounds {
    /// sup |q_d,i| or a box: `[min, max]` per joint.
    pub q: Option<Vec<[f64; 2]>>,
    /// sup |q̇_d,i| per joint.
    pub qd: Option<Vec<f64>>,
    /// sup |q̈_d,i| per joint.
    pub qdd: Option<Vec<f64>>,
}

/// The region in which the verification's bounds must hold.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Region {
    /// Joint position box `[min, max]` per joint (defaults from joint limits, else a full turn).
    pub q: Vec<[f64; 2]>,
    /// Speed bound |q̇_i| ≤ `qd[i]` per joint.
    pub qd: Vec<f64>,
    /// Desired trajectory bounds.
    pub trajectory: TrajectoryBounds,
}

/// The control period a report verifies when neither the description (`control_period`) nor
/// the command line (`--period`) gives one, s: 1 kHz, the rate of common joint-torque interfaces.
pub const DEFAULT_CONTROL_PERIOD: f64 = 1e-3;
/// The shortest control period a description or `--period` may give, s (1 MHz; below it a
/// simulated run would take hours).
pub const MIN_CONTROL_PERIOD: f64 = 1e-6;
/// The longest control period, s.
pub const MAX_CONTROL_PERIOD: f64 = 1.0;

/// How the controller as implemented obtains q̇ and when its command takes effect: the
/// implementation model a report's sampled-loop check and its simulation use (the description's
/// `control_velocity`, `control_delay`; `--velocity`, `--delay`; `controller!`'s
/// `velocity = "…"`, `delay = 1`).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct Sampling {
    /// Where the controller's q̇ comes from.
    pub velocity: Velocity,
    /// `true`: the command computed from the sample at t_k is applied over [t_{k+1}, t_{k+2})
    /// (a one-period computation delay); `false`: over [t_k, t_{k+1}).
    pub delay: bool,
}

/// The source of the q̇ a controller is given.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Velocity {
    /// q̇(t_k) measured (a tachometer, or a drive that estimates it well above the control rate).
    #[default]
    Measured,
    /// The backward difference (q(t_k) − q(t_{k−1}))/T of the sampled positions (encoders only).
    Difference,
}

impl Sampling {
    /// One sentence for a report: what the controller is given and when its command acts.
    pub fn describe(&self) -> String {
        let v = match self.velocity {
            Velocity::Measured => "q̇ measured",
            Velocity::Difference => "q̇ from the backward difference of q",
        };
        let d = if self.delay {
            "a one-period computation delay"
        } else {
            "no computation delay"
        };
        format!("{v}, {d}")
    }

    /// The `--velocity` value a command line gives for this model.
    pub fn velocity_arg(&self) -> &'static str {
        match self.velocity {
            Velocity::Measured => "measured",
            Velocity::Difference => "difference",
        }
    }
}

impl std::str::FromStr for Velocity {
    type Err = String;
    fn from_str(s: &str) -> Result<Velocity, String> {
        match s {
            "measured" => Ok(Velocity::Measured),
            "difference" => Ok(Velocity::Difference),
            _ => Err(format!(
                "unknown velocity source `{s}`: it is `measured` (q̇ measured) or `difference` (the backward difference of q)"
            )),
        }
    }
}

/// A validated arm.
#[derive(Clone, Debug)]
pub struct Arm {
    /// Arm name; a valid Rust identifier (snake case).
    pub name: String,
    /// Where it was described (path as given), for reports and generated headers.
    pub source: String,
    /// Free-text description from the file.
    pub description: String,
    /// Gravity vector in base coordinates, m/s².
    pub gravity: [f64; 3],
    /// Moving bodies in topological order (parents before children); index = joint index.
    pub bodies: Vec<Body>,
    /// The uncertain parameter vector θ (regressor columns), in a stable order.
    pub params: Vec<Param>,
    /// Optional motor per joint (all joints or none).
    pub motors: Option<Vec<Motor>>,
    /// Optional elasticity per joint (all joints or none).
    pub elasticity: Option<Vec<Elasticity>>,
    /// Operating region.
    pub region: Region,
    /// The control period T the arm's controllers run at, s (`control_period`); `None`: not
    /// declared, and reports use [`DEFAULT_CONTROL_PERIOD`].
    pub control_period: Option<f64>,
    /// How the controllers obtain q̇ and when their command acts (`control_velocity`,
    /// `control_delay`; `--velocity`, `--delay` and `controller!` override it; default q̇
    /// measured, no delay).
    pub sampling: Sampling,
    /// What the description reader accepted but flagged (physically inconsistent inertias,
    /// limits read as "unbounded", a floating base joint read as fixed, a mass matrix that is
    /// not positive definite at a sampled configuration), in file order. Every report of the arm
    /// should record them; `armgen check --strict` turns them into errors.
    pub warnings: Vec<Warning>,
}

/// What a [`Warning`] is about; lets callers treat some kinds more strictly than others.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum WarningKind {
    /// An inertia tensor about the CoM violates the triangle inequality, or has a slightly negative
    /// principal moment (rounding, at most 1e-9 of its trace).
    InconsistentInertia,
    /// A joint limit read as "no limit" (URDF `lower == upper` on a revolute joint, or a limit
    /// beyond the magnitude caps).
    UnboundedLimit,
    /// A URDF `floating` joint from the root to the arm's base, read as a fixed base.
    FloatingBase,
    /// A link with mass 0 but a non-zero rotational inertia (kept as written).
    MasslessInertia,
    /// M(q) with the nominal parameters is not positive definite at a sampled configuration.
    /// `armgen check` refuses an arm with this warning even without `--strict`.
    SingularMassMatrix,
}

/// A located warning of the description reader: the diagnostic (file, line, column, message,
/// help) and its kind.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Warning {
    /// What the warning is about.
    pub kind: WarningKind,
    /// Where and what: rendered with [`Diagnostic::render_warning`](crate::diag::Diagnostic::render_warning).
    pub diagnostic: crate::diag::Diagnostic,
}

impl Arm {
    /// The control period the arm declares, or [`DEFAULT_CONTROL_PERIOD`], s.
    pub fn period(&self) -> f64 {
        self.control_period.unwrap_or(DEFAULT_CONTROL_PERIOD)
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Nominal θ.
    pub fn theta_nominal(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.nominal).collect()
    }
}

/// Turns free text (a URDF name like `${prefix}joint_eef`) into a safe snake-case Rust identifier:
/// ASCII alphanumerics kept (lower-cased), every other run of characters becomes one `_`, a leading
/// digit or a Rust keyword gets a prefix. Never empty.
pub fn ident(text: &str) -> String {
    let mut out = String::new();
    let mut pending_sep = false;
    for ch in text.chars() {
        if ch.is_ascii_alphanumeric() {
            if pending_sep && !out.is_empty() {
                out.push('_');
            }
            pending_sep = false;
            out.push(ch.to_ascii_lowercase());
        } else {
            pending_sep = true;
        }
    }
    if out.is_empty() {
        out.push_str("unnamed");
    }
    if out.as_bytes()[0].is_ascii_digit() || is_keyword(&out) {
        out.insert_str(0, "n_");
    }
    out
}

fn is_keyword(s: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum",
        "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod",
        "move", "mut", "pub", "ref", "return", "self", "static", "struct", "super", "trait",
        "true", "type", "unsafe", "use", "where", "while", "abstract", "become", "box", "do",
        "final", "macro", "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
        "union",
    ];
    KEYWORDS.contains(&s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn idents_are_safe() {
        assert_eq!(ident("${prefix}joint_eef"), "prefix_joint_eef");
        assert_eq!(ident("Link 1"), "link_1");
        assert_eq!(ident("1st"), "n_1st");
        assert_eq!(ident("fn"), "n_fn");
        assert_eq!(ident("}//\"évil"), "vil");
        assert_eq!(ident("ü"), "unnamed");
    }

    #[test]
    fn rpy_matches_composition() {
        let rpy = [0.3, -0.7, 1.1];
        let p = Pose::from_xyz_rpy([0.0; 3], rpy);
        // Rz(y)·Ry(p)·Rx(r) with Ry built from Rx/Rz: check orthonormality and one known entry.
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| p.rot[k][i] * p.rot[k][j]).sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        assert!((p.rot[2][0] + rpy[1].sin()).abs() < 1e-15);
        let rz = Pose::rot_z(rpy[2]);
        let rx = Pose::rot_x(rpy[0]);
        // With pitch 0 the rpy rotation is Rz·Rx.
        let q = Pose::from_xyz_rpy([0.0; 3], [rpy[0], 0.0, rpy[2]]);
        let c = rz.compose(&rx);
        for i in 0..3 {
            for j in 0..3 {
                assert!((q.rot[i][j] - c.rot[i][j]).abs() < 1e-15);
            }
        }
    }
}
