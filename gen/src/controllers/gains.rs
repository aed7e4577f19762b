//! Controller gains: what users write (a number, a list, a matrix), checked against the
//! controller's [`GainSpec`]s for an arm's size, collecting every error before giving up.
//!
//! Inputs come from three places that all end here: `--gains k=v,...` on the command line, a gain
//! file (TOML, `kp = [100, 100]`), and the controller macro. Each value keeps the byte span it
//! was read from, so an error can point at it.

use super::{ControllerSpec, GainSpec, Shape, Sign};
use std::collections::BTreeMap;

/// A gain as written: a number, a list or a matrix (row-major).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum GainValue {
    /// One number.
    Scalar(f64),
    /// A list (a diagonal, or a per-parameter list).
    Vector(Vec<f64>),
    /// A matrix, row-major.
    Matrix(Vec<Vec<f64>>),
}

/// Gains as written, by name, each with the byte span of its value (if it came from a text).
pub type GainInput = BTreeMap<String, (GainValue, Option<(usize, usize)>)>;

/// One problem with the gains.
#[derive(Clone, Debug, PartialEq)]
pub struct GainError {
    /// The gain concerned (`None` for a problem with the whole set).
    pub gain: Option<String>,
    /// Byte span of the offending value or name, if known.
    pub span: Option<(usize, usize)>,
    /// What is wrong (lower-case, names in backticks).
    pub message: String,
    /// What would be right.
    pub help: String,
}

/// Checked gains: every gain of the controller, in its full shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Gains {
    /// Gains by name; diagonal shapes are stored as their diagonal, scalars as one number,
    /// matrices row-major.
    pub values: BTreeMap<String, GainValue>,
}

impl Gains {
    /// Checks `input` against `spec` for an arm with `n` joints and `p` uncertain parameters.
    /// Scalars broadcast (`kp = 100` is `100·I`); lists give diagonals.
    pub fn resolve(
        spec: &ControllerSpec,
        n: usize,
        p: usize,
        input: &GainInput,
    ) -> Result<Gains, Vec<GainError>> {
        let mut errors = Vec::new();
        for (name, (_, span)) in input {
            if spec.gain(name).is_none() {
                let known: Vec<String> =
                    spec.gains.iter().map(|g| format!("`{}`", g.name)).collect();
                let close = closest(name, spec.gains.iter().map(|g| g.name));
                errors.push(GainError {
                    gain: Some(name.clone()),
                    span: *span,
                    message: format!("unknown gain `{name}` for `{}`", spec.slug),
                    help: match close {
                        Some(c) => format!("did you mean `{c}`? (gains: {})", known.join(", ")),
                        None => format!("the gains of `{}` are {}", spec.slug, known.join(", ")),
                    },
                });
            }
        }
        let mut values = BTreeMap::new();
        for g in spec.gains {
            match input.get(g.name) {
                None => errors.push(GainError {
                    gain: Some(g.name.into()),
                    span: None,
                    message: format!("missing gain `{}` ({}, {})", g.name, g.symbol, g.doc),
                    help: format!("give `{}` as {}", g.name, g.shape.describe(n, p)),
                }),
                Some((value, span)) => match shape(g, n, p, value) {
                    Ok(v) => match sign(g, &v) {
                        Ok(()) => {
                            values.insert(g.name.to_string(), v);
                        }
                        Err(why) => errors.push(GainError {
                            gain: Some(g.name.into()),
                            span: *span,
                            message: format!("gain `{}` ({}) {why}", g.name, g.symbol),
                            help: match g.sign {
                                Sign::Positive if g.shape == Shape::Matrix => {
                                    format!("`{}` must be symmetric positive definite", g.name)
                                }
                                Sign::Positive => {
                                    format!("every entry of `{}` must be > 0", g.name)
                                }
                                _ => format!("every entry of `{}` must be ≥ 0", g.name),
                            },
                        }),
                    },
                    Err(why) => errors.push(GainError {
                        gain: Some(g.name.into()),
                        span: *span,
                        message: format!("gain `{}` has the wrong shape: {why}", g.name),
                        help: format!("give `{}` as {}", g.name, g.shape.describe(n, p)),
                    }),
                },
            }
        }
        if errors.is_empty() {
            Ok(Gains { values })
        } else {
            Err(errors)
        }
    }

