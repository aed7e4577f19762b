//! armgen-theory: the controller theories and what their checks produce.
//!
//! For each catalogue controller, its theorem (statement, assumptions, source), the conditions
//! the theorem puts on the gains, evaluated with certified model bounds and LMIs
//! (`armgen-certify`), and the simulation scenario its report runs. No rendering: the check data
//! ([`checks`]) are plain serde structs that `armgen-reports` renders and `armgen::controller!`
//! ([`macro_api`]) turns into compile errors.
//!
//! One module per controller; [`theory`] finds one by slug. A controller's module uses the shared
//! modules, never another controller's: the model bounds of an arm (computed once and reused by
//! every controller) are here; [`common`] has the sound three-valued comparison of
//! interval-valued sides, the gain checks and the room a trajectory leaves in the joint box;
//! [`model_error`] the model-error prologue of the designs with a model θ̂ ≠ θ; [`small_gain`]
//! the certified L∞ gains of the PD error loop; [`compensator`] the Spong–Vidyasagar
//! compensators; [`zeta`] the DCAL/RCL constants ζ1..ζ4.
//!
//! * [`checks`]: theorem, conditions, bound and LMI entries; [`format`](mod@format): the number formatting
//!   their notes and the reports share.
//! * [`trajectory`], [`scenario`]: desired trajectories and what a report simulates (the crate
//!   `armgen-sim` runs it with the generated code: this crate does not depend on the runtime, so
//!   that the `armgen::controller!` proc-macro can use it).
//! * [`sampled`]: the check of the implemented loop (the controller at its control period, the
//!   command held), apart from the theorem.
//! * [`macro_api`]: the library side of `armgen::controller!` (compile-time checked controllers).

pub mod checks;
pub mod format;
pub mod macro_api;
pub mod scenario;
pub mod trajectory;

pub mod adaptive_ct;
pub mod adaptive_robust;
pub mod approximate_ct;
pub mod becker_grimm;
pub mod campion_bastin;
pub mod common;
pub mod compensator;
pub mod computed_torque;
pub mod craig_small_gain;
pub mod dawson_saturation;
pub mod dcal;
pub mod effort;
pub mod imaginary_robot;
pub mod lyapunov_spr;
pub mod model_error;
pub mod passive_spr;
pub mod pd_gravity;
pub mod rcl;
pub mod rled_corrective;
pub mod rlfj_corrective;
pub mod sampled;
pub mod sliding_mode;
pub mod slotine_li;
pub mod small_gain;
pub mod spong_saturation;
pub mod spong_vidyasagar;
pub mod two_dof;
pub mod zeta;

use crate::checks::{BoundEntry, Condition, LmiEntry, Theorem};
use crate::scenario::Scenario;
use armgen_certify::bounds::model_error::ModelErrorBounds;
use armgen_certify::bounds::{arm_bounds, ModelBounds, ModelBoundsOptions, ThetaRange};
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{ControllerSpec, GainInput, Gains};
use armgen_gen::dynamics::Dynamics;
use armgen_gen::model::{Arm, Sampling};
use std::collections::BTreeMap;
use std::sync::{Mutex, OnceLock};

/// What a theory's check may use: the arm, its symbolic dynamics, and its model bounds (computed
/// on first use, once per θ range, shared by all controllers of a report run).
pub struct Context<'a> {
    /// The arm.
    pub arm: &'a Arm,
    /// Its symbolic dynamics (the same expressions the generated code evaluates).
    pub dynamics: &'a Dynamics,
    /// The control period T the implemented loop runs at, s: the arm's
    /// ([`Arm::period`]) unless [`Context::with_period`] says otherwise.
    pub period: f64,
    /// How the implemented loop obtains q̇ and when its command acts: the arm's
    /// ([`Arm::sampling`]) unless [`Context::with_sampling`] says otherwise.
    pub sampling: Sampling,
    nominal: OnceLock<Result<ModelBounds, String>>,
    uncertain: OnceLock<Result<ModelBounds, String>>,
    /// Model-error bounds by (θ̂, ε_θ) bit patterns: eight theories use the same ones.
    model_errors: Mutex<ModelErrorCache>,
}

type ModelErrorCache = BTreeMap<(Vec<u64>, u64), Result<ModelErrorBounds, String>>;

