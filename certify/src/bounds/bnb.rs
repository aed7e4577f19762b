//! Branch and bound: certified enclosure of `inf g` over a box, for any objective that can give a
//! certified lower bound of `g` on a sub-box and a certified upper bound of `g` at a point.
//!
//! Everything is phrased as a minimisation; a maximisation minimises `−f` (the callers negate).
//! The algorithm keeps a priority queue of sub-boxes keyed by their lower bound. The box with the
//! worst (smallest) lower bound is taken out, its midpoint sampled, and it is bisected — along the
//! dimension the objective says matters most (its width weighted by the sensitivity of g), or,
//! when that choice stopped raising the bound, the dimension widest relative to the root box.
//! Children whose lower bound exceeds the best certified point value cannot hold the infimum and
//! are dropped. The loop stops when the relative gap between the smallest lower bound and the
//! best point value is reached, or on the box/time budget; at any stop,
//! `[smallest lower bound over all leaves, best point value]` is a valid enclosure of `inf g`.
//!
//! [`minimise_corners`] splits a problem into the corners of the dimensions the objective is
//! concave in (θ for λ_min of M = M₀ + Σ θⱼMⱼ), which turns a search in q × θ into 2^p searches
//! in q whose expressions have θ folded in.

use super::interval::Interval;
use super::Options;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// A certified lower bound of the objective on one sub-box.
#[derive(Clone, Debug)]
pub struct BoxBound {
    /// `lower ≤ g(x)` for every x in the box (−∞ when nothing is known).
    pub lower: f64,
    /// The dimension to bisect next, if the objective has an opinion.
    pub split: Option<usize>,
}

/// The objective at one point.
#[derive(Clone, Copy, Debug)]
pub struct PointValue {
    /// g(x) in floating point: a sampled estimate, not a bound.
    pub value: f64,
    /// A certified upper bound of g(x) (so of `inf g` over any box holding x).
    pub upper: f64,
}

/// What branch and bound needs from an objective g (to be minimised).
pub trait Objective {
    /// Certified lower bound of g on `b`. `target` is the caller's current best upper bound of
    /// `inf g` (+∞ at first), so that the objective can size inner tolerances.
    fn lower_bound(&mut self, b: &[Interval], target: f64) -> BoxBound;
    /// g at `x` (inside the root box), with a certified upper bound.
    fn at_point(&mut self, x: &[f64]) -> PointValue;
}

/// The outcome of a minimisation.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Certified: `lower ≤ inf g`.
    pub lower: f64,
    /// Certified: `inf g ≤ upper` (a certified point value).
    pub upper: f64,
    /// Smallest and largest sampled g (random points and box midpoints).
    pub sampled: [f64; 2],
    /// Where the best certified point value was found.
    pub argmin: Vec<f64>,
    /// Sub-boxes whose bound was computed.
    pub boxes: usize,
    /// Whether the requested gap was reached (rather than the budget).
    pub converged: bool,
    /// The unfinished sub-box with the smallest lower bound (where the enclosure is weakest).
    pub worst: Vec<Interval>,
}

struct Node {
    lower: f64,
    split: Option<usize>,
    b: Vec<Interval>,
    /// Consecutive splits that did not raise the bound: then the objective's choice of
    /// dimension is not working and the box is cut along its relatively widest one instead.
    stall: u32,
}

impl PartialEq for Node {
    fn eq(&self, o: &Node) -> bool {
        self.lower.total_cmp(&o.lower) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Node) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    /// Reversed: `BinaryHeap` is a max-heap and we want the smallest lower bound first.
    fn cmp(&self, o: &Node) -> Ordering {
        o.lower.total_cmp(&self.lower)
    }
}

/// Whether `[lower, upper]` is within the requested gap.
pub(crate) fn gap_reached(lower: f64, upper: f64, opts: &Options) -> bool {
    let diff = upper - lower;
    // An infinite end is never within a relative gap (∞ ≤ gap·∞ would say it is).
    diff.is_finite() && (diff <= opts.abs_tol || diff <= opts.gap * lower.abs().max(upper.abs()))
}

