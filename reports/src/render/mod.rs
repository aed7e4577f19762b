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
//!   PASS only if there is at least one check and every condition and LMI is
//!   PASS; FAIL if any is FAIL; otherwise INCONCLUSIVE.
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

use crate::verdict::Verdict;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

pub use index::{index_file, render_index, ReportSummary};
pub use json::render_json;
pub use markdown::render_markdown;
pub use svg::render_svgs;

/// A row-major matrix.
pub type Matrix = Vec<Vec<f64>>;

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
    /// Closed-loop simulation, if one was run.
    #[serde(default)]
    pub simulation: Option<Simulation>,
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
pub const SCHEMA_VERSION: u32 = 2;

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

/// A controller gain: a scalar, a vector (e.g. a diagonal) or a matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum GainValue {
    /// A scalar gain.
    Scalar(f64),
    /// A vector (for a diagonal gain matrix, its diagonal).
    Vector(Vec<f64>),
    /// A full matrix, row-major.
    Matrix(Matrix),
}

/// The theorem a report checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Theorem {
    /// Short name, e.g. "Computed-torque tracking (exponential stability)".
    pub name: String,
    /// The statement, in Markdown.
    pub statement: String,
    /// Citation (paper, section, equation numbers).
    pub source: String,
    /// Link to the derivation in the docs, relative to the report file.
    pub derivation_link: String,
}

/// The relation a condition requires between its two sides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Relation {
    /// `lhs < rhs`
    #[serde(rename = "<")]
    Lt,
    /// `lhs <= rhs`
    #[serde(rename = "<=")]
    Le,
    /// `lhs > rhs`
    #[serde(rename = ">")]
    Gt,
    /// `lhs >= rhs`
    #[serde(rename = ">=")]
    Ge,
}

impl Relation {
    /// Symbol shown in the Markdown.
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::Lt => "<",
            Relation::Le => "≤",
            Relation::Gt => ">",
            Relation::Ge => "≥",
        }
    }
}

fn default_relation() -> Relation {
    Relation::Lt
}

/// What a row of a report is, and so whether it counts toward the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// A condition of the theorem evaluated with certified numbers: counts toward the verdict.
    #[default]
    Check,
    /// Validation of an input (a gain's sign, a period matching the trajectory): shown in its own
    /// "Inputs" table and not counted as a check. It cannot make a report PASS; one that is not
    /// PASS makes the report INCONCLUSIVE (the theorem's hypotheses on its inputs are not met).
    Input,
    /// A computed number (a gain bound, a norm) that later checks use: shown, never counted.
    Figure,
    /// Evidence from simulating an implementation (not part of the theorem): counts, and a FAIL
    /// of it reads "unstable", not "not certified".
    Evidence,
}

impl Role {
    fn is_check(r: &Role) -> bool {
        *r == Role::Check
    }
}

/// One scalar condition of a theorem, `lhs <relation> rhs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// Identifier of a conclusion condition (one the theorem's conclusion needs, see
    /// [`Report::conclusions`]); `None` for the others.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// What the row is (a check, an input validation, …); default a check.
    #[serde(default, skip_serializing_if = "Role::is_check")]
    pub role: Role,
    /// Name, e.g. "Kv > 0 (damping)".
    pub name: String,
    /// Where the condition comes from (theorem, equation).
    pub source: String,
    /// Left side, evaluated with certified bounds.
    pub lhs: f64,
    /// Right side, evaluated with certified bounds.
    pub rhs: f64,
    /// Required relation between the sides (default `<`).
    #[serde(default = "default_relation")]
    pub relation: Relation,
    /// Margin, positive when the condition holds (as computed by the checker).
    pub margin: f64,
    /// Verdict of this condition.
    #[serde(deserialize_with = "de_verdict")]
    pub verdict: Verdict,
    /// Explanation, in particular of any non-PASS verdict.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// The gain (its name in the catalogue, `kv`) a user would change to fix this condition when
    /// it fails; `None` for conditions on the model alone. `controller!` points a failed
    /// condition's error at this gain. Not serialised: the report names gains in the condition
    /// text, and a new JSON field would change every report for a compile-time concern.
    #[serde(skip)]
    pub gain: Option<String>,
}

/// One model bound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundEntry {
    /// Certified enclosure `[lo, hi]`; `None` if the bound could not be
    /// certified (then it may be shown only with its sampled estimate, and
    /// anything depending on it cannot PASS).
    pub certified: Option<[f64; 2]>,
    /// Range `[min, max]` seen on samples of the region, shown beside the
    /// certified bound, never instead of it.
    #[serde(default)]
    pub sampled: Option<[f64; 2]>,
    /// How the certified bound was obtained (e.g. "interval B&B, 4096 boxes").
    pub method: String,
    /// What the bound is, e.g. "λ_min(M(q)) over the region".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// The kind of an LMI check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LmiKind {
    /// Lyapunov equation / inequality.
    Lyapunov,
    /// Strict positive realness (KYP lemma).
    Spr,
    /// L2 gain (bounded-real lemma).
    L2Gain,
    /// L∞ (peak-to-peak) gain.
    LinfGain,
    /// Anything else.
    Other,
}