impl<'a> Context<'a> {
    /// A context for `arm` with dynamics `dynamics`.
    pub fn new(arm: &'a Arm, dynamics: &'a Dynamics) -> Context<'a> {
        Context {
            arm,
            dynamics,
            period: arm.period(),
            sampling: arm.sampling,
            nominal: OnceLock::new(),
            uncertain: OnceLock::new(),
            model_errors: Mutex::new(BTreeMap::new()),
        }
    }

    /// The same context with the control period `period` s (`controller!`'s `period = …`).
    pub fn with_period(mut self, period: f64) -> Context<'a> {
        self.period = period;
        self
    }

    /// The same context with the implementation model `sampling` (`controller!`'s `velocity`,
    /// `delay`).
    pub fn with_sampling(mut self, sampling: Sampling) -> Context<'a> {
        self.sampling = sampling;
        self
    }

    /// The model-error bounds of the model θ̂ = `theta_hat` against the plants of the box
    /// Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} (see [`model_error::error_terms`]), computed by `compute`
    /// on first use and shared by every theory of the run that asks for the same θ̂ and ε_θ.
    pub fn model_error_bounds(
        &self,
        theta_hat: &[f64],
        eps: f64,
        compute: impl FnOnce() -> Result<ModelErrorBounds, String>,
    ) -> Result<ModelErrorBounds, String> {
        let key = (
            theta_hat.iter().map(|x| x.to_bits()).collect(),
            eps.to_bits(),
        );
        let mut cache = self
            .model_errors
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        cache.entry(key).or_insert_with(compute).clone()
    }

    /// The certified model bounds over the arm's region, θ nominal or over its whole range.
    pub fn bounds(&self, theta: ThetaRange) -> Result<&ModelBounds, &str> {
        let cell = match theta {
            ThetaRange::Nominal => &self.nominal,
            ThetaRange::Uncertain => &self.uncertain,
        };
        cell.get_or_init(|| {
            let opts = ModelBoundsOptions {
                theta,
                ..ModelBoundsOptions::default()
            };
            arm_bounds(self.dynamics, self.arm, &opts).map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(String::as_str)
    }

    /// Degrees of freedom.
    pub fn n(&self) -> usize {
        self.arm.dof()
    }
}

/// Everything a theory's check produces for the report.
#[derive(Clone, Debug, Default)]
pub struct Checks {
    /// Scalar conditions.
    pub conditions: Vec<Condition>,
    /// LMI / Lyapunov / SPR / gain checks.
    pub lmis: Vec<LmiEntry>,
    /// Bounds used, by name.
    pub bounds: BTreeMap<String, BoundEntry>,
    /// Certificates and conclusions, Markdown.
    pub certificates: String,
    /// The bounds on the scenario's run the theorem concludes (sup ‖e‖, ultimate bounds), for the
    /// simulation to be checked against.
    pub claims: Vec<checks::Claim>,
    /// The claims carried over to the loop as implemented (sampled at [`Context::period`], the
    /// command held): the row that derives them ([`sampled::claims_row`]), `None` for a theory
    /// that derives none.
    pub sampled: Option<checks::ImplementationRow>,
}

/// A controller's theory.
pub trait Theory: Sync {
    /// Its catalogue entry.
    fn spec(&self) -> &'static ControllerSpec;
    /// The theorem the report checks.
    fn theorem(&self) -> Theorem;
    /// The theorem's assumptions, Markdown, one item each.
    fn assumptions(&self) -> Vec<String>;
    /// Gains for `arm` whose report is expected to PASS (the demo's and the docs' example).
    fn default_gains(&self, arm: &Arm) -> GainInput;
    /// Example gains for the arm of `ctx`; by default [`Theory::default_gains`]. Theories with
    /// torque-level gains override it to scale them by the arm's joint inertias (see
    /// [`common::inertia_scale`]), so that a wrist with 10⁻⁴ kg·m² is not given the gains of a
    /// shoulder.
    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        self.default_gains(ctx.arm)
    }
    /// The simulation the report runs for `arm`.
    fn scenario(&self, arm: &Arm) -> Scenario;
    /// Evaluates every condition of the theorem for these (shape-checked) gains.
    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks;
    /// The ids ([`Condition::id`], [`LmiEntry::id`]) of the conditions the theorem's conclusion
    /// needs on `arm`: a report where one is missing (an early return) or not PASS is not PASS.
    /// Declared apart from [`Theory::check`] so that a path of `check` that skips a condition
    /// cannot also skip its requirement.
    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion>;
    /// The law's linear feedback near e = 0 as the sampled-loop check models it
    /// ([`sampled::SampledLoop`]), or why the law is outside that model (its states, switching
    /// or memory): then the implemented loop is not certified.
    fn sampled_loop(
        &self,
        ctx: &Context<'_>,
        gains: &Gains,
    ) -> Result<sampled::SampledLoop, String> {
        let _ = (ctx, gains);
        Err("the law has dynamics of its own (filter or compensator states, learning memory, \
             adaptation through its model, or switching) that the sampled-loop check does not model"
            .into())
    }
    /// The theorem assumes the controller's model θ̂ is the plant's (computed torque, exact
    /// gravity compensation): its verified parameter set is the point θ̂.
    fn assumes_exact_model(&self) -> bool {
        false
    }
    /// The parameter box the checks verify, `[lo, hi]` per θ_i, for the scenario's model θ̂: the
    /// point θ̂ for a law that [assumes its model exact](Theory::assumes_exact_model); the box
    /// Θ(ε_θ) around θ̂ where the law has the design gain `theta_error` (the model-error theories
    /// certify their bounds there); else the declared box (the bounds are certified over it).
    fn verified_set(&self, arm: &Arm, gains: &Gains, sc: &Scenario) -> Vec<[f64; 2]> {
        if self.assumes_exact_model() {
            return common::model_point(sc);
        }
        match gains.values.get("theta_error") {
            Some(armgen_gen::controllers::GainValue::Scalar(eps)) => {
                model_error::theta_box(arm, &sc.theta_hat, *eps)
                    .iter()
                    .map(|i| [i.lo(), i.hi()])
                    .collect()
            }
            _ => arm.params.iter().map(|p| [p.min, p.max]).collect(),
        }
    }
}

