//! The closed loop of a generated crate's `simulate` example as a report's samples.
//!
//! The example records its run as one JSON object (`t`, `q`, `q_des`, `qd_des`, `e`, `tau`, rows
//! per sample, non-finite values as `null`, `stopped_at` and `effort_exceeded`). `armgen report` gets that text
//! from the example run as a subprocess (a file under `ARMGEN_SAMPLES`), the example's `verify`
//! feature hands it over in memory; both read it here, with [`GeneratedExample`], so the two
//! reports are the same byte for byte. Going through the text in process too costs little and
//! spares an argument about float round trips: both paths parse the same bytes.

use crate::render::{fmt_num, Simulation};
use crate::report::SampleSource;
use armgen_gen::controllers::{ControllerSpec, Gains, Needs};
use armgen_theory::scenario::Scenario;
use armgen_theory::Theory;

/// Why the generated example cannot simulate `spec`, if it cannot (it simulates rigid arms
/// only).
pub fn not_simulated(spec: &ControllerSpec) -> Option<String> {
    (spec.needs != Needs::Rigid).then(|| {
        format!(
            "the generated crate's example simulates rigid arms only, and `{}` needs the motor or \
             elasticity states",
            spec.slug
        )
    })
}

/// A [`SampleSource`] running the `simulate` example code of the crate generated for the arm
/// `arm`: `run(slug, gains, scenario)` returns the JSON the example records, or why it could not.
pub struct GeneratedExample<'a> {
    /// The arm's name.
    pub arm: &'a str,
    /// Runs the example's closed loop of one controller and returns its samples' JSON.
    pub run: &'a dyn Fn(&str, &Gains, &Scenario) -> Result<String, String>,
}

impl SampleSource for GeneratedExample<'_> {
    fn simulate(
        &self,
        th: &dyn Theory,
        gains: &Gains,
        sc: &Scenario,
    ) -> Result<Simulation, String> {
        let spec = th.spec();
        if let Some(why) = not_simulated(spec) {
            return Err(why);
        }
        let text = (self.run)(spec.slug, gains, sc)?;
        read(&text, sc, spec.slug, spec.adaptive, self.arm)
    }
}

