//! Figures that the controller pages quote from the checked-in reports are checked against the
//! reports' JSON, so a page cannot drift from the report it describes.
//!
//! A quoted figure carries its source right after it, as an HTML comment (invisible when the page
//! is rendered): `0.0675<!-- two_link/craig-small-gain /claims/0/value -->`, the arm and the
//! controller of `reports/out/<arm>/<controller>.json` and a JSON pointer (RFC 6901) into it. The
//! figure must equal the value to the digits it shows (half a unit of its last digit). Numbers are
//! written `0.0675`, `27.0`, `3.5·10⁻³` or `1.2e-3`.
//!
//! On every page of [`CHECKED_FOLDER`] every figure (a number with a decimal point and at least
//! three significant digits, or with a power of ten) must carry a source: a figure nobody checks
//! is not quoted there. Equation and section labels (`(7.2.41)`, `5.2-2`) are not figures.

use std::path::{Path, PathBuf};

/// The folder whose every page has every figure checked.
const CHECKED_FOLDER: &str = "docs/controllers";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The page's lines outside fenced code blocks, with their line numbers (from 1).
fn prose(text: &str) -> Vec<(usize, &str)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push((i + 1, line));
        }
    }
    out
}

/// `line` with its inline code spans blanked (a span shows syntax, e.g. the source comment itself).
fn without_code(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut code = false;
    for c in line.chars() {
        if c == '`' {
            code = !code;
            out.push(' ');
        } else if code {
            // Keep byte offsets stable: one space per byte.
            out.extend(std::iter::repeat_n(' ', c.len_utf8()));
        } else {
            out.push(c);
        }
    }
    out
}

/// A number as written on a page: its value and the size of a unit in its last shown digit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Written {
    value: f64,
    unit: f64,
    significant: usize,
}

const SUPERSCRIPTS: [(char, char); 11] = [
    ('⁰', '0'),
    ('¹', '1'),
    ('²', '2'),
    ('³', '3'),
    ('⁴', '4'),
    ('⁵', '5'),
    ('⁶', '6'),
    ('⁷', '7'),
    ('⁸', '8'),
    ('⁹', '9'),
    ('⁻', '-'),
];

/// Parses the number that ends at byte `end` of `line` (`3.5·10⁻³`, `0.0675`, `1.2e-3`, `27`).
fn number_before(line: &str, end: usize) -> Option<(usize, Written)> {
    let head = &line[..end];
    let chars: Vec<(usize, char)> = head.char_indices().collect();
    let mut i = chars.len();
    let is_num = |c: char| c.is_ascii_digit() || c == '.';
    // A power of ten: mantissa·10 followed by superscripts.
    let mut exp = 0i32;
    let mut j = i;
    while j > 0 && SUPERSCRIPTS.iter().any(|(s, _)| *s == chars[j - 1].1) {
        j -= 1;
    }
    if j < i && j >= 3 && chars[j - 1].1 == '0' && chars[j - 2].1 == '1' && chars[j - 3].1 == '·' {
        let sup: String = chars[j..i]
            .iter()
            .map(|(_, c)| SUPERSCRIPTS.iter().find(|(s, _)| s == c).unwrap().1)
            .collect();
        exp = sup.parse().ok()?;
        i = j - 3;
    } else {
        // 1.2e-3
        let mut k = i;
        while k > 0 && (chars[k - 1].1.is_ascii_digit()) {
            k -= 1;
        }
        if k < i && k > 0 && chars[k - 1].1 == '-' {
            k -= 1;
        }
        if k < i && k > 0 && chars[k - 1].1 == 'e' {
            let e: String = chars[k..i].iter().map(|(_, c)| *c).collect();
            if let Ok(x) = e.parse::<i32>() {
                exp = x;
                i = k - 1;
            }
        }
    }
    let mut start = i;
    while start > 0 && is_num(chars[start - 1].1) {
        start -= 1;
    }
    if start > 0 && chars[start - 1].1 == '-' {
        start -= 1;
    }
    let mantissa: String = chars[start..i].iter().map(|(_, c)| *c).collect();
    let m: f64 = mantissa.parse().ok()?;
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    let significant = digits.trim_start_matches('0').len().max(1);
    let scale = 10f64.powi(exp);
    Some((
        chars.get(start).map_or(end, |c| c.0),
        Written {
            value: m * scale,
            unit: 10f64.powi(-decimals) * scale,
            significant,
        },
    ))
}

/// Every `NUMBER<!-- arm/controller /pointer -->` of a line: (number, arm/controller, pointer).
fn sourced(line: &str) -> Vec<(Written, String, String)> {
    let mut out = Vec::new();
    let mut rest = 0;
    while let Some(k) = line[rest..].find("<!-- ") {
        let at = rest + k;
        let Some(close) = line[at..].find("-->") else {
            break;
        };
        let inner = line[at + 5..at + close].trim();
        rest = at + close + 3;
        let mut parts = inner.split_whitespace();
        let (Some(report), Some(pointer), None) = (parts.next(), parts.next(), parts.next()) else {
            continue;
        };
        if let Some((_, w)) = number_before(line, at) {
            out.push((w, report.to_string(), pointer.to_string()));
        } else {
            out.push((
                Written {
                    value: f64::NAN,
                    unit: 0.0,
                    significant: 0,
                },
                report.to_string(),
                pointer.to_string(),
            ));
        }
    }
    out
}

