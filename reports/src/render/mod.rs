//! Report rendering: the data model of one verification report and its
//! renderings — Markdown (tera templates), JSON (every number, exactly),
//! SVG plots (plotters) and a per-arm index page.
//!
//! The model is made of plain serde structs so that the code that computes
//! bounds, LMIs and simulations can convert its own types into it. Rendering is
//! pure: [`report_files`] returns `(relative path, contents)` pairs and writes
//! nothing; the single writer is `armgen_gen::write::write_all`.
//!
//! Conventions:
//! * Matrices are row-major `Vec<Vec<f64>>`; simulation signals are time-major
//!   (`q[k][j]` is joint `j` at time `t[k]`).
//! * The overall verdict is **computed** by [`overall_verdict`], never stored:
//!   FAIL if any counted row (a check or evidence) is FAIL; PASS only if there is
//!   at least one counted row, every one is PASS, every input validation is PASS
//!   and every conclusion condition the theorem declares is present and PASS;
//!   otherwise INCONCLUSIVE. Inputs and figures are shown but not counted.
//! * Markdown shows numbers with 6 significant digits; certified interval
//!   bounds are rounded *outwards* (lower end down, upper end up) so the shown
//!   interval still contains the certified one. The JSON holds the exact `f64`
//!   values (shortest round-trip form). JSON cannot represent non-finite
//!   numbers: serde_json writes them as `null`.
//! * Nothing time-dependent is rendered except the optional [`Report::timing`],
//!   which appears only under the top-level JSON key `timing` (never in the
//!   Markdown), so determinism tests can strip that key.

pub mod index;
pub mod json;
pub mod markdown;
pub mod svg;

#[cfg(test)]
mod tests;

use armgen_certify::verdict::Verdict;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

// The check data and the number formatting live beside the theories (`armgen-theory`), which
// fill them in without depending on rendering; re-exported here as part of a report's model.
pub use armgen_theory::checks::{
    missing_conclusions, overall_verdict, BoundEntry, Claim, Condition, Coverage, GainValue,
    Implementation, ImplementationRow, LmiEntry, LmiKind, Matrix, Relation, Role, Signal, Theorem,
    Uncertainty,
};
pub use armgen_theory::format::{
    fmt_gain, fmt_interval, fmt_interval_outward, fmt_num, fmt_num_dir, fmt_side, fmt_vec, Round,
    SIG_DIGITS,
};

pub use index::{index_file, render_index, ReportSummary};
pub use json::render_json;
pub use markdown::render_markdown;
pub use svg::render_svgs;

/// One verification report: an arm, a controller and everything used to reach
/// the verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Arm name (directory under `reports/out/`).
    pub arm: String,
    /// The arm's description file, repository-relative (e.g. `arms/two_link.toml`).
    pub arm_source: String,
    /// Controller name (file stem of the report).
    pub controller: String,
    /// Controller gains by name (`BTreeMap`: deterministic order).
    #[serde(default)]
    pub gains: BTreeMap<String, GainValue>,
    /// The theorem whose conditions are checked.
    pub theorem: Theorem,
    /// Assumptions of the theorem, in Markdown (one item each).
    #[serde(default)]
    pub assumptions: Vec<String>,
    /// Scalar conditions of the theorem.
    #[serde(default)]
    pub conditions: Vec<Condition>,
    /// Model bounds used, by name; the eigenvalue bounds of `M` are `mu1`, `mu2`.
    #[serde(default)]
    pub bounds: BTreeMap<String, BoundEntry>,
    /// LMI / Lyapunov / SPR / gain checks.
    #[serde(default)]
    pub lmis: Vec<LmiEntry>,
    /// Free text (Markdown) describing the certificates and how they were re-checked.
    #[serde(default)]
    pub certificates: String,
    /// The control period T the report verifies, s: the controller runs every T with its command
    /// held, in the simulation as on the robot (`None` in reports older than schema 4).
    #[serde(default)]
    pub control_period: Option<f64>,
    /// How the implemented loop obtains q̇ and when its command acts (`None` in reports older
    /// than schema 7).
    #[serde(default)]
    pub sampling: Option<armgen_gen::model::Sampling>,
    /// The check of the implemented loop at that period (`None` in reports older than schema 4,
    /// which read as not verified).
    #[serde(default)]
    pub implementation: Option<Implementation>,
    /// The parameter set the verdict covers beside the declared one (`None` in reports older
    /// than schema 5).
    #[serde(default)]
    pub uncertainty: Option<Uncertainty>,
    /// Closed-loop simulation, if one was run.
    #[serde(default)]
    pub simulation: Option<Simulation>,
    /// The bounds the theorem concludes for the scenario's run, each beside what the simulation
    /// showed ([`ClaimCheck::of`]; empty in reports older than schema 6).
    #[serde(default)]
    pub claims: Vec<ClaimCheck>,
    /// Ids of the conclusion conditions the theorem needs ([`Condition::id`], [`LmiEntry::id`]):
    /// a report in which one of them is missing or not PASS cannot PASS.
    #[serde(default)]
    pub conclusions: Vec<String>,
    /// Provenance: the armgen version, a hash of the description, the JSON schema version.
    #[serde(default)]
    pub provenance: Provenance,
    /// The exact command that regenerates this report.
    pub regenerate: String,
    /// Wall-clock timings (seconds) by phase. Emitted only under the JSON key
    /// `timing`, never in the Markdown, so that everything else is deterministic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<BTreeMap<String, f64>>,
}

