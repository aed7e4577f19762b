//! Numeric evaluation of expressions in f64, for `armgen eval`, the tests and the verifier's
//! sampled estimates. (The generated code is the fast path; this is the reference path.)

use super::{Ex, Graph, Node, Var};

/// Values of the free variables. Vectors are indexed by joint (or parameter) index; sin/cos
/// atoms are taken from `q`.
#[derive(Clone, Debug, PartialEq)]
pub struct Env {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Slotine-Li reference velocity v.
    pub v: Vec<f64>,
    /// Slotine-Li reference acceleration a.
    pub a: Vec<f64>,
    /// Parameters θ.
    pub theta: Vec<f64>,
}

impl Env {
    /// All variables zero, for `n` joints and `p` parameters.
    pub fn zeros(n: usize, p: usize) -> Env {
        Env {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            theta: vec![0.0; p],
        }
    }

    fn var(&self, v: Var) -> f64 {
        let pick = |xs: &[f64], i: u16| xs.get(i as usize).copied().unwrap_or(0.0);
        match v {
            Var::Q(i) => pick(&self.q, i),
            Var::Qd(i) => pick(&self.qd, i),
            Var::Qdd(i) => pick(&self.qdd, i),
            Var::V(i) => pick(&self.v, i),
            Var::A(i) => pick(&self.a, i),
            Var::Theta(i) => pick(&self.theta, i),
        }
    }
}

impl Graph {
    /// Value of one expression.
    pub fn eval(&self, e: Ex, env: &Env) -> f64 {
        self.eval_all(&[e], env)[0]
    }

    /// Values of many expressions, evaluating each reachable node once.
    pub fn eval_all(&self, es: &[Ex], env: &Env) -> Vec<f64> {
        let order = self.reachable(es);
        let mut value = vec![0.0; self.len()];
        for e in order {
            value[e.index()] = match self.node(e) {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Var(v) => env.var(v),
                Node::Sin(i) => env.var(Var::Q(i)).sin(),
                Node::Cos(i) => env.var(Var::Q(i)).cos(),
                Node::Add(a, b) => value[a.index()] + value[b.index()],
                Node::Mul(a, b) => value[a.index()] * value[b.index()],
                Node::Neg(a) => -value[a.index()],
                Node::Sign(a) => {
                    let x: f64 = value[a.index()];
                    if x > 0.0 {
                        1.0
                    } else if x < 0.0 {
                        -1.0
                    } else {
                        0.0
                    }
                }
            };
        }
        es.iter().map(|e| value[e.index()]).collect()
    }
}