/// Bisects `b` along `k`.
fn bisect(b: &[Interval], k: usize) -> (Vec<Interval>, Vec<Interval>) {
    let m = b[k].mid();
    let (mut l, mut r) = (b.to_vec(), b.to_vec());
    l[k] = Interval::new(b[k].lo(), m);
    r[k] = Interval::new(m, b[k].hi());
    (l, r)
}

/// The dimension widest relative to the root box (ties: lowest index), `None` when every
/// width is 0.
fn relatively_widest(b: &[Interval], root: &[Interval]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, (iv, r)) in b.iter().zip(root).enumerate() {
        let w = iv.width();
        if w > 0.0 {
            let rel = w / r.width();
            if best.is_none_or(|(_, bw)| rel > bw) {
                best = Some((k, rel));
            }
        }
    }
    best.map(|(k, _)| k)
}

/// Minimises `obj` over `root` (see the module docs).
pub fn minimise(obj: &mut dyn Objective, root: &[Interval], opts: &Options) -> Outcome {
    minimise_from(obj, root, opts, f64::INFINITY)
}

/// [`minimise`] knowing a certified upper bound `incumbent` of the infimum of a larger problem
/// this one is part of: boxes whose bound exceeds it are dropped, and the search stops when the
/// gap to `min(incumbent, own best)` is reached. The returned `upper` is this problem's own.
pub fn minimise_from(
    obj: &mut dyn Objective,
    root: &[Interval],
    opts: &Options,
    incumbent: f64,
) -> Outcome {
    let start = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut upper = f64::INFINITY;
    let mut argmin: Vec<f64> = root.iter().map(|iv| iv.mid()).collect();
    let mut sampled = [f64::INFINITY, f64::NEG_INFINITY];
    let mut record = |x: &[f64], pv: PointValue, upper: &mut f64, argmin: &mut Vec<f64>| {
        if pv.value.is_finite() {
            sampled[0] = sampled[0].min(pv.value);
            sampled[1] = sampled[1].max(pv.value);
        }
        if pv.upper < *upper {
            *upper = pv.upper;
            argmin.clear();
            argmin.extend_from_slice(x);
        }
    };

    // Random points first, so that pruning starts with a good incumbent.
    let centre = argmin.clone();
    let pv = obj.at_point(&centre);
    record(&centre, pv, &mut upper, &mut argmin);
    // Every fourth sample is a random corner: extrema of functions concave or convex in some
    // variables (λ_min and norms are, in the affine parameters θ) sit at corners.
    for i in 0..opts.samples {
        let corner = i % 4 == 3;
        let x: Vec<f64> = root
            .iter()
            .map(|iv| {
                let t: f64 = rng.random();
                let t = if corner { t.round() } else { t };
                (iv.lo() + t * (iv.hi() - iv.lo())).clamp(iv.lo(), iv.hi())
            })
            .collect();
        let pv = obj.at_point(&x);
        record(&x, pv, &mut upper, &mut argmin);
    }

    let mut heap = BinaryHeap::new();
    // Boxes that cannot be split further (all widths 0) keep their bound here.
    let mut final_lower = f64::INFINITY;
    // Dropped boxes keep theirs too: then the final bound is the minimum over all leaves of the
    // subdivision, which is sound whatever happened (it is > `upper` for every dropped box).
    let mut pruned_lower = f64::INFINITY;
    let bb = obj.lower_bound(root, upper);
    let mut boxes = 1usize;
    heap.push(Node {
        lower: bb.lower.min(upper),
        split: bb.split,
        b: root.to_vec(),
        stall: 0,
    });
    let mut converged = false;
    while let Some(node) = heap.pop() {
        let lower = node.lower.min(final_lower);
        if gap_reached(lower, upper.min(incumbent), opts) {
            converged = true;
            heap.push(node);
            break;
        }
        let over_time = opts.time_limit.is_some_and(|t| start.elapsed() >= t);
        if boxes >= opts.max_boxes || over_time {
            heap.push(node);
            break;
        }
        let mid: Vec<f64> = node.b.iter().map(|iv| iv.mid()).collect();
        let pv = obj.at_point(&mid);
        record(&mid, pv, &mut upper, &mut argmin);
        let chosen = if node.stall > 0 {
            None
        } else {
            node.split.filter(|&k| node.b[k].width() > 0.0)
        };
        let k = match chosen.or_else(|| relatively_widest(&node.b, root)) {
            Some(k) => k,
            None => {
                final_lower = final_lower.min(node.lower);
                continue;
            }
        };
        let (l, r) = bisect(&node.b, k);
        for child in [l, r] {
            let bb = obj.lower_bound(&child, upper);
            boxes += 1;
            // A sub-box inherits its parent's bound: the infimum over a subset is not smaller.
            let lower = bb.lower.max(node.lower);
            if lower > upper.min(incumbent) {
                // inf over this child > upper ≥ inf g: the infimum is elsewhere.
                pruned_lower = pruned_lower.min(lower);
                continue;
            }
            let stall = if bb.lower > node.lower {
                0
            } else {
                node.stall + 1
            };
            heap.push(Node {
                lower,
                split: bb.split,
                b: child,
                stall,
            });
        }
    }
    let queue_lower = heap.iter().map(|n| n.lower).fold(f64::INFINITY, f64::min);
    let worst = heap.peek().map_or_else(|| root.to_vec(), |n| n.b.clone());
    let lower = queue_lower.min(final_lower).min(pruned_lower);
    debug_assert!(
        lower <= upper || incumbent < upper,
        "certified bounds cross: {lower} > {upper}"
    );
    if !converged {
        converged = gap_reached(lower, upper.min(incumbent), opts);
    }
    Outcome {
        lower,
        upper,
        sampled,
        argmin,
        boxes,
        converged,
        worst,
    }
}