/// The version of the report's JSON layout; raised whenever a field changes meaning or is added.
pub const SCHEMA_VERSION: u32 = 7;

/// Where a report comes from.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Provenance {
    /// armgen version (`CARGO_PKG_VERSION` of the reports crate) that wrote the report.
    pub armgen_version: String,
    /// FNV-1a 64-bit hash (hex) of the validated description, see [`description_hash`].
    pub description_hash: String,
    /// [`SCHEMA_VERSION`] of the JSON.
    pub schema_version: u32,
}

impl Provenance {
    /// The provenance of a report made now from a description whose canonical text is `canonical`.
    pub fn new(canonical: &str) -> Provenance {
        Provenance {
            armgen_version: env!("CARGO_PKG_VERSION").into(),
            description_hash: description_hash(canonical),
            schema_version: SCHEMA_VERSION,
        }
    }
}

/// FNV-1a 64-bit hash of `text`, as 16 hex digits (identifies a description; not cryptographic).
pub fn description_hash(text: &str) -> String {
    use std::hash::Hasher;
    let mut h = fnv::FnvHasher::default();
    h.write(text.as_bytes());
    format!("{:016x}", h.finish())
}

/// Closed-loop simulation samples, time-major.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Joint positions `q[k][j]`.
    pub q: Matrix,
    /// Desired positions.
    #[serde(default)]
    pub q_des: Matrix,
    /// Desired velocities (the desired-trajectory samples `q̇_d(t_k)`, named `qd_des` in the JSON).
    pub qd_des: Matrix,
    /// Joint velocities `q̇[k][j]` (empty in reports older than schema 6: the velocity claims are
    /// then not observed).
    #[serde(default)]
    pub qd: Matrix,
    /// Tracking error `e = q_des - q` (or as the controller defines it).
    pub e: Matrix,
    /// Joint torques.
    pub tau: Matrix,
    /// Parameter estimates, where the controller has them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta_hat: Option<Matrix>,
    /// What was simulated: plant, unmodelled effects, integrator, step.
    #[serde(default)]
    pub description: String,
    /// Time (s) at which the run stopped before its end (a non-finite state, a singular mass
    /// matrix); `null` in the JSON when it ran to the end. The samples go up to the stop.
    #[serde(default)]
    pub stopped_at: Option<f64>,
    /// Why the run stopped, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_cause: Option<String>,
    /// The first sample whose command exceeded a joint's effort limit (the plant received the
    /// limit); absent when the command stayed within every limit the arm declares.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort_exceeded: Option<EffortExceeded>,
    /// Each joint's effort limit the run was held to (N·m or N; `null` for a joint without one),
    /// drawn on the torque plot; absent when the arm declares none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort_limits: Option<Vec<Option<f64>>>,
}