    /// Entry `(i, j)` of gain `name` viewed as a matrix (scalar: its value at `(0, 0)`; diagonal:
    /// zero off the diagonal). Unknown names and out-of-range indices give 0.
    pub fn get(&self, name: &str, i: usize, j: usize) -> f64 {
        match self.values.get(name) {
            Some(GainValue::Scalar(v)) if i == 0 && j == 0 => *v,
            Some(GainValue::Vector(d)) if i == j => d.get(i).copied().unwrap_or(0.0),
            Some(GainValue::Matrix(m)) => m.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0.0),
            _ => 0.0,
        }
    }

    /// A scalar gain.
    pub fn scalar(&self, name: &str) -> f64 {
        self.get(name, 0, 0)
    }

    /// A diagonal gain's diagonal (a full matrix's diagonal).
    pub fn diagonal(&self, name: &str) -> Vec<f64> {
        match self.values.get(name) {
            Some(GainValue::Vector(d)) => d.clone(),
            Some(GainValue::Matrix(m)) => (0..m.len()).map(|i| m[i][i]).collect(),
            Some(GainValue::Scalar(v)) => vec![*v],
            None => Vec::new(),
        }
    }

    /// A gain as a dense `n`×`n` matrix.
    pub fn matrix(&self, name: &str, n: usize) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(n, n, |i, j| self.get(name, i, j))
    }
}

/// Brings `value` to the full shape of `g`.
fn shape(g: &GainSpec, n: usize, p: usize, value: &GainValue) -> Result<GainValue, String> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let len = match g.shape {
        Shape::ParamDiagonal => p,
        _ => n,
    };
    let out = match (g.shape, value) {
        (Shape::Scalar, GainValue::Scalar(v)) => GainValue::Scalar(*v),
        (Shape::Scalar, _) => return Err("expected one number".into()),
        (Shape::Diagonal | Shape::ParamDiagonal, GainValue::Scalar(v)) => {
            GainValue::Vector(vec![*v; len])
        }
        (Shape::Diagonal | Shape::ParamDiagonal, GainValue::Vector(d)) if d.len() == len => {
            GainValue::Vector(d.clone())
        }
        (Shape::Diagonal | Shape::ParamDiagonal, GainValue::Vector(d)) => {
            return Err(format!(
                "a list of {} numbers where {len} are needed",
                d.len()
            ))
        }
        (Shape::Diagonal | Shape::ParamDiagonal, GainValue::Matrix(_)) => {
            return Err("a matrix where a diagonal (list) is needed".into())
        }
        (Shape::Matrix, GainValue::Scalar(v)) => GainValue::Matrix(
            (0..n)
                .map(|i| (0..n).map(|j| if i == j { *v } else { 0.0 }).collect())
                .collect(),
        ),
        (Shape::Matrix, GainValue::Vector(d)) if d.len() == n => GainValue::Matrix(
            (0..n)
                .map(|i| (0..n).map(|j| if i == j { d[i] } else { 0.0 }).collect())
                .collect(),
        ),
        (Shape::Matrix, GainValue::Vector(d)) => {
            return Err(format!(
                "a list of {} numbers where {n} are needed",
                d.len()
            ))
        }
        (Shape::Matrix, GainValue::Matrix(m)) => {
            if m.len() != n || m.iter().any(|r| r.len() != n) {
                let cols = m.first().map_or(0, Vec::len);
                return Err(format!(
                    "a {}×{cols} matrix where {n}×{n} is needed",
                    m.len()
                ));
            }
            GainValue::Matrix(m.clone())
        }
    };
    let all: Vec<f64> = match &out {
        GainValue::Scalar(v) => vec![*v],
        GainValue::Vector(d) => d.clone(),
        GainValue::Matrix(m) => m.concat(),
    };
    if !finite(&all) {
        return Err("an entry is not a finite number".into());
    }
    Ok(out)
}

/// Checks the sign constraint; `Err` says what is wrong.
fn sign(g: &GainSpec, value: &GainValue) -> Result<(), String> {
    let entries = |pred: &dyn Fn(f64) -> bool, what: &str| -> Result<(), String> {
        let bad: Vec<String> = match value {
            GainValue::Scalar(v) => (!pred(*v)).then(|| format!("{v}")).into_iter().collect(),
            GainValue::Vector(d) => d
                .iter()
                .enumerate()
                .filter(|(_, v)| !pred(**v))
                .map(|(i, v)| format!("entry {} is {v}", i + 1))
                .collect(),
            GainValue::Matrix(_) => Vec::new(),
        };
        if bad.is_empty() {
            Ok(())
        } else {
            Err(format!("is not {what}: {}", bad.join(", ")))
        }
    };
    match (g.sign, value) {
        (Sign::Any, _) => Ok(()),
        (Sign::Positive, GainValue::Matrix(m)) => {
            let n = m.len();
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
            let asym = (&a - a.transpose()).abs().max();
            if asym > 1e-12 * a.abs().max().max(1.0) {
                return Err(format!("is not symmetric (max |a_ij − a_ji| = {asym:e})"));
            }
            let lmin = a.symmetric_eigenvalues().min();
            if lmin > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "is not positive definite (smallest eigenvalue {lmin})"
                ))
            }
        }
        (Sign::Positive, _) => entries(&|v| v > 0.0, "positive"),
        (Sign::NonNegative, _) => entries(&|v| v >= 0.0, "non-negative"),
    }
}