impl LmiKind {
    /// The serialised name.
    pub fn as_str(self) -> &'static str {
        match self {
            LmiKind::Lyapunov => "lyapunov",
            LmiKind::Spr => "spr",
            LmiKind::L2Gain => "l2_gain",
            LmiKind::LinfGain => "linf_gain",
            LmiKind::Other => "other",
        }
    }
}

/// One LMI / SDP check with its system realization and certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LmiEntry {
    /// Identifier of a conclusion check, as for [`Condition::id`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// What the row is: a check (re-validated from its numbers, see
    /// [`LmiEntry::effective_verdict`]) or a figure (a computed gain, shown, not counted).
    #[serde(default, skip_serializing_if = "Role::is_check")]
    pub role: Role,
    /// Name of the check.
    pub name: String,
    /// Kind of the check.
    pub kind: LmiKind,
    /// System matrix `A`, where one exists.
    #[serde(rename = "A", default)]
    pub a: Option<Matrix>,
    /// Input matrix `B`, where one exists.
    #[serde(rename = "B", default)]
    pub b: Option<Matrix>,
    /// Output matrix `C`, where one exists.
    #[serde(rename = "C", default)]
    pub c: Option<Matrix>,
    /// Feedthrough `D`, where one exists.
    #[serde(rename = "D", default)]
    pub d: Option<Matrix>,
    /// The solution (certificate) `P`.
    #[serde(rename = "P", default)]
    pub p: Option<Matrix>,
    /// The value the check produced (e.g. a gain bound γ, or a margin).
    #[serde(default)]
    pub value: Option<f64>,
    /// Verdict of the check.
    #[serde(deserialize_with = "de_verdict")]
    pub verdict: Verdict,
    /// Smallest eigenvalue of the re-checked certificate (independent of the solver).
    #[serde(default)]
    pub min_eig: Option<f64>,
    /// Tolerance the re-check used.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// Explanation (solver status, why INCONCLUSIVE, what `value` means).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// The gain that decides the check, as for [`Condition::gain`] (not serialised either).
    #[serde(skip)]
    pub gain: Option<String>,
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
    /// Desired velocities (the desired-trajectory samples the issue calls `qd_des`).
    pub qd_des: Matrix,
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
}

