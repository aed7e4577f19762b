//! The controller catalogue: what each controller is called, which gains it takes (names, shapes,
//! sign constraints) and the tera template that instantiates it for an arm.
//!
//! This is the single source of truth shared by the generator (templates), the verifier (the
//! theory modules in `armgen-theory` look their controller up here), the CLI (`armgen list`) and
//! the controller macro (shape checks). A controller is listed only once its template, theory,
//! checks, simulation and tests exist.

pub mod gains;
pub mod render;

pub use gains::{GainError, GainInput, GainValue, Gains};
pub use render::{controller_files, inline_controllers};

use crate::model::Arm;

/// The shape of one gain for an arm with `n` joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// One number.
    Scalar,
    /// A diagonal `n`×`n` matrix, given by its `n` diagonal entries (a scalar `k` means `k·I`).
    Diagonal,
    /// A full `n`×`n` matrix (a scalar means `k·I`, a vector its diagonal).
    Matrix,
    /// A diagonal matrix over the `P` uncertain parameters (adaptation gains Γ).
    ParamDiagonal,
}

impl Shape {
    /// How the shape reads in messages, for an arm with `n` joints and `p` parameters.
    pub fn describe(self, n: usize, p: usize) -> String {
        match self {
            Shape::Scalar => "a number".into(),
            Shape::Diagonal => format!("a number or a list of {n} numbers (the diagonal)"),
            Shape::Matrix => format!("a number, a list of {n} numbers or a {n}×{n} matrix"),
            Shape::ParamDiagonal => {
                format!("a number or a list of {p} numbers (one per uncertain parameter)")
            }
        }
    }
}

/// The sign constraint of a gain (checked before any theorem: a shape/sign error is not a
/// stability verdict).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sign {
    /// Every entry (diagonal entry) strictly positive; a full matrix symmetric positive definite.
    Positive,
    /// Every entry ≥ 0.
    NonNegative,
    /// No constraint.
    Any,
}

/// One gain of a controller.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct GainSpec {
    /// Name as written in gain files, `--gains` and the macro (`kp`, `kv`, `lambda`, ...).
    pub name: &'static str,
    /// Symbol in the theorem (`K_p`, `Λ`, ...).
    pub symbol: &'static str,
    /// Shape.
    pub shape: Shape,
    /// Sign constraint.
    pub sign: Sign,
    /// SI unit of the entries.
    pub unit: &'static str,
    /// What it does, one line.
    pub doc: &'static str,
}

/// What a controller needs from the arm beyond rigid-body dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Needs {
    /// Rigid-body model only.
    Rigid,
    /// A motor model on every joint (RLED controllers).
    Motors,
    /// An elasticity on every joint (RLFJ controllers).
    Elasticity,
}

/// One catalogue entry.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct ControllerSpec {
    /// Slug: report file name, `--controller` value, generated module name (with `_`).
    pub slug: &'static str,
    /// Rust type name of the generated controller.
    pub type_name: &'static str,
    /// Human name.
    pub title: &'static str,
    /// Family: baseline, robust (Lewis et al. ch. 5), adaptive (ch. 6, Campion-Bastin) or advanced (ch. 7).
    pub family: &'static str,
    /// Where the law comes from.
    pub source: &'static str,
    /// The theory page under `docs/controllers/`.
    pub doc_page: &'static str,
    /// The gains, in the order of the generated `Gains` struct.
    pub gains: &'static [GainSpec],
    /// Whether the controller adapts parameter estimates θ̂ (the report then plots them).
    pub adaptive: bool,
    /// What the arm must have.
    pub needs: Needs,
    /// The tera template (Rust source with `{{ }}` holes), see [`render`].
    #[serde(skip)]
    pub template: &'static str,
}

impl ControllerSpec {
    /// The generated module name: the slug with `_` for `-`.
    pub fn module(&self) -> String {
        self.slug.replace('-', "_")
    }