/// A command beyond a joint's effort limit: the loop ran saturated, which the theorems do not
/// cover.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EffortExceeded {
    /// Time of the sample, s.
    pub t: f64,
    /// The joint's index in q (0-based).
    pub joint: usize,
    /// The commanded torque (N·m) or force (N).
    pub tau: f64,
    /// The joint's effort limit, same unit.
    pub limit: f64,
}

impl EffortExceeded {
    /// [`EffortExceeded::describe`] as a sentence of its own, in bold, for a simulation's
    /// description.
    pub fn sentence(&self) -> String {
        let d = self.describe();
        let mut c = d.chars();
        let first = c.next().map(|f| f.to_uppercase().collect::<String>());
        format!("**{}{}.**", first.unwrap_or_default(), c.as_str())
    }

    /// One sentence: when, which joint, by how much.
    pub fn describe(&self) -> String {
        format!(
            "the command exceeded the effort limit of joint {} at t = {} s (|τ| = {} > {}); the \
             plant received at most the limits",
            self.joint + 1,
            fmt_num(self.t),
            fmt_num(self.tau.abs()),
            fmt_num(self.limit)
        )
    }
}

/// A [`Claim`] of the theorem beside the report's simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimCheck {
    /// The claim.
    #[serde(flatten)]
    pub claim: Claim,
    /// For a bound that holds for all t, the largest value of the signal over the recorded
    /// samples and its time (s); for an ultimate bound, the value at the last sample and its
    /// time. `None` when the run has no samples of it (no simulation, or no velocity samples).
    pub observed: Option<[f64; 2]>,
    /// For a bound that holds for all t: PASS when no recorded sample exceeds it; FAIL when one
    /// does while the claims are established ([`Report::claims_basis`] PASS: the run contradicts
    /// the report's claim); INCONCLUSIVE when one does but they are not. `None` for an
    /// ultimate bound (a finite run cannot check it) or when nothing was observed.
    #[serde(default, deserialize_with = "armgen_theory::checks::de_opt_verdict")]
    pub verdict: Option<Verdict>,
}

impl ClaimCheck {
    /// `claim` checked against `sim`, the claims resting on `basis` ([`Report::claims_basis`]).
    pub fn of(claim: Claim, sim: Option<&Simulation>, basis: Verdict) -> ClaimCheck {
        let observed = sim.and_then(|s| {
            if claim.for_all_t {
                s.peak(claim.signal)
            } else {
                Some([*s.signal(claim.signal)?.last()?, *s.t.last()?])
            }
        });
        let verdict = match observed {
            Some([peak, _]) if claim.for_all_t && claim.value.is_finite() => {
                // A sample at rounding level above the bound is not a contradiction.
                let held = peak <= claim.value * (1.0 + 1e-9) + 1e-12;
                Some(match (held, basis) {
                    (true, _) => Verdict::Pass,
                    (false, Verdict::Pass) => Verdict::Fail,
                    (false, _) => Verdict::Inconclusive,
                })
            }
            _ => None,
        };
        ClaimCheck {
            claim,
            observed,
            verdict,
        }
    }
}

impl Simulation {
    /// A simulation with no samples yet, described by `description`, that has not stopped.
    pub fn empty(description: String) -> Simulation {
        Simulation {
            t: Vec::new(),
            q: Vec::new(),
            q_des: Vec::new(),
            qd_des: Vec::new(),
            qd: Vec::new(),
            e: Vec::new(),
            tau: Vec::new(),
            theta_hat: None,
            description,
            stopped_at: None,
            stop_cause: None,
            effort_exceeded: None,
            effort_limits: None,
        }
    }

    /// The same simulation without samples (description, estimates' presence and outcome kept).
    pub fn clone_empty(&self) -> Simulation {
        Simulation {
            theta_hat: self.theta_hat.as_ref().map(|_| Vec::new()),
            stopped_at: self.stopped_at,
            stop_cause: self.stop_cause.clone(),
            ..Simulation::empty(self.description.clone())
        }
    }