/// The candidate closest to `name` by edit distance, if any is close (≤ 2 edits).
fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .map(|c| (levenshtein(name, c), c))
        .filter(|(d, _)| *d <= 2)
        .min()
        .map(|(_, c)| c)
}

// Hand-written: twelve lines, not worth a dependency.
fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// Parses `k=v,k=v` (as given to `--gains`): values are numbers, `[a, b]` lists or `[[..],[..]]`
/// matrices. Spans are byte offsets into `text`.
pub fn parse_assignments(text: &str) -> Result<GainInput, Vec<GainError>> {
    let mut out = GainInput::new();
    let mut errors = Vec::new();
    let bytes = text.as_bytes();
    let mut start = 0;
    while start < text.len() {
        // The next top-level comma ends this assignment (commas inside brackets do not).
        let mut depth = 0i32;
        let mut end = start;
        while end < text.len() {
            match bytes[end] {
                b'[' => depth += 1,
                b']' => depth -= 1,
                b',' if depth == 0 => break,
                _ => {}
            }
            end += 1;
        }
        let item = &text[start..end];
        let lead = item.len() - item.trim_start().len();
        let span = (start + lead, start + item.trim_end().len());
        match item.split_once('=') {
            None if item.trim().is_empty() => {}
            None => errors.push(GainError {
                gain: None,
                span: Some(span),
                message: format!("`{}` is not an assignment", item.trim()),
                help: "write gains as `name=value`, e.g. `kp=100,kv=[20,20]`".into(),
            }),
            Some((name, value)) => {
                let name = name.trim();
                let eq = item.find('=').unwrap_or(0);
                let vlead = value.len() - value.trim_start().len();
                let vstart = start + eq + 1 + vlead;
                let vspan = (vstart, span.1.max(vstart));
                match parse_value(value.trim()) {
                    Ok(v) => {
                        if out.insert(name.to_string(), (v, Some(vspan))).is_some() {
                            errors.push(GainError {
                                gain: Some(name.into()),
                                span: Some(span),
                                message: format!("gain `{name}` is given twice"),
                                help: "give each gain once".into(),
                            });
                        }
                    }
                    Err(why) => errors.push(GainError {
                        gain: Some(name.into()),
                        span: Some(vspan),
                        message: format!(
                            "the value of `{name}` is not a number, list or matrix: {why}"
                        ),
                        help: "e.g. `kp=100`, `kp=[100,50]` or `p=[[2,0],[0,1]]`".into(),
                    }),
                }
            }
        }
        start = end + 1;
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

fn parse_value(text: &str) -> Result<GainValue, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    serde_json::from_value(v)
        .map_err(|_| "expected a number, a list of numbers or a list of lists".into())
}

/// Parses a gain file (TOML: `kp = [100, 100]`, `ka = 10`, `p = [[2, 0], [0, 1]]`), keeping spans.
pub fn parse_toml(text: &str) -> Result<GainInput, Vec<GainError>> {
    let table: BTreeMap<String, toml::Spanned<toml::Value>> =
        toml::from_str(text).map_err(|e| {
            vec![GainError {
                gain: None,
                span: e.span().map(|r| (r.start, r.end)),
                message: format!("the gain file is not valid TOML: {}", e.message()),
                help: "write one `name = value` per line, e.g. `kp = [100, 100]`".into(),
            }]
        })?;
    let mut out = GainInput::new();
    let mut errors = Vec::new();
    for (name, value) in table {
        let span = value.span();
        let span = (span.start, span.end);
        let parsed: Result<GainValue, _> = value.into_inner().try_into();
        match parsed {
            Ok(v) => {
                out.insert(name, (v, Some(span)));
            }
            Err(_) => errors.push(GainError {
                gain: Some(name.clone()),
                span: Some(span),
                message: format!("the value of `{name}` is not a number, list or matrix"),
                help: "e.g. `kp = 100`, `kp = [100, 50]` or `p = [[2, 0], [0, 1]]` (numbers, not strings)".into(),
            }),
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// Gains from plain values without spans (defaults, tests).
pub fn input(pairs: &[(&str, GainValue)]) -> GainInput {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), (v.clone(), None)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::find;

    fn ct() -> &'static ControllerSpec {
        find("computed-torque").unwrap()
    }

    #[test]
    fn scalars_broadcast_and_lists_are_diagonals() {
        let g = Gains::resolve(
            ct(),
            2,
            2,
            &input(&[
                ("kp", GainValue::Scalar(100.0)),
                ("kv", GainValue::Vector(vec![20.0, 30.0])),
            ]),
        )
        .unwrap();
        assert_eq!(g.diagonal("kp"), vec![100.0, 100.0]);
        assert_eq!(g.get("kv", 1, 1), 30.0);
        assert_eq!(g.get("kv", 0, 1), 0.0);
    }

    #[test]
    fn every_error_is_collected() {
        let errs = Gains::resolve(
            ct(),
            2,
            2,
            &input(&[
                ("kpp", GainValue::Scalar(1.0)),
                ("kv", GainValue::Vector(vec![1.0, -2.0, 3.0])),
            ]),
        )
        .unwrap_err();
        let msgs: Vec<&str> = errs.iter().map(|e| e.message.as_str()).collect();
        assert_eq!(msgs.len(), 3, "{msgs:?}");
        assert!(msgs[0].contains("unknown gain `kpp`"));
        assert!(errs[0].help.contains("did you mean `kp`"));
        assert!(msgs.iter().any(|m| m.contains("missing gain `kp`")));
        assert!(msgs
            .iter()
            .any(|m| m.contains("wrong shape: a list of 3 numbers where 2")));
    }

    #[test]
    fn non_positive_entries_are_named() {
        let errs = Gains::resolve(
            ct(),
            2,
            2,
            &input(&[
                ("kp", GainValue::Vector(vec![1.0, 0.0])),
                ("kv", GainValue::Scalar(-1.0)),
            ]),
        )
        .unwrap_err();
        assert!(
            errs[0].message.contains("is not positive: entry 2 is 0"),
            "{errs:?}"
        );
        assert!(
            errs[1].message.contains("is not positive: entry 1 is -1"),
            "{errs:?}"
        );
    }

    #[test]
    fn assignments_keep_spans_and_nested_commas() {
        let text = "kp=[100, 50], kv = 20";
        let g = parse_assignments(text).unwrap();
        let (v, span) = &g["kp"];
        assert_eq!(v, &GainValue::Vector(vec![100.0, 50.0]));
        assert_eq!(&text[span.unwrap().0..span.unwrap().1], "[100, 50]");
        let (v, span) = &g["kv"];
        assert_eq!(v, &GainValue::Scalar(20.0));
        assert_eq!(&text[span.unwrap().0..span.unwrap().1], "20");
        let errs = parse_assignments("kp=1,kv").unwrap_err();
        assert!(errs[0].message.contains("`kv` is not an assignment"));
        let errs = parse_assignments("kp=abc").unwrap_err();
        assert_eq!(errs[0].span, Some((3, 6)));
    }

    #[test]
    fn toml_gain_files_keep_spans() {
        let text = "kp = [100, 100]\nkv = \"20\"\n";
        let errs = parse_toml(text).unwrap_err();
        assert_eq!(errs.len(), 1);
        let (a, b) = errs[0].span.unwrap();
        assert_eq!(&text[a..b], "\"20\"");
        let ok = parse_toml("kp = 100\nm = [[1, 0], [0, 2.5]]\n").unwrap();
        assert_eq!(
            ok["m"].0,
            GainValue::Matrix(vec![vec![1.0, 0.0], vec![0.0, 2.5]])
        );
    }

    #[test]
    fn matrices_must_be_symmetric_positive_definite() {
        let spec = GainSpec {
            name: "p",
            symbol: "P",
            shape: Shape::Matrix,
            sign: Sign::Positive,
            unit: "",
            doc: "",
        };
        let ok = GainValue::Matrix(vec![vec![2.0, 1.0], vec![1.0, 2.0]]);
        assert!(sign(&spec, &ok).is_ok());
        let indefinite = GainValue::Matrix(vec![vec![1.0, 2.0], vec![2.0, 1.0]]);
        assert!(sign(&spec, &indefinite)
            .unwrap_err()
            .contains("smallest eigenvalue -1"));
        let asym = GainValue::Matrix(vec![vec![1.0, 2.0], vec![0.0, 1.0]]);
        assert!(sign(&spec, &asym).unwrap_err().contains("not symmetric"));
        assert_eq!(
            shape(&spec, 2, 0, &GainValue::Vector(vec![1.0, 2.0])).unwrap(),
            GainValue::Matrix(vec![vec![1.0, 0.0], vec![0.0, 2.0]])
        );
    }
}