    /// The gain called `name`.
    pub fn gain(&self, name: &str) -> Option<&'static GainSpec> {
        self.gains.iter().find(|g| g.name == name)
    }

    /// Whether the controller can be instantiated for `arm`.
    pub fn applies_to(&self, arm: &Arm) -> bool {
        match self.needs {
            Needs::Rigid => true,
            Needs::Motors => arm.motors.is_some(),
            Needs::Elasticity => arm.elasticity.is_some(),
        }
    }
}

const KP: GainSpec = GainSpec {
    name: "kp",
    symbol: "K_p",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s²",
    doc: "position error gain",
};
const KV: GainSpec = GainSpec {
    name: "kv",
    symbol: "K_v",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s",
    doc: "velocity error gain",
};
const KP_TORQUE: GainSpec = GainSpec {
    name: "kp",
    symbol: "K_p",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "N·m/rad",
    doc: "position error gain (torque per unit error)",
};
const KV_TORQUE: GainSpec = GainSpec {
    name: "kv",
    symbol: "K_v",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "N·m·s/rad",
    doc: "velocity error gain (torque per unit error rate)",
};
const LAMBDA: GainSpec = GainSpec {
    name: "lambda",
    symbol: "Λ",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s",
    doc: "filtered-error slope: r = ė + Λe",
};
const GAMMA: GainSpec = GainSpec {
    name: "gamma",
    symbol: "Γ",
    shape: Shape::ParamDiagonal,
    sign: Sign::Positive,
    unit: "(unit of θ_i)²/J",
    doc: "adaptation gain of the parameter estimates",
};

const RHO_THETA: GainSpec = GainSpec {
    name: "rho",
    symbol: "ρ",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "unit of θ (Euclidean norm)",
    doc: "bound on the parameter error: ‖θ − θ̂‖ ≤ ρ",
};
const EPS_BOUNDARY: GainSpec = GainSpec {
    name: "eps",
    symbol: "ε",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "unit of Yᵀr",
    doc: "boundary-layer width of the saturation (continuous approximation of the unit vector)",
};

const DBAR: GainSpec = GainSpec {
    name: "dbar",
    symbol: "d̄",
    shape: Shape::Diagonal,
    sign: Sign::NonNegative,
    unit: "N·m",
    doc: "bound on the disturbance: |τ_d,i| ≤ d̄_i",
};
const ETA_REACH: GainSpec = GainSpec {
    name: "eta",
    symbol: "η",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "N·m",
    doc: "reaching margin of the switching gain",
};
const EPS_LAYER: GainSpec = GainSpec {
    name: "eps",
    symbol: "ε",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "N·m·rad/s",
    doc: "boundary layer: |r_i| ≤ ε_i/k_i (k_i the switching gain)",
};

const KA: GainSpec = GainSpec {
    name: "ka",
    symbol: "k_a",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "N·m·s/rad³",
    doc: "nonlinear damping gain of the term k_a‖e‖²r",
};

const KL: GainSpec = GainSpec {
    name: "kl",
    symbol: "k_L",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "N·m·s/rad",
    doc: "learning gain of the repetitive update û(t) = sat_β(û(t − T)) + k_L r(t)",
};
const BETA: GainSpec = GainSpec {
    name: "beta",
    symbol: "β",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "N·m",
    doc: "saturation levels of the learned feedforward (must exceed sup |u_d,i|)",
};
const PERIOD: GainSpec = GainSpec {
    name: "period",
    symbol: "T",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "s",
    doc: "period of the desired trajectory (length of the learning memory)",
};

const KF_SPR: GainSpec = GainSpec {
    name: "kf",
    symbol: "k_f",
    shape: Shape::Diagonal,
    sign: Sign::Any,
    unit: "N·m·s/rad",
    doc: "gain of the low-pass part of the SPR filter Λ(s) = k_v + k_f a_f/(s + a_f)",
};
const AF_SPR: GainSpec = GainSpec {
    name: "af",
    symbol: "a_f",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s",
    doc: "pole of the SPR filter Λ(s) = k_v + k_f a_f/(s + a_f)",
};