/// The scenario of `th` for `arm` with `gains`: [`Theory::scenario`] with the simulated plant
/// moved into the verified parameter set where it lies outside (a theory's example plant sits at
/// a corner of the set its example gains verify; smaller design gains verify a smaller set, and a
/// run against a plant outside it would test nothing the report claims).
pub fn scenario_for(th: &dyn Theory, arm: &Arm, gains: &Gains) -> Scenario {
    let mut sc = th.scenario(arm);
    let verified = th.verified_set(arm, gains, &sc);
    let mut moved = Vec::new();
    for (i, (t, [lo, hi])) in sc.theta_plant.iter_mut().zip(&verified).enumerate() {
        let c = t.clamp(*lo, *hi);
        if c != *t {
            moved.push(format!(
                "{} {} → {}",
                arm.params.get(i).map_or("θ", |p| p.name.as_str()),
                format::fmt_num(*t),
                format::fmt_num(c)
            ));
            *t = c;
        }
    }
    if !moved.is_empty() {
        sc.description.push_str(&format!(
            " The plant's parameters are moved into the verified set these gains give: {}.",
            moved.join(", ")
        ));
    }
    sc
}

/// The parameter set `th` verifies with `gains`, beside the declared one.
pub fn uncertainty(
    th: &dyn Theory,
    arm: &Arm,
    gains: &Gains,
    sc: &Scenario,
) -> checks::Uncertainty {
    checks::Uncertainty {
        names: arm.params.iter().map(|p| p.name.clone()).collect(),
        declared: arm.params.iter().map(|p| [p.min, p.max]).collect(),
        verified: th.verified_set(arm, gains, sc),
    }
}

/// One condition the conclusion of a theorem needs: its id in the report and the start of the
/// name of the condition (or LMI check) that carries it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Conclusion {
    /// Id written into the report ([`Condition::id`], and the report's list of conclusions).
    pub id: &'static str,
    /// The name of the row that carries it starts with this.
    pub prefix: &'static str,
}

/// Shorthand for a [`Conclusion`].
pub const fn needs(id: &'static str, prefix: &'static str) -> Conclusion {
    Conclusion { id, prefix }
}

/// The checks of `th` for `gains` with the conclusion rows tagged by their ids (see
/// [`Theory::conclusions`]): what a report is made of.
pub fn run_check(th: &dyn Theory, ctx: &Context<'_>, gains: &Gains) -> Checks {
    let mut out = th.check(ctx, gains);
    tag_conclusions(&mut out, &th.conclusions(ctx.arm));
    out
}

