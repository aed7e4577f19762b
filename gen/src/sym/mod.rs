//! The symbolic engine: a hash-consed expression DAG.
//!
//! Every distinct node exists once ([`Graph`] interns them), so common subexpressions are shared
//! by construction, and node ids are created children-first, so id order is a topological order.
//! The builders fold constants and apply the identities `x+0`, `x·1`, `x·0`, `x+(−x)`, `−(−x)`,
//! `c1·(c2·x)`, `c1+(c2+x)`, and `k·cos²qᵢ + k·sin²qᵢ = k`. The sine and cosine of each joint
//! angle are atoms ([`Node::Sin`], [`Node::Cos`]): they are computed once per call in the generated
//! code, and differentiation with respect to `qᵢ` maps one to the other.
//!
//! Submodules: [`diff`] (exact differentiation, substitution), [`eval`] (numeric evaluation),
//! [`schedule`] (reachable nodes in topological order, operation counts).

pub mod diff;
pub mod eval;
pub mod schedule;

use std::collections::HashMap;

/// A handle to a node of a [`Graph`]. Ids grow in creation order, which is topological.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Ex(u32);

impl Ex {
    /// The position of the node in its graph.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A free variable. Indices are joint indices (0-based) or parameter indices for `Theta`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// Joint position qᵢ (appears directly for prismatic joints only).
    Q(u16),
    /// Joint velocity q̇ᵢ.
    Qd(u16),
    /// Joint acceleration q̈ᵢ.
    Qdd(u16),
    /// Slotine-Li reference velocity vᵢ.
    V(u16),
    /// Slotine-Li reference acceleration aᵢ.
    A(u16),
    /// Uncertain parameter θⱼ.
    Theta(u16),
}

/// One node of the DAG.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite constant, stored by its bits (so `-0.0` is normalised to `0.0` first).
    Const(u64),
    /// A free variable.
    Var(Var),
    /// sin(qᵢ), an atom.
    Sin(u16),
    /// cos(qᵢ), an atom.
    Cos(u16),
    /// Sum of two nodes (operands ordered).
    Add(Ex, Ex),
    /// Product of two nodes (operands ordered).
    Mul(Ex, Ex),
    /// Negation.
    Neg(Ex),
    /// sign(x) ∈ {−1, 0, 1} (Coulomb friction).
    Sign(Ex),
}