const PSI: GainSpec = GainSpec {
    name: "psi",
    symbol: "Ψ",
    shape: Shape::Diagonal,
    sign: Sign::Any,
    unit: "1/s",
    doc: "zero of the adaptation filter E₁ = ė + Ψe; (s + ψ_i)/(s² + k_v,i s + k_p,i) is SPR iff 0 < ψ_i < k_v,i",
};
const GAMMA_BOUND: GainSpec = GainSpec {
    name: "gamma",
    symbol: "γ",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "(N·m)²/J per unit of S",
    doc: "adaptation gain of the bounding-constant estimates δ̂ = [δ̂₀, δ̂₁, δ̂₂]",
};
const KEPS: GainSpec = GainSpec {
    name: "keps",
    symbol: "k_ε",
    shape: Shape::Scalar,
    sign: Sign::NonNegative,
    unit: "1/s",
    doc: "decay rate of the boundary layer: ε̇ = −k_ε ε (the theorem needs k_ε > 0)",
};
const EPS0: GainSpec = GainSpec {
    name: "eps0",
    symbol: "ε(0)",
    shape: Shape::Scalar,
    sign: Sign::NonNegative,
    unit: "W (N·m·rad/s)",
    doc: "initial boundary layer of v_R = ρ̂² r/(ρ̂‖r‖ + ε) (the theorem needs ε(0) > 0)",
};

const A_SPR: GainSpec = GainSpec {
    name: "a",
    symbol: "a",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "1/s (K_v = 2a I in 1/s, K_p = 4a I in 1/s²: the factor 4 carries 1/s)",
    doc: "scalar servo gain of K_v = 2aI, K_p = 4aI: u = −2a(ė + 2e); (s + 2)/(s² + 2as + 4a) is SPR iff a > 1",
};

const GAMMA0_DQLD: GainSpec = GainSpec {
    name: "gamma0",
    symbol: "γ₀",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "rad/s²",
    doc: "constant term of the bounding function ρ(x) = γ₀ + γ₁‖x‖ + γ₂‖x‖² of v_R",
};
const GAMMA1_DQLD: GainSpec = GainSpec {
    name: "gamma1",
    symbol: "γ₁",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "rad/s² per unit of ‖x‖, x = [e; ė]",
    doc: "linear term of the bounding function ρ(x) = γ₀ + γ₁‖x‖ + γ₂‖x‖² of v_R",
};
const GAMMA2_DQLD: GainSpec = GainSpec {
    name: "gamma2",
    symbol: "γ₂",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "rad/s² per unit of ‖x‖²",
    doc: "quadratic term of the bounding function ρ(x) = γ₀ + γ₁‖x‖ + γ₂‖x‖² of v_R",
};
const EPS_DQLD: GainSpec = GainSpec {
    name: "eps",
    symbol: "ε",
    shape: Shape::Scalar,
    sign: Sign::Positive,
    unit: "unit of w = BᵀPx (P from AᵀP + PA = −I)",
    doc: "boundary-layer width: v_R = ρ w/‖w‖ for ‖w‖ > ε, ρ w/ε otherwise",
};
const A_POLE: GainSpec = GainSpec {
    name: "a",
    symbol: "a",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s",
    doc: "double closed-loop pole −a of the factorization compensator: N = 1/(s + a)², D = s²/(s + a)²",
};
const C_POLE: GainSpec = GainSpec {
    name: "c",
    symbol: "c",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s",
    doc: "third closed-loop pole −c of the factorization compensator (closed loop (s + a)²(s + c))",
};

const THETA_ERROR: GainSpec = GainSpec {
    name: "theta_error",
    symbol: "ε_θ",
    shape: Shape::Scalar,
    sign: Sign::NonNegative,
    unit: "1 (relative)",
    doc: "design assumption, not used at run time: the plant's θ is within |θ_i − θ̂_i| ≤ ε_θ|θ̂_i|",
};