/// The check of `th`'s implemented loop with `gains` at the control period `period` s
/// ([`sampled`]), given the theorem's `checks`: where the theorem claims bounds on the run, the
/// implemented loop is PASS only if they were carried over to it ([`Checks::sampled`]).
pub fn implementation(
    th: &dyn Theory,
    ctx: &Context<'_>,
    gains: &Gains,
    period: f64,
    checks: &Checks,
) -> checks::Implementation {
    let mut imp = match th.sampled_loop(ctx, gains) {
        Ok(lp) => sampled::check(ctx, &lp, period, &scenario_for(th, ctx.arm, gains)),
        Err(why) => return sampled::not_modelled(period, ctx.sampling, &why),
    };
    // Evidence of instability needs no word on the bounds.
    if imp.verdict == Verdict::Fail || checks.claims.iter().all(|c| !c.for_all_t) {
        return imp;
    }
    let row = checks.sampled.clone().unwrap_or_else(|| {
        sampled::claims_row(
            period,
            Err("the theory derives no bound for the sampled loop".into()),
        )
    });
    if imp.verdict == Verdict::Pass && row.verdict != Verdict::Pass {
        imp.verdict = Verdict::Inconclusive;
        imp.summary = format!(
            "stable but its bounds not certified at T = {} s: the sampled error loop is quadratically \
             stable, but the bounds the theorem claims are not carried over to it",
            format::fmt_num(period)
        );
    }
    imp.rows.push(row);
    imp
}

/// Gives every counted row whose name starts with a conclusion's prefix that conclusion's id.
pub fn tag_conclusions(out: &mut Checks, conclusions: &[Conclusion]) {
    use crate::checks::Role;
    for c in conclusions {
        for row in out
            .conditions
            .iter_mut()
            .filter(|x| x.role == Role::Check && x.id.is_none() && x.name.starts_with(c.prefix))
        {
            row.id = Some(c.id.into());
        }
        for row in out
            .lmis
            .iter_mut()
            .filter(|x| x.role == Role::Check && x.id.is_none() && x.name.starts_with(c.prefix))
        {
            row.id = Some(c.id.into());
        }
    }
}

/// Every theory, in catalogue order.
pub fn all() -> Vec<&'static dyn Theory> {
    vec![
        &computed_torque::ComputedTorque,
        &pd_gravity::PdGravity,
        &slotine_li::SlotineLi,
        &spong_saturation::SpongSaturation,
        &dawson_saturation::DawsonSaturation,
        &sliding_mode::SlidingMode,
        &dcal::Dcal,
        &rcl::Rcl,
        &passive_spr::PassiveSpr,
        &approximate_ct::ApproximateCt,
        &lyapunov_spr::LyapunovSpr,
        &craig_small_gain::CraigSmallGain,
        &imaginary_robot::ImaginaryRobot,
        &two_dof::TwoDof,
        &spong_vidyasagar::SpongVidyasagar,
        &becker_grimm::BeckerGrimm,
        &adaptive_ct::AdaptiveCt,
        &adaptive_robust::AdaptiveRobust,
        &rled_corrective::RledCorrective,
        &rlfj_corrective::RlfjCorrective,
        &campion_bastin::CampionBastin,
    ]
}

/// The theory of the controller `slug`.
pub fn theory(slug: &str) -> Option<&'static dyn Theory> {
    all().into_iter().find(|t| t.spec().slug == slug)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_catalogue_entry_has_a_theory_and_back() {
        for spec in armgen_gen::controllers::CATALOGUE {
            assert!(theory(spec.slug).is_some(), "no theory for `{}`", spec.slug);
        }
        assert_eq!(all().len(), armgen_gen::controllers::CATALOGUE.len());
    }

    /// Every deciding gain a theory names (`decided_by("…")`, `gain: Some("…")`) is a gain of its
    /// controller: a misspelt one would silently send `controller!`'s error to the controller's
    /// name. Read from the sources, so that no theory has to fail to be checked.
    #[test]
    fn deciding_gains_are_gains_of_their_controller() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut named = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.ends_with("lib.rs") || path.is_dir() {
                continue; // this test's own text names the patterns
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // A theory names its controller; a shared module (no `find`) serves several, so a
            // gain it names must be a gain of at least one controller of the catalogue.
            let slug = text
                .split("controllers::find(\"")
                .nth(1)
                .and_then(|s| s.split('"').next());
            let known = |gain: &str| match slug {
                Some(slug) => armgen_gen::controllers::find(slug)
                    .unwrap()
                    .gain(gain)
                    .is_some(),
                None => armgen_gen::controllers::CATALOGUE
                    .iter()
                    .any(|c| c.gain(gain).is_some()),
            };
            for pat in ["decided_by(\"", "gain: Some(\""] {
                for piece in text.split(pat).skip(1) {
                    let gain = piece.split('"').next().unwrap();
                    assert!(
                        known(gain),
                        "{}: `{gain}` is not a gain of `{}`",
                        path.display(),
                        slug.unwrap_or("any controller")
                    );
                    named += 1;
                }
            }
        }
        assert!(named >= 100, "{named} deciding gains found");
    }
}