/// The example's samples `text` as the report's simulation of `slug` on `arm` in `sc`.
pub fn read(
    text: &str,
    sc: &Scenario,
    slug: &str,
    adaptive: bool,
    arm: &str,
) -> Result<Simulation, String> {
    let bad = |e: String| format!("the generated crate's samples are unreadable: {e}");
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
    let get = |k: &str| -> Result<Vec<Vec<f64>>, String> {
        serde_json::from_value(v[k].clone()).map_err(|e| bad(format!("`{k}`: {e}")))
    };
    let t: Vec<f64> = serde_json::from_value(v["t"].clone()).map_err(|e| bad(e.to_string()))?;
    // Says nothing of where the crate was built: `armgen report` builds it under the temporary
    // folder, the `verify` feature wherever the user generated it, and the text must be the same.
    let mut description = format!(
        "{} The samples come from the compiled generated code: the `simulate` example of the \
         crate `armgen generate` writes for `{arm}` with this controller and these gains, built \
         by cargo (release).",
        sc.described_loop()
    );
    if slug == "adaptive-robust" {
        description.push_str(
            " Unlike the bundled arms' runs, the example's plant has no friction the controller \
             does not know.",
        );
    }
    if adaptive {
        description.push_str(" The example does not record the parameter estimates.");
    }
    let stopped_at = v["stopped_at"].as_f64();
    let stop_cause = stopped_at.map(|_| {
        v["stop_cause"]
            .as_str()
            .unwrap_or("the run stopped (no cause recorded)")
            .to_string()
    });
    if let (Some(ts), Some(why)) = (stopped_at, &stop_cause) {
        description.push_str(&format!(
            "\n\n**The simulation stopped at t = {} s: {why}.**",
            fmt_num(ts)
        ));
    }
    let effort_exceeded: Option<crate::render::EffortExceeded> = match &v["effort_exceeded"] {
        serde_json::Value::Null => None,
        x => Some(
            serde_json::from_value(x.clone())
                .map_err(|e| bad(format!("`effort_exceeded`: {e}")))?,
        ),
    };
    if let (None, Some(x)) = (stopped_at, &effort_exceeded) {
        description.push_str(&format!("\n\n{}", x.sentence()));
    }
    // Infinite limits are written as `null`: no limit.
    let effort_limits: Option<Vec<Option<f64>>> = match &v["effort_limits"] {
        serde_json::Value::Null => None,
        x => Some(
            serde_json::from_value(x.clone()).map_err(|e| bad(format!("`effort_limits`: {e}")))?,
        ),
    }
    .filter(|l: &Vec<Option<f64>>| l.iter().any(Option::is_some));
    let sim = Simulation {
        t,
        q: get("q")?,
        q_des: get("q_des")?,
        qd_des: get("qd_des")?,
        // Absent from the output of crates generated before schema 6: the velocity claims are
        // then not observed.
        qd: if v.get("qd").is_some() {
            get("qd")?
        } else {
            Vec::new()
        },
        e: get("e")?,
        tau: get("tau")?,
        theta_hat: None,
        description,
        stopped_at,
        stop_cause,
        effort_exceeded,
        effort_limits,
    };
    sim.validate().map_err(bad)?;
    Ok(sim)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_read_back_and_checked() {
        let sc = Scenario {
            duration: 1.0,
            dt: 0.5,
            sampling: Default::default(),
            trajectory: armgen_theory::trajectory::Trajectory::SetPoint { q: vec![0.0] },
            theta_plant: vec![],
            theta_hat: vec![],
            q0: vec![0.0],
            qd0: vec![0.0],
            disturbance: vec![0.0],
            disturbance_freq: 0.0,
            record_every: 1,
            description: "RK4.".into(),
        };
        let ok = r#"{"t":[0.0,0.5],"q":[[0.1],[0.2]],"q_des":[[0.0],[0.0]],"qd_des":[[0.0],[0.0]],"e":[[-0.1],[-0.2]],"tau":[[1.0],[2.0]],"stopped_at":0.5}"#;
        let sim = read(ok, &sc, "pd-gravity", false, "a").unwrap();
        assert_eq!(sim.e[1], vec![-0.2]);
        assert!(sim.description.contains("stopped at t = 0.5"));
        // One row short, and a non-finite value written as `null`: refused, with the reason.
        let short = ok.replace("\"tau\":[[1.0],[2.0]]", "\"tau\":[[1.0]]");
        assert!(read(&short, &sc, "pd-gravity", false, "a")
            .unwrap_err()
            .contains("tau"));
        let nan = ok.replace("[[1.0],[2.0]]", "[[1.0],[null]]");
        assert!(read(&nan, &sc, "pd-gravity", false, "a").is_err());
        // The example's first command beyond an effort limit (the format its `json` writes).
        let ran = ok.replace(
            "\"stopped_at\":0.5",
            "\"stopped_at\":null,\"stop_cause\":null,\"effort_exceeded\":{\"t\":0.5,\"joint\":0,\"tau\":-2.0,\"limit\":1.5}",
        );
        let sim = read(&ran, &sc, "pd-gravity", false, "a").unwrap();
        let x = sim.effort_exceeded.as_ref().unwrap();
        assert_eq!((x.t, x.joint, x.tau, x.limit), (0.5, 0, -2.0, 1.5));
        assert!(
            sim.description
                .contains("**The command exceeded the effort limit of joint 1"),
            "{}",
            sim.description
        );
        let none = ran.replace("{\"t\":0.5,\"joint\":0,\"tau\":-2.0,\"limit\":1.5}", "null");
        assert!(read(&none, &sc, "pd-gravity", false, "a")
            .unwrap()
            .effort_exceeded
            .is_none());
        let limited = ran.replace("\"limit\":1.5}", "\"limit\":1.5},\"effort_limits\":[1.5]");
        let sim = read(&limited, &sc, "pd-gravity", false, "a").unwrap();
        assert_eq!(sim.effort_limits, Some(vec![Some(1.5)]));
        let unlimited = ran.replace("\"limit\":1.5}", "\"limit\":1.5},\"effort_limits\":[null]");
        let sim = read(&unlimited, &sc, "pd-gravity", false, "a").unwrap();
        assert_eq!(sim.effort_limits, None);
        let bad = ran.replace("\"joint\":0", "\"joint\":\"one\"");
        assert!(read(&bad, &sc, "pd-gravity", false, "a")
            .unwrap_err()
            .contains("effort_exceeded"));
    }
}