    /// Appends `other`'s samples after this one's.
    pub fn append(&mut self, other: Simulation) {
        self.t.extend(other.t);
        self.q.extend(other.q);
        self.q_des.extend(other.q_des);
        self.qd_des.extend(other.qd_des);
        self.qd.extend(other.qd);
        self.e.extend(other.e);
        self.tau.extend(other.tau);
        if let (Some(a), Some(b)) = (&mut self.theta_hat, other.theta_hat) {
            a.extend(b);
        }
    }

    /// Checks that every signal has one row per sample time and rows of equal width.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.t.len();
        let mut signals: Vec<(&str, &Matrix)> = vec![
            ("q", &self.q),
            ("qd_des", &self.qd_des),
            ("e", &self.e),
            ("tau", &self.tau),
        ];
        if !self.q_des.is_empty() {
            signals.push(("q_des", &self.q_des));
        }
        if !self.qd.is_empty() {
            signals.push(("qd", &self.qd));
        }
        if let Some(th) = &self.theta_hat {
            signals.push(("theta_hat", th));
        }
        for (name, m) in signals {
            if m.len() != n {
                return Err(format!("simulation.{name} has {} rows, t has {n}", m.len()));
            }
            if let Some(w) = m.first().map(Vec::len) {
                if m.iter().any(|r| r.len() != w) {
                    return Err(format!("simulation.{name} has rows of different widths"));
                }
            }
        }
        Ok(())
    }
}

impl Report {
    /// The overall verdict, computed from the conditions, LMIs and conclusions (see
    /// [`overall_verdict`]).
    ///
    /// A simulation that stopped (diverged, or left the set where the model is defined) is
    /// evidence that the loop as implemented (sampled, on the simulated plant) is unstable, so
    /// the report is FAIL whatever the theorem's conditions say: the theorem is continuous-time
    /// and the run is not.
    ///
    /// The overall verdict combines the three parts: FAIL if the simulation stopped, the
    /// implementation is unstable or the theorem is not certified; PASS only when the theorem, the
    /// implementation and the simulation all PASS; INCONCLUSIVE otherwise.
    pub fn verdict(&self) -> Verdict {
        if self.simulation_stop().is_some()
            || self.implementation_verdict() == Verdict::Fail
            || self.contradicted_claim().is_some()
        {
            return Verdict::Fail;
        }
        match (self.theorem_verdict(), self.implementation_verdict()) {
            (Verdict::Fail, _) => Verdict::Fail,
            // A run that needed more than a joint's effort is not the loop the theorem covers.
            (Verdict::Pass, Verdict::Pass) if self.effort_exceeded().is_none() => Verdict::Pass,
            _ => Verdict::Inconclusive,
        }
    }

    /// The first claim of a PASS theorem that the simulation exceeded, if any.
    pub fn contradicted_claim(&self) -> Option<&ClaimCheck> {
        self.claims
            .iter()
            .find(|c| c.verdict == Some(Verdict::Fail))
    }

    /// The simulation's first command beyond a joint's effort limit, if it had one.
    pub fn effort_exceeded(&self) -> Option<&EffortExceeded> {
        self.simulation.as_ref()?.effort_exceeded.as_ref()
    }

    /// The verdict of the implemented loop at the control period (INCONCLUSIVE when the report
    /// has no implementation check).
    pub fn implementation_verdict(&self) -> Verdict {
        self.implementation
            .as_ref()
            .map_or(Verdict::Inconclusive, |i| i.verdict)
    }