/// The expression arena.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    interned: HashMap<Node, Ex>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind a handle.
    pub fn node(&self, e: Ex) -> Node {
        self.nodes[e.index()]
    }

    fn intern(&mut self, node: Node) -> Ex {
        if let Some(&e) = self.interned.get(&node) {
            return e;
        }
        let e = Ex(u32::try_from(self.nodes.len()).expect("expression graph exceeds 2^32 nodes"));
        self.nodes.push(node);
        self.interned.insert(node, e);
        e
    }

    /// A constant. Non-finite values are a bug in the caller (descriptions are validated).
    pub fn constant(&mut self, value: f64) -> Ex {
        debug_assert!(value.is_finite(), "non-finite constant {value}");
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> Ex {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> Ex {
        self.constant(1.0)
    }

    /// A free variable.
    pub fn var(&mut self, v: Var) -> Ex {
        self.intern(Node::Var(v))
    }

    /// sin(qᵢ).
    pub fn sin_q(&mut self, joint: u16) -> Ex {
        self.intern(Node::Sin(joint))
    }

    /// cos(qᵢ).
    pub fn cos_q(&mut self, joint: u16) -> Ex {
        self.intern(Node::Cos(joint))
    }

    /// The value of a constant node.
    pub fn as_const(&self, e: Ex) -> Option<f64> {
        match self.node(e) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Whether `e` is the constant `value`.
    pub fn is_const(&self, e: Ex, value: f64) -> bool {
        self.as_const(e) == Some(value)
    }

    /// `a + b`.
    pub fn add(&mut self, a: Ex, b: Ex) -> Ex {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if self.node(a) == Node::Neg(b) || self.node(b) == Node::Neg(a) {
            return self.zero();
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        // c1 + (c2 + x) = (c1 + c2) + x keeps constants together.
        if let Some(c1) = self.as_const(a).or(self.as_const(b)) {
            let other = if self.as_const(a).is_some() { b } else { a };
            if let Node::Add(x, y) = self.node(other) {
                if let Some(c2) = self.as_const(x) {
                    let c = self.constant(c1 + c2);
                    return self.add(c, y);
                }
            }
        }
        if let Some(k) = self.pythagorean(a, b) {
            return k;
        }
        let (a, b) = self.order(a, b);
        self.intern(Node::Add(a, b))
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Ex, b: Ex) -> Ex {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Ex, b: Ex) -> Ex {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) | (_, Some(x)) if x == 0.0 => return self.zero(),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        // Pull negations out so that signs cancel: (−x)·y = −(x·y).
        if let Node::Neg(x) = self.node(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        // c1·(c2·x) = (c1·c2)·x.
        if let Some(c1) = self.as_const(a).or(self.as_const(b)) {
            let other = if self.as_const(a).is_some() { b } else { a };
            if let Node::Mul(x, y) = self.node(other) {
                if let Some(c2) = self.as_const(x) {
                    let c = self.constant(c1 * c2);
                    return self.mul(c, y);
                }
            }
        }
        let (a, b) = self.order(a, b);
        self.intern(Node::Mul(a, b))
    }

    /// `−a`.
    pub fn neg(&mut self, a: Ex) -> Ex {
        match self.node(a) {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(x) => x,
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// sign(a).
    pub fn sign(&mut self, a: Ex) -> Ex {
        match self.as_const(a) {
            Some(x) => self.constant(if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }),
            None => self.intern(Node::Sign(a)),
        }
    }

    /// Sum of many terms (left fold; empty sum is 0).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Ex>) -> Ex {
        let mut acc = self.zero();
        for t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// Constants first, then by id: a canonical order for commutative operands.
    fn order(&self, a: Ex, b: Ex) -> (Ex, Ex) {
        let key = |e: Ex| (self.as_const(e).is_none(), e);
        if key(a) <= key(b) {
            (a, b)
        } else {
            (b, a)
        }
    }

    /// Splits `e` as `k · rest` with a constant `k` (1 when there is none).
    fn split_coeff(&self, e: Ex) -> (f64, Ex) {
        match self.node(e) {
            Node::Mul(x, y) => match self.as_const(x) {
                Some(k) => (k, y),
                None => (1.0, e),
            },
            Node::Neg(x) => {
                let (k, rest) = self.split_coeff(x);
                (-k, rest)
            }
            _ => (1.0, e),
        }
    }

    /// `k·cos²qᵢ + k·sin²qᵢ` → `k`; the identity that keeps rotations composed with their
    /// transposes from leaving dead trigonometry in the generated code.
    fn pythagorean(&mut self, a: Ex, b: Ex) -> Option<Ex> {
        let (ka, ra) = self.split_coeff(a);
        let (kb, rb) = self.split_coeff(b);
        if ka != kb {
            return None;
        }
        let square_of = |g: &Graph, e: Ex| match g.node(e) {
            Node::Mul(x, y) if x == y => Some(g.node(x)),
            _ => None,
        };
        match (square_of(self, ra), square_of(self, rb)) {
            (Some(Node::Sin(i)), Some(Node::Cos(j))) | (Some(Node::Cos(i)), Some(Node::Sin(j)))
                if i == j =>
            {
                Some(self.constant(ka))
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_nodes() {
        let mut g = Graph::new();
        let x = g.var(Var::Qd(0));
        let y = g.var(Var::Qd(1));
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b, "commutative operands are ordered");
        let n = g.len();
        let _ = g.add(a, x);
        let _ = g.add(x, b);
        assert_eq!(g.len(), n + 1);
    }

    #[test]
    fn identities_fold() {
        let mut g = Graph::new();
        let x = g.var(Var::Q(0));
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.mul(zero, x), zero);
        let nx = g.neg(x);
        assert_eq!(g.add(x, nx), zero);
        assert_eq!(g.neg(nx), x);
        let c2 = g.constant(2.0);
        let c3 = g.constant(3.0);
        let a = g.mul(c2, x);
        let b = g.mul(c3, a);
        assert_eq!(g.node(b), Node::Mul(g.constant(6.0), x));
        let s = g.add(c2, x);
        let t = g.add(c3, s);
        assert_eq!(g.node(t), Node::Add(g.constant(5.0), x));
        let m = g.constant(-1.0);
        assert_eq!(g.mul(m, nx), x);
        assert_eq!(g.add(x, x), g.mul(c2, x));
    }

    #[test]
    fn pythagorean_identity() {
        let mut g = Graph::new();
        let s = g.sin_q(1);
        let c = g.cos_q(1);
        let s2 = g.mul(s, s);
        let c2 = g.mul(c, c);
        let k = g.constant(0.7);
        let ks2 = g.mul(k, s2);
        let kc2 = g.mul(k, c2);
        assert_eq!(g.add(ks2, kc2), k);
        assert_eq!(g.add(c2, s2), g.one());
        let other = g.cos_q(0);
        let o2 = g.mul(other, other);
        let mixed = g.add(s2, o2);
        assert!(g.as_const(mixed).is_none());
    }
}
