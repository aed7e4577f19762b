//! The stable-factorization compensators of Spong & Vidyasagar (1987): per joint
//! C(s) = (y1 s + y0)/(s + x0) from the Bezout identity of 1/s², the certified L∞ gains of the
//! loop they close, the small-gain numbers, and the scenario both theories built on them
//! (spong-vidyasagar and its L2 variant becker-grimm) simulate.
use crate::checks::{LmiEntry, LmiKind};
use crate::common::num;
use crate::model_error::theta_box;
use crate::scenario::{record_every, Scenario};
use crate::small_gain::fixed_point;
use crate::trajectory::Trajectory;
use armgen_certify::lmi::linf::linf_gain;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The compensator C(s) = (y1 s + y0)/(s + x0) of one joint, from the Bezout identity of the
/// coprime factorization of 1/s² with the double pole −a and the compensator pole parameter c
/// (both 1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compensator {
    /// Double closed-loop pole −a, 1/s.
    pub a: f64,
    /// Third closed-loop pole −c, 1/s.
    pub c: f64,
    /// Pole of C: x0 = c + 2a, 1/s.
    pub x0: f64,
    /// y1 = a² + 2ac, 1/s².
    pub y1: f64,
    /// y0 = a²c, 1/s³.
    pub y0: f64,
}

impl Compensator {
    /// The Q = 0 compensator for (a, c).
    pub fn new(a: f64, c: f64) -> Self {
        Compensator {
            a,
            c,
            x0: c + 2.0 * a,
            y1: a * a + 2.0 * a * c,
            y0: a * a * c,
        }
    }

    /// Coefficients (descending powers) of the closed-loop characteristic polynomial
    /// s²(s + x0) + y1 s + y0, the numerator of X D + Y N over (s + a)²(s + c).
    pub fn characteristic(&self) -> [f64; 4] {
        [1.0, self.x0, self.y1, self.y0]
    }

    /// The closed-loop maps η → (v, ė, e) in a well-scaled cascade realisation: the states
    /// w₁ = η/(s + c), w₂ = w₁/(s + a), w₃ = w₂/(s + a), so w₃ = η/Δ and
    /// e = (s + x0)w₃ = w₂ + (x0 − a)w₃, ė = s e, v = (y1 s + y0)w₃. The physical realisation
    /// (e, ė, z) has entries up to y1x0 and would make the L1 integration take steps of 1/‖A‖;
    /// the transfer functions are the same (unit test against the physical one).
    pub fn loop_system(&self, output: LoopOutput) -> Option<StateSpace> {
        let (a, c) = (self.a, self.c);
        let am = DMatrix::from_row_slice(3, 3, &[-c, 0.0, 0.0, 1.0, -a, 0.0, 0.0, 1.0, -a]);
        let b = DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.0]);
        let k = self.x0 - a;
        // ẇ₂ = w₁ − a w₂, ẇ₃ = w₂ − a w₃: v = y1ẇ₃ + y0w₃, e = w₂ + k w₃,
        // ė = ẇ₂ + k ẇ₃ = w₁ + (k − a)w₂ − a k w₃.
        let row = match output {
            LoopOutput::V => [0.0, self.y1, self.y0 - self.y1 * a],
            LoopOutput::Ed => [1.0, k - a, -a * k],
            LoopOutput::E => [0.0, 1.0, k],
        };
        StateSpace::new(
            am,
            b,
            DMatrix::from_row_slice(1, 3, &row),
            DMatrix::zeros(1, 1),
        )
        .ok()
    }

    /// The closed loop of one joint in the controller's own coordinates (e, ė, z), z the
    /// compensator state (ż = −x0 z + e, v = y1 e + (y0 − y1x0)z), input η: for checking
    /// [`Compensator::loop_system`].
    pub fn physical_loop(&self, output: LoopOutput) -> Option<StateSpace> {
        let kz = self.y0 - self.y1 * self.x0;
        let am = DMatrix::from_row_slice(
            3,
            3,
            &[0.0, 1.0, 0.0, -self.y1, 0.0, -kz, 1.0, 0.0, -self.x0],
        );
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.0]);
        let row = match output {
            LoopOutput::V => [self.y1, 0.0, kz],
            LoopOutput::Ed => [0.0, 1.0, 0.0],
            LoopOutput::E => [1.0, 0.0, 0.0],
        };
        StateSpace::new(
            am,
            b,
            DMatrix::from_row_slice(1, 3, &row),
            DMatrix::zeros(1, 1),
        )
        .ok()
    }
}