    /// Which part decided a verdict that is not PASS: "theorem", "implementation" or
    /// "simulation" (the first that is not PASS, simulation first when it stopped).
    pub fn deciding_part(&self) -> Option<&'static str> {
        if self.simulation_stop().is_some() {
            return Some("simulation");
        }
        if self.implementation_verdict() == Verdict::Fail {
            return Some("implementation");
        }
        if self.contradicted_claim().is_some() {
            return Some("simulation");
        }
        if self.implementation_verdict() == Verdict::Fail {
            return Some("implementation");
        }
        if self.theorem_verdict() != Verdict::Pass {
            return Some("theorem");
        }
        if self.implementation_verdict() != Verdict::Pass {
            return Some("implementation");
        }
        self.effort_exceeded().map(|_| "simulation")
    }

    /// What the claims of the run rest on: PASS when the theorem and the implemented loop are
    /// both PASS (the claims then hold for the sampled loop the simulation runs), FAIL when the
    /// theorem is not certified, INCONCLUSIVE otherwise.
    pub fn claims_basis(&self) -> Verdict {
        match (self.theorem_verdict(), self.implementation_verdict()) {
            (Verdict::Pass, Verdict::Pass) => Verdict::Pass,
            (Verdict::Fail, _) => Verdict::Fail,
            _ => Verdict::Inconclusive,
        }
    }

    /// The verdict of the theorem's conditions alone (see [`overall_verdict`]), without the
    /// simulation.
    pub fn theorem_verdict(&self) -> Verdict {
        overall_verdict(&self.conditions, &self.lmis, &self.conclusions)
    }

    /// The simulation in a few words: `ran to t = 10 s`, `stopped at t = 0.001 s`, or `none`.
    pub fn simulation_outcome(&self) -> String {
        match (&self.simulation, self.simulation_stop()) {
            (_, Some((t, _))) => format!("stopped at t = {} s", fmt_num(t)),
            (Some(s), None) => match (s.t.last(), &s.effort_exceeded) {
                (Some(&t), None) => format!("ran to t = {} s", fmt_num(t)),
                (Some(&t), Some(x)) => format!(
                    "ran to t = {} s, saturated (joint {} from t = {} s)",
                    fmt_num(t),
                    x.joint + 1,
                    fmt_num(x.t)
                ),
                (None, _) => "no samples".into(),
            },
            (None, None) => "none".into(),
        }
    }

    /// When (s) and why the simulation stopped before its end, if it did.
    pub fn simulation_stop(&self) -> Option<(f64, &str)> {
        let s = self.simulation.as_ref()?;
        let t = s.stopped_at?;
        Some((t, s.stop_cause.as_deref().unwrap_or("the run stopped")))
    }

    /// File stem of this report's files (the controller name, made path-safe).
    pub fn file_stem(&self) -> String {
        slug(&self.controller)
    }

    /// Directory of this report's files, relative to `reports/out/`.
    pub fn dir(&self) -> PathBuf {
        PathBuf::from(slug(&self.arm))
    }
}

impl Report {
    /// The report as rendered: every condition whose stored PASS contradicts
    /// its numbers is downgraded to INCONCLUSIVE, with a note saying so. All
    /// renderers render this form.
    pub fn normalized(&self) -> Report {
        let mut r = self.clone();
        for c in &mut r.conditions {
            let v = c.effective_verdict();
            if v != c.verdict {
                let why = format!(
                    "stored verdict {} contradicts its own numbers (needs lhs {} rhs and margin ≥ 0); counted as {}",
                    c.verdict,
                    c.relation.symbol(),
                    v
                );
                c.note = Some(match c.note.take() {
                    Some(n) => format!("{n} ({why})"),
                    None => why,
                });
                c.verdict = v;
            }
        }
        for l in &mut r.lmis {
            let v = l.effective_verdict();
            if v != l.verdict {
                let why = format!(
                    "stored verdict {} is not backed by its own numbers (needs a certificate with \
                     λ_min > 0 and a positive, finite value); counted as {}",
                    l.verdict, v
                );
                l.note = Some(match l.note.take() {
                    Some(n) => format!("{n} ({why})"),
                    None => why,
                });
                l.verdict = v;
            }
        }
        r
    }

    /// The effective verdicts of the rows that count ([`Role::Check`], [`Role::Evidence`]).
    pub fn counted_verdicts(&self) -> Vec<Verdict> {
        let counts = |r: Role| matches!(r, Role::Check | Role::Evidence);
        self.conditions
            .iter()
            .filter(|c| counts(c.role))
            .map(Condition::effective_verdict)
            .chain(
                self.lmis
                    .iter()
                    .filter(|l| counts(l.role))
                    .map(LmiEntry::effective_verdict),
            )
            .collect()
    }

