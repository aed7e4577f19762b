//! Exact differentiation and substitution over the DAG, memoised per call so shared
//! subexpressions are visited once.

use super::{Ex, Graph, Node, Var};
use std::collections::HashMap;

impl Graph {
    /// ∂e/∂v. Joint angles enter through their sine and cosine atoms, so `Var::Q(i)` also
    /// differentiates `Sin(i)` and `Cos(i)`; sign(x) has derivative 0 almost everywhere.
    pub fn diff(&mut self, e: Ex, v: Var) -> Ex {
        let mut memo = HashMap::new();
        self.diff_memo(e, v, &mut memo)
    }

    /// ∂eₖ/∂v for many expressions, sharing one memo table.
    pub fn diff_all(&mut self, es: &[Ex], v: Var) -> Vec<Ex> {
        let mut memo = HashMap::new();
        es.iter()
            .map(|&e| self.diff_memo(e, v, &mut memo))
            .collect()
    }

    fn diff_memo(&mut self, e: Ex, v: Var, memo: &mut HashMap<Ex, Ex>) -> Ex {
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        let d = match self.node(e) {
            Node::Const(_) | Node::Sign(_) => self.zero(),
            Node::Var(w) => {
                if w == v {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Node::Sin(i) => {
                if v == Var::Q(i) {
                    self.cos_q(i)
                } else {
                    self.zero()
                }
            }
            Node::Cos(i) => {
                if v == Var::Q(i) {
                    let s = self.sin_q(i);
                    self.neg(s)
                } else {
                    self.zero()
                }
            }
            Node::Add(a, b) => {
                let da = self.diff_memo(a, v, memo);
                let db = self.diff_memo(b, v, memo);
                self.add(da, db)
            }
            Node::Mul(a, b) => {
                let da = self.diff_memo(a, v, memo);
                let db = self.diff_memo(b, v, memo);
                let l = self.mul(da, b);
                let r = self.mul(a, db);
                self.add(l, r)
            }
            Node::Neg(a) => {
                let da = self.diff_memo(a, v, memo);
                self.neg(da)
            }
        };
        memo.insert(e, d);
        d
    }

    /// Replaces variables by expressions (`Var::Q(i)` replacement does not touch the sin/cos
    /// atoms: substitute positions only through prismatic coordinates).
    pub fn substitute(&mut self, es: &[Ex], map: &HashMap<Var, Ex>) -> Vec<Ex> {
        let mut memo = HashMap::new();
        es.iter()
            .map(|&e| self.subst_memo(e, map, &mut memo))
            .collect()
    }

    fn subst_memo(&mut self, e: Ex, map: &HashMap<Var, Ex>, memo: &mut HashMap<Ex, Ex>) -> Ex {
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        let out = match self.node(e) {
            Node::Var(v) => map.get(&v).copied().unwrap_or(e),
            Node::Const(_) | Node::Sin(_) | Node::Cos(_) => e,
            Node::Add(a, b) => {
                let (a, b) = (self.subst_memo(a, map, memo), self.subst_memo(b, map, memo));
                self.add(a, b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (self.subst_memo(a, map, memo), self.subst_memo(b, map, memo));
                self.mul(a, b)
            }
            Node::Neg(a) => {
                let a = self.subst_memo(a, map, memo);
                self.neg(a)
            }
            Node::Sign(a) => {
                let a = self.subst_memo(a, map, memo);
                self.sign(a)
            }
        };
        memo.insert(e, out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::eval::Env;
    use super::*;

    /// Central finite differences of a random polynomial-trig expression agree with `diff`.
    #[test]
    fn derivative_matches_finite_differences() {
        let mut g = Graph::new();
        let s0 = g.sin_q(0);
        let c0 = g.cos_q(0);
        let c1 = g.cos_q(1);
        let qd0 = g.var(Var::Qd(0));
        let q2 = g.var(Var::Q(2));
        // e = s0·c0·qd0² + 3·c1·s0 − q2·c0 + sign(qd0)
        let a = g.mul(s0, c0);
        let qq = g.mul(qd0, qd0);
        let t1 = g.mul(a, qq);
        let k = g.constant(3.0);
        let t2 = g.mul(c1, s0);
        let t2 = g.mul(k, t2);
        let t3 = g.mul(q2, c0);
        let sg = g.sign(qd0);
        let e = g.sum([t1, t2]);
        let e = g.sub(e, t3);
        let e = g.add(e, sg);
        let at = |q: [f64; 3], qd0: f64| Env {
            q: q.to_vec(),
            qd: vec![qd0, 0.0, 0.0],
            ..Env::zeros(3, 0)
        };
        let q = [0.3, -1.2, 0.7];
        let h = 1e-6;
        for (var, idx) in [(Var::Q(0), 0usize), (Var::Q(1), 1), (Var::Q(2), 2)] {
            let d = g.diff(e, var);
            let mut qp = q;
            let mut qm = q;
            qp[idx] += h;
            qm[idx] -= h;
            let fd = (g.eval(e, &at(qp, 0.4)) - g.eval(e, &at(qm, 0.4))) / (2.0 * h);
            let exact = g.eval(d, &at(q, 0.4));
            assert!((fd - exact).abs() < 1e-8, "{var:?}: {fd} vs {exact}");
        }
        let d = g.diff(e, Var::Qd(0));
        let fd = (g.eval(e, &at(q, 0.4 + h)) - g.eval(e, &at(q, 0.4 - h))) / (2.0 * h);
        assert!((fd - g.eval(d, &at(q, 0.4))).abs() < 1e-8);
    }

    #[test]
    fn substitution_folds() {
        let mut g = Graph::new();
        let x = g.var(Var::Qd(0));
        let y = g.var(Var::Qdd(0));
        let e = g.mul(x, y);
        let e = g.add(e, y);
        let zero = g.zero();
        let map = HashMap::from([(Var::Qd(0), zero)]);
        let out = g.substitute(&[e], &map);
        assert_eq!(out[0], y);
    }
}