impl Simulation {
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
    pub fn verdict(&self) -> Verdict {
        overall_verdict(&self.conditions, &self.lmis, &self.conclusions)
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

impl Relation {
    /// Whether `lhs <relation> rhs` holds (false if either side is NaN).
    pub fn holds(self, lhs: f64, rhs: f64) -> bool {
        match self {
            Relation::Lt => lhs < rhs,
            Relation::Le => lhs <= rhs,
            Relation::Gt => lhs > rhs,
            Relation::Ge => lhs >= rhs,
        }
    }
}

impl Condition {
    /// The condition with `gain` as its deciding gain (see [`Condition::gain`]).
    pub fn decided_by(mut self, gain: &str) -> Condition {
        self.gain = Some(gain.into());
        self
    }

    /// Whether a stored PASS is backed by the numbers: the relation holds on
    /// `lhs`/`rhs` and the margin is not negative (or NaN).
    pub fn pass_is_consistent(&self) -> bool {
        self.relation.holds(self.lhs, self.rhs) && self.margin >= 0.0
    }

    /// The verdict used for this condition: the stored one, except that a
    /// PASS contradicted by its own numbers counts as INCONCLUSIVE.
    pub fn effective_verdict(&self) -> Verdict {
        if self.verdict.is_pass() && !self.pass_is_consistent() {
            Verdict::Inconclusive
        } else {
            self.verdict
        }
    }
}

impl Condition {
    /// The condition as the conclusion condition `id` (see [`Report::conclusions`]).
    pub fn concludes(mut self, id: &str) -> Condition {
        self.id = Some(id.into());
        self
    }

    /// The condition as an input validation ([`Role::Input`]).
    pub fn input(mut self) -> Condition {
        self.role = Role::Input;
        self
    }
}

impl LmiEntry {
    /// The check with `gain` as its deciding gain (see [`Condition::gain`]).
    pub fn decided_by(mut self, gain: &str) -> LmiEntry {
        self.gain = Some(gain.into());
        self
    }

    /// The check as the conclusion check `id` (see [`Report::conclusions`]).
    pub fn concludes(mut self, id: &str) -> LmiEntry {
        self.id = Some(id.into());
        self
    }

    /// The entry as a figure ([`Role::Figure`]): a computed gain bound, shown, not counted.
    pub fn figure(mut self) -> LmiEntry {
        self.role = Role::Figure;
        self
    }

    /// Whether a stored PASS is backed by the entry's own numbers: a certificate `P` with a
    /// positive smallest eigenvalue for the Lyapunov, SPR and L2-gain kinds, a positive decrease
    /// (`value`) for the Lyapunov and SPR kinds, a finite `value` for the gain kinds.
    pub fn pass_is_consistent(&self) -> bool {
        let pos = |x: Option<f64>| x.is_some_and(|v| v > 0.0);
        let finite = self.value.is_some_and(f64::is_finite);
        match self.kind {
            LmiKind::Lyapunov | LmiKind::Spr => {
                self.p.is_some() && pos(self.min_eig) && pos(self.value)
            }
            LmiKind::L2Gain => self.p.is_some() && pos(self.min_eig) && finite,
            LmiKind::LinfGain | LmiKind::Other => finite,
        }
    }

    /// The verdict used for this entry: the stored one, except that a PASS contradicted by its
    /// own numbers counts as INCONCLUSIVE.
    pub fn effective_verdict(&self) -> Verdict {
        if self.verdict.is_pass() && !self.pass_is_consistent() {
            Verdict::Inconclusive
        } else {
            self.verdict
        }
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
    pub fn verdict_meaning(&self) -> &'static str {
        match self.verdict() {
            Verdict::Pass => {
                "certified: every condition the theorem's conclusion needs was evaluated with certified \
                 numbers and holds"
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
        }
    }

    /// The conclusion ids the report declares but does not back with a PASS check: missing from
    /// the checks, or present but not PASS.
    pub fn missing_conclusions(&self) -> Vec<String> {
        missing_conclusions(&self.conditions, &self.lmis, &self.conclusions)
    }
}

/// The ids of `conclusions` that no counted condition or LMI with that id backs with a PASS.
pub fn missing_conclusions(
    conditions: &[Condition],
    lmis: &[LmiEntry],
    conclusions: &[String],
) -> Vec<String> {
    conclusions
        .iter()
        .filter(|id| {
            let c = conditions.iter().any(|c| {
                c.role == Role::Check
                    && c.id.as_deref() == Some(id.as_str())
                    && c.effective_verdict().is_pass()
            });
            let l = lmis.iter().any(|l| {
                l.role == Role::Check
                    && l.id.as_deref() == Some(id.as_str())
                    && l.effective_verdict().is_pass()
            });
            !(c || l)
        })
        .cloned()
        .collect()
}

/// The overall verdict rule. Counted are the conditions and LMIs with [`Role::Check`] or
/// [`Role::Evidence`], each with its effective verdict (re-validated from its numbers):
/// * FAIL if any counted row is FAIL (for a theorem's condition: a sufficient condition is
///   violated, so the property is *not certified*; for evidence: the implementation is unstable);
/// * else INCONCLUSIVE if an input validation ([`Role::Input`]) is not PASS, if a conclusion id
///   in `conclusions` is not backed by a PASS row, if any counted row is not PASS, or if nothing
///   is counted;
/// * else PASS.
///
/// Figures ([`Role::Figure`]) never count.
pub fn overall_verdict(
    conditions: &[Condition],
    lmis: &[LmiEntry],
    conclusions: &[String],
) -> Verdict {
    let counts = |r: Role| matches!(r, Role::Check | Role::Evidence);
    let all: Vec<Verdict> = conditions
        .iter()
        .filter(|c| counts(c.role))
        .map(Condition::effective_verdict)
        .chain(
            lmis.iter()
                .filter(|l| counts(l.role))
                .map(LmiEntry::effective_verdict),
        )
        .collect();
    let inputs_ok = conditions
        .iter()
        .filter(|c| c.role == Role::Input)
        .all(|c| c.effective_verdict().is_pass());
    if all.contains(&Verdict::Fail) {
        Verdict::Fail
    } else if !all.is_empty()
        && all.iter().all(|v| v.is_pass())
        && inputs_ok
        && missing_conclusions(conditions, lmis, conclusions).is_empty()
    {
        Verdict::Pass
    } else {
        Verdict::Inconclusive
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

fn de_verdict<'de, D: Deserializer<'de>>(d: D) -> Result<Verdict, D::Error> {
    let s = String::deserialize(d)?;
    match s.as_str() {
        "PASS" => Ok(Verdict::Pass),
        "FAIL" => Ok(Verdict::Fail),
        "INCONCLUSIVE" => Ok(Verdict::Inconclusive),
        other => Err(serde::de::Error::custom(format!(
            "unknown verdict `{other}` (expected PASS, FAIL or INCONCLUSIVE)"
        ))),
    }
}

/// Significant digits shown in the Markdown.
pub const SIG_DIGITS: usize = 6;

/// Rounding direction for [`fmt_num_dir`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Round {
    /// Round to nearest.
    Nearest,
    /// Round towards −∞ (for lower ends of certified intervals).
    Down,
    /// Round towards +∞ (for upper ends of certified intervals).
    Up,
}

/// Formats a number with [`SIG_DIGITS`] significant digits, rounded to nearest.
pub fn fmt_num(x: f64) -> String {
    fmt_num_dir(x, Round::Nearest)
}

/// A side or margin of a condition as shown: [`fmt_num`], except that a side the theory could not
/// compute (NaN) reads "not computed" (the condition's note says why) instead of `NaN`.
pub fn fmt_side(x: f64) -> String {
    if x.is_nan() {
        "not computed".into()
    } else {
        fmt_num(x)
    }
}

/// Formats a number with [`SIG_DIGITS`] significant digits in the given
/// rounding direction (directed rounding is exact: the shown value is ≤ `x`
/// for [`Round::Down`] and ≥ `x` for [`Round::Up`]). Plain decimal notation for
/// magnitudes in [1e-3, 1e6), scientific otherwise; trailing zeros trimmed.
pub fn fmt_num_dir(x: f64, dir: Round) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let neg = x < 0.0;
    let a = x.abs();
    // Exact decimal expansion of `a` (an f64 has at most 767 significant digits).
    let exact = format!("{:.780e}", a);
    let (mant, exp) = exact.split_once('e').expect("scientific format");
    let mut exp: i32 = exp.parse().expect("exponent");
    let digits: Vec<u8> = mant
        .bytes()
        .filter(u8::is_ascii_digit)
        .map(|b| b - b'0')
        .collect();
    let mut n: u64 = digits[..SIG_DIGITS]
        .iter()
        .fold(0, |acc, &d| acc * 10 + u64::from(d));
    let rest = &digits[SIG_DIGITS..];
    let rest_nonzero = rest.iter().any(|&d| d != 0);
    // Direction on the magnitude: rounding `x` down means rounding |x| up when x < 0.
    let up = match dir {
        Round::Nearest => {
            rest[0] > 5 || (rest[0] == 5 && (rest[1..].iter().any(|&d| d != 0) || n % 2 == 1))
        }
        Round::Down => neg && rest_nonzero,
        Round::Up => !neg && rest_nonzero,
    };
    if up {
        n += 1;
        if n == 10u64.pow(SIG_DIGITS as u32) {
            n /= 10;
            exp += 1;
        }
    }
    let s = format_digits(n, exp);
    if neg {
        format!("-{s}")
    } else {
        s
    }
}

/// Renders the SIG_DIGITS-digit integer `n` (leading digit nonzero) times
/// 10^(exp - SIG_DIGITS + 1).
fn format_digits(n: u64, exp: i32) -> String {
    let ds = n.to_string();
    debug_assert_eq!(ds.len(), SIG_DIGITS);
    if (-3..6).contains(&exp) {
        let s = if exp >= 0 {
            let int_len = exp as usize + 1;
            format!("{}.{}", &ds[..int_len], &ds[int_len..])
        } else {
            format!("0.{}{}", "0".repeat((-exp - 1) as usize), ds)
        };
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let frac = ds[1..].trim_end_matches('0');
        if frac.is_empty() {
            format!("{}e{}", &ds[..1], exp)
        } else {
            format!("{}.{}e{}", &ds[..1], frac, exp)
        }
    }
}

/// Formats a certified interval outwards: `[lo↓, hi↑]`.
pub fn fmt_interval_outward(iv: [f64; 2]) -> String {
    format!(
        "[{}, {}]",
        fmt_num_dir(iv[0], Round::Down),
        fmt_num_dir(iv[1], Round::Up)
    )
}

/// Formats an interval to nearest: `[lo, hi]`.
pub fn fmt_interval(iv: [f64; 2]) -> String {
    format!("[{}, {}]", fmt_num(iv[0]), fmt_num(iv[1]))
}

/// Formats a vector `[a, b, …]`.
pub fn fmt_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| fmt_num(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Formats a gain value.
pub fn fmt_gain(g: &GainValue) -> String {
    match g {
        GainValue::Scalar(x) => fmt_num(*x),
        GainValue::Vector(v) => fmt_vec(v),
        GainValue::Matrix(m) => {
            let rows: Vec<String> = m.iter().map(|r| fmt_vec(r)).collect();
            format!("[{}]", rows.join(", "))
        }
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