/// Which closed-loop signal a map η → · ends in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopOutput {
    /// The compensator output v.
    V,
    /// The error rate ė.
    Ed,
    /// The error e.
    E,
}

impl LoopOutput {
    /// The symbol in reports.
    pub fn symbol(self) -> &'static str {
        match self {
            LoopOutput::V => "v",
            LoopOutput::Ed => "ė",
            LoopOutput::E => "e",
        }
    }
}

/// Certified [lower, upper] L∞ gains η → v, ė, e of the closed loop (max over joints).
#[derive(Clone, Copy, Debug)]
pub struct LoopGains {
    /// η → v.
    pub v: [f64; 2],
    /// η → ė.
    pub ed: [f64; 2],
    /// η → e.
    pub e: [f64; 2],
}

/// The distinct per-joint compensators of the gains (a, c).
pub fn compensators(a: &[f64], c: &[f64]) -> Vec<Compensator> {
    let mut out: Vec<Compensator> = Vec::new();
    for (&ai, &ci) in a.iter().zip(c) {
        let k = Compensator::new(ai, ci);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// Certified L∞ gains of the loop η → v, ė, e: the loop is diagonal, so the MIMO gain in vector
/// ∞-norms is the largest joint's L1 norm. One report entry per distinct joint and output.
pub fn loop_gains(a: &[f64], c: &[f64]) -> Option<(LoopGains, Vec<LmiEntry>)> {
    let mut entries = Vec::new();
    let mut g = LoopGains {
        v: [0.0; 2],
        ed: [0.0; 2],
        e: [0.0; 2],
    };
    for k in compensators(a, c) {
        for out in [LoopOutput::V, LoopOutput::Ed, LoopOutput::E] {
            let sys = k.loop_system(out)?;
            let r = linf_gain(&sys).ok()?;
            entries.push(LmiEntry {
                id: None,
                // A computed gain that later conditions use: shown, not counted.
                role: crate::checks::Role::Figure,
                gain: None,
                name: format!(
                    "L∞ gain of the closed loop, η → {} (a = {}, c = {})",
                    out.symbol(),
                    num(k.a),
                    num(k.c)
                ),
                kind: LmiKind::LinfGain,
                a: Some(armgen_certify::lmi::linalg::rows(&sys.a)),
                b: Some(armgen_certify::lmi::linalg::rows(&sys.b)),
                c: Some(armgen_certify::lmi::linalg::rows(&sys.c)),
                d: None,
                p: None,
                value: Some(r.upper),
                verdict: Verdict::Pass,
                min_eig: None,
                tolerance: None,
                note: Some(format!(
                    "certified [{}, {}]; cascade realisation w₁ = η/(s + c), w₂ = w₁/(s + a), \
                     w₃ = w₂/(s + a); {}",
                    num(r.lower),
                    num(r.upper),
                    r.method
                )),
            });
            let slot = match out {
                LoopOutput::V => &mut g.v,
                LoopOutput::Ed => &mut g.ed,
                LoopOutput::E => &mut g.e,
            };
            slot[0] = slot[0].max(r.lower);
            slot[1] = slot[1].max(r.upper);
        }
    }
    Some((g, entries))
}

/// The small-gain numbers: h ≤ c0 + b h + q h² in ∞-norms (upper ends of the gains).
#[derive(Clone, Copy, Debug)]
pub struct SmallGain {
    /// √nβγ_v: the small-gain product of the inertia error alone.
    pub sg: [f64; 2],
    /// b = √nβγ_v + √n d1γ_ė.
    pub b: f64,
    /// q = n d2 γ_ė².
    pub q: f64,
    /// c0 = d0.
    pub c0: f64,
    /// The smaller root h* (sup ‖η‖∞), if b < 1 and (1 − b)² > 4 q c0.
    pub h: Option<f64>,
}

/// The small-gain inequality of the theorem for n joints, β and d, and the loop gains.
pub fn small_gain(n: usize, beta: f64, d: [f64; 3], g: &LoopGains) -> SmallGain {
    let rn = (n as f64).sqrt();
    let up = 1.0 + 1e-12;
    let b = (rn * beta * g.v[1] + d[1] * rn * g.ed[1]) * up;
    let q = d[2] * n as f64 * g.ed[1] * g.ed[1] * up;
    SmallGain {
        sg: [rn * beta * g.v[0], rn * beta * g.v[1]],
        b,
        q,
        c0: d[0],
        h: fixed_point(q, b, d[0]),
    }
}

/// Whether (a, c) meets every condition: the fixed point exists and γ_ė h* ≤ `speed_room`.
fn admissible(a: f64, c: f64, n: usize, beta: f64, d: [f64; 3], speed_room: f64) -> bool {
    loop_gains(&[a], &[c]).is_some_and(|(g, _)| {
        small_gain(n, beta, d, &g)
            .h
            .is_some_and(|h| g.ed[1] * h <= speed_room)
    })
}

/// The smallest a (to 0.5 %, searched over c/20 … 50c) for this c at which the theorem's
/// conditions hold (b < 1, (1 − b)² > 4q c0 and the speed box), by bisection on the certified
/// gains; the returned value is itself checked admissible. The "pole speed a > …" requirement of
/// the book's examples' kind (theirs not recovered).
pub fn smallest_a(c: f64, n: usize, beta: f64, d: [f64; 3], speed_room: f64) -> Option<f64> {
    let ok = |a: f64| admissible(a, c, n, beta, d, speed_room);
    let (mut lo, mut hi) = (c / 20.0, 50.0 * c);
    if !ok(hi) {
        return None;
    }
    if ok(lo) {
        return Some(lo);
    }
    while hi / lo > 1.005 {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The scenario shared with becker-grimm: the plant 5 % heavier than the model, zero initial
/// error (q(0) = q_d(0), q̇(0) = q̇_d(0), compensator at rest).
pub fn scenario_for(arm: &Arm, what: &str) -> Scenario {
    let traj = Trajectory::book(arm);
    let n = arm.dof();
    let eps = 0.05;
    let theta_hat = arm.theta_nominal();
    let theta_plant: Vec<f64> = theta_box(arm, &theta_hat, eps)
        .iter()
        .map(|iv| iv.hi())
        .collect();
    Scenario {
        duration: 10.0,
        dt: arm.period(),
        sampling: arm.sampling,
        q0: (0..n).map(|i| traj.joint(i, 0.0)[0]).collect(),
        qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
        theta_plant,
        theta_hat,
        disturbance: vec![0.0; n],
        disturbance_freq: 0.0,
        record_every: record_every(10.0, arm.period()),
        description: format!(
            "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
             controller uses (a corner of Θ for ε_θ = 0.05). No disturbance. Desired trajectory {}; \
             zero initial error (q(0) = q_d(0), q̇(0) = q̇_d(0)) and the compensator at rest, {}. \
             Command held over each control period; the compensator state is advanced by \
             the exact zero-order-hold rule.",
            arm.name,
            num(100.0 * eps),
            traj.describe(),
            what
        ),
        trajectory: traj,
    }
}
