//! `armgen eval`: the symbolic model evaluated at one state, as JSON.

use armgen_gen::dynamics::derive;
use armgen_gen::model::Arm;
use armgen_gen::sym::eval::Env;
use serde_json::{json, Value};

/// Parses a comma-separated list of exactly `len` finite numbers.
fn parse_list(name: &str, text: &str, len: usize) -> Result<Vec<f64>, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("`--{name}`: `{}` is not a number", s.trim()))
        })
        .collect::<Result<_, _>>()?;
    if values.len() != len {
        return Err(format!(
            "`--{name}` has {} values, the arm needs {len}",
            values.len()
        ));
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!("`--{name}`: `{bad}` is not finite"));
    }
    Ok(values)
}

fn rows(values: &[f64], cols: usize) -> Value {
    if cols == 0 {
        return json!(values.iter().map(|_| json!([])).collect::<Vec<_>>());
    }
    Value::Array(values.chunks(cols).map(|r| json!(r)).collect())
}

/// Evaluates M, C, G, F, τ, Y at the given state; returns the JSON text.
pub fn eval(
    arm: &Arm,
    q: &str,
    qd: Option<&str>,
    qdd: Option<&str>,
    theta: Option<&str>,
) -> Result<String, String> {
    let (n, p) = (arm.dof(), arm.params.len());
    let mut env = Env::zeros(n, p);
    env.q = parse_list("q", q, n)?;
    if let Some(t) = qd {
        env.qd = parse_list("qd", t, n)?;
    }
    if let Some(t) = qdd {
        env.qdd = parse_list("qdd", t, n)?;
    }
    env.theta = match theta {
        Some(t) => parse_list("theta", t, p)?,
        None => arm.theta_nominal(),
    };
    let d = derive(arm);
    let g = &d.graph;
    let out = json!({
        "arm": arm.name,
        // The moving joints in the order of q (body order: parents first, otherwise file order).
        "joints": arm.bodies.iter().map(|b| b.joint_name.clone()).collect::<Vec<_>>(),
        "q": env.q, "qd": env.qd, "qdd": env.qdd,
        "M": rows(&g.eval_all(&d.mass_matrix, &env), n),
        "C": rows(&g.eval_all(&d.coriolis, &env), n),
        "G": g.eval_all(&d.gravity, &env),
        "F": g.eval_all(&d.friction, &env),
        "tau": g.eval_all(&d.inverse_dynamics, &env),
        "Y": rows(&g.eval_all(&d.regressor, &env), p),
        "tau_known": g.eval_all(&d.known_torque, &env),
        "theta": env.theta,
        "theta_names": arm.params.iter().map(|x| x.name.clone()).collect::<Vec<_>>(),
    });
    Ok(serde_json::to_string(&out).expect("JSON of numbers"))
}