/// Most affine dimensions whose corners [`minimise_corners`] enumerates (2^k sub-problems).
pub const MAX_CORNER_DIMS: usize = 6;

/// Minimisation of an objective that is **concave** along the dimensions `corner_dims` (for
/// every value of the others): then its infimum over the box is attained where each of those
/// dimensions is at an end of its interval, and the box splits into 2^k sub-problems with those
/// dimensions fixed. λ_min(M) with M affine in θ is such an objective (a minimum of affine
/// functions of θ), and so are −λ_max(M), −‖A‖₂ (norms are convex) and ±f for f affine in θ.
/// The sub-problems share the incumbent, best-looking corner first, so corners that cannot hold
/// the infimum finish after a few boxes. `make` builds the objective for a corner's box (so that
/// it can specialise its expressions to the fixed values).
///
/// Falls back to one [`minimise`] over the whole box when there are no such dimensions of
/// positive width or more than [`MAX_CORNER_DIMS`].
pub fn minimise_corners<O: Objective>(
    root: &[Interval],
    corner_dims: &[usize],
    opts: &Options,
    mut make: impl FnMut(&[Interval]) -> O,
) -> Outcome {
    let dims: Vec<usize> = corner_dims
        .iter()
        .copied()
        .filter(|&k| root[k].width() > 0.0)
        .collect();
    if dims.is_empty() || dims.len() > MAX_CORNER_DIMS {
        let mut obj = make(root);
        return minimise(&mut obj, root, opts);
    }
    let start = Instant::now();
    let mut corners: Vec<(f64, Vec<Interval>, O)> = (0..1usize << dims.len())
        .map(|c| {
            let mut b = root.to_vec();
            for (i, &k) in dims.iter().enumerate() {
                let v = if c >> i & 1 == 1 {
                    root[k].hi()
                } else {
                    root[k].lo()
                };
                b[k] = Interval::point(v);
            }
            let mut obj = make(&b);
            let centre: Vec<f64> = b.iter().map(|iv| iv.mid()).collect();
            let v = obj.at_point(&centre).upper;
            (v, b, obj)
        })
        .collect();
    corners.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n_corners = corners.len();
    let mut merged: Option<Outcome> = None;
    let mut boxes = 0usize;
    for (i, (_, b, obj)) in corners.iter_mut().enumerate() {
        let sub = Options {
            samples: (opts.samples / n_corners).max(8),
            // An equal share of what is left: a corner that needs less passes the rest on, and no
            // corner is left with nothing (its bound would stay at the first box's).
            max_boxes: (opts.max_boxes.saturating_sub(boxes) / (n_corners - i)).max(1),
            time_limit: opts
                .time_limit
                .map(|t| t.saturating_sub(start.elapsed()) / (n_corners - i) as u32),
            seed: opts.seed.wrapping_add(i as u64),
            ..opts.clone()
        };
        let incumbent = merged.as_ref().map_or(f64::INFINITY, |m| m.upper);
        let out = minimise_from(obj, b, &sub, incumbent);
        boxes += out.boxes;
        merged = Some(match merged {
            None => out,
            Some(m) => Outcome {
                lower: m.lower.min(out.lower),
                upper: m.upper.min(out.upper),
                sampled: [
                    m.sampled[0].min(out.sampled[0]),
                    m.sampled[1].max(out.sampled[1]),
                ],
                argmin: if out.upper < m.upper {
                    out.argmin
                } else {
                    m.argmin
                },
                boxes,
                converged: false,
                worst: if out.lower < m.lower {
                    out.worst
                } else {
                    m.worst
                },
            },
        });
    }
    let mut out = merged.expect("at least one corner");
    out.boxes = boxes;
    out.converged = gap_reached(out.lower, out.upper, opts);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// g(x) = (x0 − 0.3)² + (x1 + 0.2)² − 1 with a deliberately loose box bound.
    struct Bowl;

    impl Objective for Bowl {
        fn lower_bound(&mut self, b: &[Interval], _target: f64) -> BoxBound {
            let v = (b[0] - Interval::point(0.3)).sqr() + (b[1] + Interval::point(0.2)).sqr()
                - Interval::ONE;
            BoxBound {
                lower: v.lo(),
                split: None,
            }
        }
        fn at_point(&mut self, x: &[f64]) -> PointValue {
            let xs: Vec<Interval> = x.iter().map(|&v| Interval::point(v)).collect();
            let v = (xs[0] - Interval::point(0.3)).sqr() + (xs[1] + Interval::point(0.2)).sqr()
                - Interval::ONE;
            PointValue {
                value: v.mid(),
                upper: v.hi(),
            }
        }
    }

    #[test]
    fn finds_the_minimum_of_a_bowl() {
        let opts = Options {
            gap: 1e-6,
            ..Options::default()
        };
        let root = [Interval::new(-2.0, 2.0), Interval::new(-1.0, 3.0)];
        let out = minimise(&mut Bowl, &root, &opts);
        assert!(out.converged);
        assert!(out.lower <= -1.0 && -1.0 <= out.upper, "{out:?}");
        assert!(out.upper - out.lower <= 1e-6);
        assert!((out.argmin[0] - 0.3).abs() < 2e-3 && (out.argmin[1] + 0.2).abs() < 2e-3);
    }

    #[test]
    fn budget_stop_is_still_an_enclosure() {
        let opts = Options {
            gap: 0.0,
            abs_tol: 0.0,
            max_boxes: 10,
            ..Options::default()
        };
        let root = [Interval::new(-2.0, 2.0), Interval::new(-1.0, 3.0)];
        let out = minimise(&mut Bowl, &root, &opts);
        assert!(!out.converged);
        assert!(out.lower <= -1.0 && -1.0 <= out.upper);
    }
}