#[test]
fn every_sourced_figure_matches_its_report() {
    let mut problems = Vec::new();
    let mut checked = 0;
    for page in std::fs::read_dir(root().join("docs/controllers")).unwrap() {
        let page = page.unwrap().path();
        if page.extension().is_none_or(|e| e != "md") {
            continue;
        }
        let text = std::fs::read_to_string(&page).unwrap();
        let name = page
            .strip_prefix(root())
            .unwrap_or(&page)
            .display()
            .to_string();
        for (n, line) in prose(&text) {
            for (w, report, pointer) in sourced(&without_code(line)) {
                let path = root().join(format!("reports/out/{report}.json"));
                let json: serde_json::Value = match std::fs::read_to_string(&path) {
                    Ok(t) => serde_json::from_str(&t).unwrap(),
                    Err(e) => {
                        problems.push(format!("{name}:{n}: `{}`: {e}", path.display()));
                        continue;
                    }
                };
                let Some(value) = json.pointer(&pointer).and_then(|v| v.as_f64()) else {
                    problems.push(format!(
                        "{name}:{n}: {report}.json has no number at `{pointer}`"
                    ));
                    continue;
                };
                checked += 1;
                if !(w.value.is_finite() && (w.value - value).abs() <= 0.5 * w.unit * (1.0 + 1e-9))
                {
                    problems.push(format!(
                        "{name}:{n}: the page says {} where {report}.json{pointer} is {value} (fix: write the report's value, rounded)",
                        w.value
                    ));
                }
            }
        }
    }
    assert!(checked > 0, "no sourced figure found: the scan is broken");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn checked_pages_quote_no_unsourced_figure() {
    let mut problems = Vec::new();
    let mut pages: Vec<String> = std::fs::read_dir(root().join(CHECKED_FOLDER))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .map(|p| {
            format!(
                "{CHECKED_FOLDER}/{}",
                p.file_name().unwrap().to_string_lossy()
            )
        })
        .collect();
    pages.sort();
    assert!(pages.len() > 20, "the scan found {} pages", pages.len());
    for page in &pages {
        let text = std::fs::read_to_string(root().join(page)).unwrap();
        for (n, line) in prose(&text) {
            // Drop the sources, then look at every number token.
            let line = without_code(line);
            let mut bare = String::new();
            let mut rest = line.as_str();
            while let Some(k) = rest.find("<!--") {
                bare.push_str(&rest[..k]);
                bare.push('\u{1}'); // marks "sourced" right after the number
                rest = rest[k..].find("-->").map_or("", |c| &rest[k + c + 3..]);
            }
            bare.push_str(rest);
            let chars: Vec<(usize, char)> = bare.char_indices().collect();
            let mut i = 0;
            while i < chars.len() {
                let c = chars[i].1;
                let prev = if i > 0 { chars[i - 1].1 } else { ' ' };
                if !c.is_ascii_digit()
                    || prev.is_ascii_digit()
                    || prev == '.'
                    || prev.is_alphabetic()
                    || prev == '_'
                {
                    i += 1;
                    continue;
                }
                let mut j = i;
                while j < chars.len() && (chars[j].1.is_ascii_digit() || chars[j].1 == '.') {
                    j += 1;
                }
                let token: String = chars[i..j].iter().map(|x| x.1).collect();
                let token = token.trim_end_matches('.');
                // The token's end, after a power of ten if one follows.
                let mut k = j;
                let tail: String = chars[j..chars.len().min(j + 3)]
                    .iter()
                    .map(|x| x.1)
                    .collect();
                let power = tail.starts_with("·10")
                    || (tail.starts_with('e')
                        && tail[1..].starts_with(|c: char| c == '-' || c.is_ascii_digit()));
                if power {
                    k += 3;
                    while k < chars.len()
                        && (SUPERSCRIPTS.iter().any(|(s, _)| *s == chars[k].1)
                            || chars[k].1.is_ascii_digit()
                            || chars[k].1 == '-')
                    {
                        k += 1;
                    }
                }
                let dots = token.matches('.').count();
                let label = dots >= 2
                    || prev == '§'
                    || (chars.get(j).is_some_and(|x| x.1 == '-')
                        && !power
                        && dots == 1
                        && token.len() <= 4);
                let digits = token
                    .chars()
                    .filter(|c| c.is_ascii_digit())
                    .collect::<String>();
                let significant = digits.trim_start_matches('0').len();
                let figure = !label && (power || (dots == 1 && significant >= 3));
                let is_sourced = chars.get(k).is_some_and(|x| x.1 == '\u{1}');
                if figure && !is_sourced {
                    problems.push(format!(
                        "{page}:{n}: `{}` is quoted without a source (fix: add `<!-- <arm>/<controller> /json/pointer -->` right after it, or drop it)",
                        chars[i..k].iter().map(|x| x.1).collect::<String>()
                    ));
                }
                i = k.max(j);
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_number_reader_reads_the_page_notations() {
    let w = |s: &str| number_before(s, s.len()).unwrap().1;
    assert_eq!(w("x 0.0675").value, 0.0675);
    assert!((w("3.5·10⁻³").value - 3.5e-3).abs() < 1e-18);
    assert!((w("3.5·10⁻³").unit - 1e-4).abs() < 1e-18);
    assert!((w("is 1.2e-3").value - 1.2e-3).abs() < 1e-18);
    assert_eq!(w("h* = 27.0").unit, 0.1);
    assert_eq!(w("k_v > 11").value, 11.0);
    assert_eq!(w("0.0675").significant, 3);
    let s = sourced("bound 0.0675<!-- two_link/craig-small-gain /claims/0/value --> rad");
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].1, "two_link/craig-small-gain");
    assert_eq!(s[0].2, "/claims/0/value");
}