    /// The overall verdict in words: PASS is "certified"; FAIL is "not certified (a sufficient
    /// condition fails)" when a condition of the theorem fails, "unstable" when only evidence
    /// from an implementation or simulation does; INCONCLUSIVE is "not decided".
    pub fn verdict_meaning(&self) -> String {
        let meaning = self.verdict_meaning_alone();
        match (self.verdict(), self.uncertainty.as_ref().map(Uncertainty::coverage)) {
            (Verdict::Pass, Some(Coverage::Point)) => format!(
                "{meaning}; for the model's parameters θ̂ only: no parameter error is covered (not robust)"
            ),
            (Verdict::Pass, Some(Coverage::Smaller(share))) => format!(
                "{meaning}; for parameters in a box smaller than the declared one (at least {} % of \
                 each declared interval, see Parameter set)",
                fmt_num(100.0 * share)
            ),
            _ => meaning,
        }
    }

    /// [`Report::verdict_meaning`] without the parameter set's qualifier.
    fn verdict_meaning_alone(&self) -> String {
        if let Some((t, why)) = self.simulation_stop() {
            return format!(
                "unstable: the simulation stopped at t = {} s ({why}), although it was to run \
                 longer; the loop as implemented does not converge from this start",
                fmt_num(t)
            );
        }
        if let Some(imp) = &self.implementation {
            if imp.verdict == Verdict::Fail {
                return format!("unstable: the implemented loop is {}", imp.summary);
            }
        }
        if let Some(c) = self.contradicted_claim() {
            let [peak, t] = c.observed.unwrap_or([f64::NAN, f64::NAN]);
            return format!(
                "contradicted: the theorem concludes {} ≤ {} ({}), but the simulated loop reached {} \
                 at t = {} s",
                c.claim.signal.symbol(),
                fmt_num(c.claim.value),
                c.claim.name,
                fmt_num(peak),
                fmt_num(t)
            );
        }
        if let Some(imp) = &self.implementation {
            if self.theorem_verdict() == Verdict::Pass && imp.verdict != Verdict::Pass {
                return format!(
                    "not decided: the theorem's conditions hold, but the implemented loop is {}",
                    imp.summary
                );
            }
        } else if self.theorem_verdict() == Verdict::Pass {
            return "not decided: the theorem's conditions hold, but the report has no check of the \
                    implemented (sampled) loop"
                .into();
        }
        if let (Some(x), Verdict::Pass, Verdict::Pass) = (
            self.effort_exceeded(),
            self.theorem_verdict(),
            self.implementation_verdict(),
        ) {
            return format!(
                "not decided: the theorem's conditions hold and the implemented loop is certified, \
                 but in the simulation {}; the theorems assume the command is delivered",
                x.describe()
            );
        }
        let words = match self.verdict() {
            Verdict::Pass => {
                "certified: every condition the theorem's conclusion needs was evaluated with certified \
                 numbers and holds, the implemented loop at its control period is certified, and the \
                 simulation ran to its end in the region"
            }
            Verdict::Fail => {
                let check_fails = self
                    .conditions
                    .iter()
                    .filter(|c| c.role == Role::Check)
                    .map(Condition::effective_verdict)
                    .chain(
                        self.lmis
                            .iter()
                            .filter(|l| l.role == Role::Check)
                            .map(LmiEntry::effective_verdict),
                    )
                    .any(|v| v == Verdict::Fail);
                if check_fails {
                    "not certified (a sufficient condition fails): the theorem does not apply with \
                     these gains and bounds; the closed loop may still be stable"
                } else {
                    "unstable: evidence from the implementation or its simulation shows the loop \
                     does not converge"
                }
            }
            Verdict::Inconclusive => {
                "not decided: a condition, an input or a conclusion the theorem needs could not be \
                 evaluated or is decided only at rounding level"
            }
        };
        words.to_string()
    }

    /// The conclusion ids the report declares but does not back with a PASS check: missing from
    /// the checks, or present but not PASS.
    pub fn missing_conclusions(&self) -> Vec<String> {
        missing_conclusions(&self.conditions, &self.lmis, &self.conclusions)
    }
}