const MBAR: GainSpec = GainSpec {
    name: "mbar",
    symbol: "M̄",
    shape: Shape::Matrix,
    sign: Sign::Positive,
    unit: "kg·m² (kg for prismatic joints)",
    doc: "constant symmetric positive definite inertia of the imaginary robot (M = M̄ + M̃(q)); armgen's example minimises the sampled α_M̄ for the arm",
};

const KI: GainSpec = GainSpec {
    name: "ki",
    symbol: "K_i",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1/s³",
    doc: "integral gain of the PID feedback K2 on the filtered error (Routh: k_v k_p > k_i)",
};
const WF: GainSpec = GainSpec {
    name: "wf",
    symbol: "ω_f",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "rad/s",
    doc: "natural frequency of the reference prefilter K1(s) = ω_f²/(s² + 2ζ_f ω_f s + ω_f²)",
};
const ZF: GainSpec = GainSpec {
    name: "zf",
    symbol: "ζ_f",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1",
    doc: "damping ratio of the reference prefilter K1(s)",
};

// The backstepping laws' gains are only required non-negative here: their theorems need them
// strictly positive, and a zero gain gets a FAIL report naming that condition (not a gain error).
const KV_BACKSTEP: GainSpec = GainSpec {
    sign: Sign::NonNegative,
    ..KV_TORQUE
};
const KETA_RLED: GainSpec = GainSpec {
    name: "keta",
    symbol: "K_η",
    shape: Shape::Diagonal,
    sign: Sign::NonNegative,
    unit: "V/A",
    doc: "current-error gain of the voltage law (u_E ∋ K_η η, η = I_d − I)",
};
const KS_RLFJ: GainSpec = GainSpec {
    name: "ks",
    symbol: "K_s",
    shape: Shape::Diagonal,
    sign: Sign::NonNegative,
    unit: "N·m·s/rad",
    doc: "gain of the second backstepping error s = η̇ + η + K r in the motor torque",
};

const Q1_CB: GainSpec = GainSpec {
    name: "q1",
    symbol: "Q_1",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "1 (design weight)",
    doc: "weight of the Lyapunov equation K_p R_1 + R_1 K_p = Q_1 (20a)",
};
const Q2_CB: GainSpec = GainSpec {
    name: "q2",
    symbol: "Q_2",
    shape: Shape::Diagonal,
    sign: Sign::Positive,
    unit: "s² (design weight)",
    doc: "weight of the Lyapunov equation K_v R_2 + R_2 K_v = Q_2 + 2R_1 (20b)",
};
const SIGMA_CB: GainSpec = GainSpec {
    name: "sigma",
    symbol: "Σ = diag(σᵢ²)",
    shape: Shape::ParamDiagonal,
    sign: Sign::Positive,
    unit: "design units (p̂̇ᵢ = σᵢ² φᵢᵀ(R₁e + R₂ė))",
    doc: "adaptation gains σᵢ² of the estimates p̂ (18a)",
};