/// All files of one report, paths relative to `reports/out/`:
/// `<arm>/<controller>.md`, `<arm>/<controller>.json` and the SVG plots
/// `<arm>/<controller>-*.svg`. Pure; writes nothing.
pub fn report_files(report: &Report) -> Vec<(PathBuf, String)> {
    let dir = report.dir();
    let stem = report.file_stem();
    let mut files = vec![
        (dir.join(format!("{stem}.md")), render_markdown(report)),
        (dir.join(format!("{stem}.json")), render_json(report)),
    ];
    files.extend(
        render_svgs(report)
            .into_iter()
            .map(|(name, svg)| (dir.join(name), svg)),
    );
    files
}

/// Makes a name path-safe: keeps ASCII letters, digits, `-`, `_` and `.`
/// (not leading), replaces everything else by `-`.
pub fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '-'
            }
        })
        .collect();
    let s = s.trim_start_matches('.').to_string();
    if s.is_empty() {
        "unnamed".to_string()
    } else {
        s
    }
}

/// Per-joint summary of a simulation (shown in the Markdown, included in the JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointSummary {
    /// Joint index, from 1.
    pub joint: usize,
    /// max_k |e_j(t_k)|.
    pub max_abs_e: f64,
    /// |e_j| at the last sample.
    pub final_abs_e: f64,
    /// max_k |τ_j(t_k)|.
    pub max_abs_tau: f64,
}

/// Summary of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSummary {
    /// Number of samples.
    pub samples: usize,
    /// First sample time.
    pub t_start: f64,
    /// Last sample time.
    pub t_end: f64,
    /// Per-joint figures.
    pub joints: Vec<JointSummary>,
}

fn col_max_abs(m: &Matrix, j: usize) -> f64 {
    m.iter().filter_map(|r| r.get(j)).fold(0.0_f64, |acc, &x| {
        if x.is_nan() {
            f64::NAN
        } else {
            acc.max(x.abs())
        }
    })
}

impl Simulation {
    /// The value of `signal` at each sample (`None` when the run has no velocity samples and the
    /// signal needs them). A non-finite sample gives +∞.
    pub fn signal(&self, signal: Signal) -> Option<Vec<f64>> {
        let needs_qd = matches!(signal, Signal::Ed | Signal::EdInf | Signal::X);
        if needs_qd && self.qd.len() != self.t.len() {
            return None;
        }
        let two = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
        let inf = |v: &mut dyn Iterator<Item = f64>| v.map(f64::abs).fold(0.0, f64::max);
        let out = (0..self.t.len())
            .map(|k| {
                let e = || self.e[k].iter().copied();
                let ed = || self.qd_des[k].iter().zip(&self.qd[k]).map(|(d, v)| d - v);
                let x = match signal {
                    Signal::E => two(&mut e()),
                    Signal::EInf => inf(&mut e()),
                    Signal::Ed => two(&mut ed()),
                    Signal::EdInf => inf(&mut ed()),
                    Signal::X => two(&mut e().chain(ed())),
                };
                if x.is_finite() {
                    x
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        Some(out)
    }

    /// The largest value of `signal` over the samples and the time of its first occurrence, s.
    pub fn peak(&self, signal: Signal) -> Option<[f64; 2]> {
        let v = self.signal(signal)?;
        let (k, &x) = v
            .iter()
            .enumerate()
            .fold(None, |best: Option<(usize, &f64)>, (k, x)| match best {
                Some((_, b)) if b >= x => best,
                _ => Some((k, x)),
            })?;
        Some([x, self.t[k]])
    }

    /// Computes the per-joint summary (NaN propagates, so a diverged run shows NaN).
    pub fn summary(&self) -> SimSummary {
        let n_joints = self
            .e
            .first()
            .map(Vec::len)
            .unwrap_or(0)
            .max(self.tau.first().map(Vec::len).unwrap_or(0));
        let joints = (0..n_joints)
            .map(|j| JointSummary {
                joint: j + 1,
                max_abs_e: col_max_abs(&self.e, j),
                final_abs_e: self
                    .e
                    .last()
                    .and_then(|r| r.get(j))
                    .map_or(f64::NAN, |x| x.abs()),
                max_abs_tau: col_max_abs(&self.tau, j),
            })
            .collect();
        SimSummary {
            samples: self.t.len(),
            t_start: self.t.first().copied().unwrap_or(f64::NAN),
            t_end: self.t.last().copied().unwrap_or(f64::NAN),
            joints,
        }
    }
}