/// The catalogue: the baselines first, then the robust, adaptive and advanced designs.
pub static CATALOGUE: &[ControllerSpec] = &[
    ControllerSpec {
        slug: "computed-torque",
        type_name: "ComputedTorque",
        title: "Computed-torque (inverse dynamics) control",
        family: "baseline",
        source: "Lewis, Dawson, Abdallah (2004), §4.4 (background of ch. 5)",
        doc_page: "computed-torque.md",
        gains: &[KP, KV],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/computed_torque.rs.tera"),
    },
    ControllerSpec {
        slug: "pd-gravity",
        type_name: "PdGravity",
        title: "PD control with gravity compensation (set-point regulation)",
        family: "baseline",
        source: "Takegaki & Arimoto (1981); Lewis, Dawson, Abdallah (2004), §4.5",
        doc_page: "pd-gravity.md",
        gains: &[KP_TORQUE, KV_TORQUE],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/pd_gravity.rs.tera"),
    },
    ControllerSpec {
        slug: "slotine-li",
        type_name: "SlotineLi",
        title: "Adaptive inertia-related controller (Slotine-Li)",
        family: "adaptive, ch. 6",
        source: "Slotine & Li (1987); Lewis, Dawson, Abdallah (2004), §6.3",
        doc_page: "slotine-li.md",
        gains: &[KV_TORQUE, LAMBDA, GAMMA],
        adaptive: true,
        needs: Needs::Rigid,
        template: include_str!("templates/slotine_li.rs.tera"),
    },
    ControllerSpec {
        slug: "spong-saturation",
        type_name: "SpongSaturation",
        title: "Saturation-type robust controller (Spong 1992)",
        family: "robust, ch. 5",
        source: "Spong (1992), IEEE TAC 37(11); Lewis, Dawson, Abdallah (2004), Theorem 5.3-4",
        doc_page: "spong-saturation.md",
        gains: &[KV_TORQUE, LAMBDA, RHO_THETA, EPS_BOUNDARY],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/spong_saturation.rs.tera"),
    },
    ControllerSpec {
        slug: "dawson-saturation",
        type_name: "DawsonSaturation",
        title: "Saturation-type robust controller with a quadratic bounding function (Dawson, Qu, Lewis, Dorsey 1990)",
        family: "robust, ch. 5",
        source: "Dawson, Qu, Lewis, Dorsey (1990), IJC 52; Lewis, Dawson, Abdallah (2004), Theorem 5.3-5 (reconstructed); conditions and bounds derived by armgen",
        doc_page: "dawson-saturation.md",
        gains: &[KP, KV, GAMMA0_DQLD, GAMMA1_DQLD, GAMMA2_DQLD, EPS_DQLD, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/dawson_saturation.rs.tera"),
    },
    ControllerSpec {
        slug: "sliding-mode",
        type_name: "SlidingMode",
        title: "Sliding-mode robust controller with boundary layer (Slotine)",
        family: "robust, ch. 5",
        source: "Slotine (1985), Slotine & Li (1991) ch. 7/9; Lewis, Dawson, Abdallah (2004), Theorem 5.3-2",
        doc_page: "sliding-mode.md",
        gains: &[KV_TORQUE, LAMBDA, RHO_THETA, DBAR, ETA_REACH, EPS_LAYER],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/sliding_mode.rs.tera"),
    },
    ControllerSpec {
        slug: "dcal",
        type_name: "Dcal",
        title: "Desired compensation adaptation law (DCAL)",
        family: "advanced, ch. 7",
        source: "Sadegh & Horowitz (1990); Lewis, Dawson, Abdallah (2004), §7.2, Table 7.2.1",
        doc_page: "dcal.md",
        gains: &[KV_TORQUE, KP_TORQUE, KA, GAMMA],
        adaptive: true,
        needs: Needs::Rigid,
        template: include_str!("templates/dcal.rs.tera"),
    },
    ControllerSpec {
        slug: "rcl",
        type_name: "Rcl",
        title: "Repetitive control law (RCL) with saturated learning",
        family: "advanced, ch. 7",
        source: "Sadegh, Horowitz, Kao & Tomizuka (1990); Lewis, Dawson, Abdallah (2004), §7.2, Table 7.2.2",
        doc_page: "rcl.md",
        gains: &[KV_TORQUE, KP_TORQUE, KA, KL, BETA, PERIOD],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/rcl.rs.tera"),
    },
    ControllerSpec {
        slug: "passive-spr",
        type_name: "PassiveSpr",
        title: "Passive controller with an SPR filter Λ(s) (Theorem 5.3-1)",
        family: "robust, ch. 5",
        source: "Lewis, Dawson, Abdallah (2004), Theorem 5.3-1 (structure); conditions derived by armgen after Ortega & Spong (1988), Brogliato, Landau & Lozano (1991)",
        doc_page: "passive-spr.md",
        gains: &[KV_TORQUE, KF_SPR, AF_SPR, LAMBDA],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/passive_spr.rs.tera"),
    },
    ControllerSpec {
        slug: "adaptive-ct",
        type_name: "AdaptiveCt",
        title: "Adaptive computed-torque controller with parameter projection (Craig, Hsu, Sastry)",
        family: "adaptive, ch. 6",
        source: "Craig, Hsu & Sastry (1987), IJRR 6(2); Lewis, Dawson, Abdallah (2004), §6.2; projection and conditions derived by armgen",
        doc_page: "adaptive-ct.md",
        gains: &[KP, KV, PSI, GAMMA],
        adaptive: true,
        needs: Needs::Rigid,
        template: include_str!("templates/adaptive_ct.rs.tera"),
    },
    ControllerSpec {
        slug: "adaptive-robust",
        type_name: "AdaptiveRobust",
        title: "Adaptive robust controller with an estimated quadratic bound (Table 7.3.1 type)",
        family: "advanced, ch. 7",
        source: "Lewis, Dawson, Abdallah (2004), §7.3, Table 7.3.1 (structure); law and conditions derived by armgen after Corless & Leitmann (1981/1983) and Qu & Dawson",
        doc_page: "adaptive-robust.md",
        gains: &[KV_TORQUE, LAMBDA, GAMMA_BOUND, KEPS, EPS0],
        adaptive: true,
        needs: Needs::Rigid,
        template: include_str!("templates/adaptive_robust.rs.tera"),
    },
    ControllerSpec {
        slug: "approximate-ct",
        type_name: "ApproximateCt",
        title: "Approximate computed-torque control (model with parameter error)",
        family: "adaptive, ch. 6",
        source: "Lewis, Dawson, Abdallah (2004), §6.2; explicit UUB bound derived by armgen",
        doc_page: "approximate-ct.md",
        gains: &[KP, KV, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/approximate_ct.rs.tera"),
    },
    ControllerSpec {
        slug: "lyapunov-spr",
        type_name: "LyapunovSpr",
        title: "Static Lyapunov design with SPR output (nominal computed torque, K_v = 2aI, K_p = 4aI)",
        family: "robust, ch. 5",
        source: "Lewis, Dawson, Abdallah (2004), Theorem 5.2-1 (statement not recovered); conditions derived by armgen",
        doc_page: "lyapunov-spr.md",
        gains: &[A_SPR, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/lyapunov_spr.rs.tera"),
    },
    ControllerSpec {
        slug: "craig-small-gain",
        type_name: "CraigSmallGain",
        title: "Craig's input-output design (nominal computed torque, small gain in ∞-norms)",
        family: "robust, ch. 5",
        source: "Craig (1988); Lewis, Dawson, Abdallah (2004), Theorem 5.2-2; condition derived by armgen",
        doc_page: "craig-small-gain.md",
        gains: &[KP, KV, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/craig_small_gain.rs.tera"),
    },
    ControllerSpec {
        slug: "imaginary-robot",
        type_name: "ImaginaryRobot",
        title: "Imaginary robot (constant inertia M̄, small gain in the M̄-norm)",
        family: "robust, ch. 5",
        source: "Gu & Loh (1988), IEEE J. Robotics & Automation; Lewis, Dawson, Abdallah (2004), §5.4, Theorem 5.4-1; condition derived by armgen",
        doc_page: "imaginary-robot.md",
        gains: &[KP, KV, MBAR, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/imaginary_robot.rs.tera"),
    },
    ControllerSpec {
        slug: "two-dof",
        type_name: "TwoDof",
        title: "Two-degree-of-freedom robust design (reference prefilter K1, PID feedback K2)",
        family: "robust, ch. 5",
        source: "Sugie, Yoshikawa, Osuka et al. (1988); Lewis, Dawson, Abdallah (2004), Theorem 5.2-5; condition derived by armgen",
        doc_page: "two-dof.md",
        gains: &[KP, KV, KI, WF, ZF, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/two_dof.rs.tera"),
    },
    ControllerSpec {
        slug: "spong-vidyasagar",
        type_name: "SpongVidyasagar",
        title: "Spong-Vidyasagar factorization compensator (nominal computed torque, v = C(s)e, small gain in ∞-norms)",
        family: "robust, ch. 5",
        source: "Spong & Vidyasagar (1987); Vidyasagar (1985); Lewis, Dawson, Abdallah (2004), Theorem 5.2-3; condition derived by armgen",
        doc_page: "spong-vidyasagar.md",
        gains: &[A_POLE, C_POLE, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/spong_vidyasagar.rs.tera"),
    },
    ControllerSpec {
        slug: "becker-grimm",
        type_name: "BeckerGrimm",
        title: "Becker-Grimm: the factorization compensator analysed in L2 (small gain with certified H∞ norms)",
        family: "robust, ch. 5",
        source: "Becker & Grimm (1988); Spong & Vidyasagar (1987); Lewis, Dawson, Abdallah (2004), Theorem 5.2-4; condition derived by armgen",
        doc_page: "becker-grimm.md",
        gains: &[A_POLE, C_POLE, THETA_ERROR],
        adaptive: false,
        needs: Needs::Rigid,
        template: include_str!("templates/becker_grimm.rs.tera"),
    },
    ControllerSpec {
        slug: "rled-corrective",
        type_name: "RledCorrective",
        title: "Corrective (backstepping) controller for an electrically driven arm (RLED)",
        family: "advanced, ch. 7",
        source: "Lewis, Dawson, Abdallah (2004), §7.4, Table 7.4.1 (setting); the law and its Lyapunov function derived by armgen after Dawson, Carroll & Schneider (1994), IEEE TCST 2(3)",
        doc_page: "rled-corrective.md",
        gains: &[KV_BACKSTEP, KETA_RLED],
        adaptive: false,
        needs: Needs::Motors,
        template: include_str!("templates/rled_corrective.rs.tera"),
    },
    ControllerSpec {
        slug: "rlfj-corrective",
        type_name: "RlfjCorrective",
        title: "Corrective (backstepping) controller for a flexible-joint arm (RLFJ)",
        family: "advanced, ch. 7",
        source: "Lewis, Dawson, Abdallah (2004), §7.4, Table 7.4.2 (setting); the law and its Lyapunov function derived by armgen after Spong (1987), Lozano & Brogliato (1992), Nicosia & Tomei (1990)",
        doc_page: "rlfj-corrective.md",
        gains: &[KV_BACKSTEP, KS_RLFJ],
        adaptive: false,
        needs: Needs::Elasticity,
        template: include_str!("templates/rlfj_corrective.rs.tera"),
    },
    ControllerSpec {
        slug: "campion-bastin",
        type_name: "CampionBastin",
        title: "Adaptive computed torque with parameter projection (Campion-Bastin)",
        family: "adaptive, Campion-Bastin",
        source: "Campion & Bastin (1989), Systems & Control Letters 12, eqs. (17)-(21); robustness analysis of sec. 5 made computable by armgen",
        doc_page: "campion-bastin.md",
        gains: &[KP, KV, Q1_CB, Q2_CB, SIGMA_CB],
        adaptive: true,
        needs: Needs::Rigid,
        template: include_str!("templates/campion_bastin.rs.tera"),
    },
];

/// The catalogue entry with this slug.
pub fn find(slug: &str) -> Option<&'static ControllerSpec> {
    CATALOGUE.iter().find(|c| c.slug == slug)
}

/// The slugs, for "expected one of" messages.
pub fn slugs() -> Vec<&'static str> {
    CATALOGUE.iter().map(|c| c.slug).collect()
}
