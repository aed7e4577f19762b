use super::*;
use armgen_certify::verdict::Verdict;
use serde_json::Value;

const KP: f64 = 100.0;
const KV: f64 = 20.0;

fn block(a: f64, b: f64, c: f64, d: f64) -> Matrix {
    // [[a I, b I], [c I, d I]] for two joints.
    vec![
        vec![a, 0.0, b, 0.0],
        vec![0.0, a, 0.0, b],
        vec![c, 0.0, d, 0.0],
        vec![0.0, c, 0.0, d],
    ]
}

fn matmul(x: &Matrix, y: &Matrix) -> Matrix {
    let n = x.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).map(|k| x[i][k] * y[k][j]).sum())
                .collect()
        })
        .collect()
}

fn transpose(x: &Matrix) -> Matrix {
    let n = x.len();
    (0..n).map(|i| (0..n).map(|j| x[j][i]).collect()).collect()
}

/// Computed torque on a two-link arm: A = [[0, I], [-Kp, -Kv]], and the
/// Lyapunov P with AᵀP + PA = -I (closed form for each decoupled joint).
fn lyapunov_entry() -> LmiEntry {
    let a = block(0.0, 1.0, -KP, -KV);
    let p12 = 1.0 / (2.0 * KP);
    let p22 = (2.0 * p12 + 1.0) / (2.0 * KV);
    let p11 = KV * p12 + KP * p22;
    let p = block(p11, p12, p12, p22);
    // Residual check: AᵀP + PA = -I.
    let at_p = matmul(&transpose(&a), &p);
    let p_a = matmul(&p, &a);
    for i in 0..4 {
        for j in 0..4 {
            let want = if i == j { -1.0 } else { 0.0 };
            assert!((at_p[i][j] + p_a[i][j] - want).abs() < 1e-12);
        }
    }
    LmiEntry {
        id: None,
        role: crate::render::Role::Check,
        gain: None,
        name: "Lyapunov P for the error dynamics".into(),
        kind: LmiKind::Lyapunov,
        a: Some(a),
        b: None,
        c: None,
        d: None,
        p: Some(p),
        value: Some(1.0),
        verdict: Verdict::Pass,
        min_eig: Some(1.0),
        tolerance: Some(1e-9),
        note: Some("-(AᵀP + PA) = I re-checked with nalgebra eigenvalues.".into()),
    }
}

fn cond(name: &str, lhs: f64, rhs: f64, verdict: Verdict) -> Condition {
    Condition {
        id: None,
        role: crate::render::Role::Check,
        gain: None,
        name: name.into(),
        source: "Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §8.3".into(),
        lhs,
        rhs,
        relation: Relation::Lt,
        margin: rhs - lhs,
        verdict,
        note: None,
    }
}

fn sample() -> Report {
    let n = 501;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let e0 = [0.1, -0.05];
    // Critically damped error (double pole at -10): e = e0 (1 + 10 t) exp(-10 t).
    let e: Matrix = t
        .iter()
        .map(|&tk| {
            e0.iter()
                .map(|&x| x * (1.0 + 10.0 * tk) * (-10.0 * tk).exp())
                .collect()
        })
        .collect();
    let q_des: Matrix = t
        .iter()
        .map(|&tk| vec![0.5 * tk.sin(), 0.3 * (2.0 * tk).cos()])
        .collect();
    let qd_des: Matrix = t
        .iter()
        .map(|&tk| vec![0.5 * tk.cos(), -0.6 * (2.0 * tk).sin()])
        .collect();
    let q: Matrix = q_des
        .iter()
        .zip(&e)
        .map(|(d, e)| vec![d[0] - e[0], d[1] - e[1]])
        .collect();
    // ė = −100 t e0 exp(−10 t), so q̇ = q̇_d − ė.
    let qd: Matrix = t
        .iter()
        .zip(&qd_des)
        .map(|(&tk, d)| {
            (0..2)
                .map(|j| d[j] + 100.0 * tk * e0[j] * (-10.0 * tk).exp())
                .collect()
        })
        .collect();
    let tau: Matrix = t
        .iter()
        .map(|&tk| vec![12.0 + 3.0 * tk.sin(), 4.0 - 1.5 * (2.0 * tk).cos()])
        .collect();
    let mut gains = BTreeMap::new();
    gains.insert("Kp".to_string(), GainValue::Vector(vec![KP, KP]));
    gains.insert("Kv".to_string(), GainValue::Vector(vec![KV, KV]));
    let mut bounds = BTreeMap::new();
    bounds.insert(
        "mu1".to_string(),
        BoundEntry {
            certified: Some([0.123456789, 0.25]),
            sampled: Some([0.130112, 0.24]),
            method: "interval B&B on M(q), 1024 boxes".into(),
            description: Some("λ_min(M(q)) over the region".into()),
        },
    );
    bounds.insert(
        "mu2".to_string(),
        BoundEntry {
            certified: Some([2.5, 3.01234567]),
            sampled: Some([2.61, 3.01]),
            method: "interval B&B on M(q), 1024 boxes".into(),
            description: Some("λ_max(M(q)) over the region".into()),
        },
    );
    Report {
        arm: "two_link".into(),
        arm_source: "arms/two_link.toml".into(),
        controller: "computed_torque".into(),
        gains,
        theorem: Theorem {
            name: "Computed-torque tracking".into(),
            statement: "With exact model knowledge, the error obeys ë + Kv ė + Kp e = 0 and \
                        converges exponentially for Kp, Kv ≻ 0."
                .into(),
            source: "Spong, Hutchinson & Vidyasagar (2006), §8.3".into(),
            derivation_link: "../../../docs/theorems/computed_torque.md".into(),
        },
        assumptions: vec!["M, C, g are known exactly.".into()],
        conditions: vec![
            cond("λ_min(Kp) > 0", 0.0, KP, Verdict::Pass),
            cond(
                "μ1 > 0 (M uniformly positive definite)",
                0.0,
                0.123456789,
                Verdict::Pass,
            ),
        ],
        bounds,
        lmis: vec![lyapunov_entry()],
        certificates: "P ≻ 0 with -(AᵀP + PA) = I; eigenvalues recomputed.".into(),
        control_period: Some(0.01),
        sampling: Some(Default::default()),
        implementation: Some(implementation(Verdict::Pass)),
        uncertainty: None,
        simulation: Some(Simulation {
            t,
            q,
            q_des,
            qd_des,
            qd,
            e,
            tau,
            theta_hat: None,
            description: "Generated two_link plant, RK4, h = 10 ms.".into(),
            stopped_at: None,
            stop_cause: None,
            effort_exceeded: None,
            effort_limits: None,
        }),
        claims: vec![],
        conclusions: vec![],
        provenance: Provenance::new("two_link"),
        regenerate: "cargo run --release -p armgen-cli -- report two_link computed_torque".into(),
        timing: None,
    }
}

#[test]
fn render_markdown_has_required_sections() {
    let r = sample();
    let md = render_markdown(&r);
    assert!(md.starts_with("# two_link — computed_torque"));
    assert!(md.contains("**Overall verdict: PASS**"), "{md}");
    assert!(md.contains("`arms/two_link.toml`"));
    assert!(md.contains("| Condition | Source | Left side | | Right side | Margin | Verdict |"));
    assert!(md.contains("| λ_min(Kp) > 0 | Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §8.3 | 0 | < | 100 | 100 | **PASS** |"), "{md}");
    assert!(md.contains("| μ1 > 0 (M uniformly positive definite) |"));
    assert!(
        md.contains("| 0 | < | 0.123457 | 0.123457 | **PASS** |"),
        "{md}"
    );
    assert!(
        md.contains("| Bound | Description | Certified [lo, hi] | Sampled [min, max] | Method |")
    );
    // Certified interval rounded outwards, sampled to nearest.
    assert!(
        md.contains(
            "| `mu1` | λ_min(M(q)) over the region | [0.123456, 0.25] | [0.130112, 0.24] |"
        ),
        "{md}"
    );
    assert!(md.contains("| [2.5, 3.01235] | [2.61, 3.01] |"), "{md}");
    assert!(md.contains(
        "```sh\ncargo run --release -p armgen-cli -- report two_link computed_torque\n```"
    ));
    assert!(md.contains(
        "[../../../docs/theorems/computed_torque.md](../../../docs/theorems/computed_torque.md)"
    ));
    assert!(md.contains("`lyapunov`"));
    assert!(md.contains("`P` ="));
    assert!(
        md.contains("![computed_torque on two_link: tracking error](computed_torque-error.svg)")
    );
    assert!(
        md.contains("![computed_torque on two_link: joint torques](computed_torque-torque.svg)")
    );
    assert!(!md.contains("estimates.svg"));
    assert!(!md.contains("{{") && !md.contains("{%"));
    // Autoescape is off: no HTML entities.
    assert!(!md.contains("&amp;") && !md.contains("&lt;"), "{md}");
}

#[test]
fn render_json_has_required_keys_and_types() {
    let r = sample();
    let v: Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(v["arm"], "two_link");
    assert_eq!(v["controller"], "computed_torque");
    assert_eq!(v["verdict"], "PASS");
    assert!(v["gains"]["Kp"].is_array());
    let c0 = &v["conditions"][0];
    for k in ["lhs", "rhs", "margin"] {
        assert!(c0[k].is_number(), "{k}");
    }
    assert!(c0["name"].is_string() && c0["source"].is_string());
    assert_eq!(c0["verdict"], "PASS");
    // Exact values in the JSON.
    assert_eq!(v["conditions"][1]["rhs"].as_f64(), Some(0.123456789));
    for b in ["mu1", "mu2"] {
        let cert = v["bounds"][b]["certified"].as_array().unwrap();
        assert_eq!(cert.len(), 2);
        assert!(cert.iter().all(Value::is_number));
        assert!(v["bounds"][b]["sampled"].is_array());
        assert!(v["bounds"][b]["method"].is_string());
    }
    let l0 = &v["lmis"][0];
    assert_eq!(l0["kind"], "lyapunov");
    assert_eq!(l0["A"].as_array().unwrap().len(), 4);
    assert_eq!(l0["A"][2][0].as_f64(), Some(-KP));
    assert!(l0["B"].is_null());
    let p00 = lyapunov_entry().p.unwrap()[0][0];
    assert_eq!(l0["P"][0][0].as_f64(), Some(p00));
    assert!((p00 - 2.625).abs() < 1e-12);
    assert!(l0["value"].is_number());
    assert_eq!(l0["verdict"], "PASS");
    let s = &v["simulation"];
    for k in ["t", "q", "q_des", "qd_des", "e", "tau"] {
        assert_eq!(s[k].as_array().unwrap().len(), 501, "{k}");
    }
    assert!(s["q"][0].is_array());
    assert!(s.get("theta_hat").is_none());
    assert!(v["regenerate"].is_string());
    assert!(v["simulation_summary"]["joints"][0]["max_abs_e"].is_number());
    assert!(v.get("timing").is_none());
    // Round trip into the model.
    let back: Report = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(back, r);
}

#[test]
fn render_svgs_are_svg_with_lines() {
    let mut r = sample();
    let svgs = render_svgs(&r);
    let names: Vec<&str> = svgs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["computed_torque-error.svg", "computed_torque-torque.svg"]
    );
    for (name, svg) in &svgs {
        assert!(
            svg.starts_with("<svg"),
            "{name}: {}",
            &svg[..60.min(svg.len())]
        );
        assert!(svg.trim_end().ends_with("</svg>"), "{name}");
        assert!(svg.contains("<polyline") || svg.contains("<path"), "{name}");
        assert!(!svg.contains("NaN"), "{name}");
    }
    // Estimates appear when present, NaN samples break the line.
    let sim = r.simulation.as_mut().unwrap();
    let mut th: Matrix = sim.t.iter().map(|&t| vec![1.0 - (-t).exp(), 0.5]).collect();
    th[10][0] = f64::NAN;
    sim.theta_hat = Some(th);
    let svgs = render_svgs(&r);
    assert_eq!(svgs.len(), 3);
    assert_eq!(svgs[2].0, "computed_torque-estimates.svg");
    assert!(!svgs[2].1.contains("NaN"));
    assert!(render_markdown(&r).contains("(computed_torque-estimates.svg)"));
}

#[test]
fn render_is_deterministic() {
    let a = report_files(&sample());
    let b = report_files(&sample());
    assert_eq!(a, b);
    let paths: Vec<String> = a.iter().map(|(p, _)| p.display().to_string()).collect();
    assert_eq!(
        paths,
        [
            "two_link/computed_torque.md",
            "two_link/computed_torque.json",
            "two_link/computed_torque-error.svg",
            "two_link/computed_torque-torque.svg"
        ]
    );
}

#[test]
fn render_timing_only_under_timing_key() {
    let plain = sample();
    let mut timed = sample();
    let mut timing = BTreeMap::new();
    timing.insert("lmi_seconds".to_string(), 0.0123);
    timed.timing = Some(timing);
    assert_eq!(render_markdown(&plain), render_markdown(&timed));
    let mut v: Value = serde_json::from_str(&render_json(&timed)).unwrap();
    assert_eq!(v["timing"]["lmi_seconds"].as_f64(), Some(0.0123));
    v.as_object_mut().unwrap().remove("timing");
    let w: Value = serde_json::from_str(&render_json(&plain)).unwrap();
    assert_eq!(v, w);
}

#[test]
fn render_overall_verdict_rule() {
    let p = || cond("a", 0.0, 1.0, Verdict::Pass);
    let f = || cond("b", 2.0, 1.0, Verdict::Fail);
    let i = || cond("c", 1.0, 1.0, Verdict::Inconclusive);
    let lmi = |v| LmiEntry {
        id: None,
        role: crate::render::Role::Check,
        gain: None,
        verdict: v,
        ..lyapunov_entry()
    };
    assert_eq!(
        overall_verdict(&[p(), p()], &[lmi(Verdict::Pass)], &[]),
        Verdict::Pass
    );
    assert_eq!(overall_verdict(&[p(), f(), i()], &[], &[]), Verdict::Fail);
    assert_eq!(
        overall_verdict(&[p()], &[lmi(Verdict::Fail)], &[]),
        Verdict::Fail
    );
    assert_eq!(
        overall_verdict(&[p(), i()], &[], &[]),
        Verdict::Inconclusive
    );
    assert_eq!(
        overall_verdict(&[p()], &[lmi(Verdict::Inconclusive)], &[]),
        Verdict::Inconclusive
    );
    assert_eq!(overall_verdict(&[], &[], &[]), Verdict::Inconclusive);
    assert_eq!(
        overall_verdict(&[], &[lmi(Verdict::Pass)], &[]),
        Verdict::Pass
    );

    // The rendered verdict follows the rule and names the failing condition.
    let mut r = sample();
    r.conditions.push(Condition {
        note: Some("ζ_c bound too loose".into()),
        ..f()
    });
    let md = render_markdown(&r);
    assert!(md.contains("**Overall verdict: FAIL**"));
    assert!(md.contains("- FAIL — condition **b**"), "{md}");
    let v: Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(v["verdict"], "FAIL");
    r.conditions.clear();
    r.lmis.clear();
    assert!(render_markdown(&r).contains("**Overall verdict: INCONCLUSIVE**"));
}

#[test]
fn render_number_formatting() {
    assert_eq!(fmt_num(0.0), "0");
    assert_eq!(fmt_num(100.0), "100");
    assert_eq!(fmt_num(0.123456789), "0.123457");
    assert_eq!(fmt_num(-2.5), "-2.5");
    assert_eq!(fmt_num(1.0e-7), "1e-7");
    assert_eq!(fmt_num(-1.234567e9), "-1.23457e9");
    assert_eq!(fmt_num(999999.7), "1e6");
    assert_eq!(fmt_num(0.001), "0.001");
    assert_eq!(fmt_num(f64::INFINITY), "∞");
    assert_eq!(fmt_num_dir(0.123456789, Round::Down), "0.123456");
    assert_eq!(fmt_num_dir(0.123456789, Round::Up), "0.123457");
    assert_eq!(fmt_num_dir(-0.123456789, Round::Down), "-0.123457");
    assert_eq!(fmt_num_dir(-0.123456789, Round::Up), "-0.123456");
    assert_eq!(fmt_num_dir(2.5, Round::Down), "2.5");
    assert_eq!(fmt_num_dir(2.5, Round::Up), "2.5");
    assert_eq!(fmt_num_dir(9.999999, Round::Up), "10");
    // 0.1 as an f64 is slightly above 1/10, so an upper bound must show more.
    assert_eq!(fmt_num_dir(0.1, Round::Up), "0.100001");
    assert_eq!(fmt_num_dir(0.1, Round::Down), "0.1");
    // Directed rounding really encloses.
    for &x in &[
        0.123456789,
        std::f64::consts::PI,
        1e-9 / 3.0,
        123456.789,
        -7.77777777,
    ] {
        let lo: f64 = fmt_num_dir(x, Round::Down).parse().unwrap();
        let hi: f64 = fmt_num_dir(x, Round::Up).parse().unwrap();
        assert!(lo <= x && x <= hi, "{x}: {lo} {hi}");
    }
}

#[test]
fn render_index_table() {
    let a = sample();
    let mut b = sample();
    b.controller = "pd gravity".into();
    b.lmis[0].verdict = Verdict::Inconclusive;
    let rows = [ReportSummary::from(&a), ReportSummary::from(&b)];
    let (path, md) = index_file("two_link", &rows);
    assert_eq!(path, PathBuf::from("two_link/index.md"));
    assert!(md.contains(
        "| Controller | Theorem | Conditions passed | Theorem verdict | Implementation | Simulation | Parameter set | Verdict | Report |"
    ));
    let ran = a.simulation_outcome();
    assert!(ran.starts_with("ran to t = "), "{ran}");
    assert!(md.contains(&format!("| `computed_torque` | Computed-torque tracking | 3 / 3 | PASS | PASS | {ran} | not recorded | **PASS** | [computed_torque.md](computed_torque.md) |")), "{md}");
    assert!(md.contains(&format!("| `pd gravity` | Computed-torque tracking | 2 / 3 | INCONCLUSIVE | PASS | {ran} | not recorded | **INCONCLUSIVE** | [pd-gravity.md](pd-gravity.md) |")), "{md}");
    assert_eq!(slug("../x y"), "-x-y");
    assert_eq!(render_index("two_link", &rows), md);
}

#[test]
fn render_decimation_keeps_extremes() {
    let pts: Vec<(f64, f64)> = (0..10_000)
        .map(|k| {
            (
                k as f64,
                if k == 4321 {
                    5.0
                } else {
                    (k as f64 * 0.01).sin()
                },
            )
        })
        .collect();
    let d = svg::decimate(&pts, svg::MAX_POINTS);
    assert!(d.len() <= svg::MAX_POINTS + 1);
    assert!(d.contains(&(4321.0, 5.0)));
    assert_eq!(d.first(), pts.first());
    assert_eq!(d.last(), pts.last());
    assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
}

#[test]
fn render_validate_simulation() {
    let mut s = sample().simulation.unwrap();
    assert!(s.validate().is_ok());
    s.tau.pop();
    assert!(s.validate().unwrap_err().contains("tau"));
}

#[test]
fn render_files_write_with_the_atomic_writer() {
    let dir = std::env::temp_dir().join(format!("armgen-render-test-{}", std::process::id()));
    let files: Vec<armgen_gen::write::OutFile> = report_files(&sample())
        .into_iter()
        .map(|(path, contents)| armgen_gen::write::OutFile { path, contents })
        .collect();
    armgen_gen::write::write_all(&dir, &files).unwrap();
    let md = std::fs::read_to_string(dir.join("two_link/computed_torque.md")).unwrap();
    assert_eq!(md, files[0].contents);
    assert!(dir.join("two_link/computed_torque-error.svg").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
#[test]
fn render_contradicted_pass_is_inconclusive() {
    let mut r = sample();
    // Claims PASS although lhs < rhs does not hold.
    r.conditions.push(cond("bogus", 3.0, 1.0, Verdict::Pass));
    assert_eq!(r.verdict(), Verdict::Inconclusive);
    assert_eq!(r.conditions[2].effective_verdict(), Verdict::Inconclusive);
    let md = render_markdown(&r);
    assert!(md.contains("| bogus |"));
    assert!(md.contains("| 3 | < | 1 | -2 | **INCONCLUSIVE** |"), "{md}");
    assert!(md.contains("contradicts its own numbers"));
    let v: Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(v["conditions"][2]["verdict"], "INCONCLUSIVE");
    assert_eq!(v["verdict"], "INCONCLUSIVE");
    let s = ReportSummary::from(&r);
    assert_eq!(
        (s.passed, s.total, s.verdict),
        (3, 4, Verdict::Inconclusive)
    );
    // Le admits equality; a NaN side never passes.
    let mut c = cond("eq", 1.0, 1.0, Verdict::Pass);
    c.relation = Relation::Le;
    assert_eq!(c.effective_verdict(), Verdict::Pass);
    c.lhs = f64::NAN;
    assert_eq!(c.effective_verdict(), Verdict::Inconclusive);
}

/// Rows that do not count: a report of inputs alone is not PASS, a PASS of a figure is not a
/// check, and an LMI PASS whose certificate has a non-positive eigenvalue is not PASS.
#[test]
fn inputs_and_figures_do_not_count_and_lmis_are_revalidated() {
    let input = || cond("λ_min(Kp) > 0", 0.0, KP, Verdict::Pass).input();
    assert_eq!(
        overall_verdict(&[input(), input()], &[], &[]),
        Verdict::Inconclusive
    );
    let figure = lyapunov_entry().figure();
    assert_eq!(
        overall_verdict(&[input()], std::slice::from_ref(&figure), &[]),
        Verdict::Inconclusive
    );
    // A failing input blocks PASS (the theorem's hypotheses on its inputs are not met).
    let bad_input = cond("T equals the period", 3.0, 2.0, Verdict::Fail).input();
    let p = cond("a", 0.0, 1.0, Verdict::Pass);
    assert_eq!(
        overall_verdict(&[p.clone(), bad_input], &[], &[]),
        Verdict::Inconclusive
    );
    // An LMI PASS not backed by its numbers.
    let mut lmi = lyapunov_entry();
    lmi.min_eig = Some(-1e-3);
    assert_eq!(lmi.effective_verdict(), Verdict::Inconclusive);
    assert_eq!(
        overall_verdict(std::slice::from_ref(&p), std::slice::from_ref(&lmi), &[]),
        Verdict::Inconclusive
    );
    let mut no_p = lyapunov_entry();
    no_p.p = None;
    assert_eq!(no_p.effective_verdict(), Verdict::Inconclusive);
    assert_eq!(lyapunov_entry().effective_verdict(), Verdict::Pass);
    // The rendered counts leave inputs and figures out.
    let mut r = sample();
    r.conditions.insert(0, input());
    r.lmis.push(figure);
    let md = render_markdown(&r);
    assert!(md.contains("## Inputs"), "{md}");
    assert!(md.contains("Computed gains (figures, not checks)"), "{md}");
    let counted = r.counted_verdicts().len();
    assert!(md.contains(&format!("{counted} checks:")), "{md}");
}

/// A declared conclusion that no PASS row carries makes the report INCONCLUSIVE, and the report
/// says which one.
#[test]
fn a_missing_conclusion_is_inconclusive() {
    let p = cond("K_v condition", 0.0, 1.0, Verdict::Pass).concludes("kv");
    let needs = vec!["kv".to_string(), "kp".to_string()];
    assert_eq!(
        overall_verdict(std::slice::from_ref(&p), &[], &needs),
        Verdict::Inconclusive
    );
    let q = cond("K_p condition", 0.0, 1.0, Verdict::Pass).concludes("kp");
    assert_eq!(overall_verdict(&[p.clone(), q], &[], &needs), Verdict::Pass);
    let mut r = sample();
    r.conditions.push(p);
    r.conclusions = needs;
    assert_eq!(r.verdict(), Verdict::Inconclusive);
    assert_eq!(r.missing_conclusions(), vec!["kp".to_string()]);
    let md = render_markdown(&r);
    assert!(
        md.contains("conclusion condition `kp` was not evaluated"),
        "{md}"
    );
    let json: Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(json["missing_conclusions"][0], "kp");
    assert_eq!(json["verdict"], "INCONCLUSIVE");
}

/// Every report says what its verdict means; a FAIL of a theorem's condition reads "not
/// certified", a FAIL of simulation evidence "unstable".
#[test]
fn fail_says_what_it_knows() {
    let mut r = sample();
    r.conditions.push(cond("b", 2.0, 1.0, Verdict::Fail));
    let md = render_markdown(&r);
    assert!(
        md.contains("not certified (a sufficient condition fails)"),
        "{md}"
    );
    assert!(!md.contains("unstable: evidence"), "{md}");
    assert!(md.contains("What the verdicts mean"), "{md}");
    let mut e = sample();
    let mut ev = cond("simulated error decays", 2.0, 1.0, Verdict::Fail);
    ev.role = Role::Evidence;
    e.conditions.push(ev);
    assert!(render_markdown(&e).contains("unstable: evidence"));
    let pass = sample();
    let md = render_markdown(&pass);
    assert!(md.contains("What the verdicts mean"));
    assert!(md.contains(&pass.provenance.description_hash));
    assert!(md.contains(&format!("report schema {SCHEMA_VERSION}")));
}

/// A run that stopped is evidence against the loop as implemented: the report is FAIL
/// ("unstable", with the time and the cause) although every condition of the theorem holds, the
/// theorem's own verdict stays PASS beside it, and the JSON says when the run stopped (`null`
/// when it ran to the end).
/// An implementation check with verdict `v` (its summary says which).
fn implementation(v: Verdict) -> Implementation {
    Implementation {
        period: 0.01,
        verdict: v,
        summary: match v {
            Verdict::Pass => "certified at T = 0.01 s: test".into(),
            Verdict::Fail => "unstable at T = 0.01 s: spectral radius 1.5 > 1".into(),
            Verdict::Inconclusive => "not certified at T = 0.01 s: test".into(),
        },
        model: "test model".into(),
        rows: vec![ImplementationRow {
            name: "frozen, discretised error dynamics: spectral radius < 1".into(),
            value: "max ρ = 0.9".into(),
            verdict: v,
            note: "test".into(),
        }],
        p: None,
    }
}

/// The overall verdict is PASS only when the theorem, the implementation and the simulation
/// all PASS: an implementation that is unstable makes a certified theorem FAIL ("unstable"), one
/// that is not certified makes it INCONCLUSIVE, and a report without the check (older than
/// schema 4) cannot PASS either.
#[test]
fn the_implemented_loop_decides_beside_the_theorem() {
    let mut r = sample();
    assert_eq!(r.verdict(), Verdict::Pass);
    r.implementation = Some(implementation(Verdict::Fail));
    assert_eq!(r.theorem_verdict(), Verdict::Pass);
    assert_eq!(r.verdict(), Verdict::Fail);
    assert_eq!(r.deciding_part(), Some("implementation"));
    assert!(
        r.verdict_meaning()
            .starts_with("unstable: the implemented loop is unstable at T = 0.01 s"),
        "{}",
        r.verdict_meaning()
    );
    let md = render_markdown(&r);
    assert!(md.contains("| Implementation verdict | FAIL |"), "{md}");
    assert!(md.contains("## Implementation (the sampled loop)"), "{md}");
    r.implementation = Some(implementation(Verdict::Inconclusive));
    assert_eq!(r.verdict(), Verdict::Inconclusive);
    assert!(r
        .verdict_meaning()
        .starts_with("not decided: the theorem's conditions hold"));
    r.implementation = None;
    assert_eq!(r.verdict(), Verdict::Inconclusive);
    let back: Report = serde_json::from_str(&render_json(&sample())).unwrap();
    assert_eq!(back.implementation_verdict(), Verdict::Pass);
}

#[test]
fn a_stopped_simulation_makes_a_certified_report_fail() {
    let ran = sample();
    assert_eq!(ran.verdict(), Verdict::Pass);
    let json: serde_json::Value = serde_json::from_str(&render_json(&ran)).unwrap();
    assert!(
        json["simulation"]["stopped_at"].is_null(),
        "{}",
        json["simulation"]
    );
    assert!(ran.simulation_outcome().starts_with("ran to t = "));

    let mut r = sample();
    let sim = r.simulation.as_mut().unwrap();
    sim.stopped_at = Some(0.001);
    sim.stop_cause = Some("the state is not finite (the closed loop diverged)".into());
    assert_eq!(r.theorem_verdict(), Verdict::Pass);
    assert_eq!(r.verdict(), Verdict::Fail);
    let meaning = r.verdict_meaning();
    assert!(
        meaning.starts_with(
            "unstable: the simulation stopped at t = 0.001 s (the state is not finite"
        ),
        "{meaning}"
    );
    let md = render_markdown(&r);
    assert!(md.contains("**Overall verdict: FAIL** — unstable"), "{md}");
    assert!(
        md.contains("| Theorem verdict | PASS (the conditions alone) |"),
        "{md}"
    );
    assert!(
        md.contains("| Simulation | stopped at t = 0.001 s |"),
        "{md}"
    );
    let json: serde_json::Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(json["simulation"]["stopped_at"], 0.001);
    let index = render_index("two_link", &[ReportSummary::from(&r)]);
    assert!(
        index.contains("| PASS | PASS | stopped at t = 0.001 s | not recorded | **FAIL** |"),
        "{index}"
    );
}

/// A condition that was not computed (NaN sides, written as `null`) reads back from the JSON, so
/// the index, which is rebuilt from the JSON files, lists the report instead of dropping it.
#[test]
fn a_report_with_an_uncomputed_condition_reads_back_from_its_json() {
    let mut r = sample();
    r.conditions.push(cond(
        "q stays in the region: not shown",
        f64::NAN,
        f64::NAN,
        Verdict::Inconclusive,
    ));
    let json = render_json(&r);
    assert!(json.contains("null"), "{json}");
    let back: Report = serde_json::from_str(&json).unwrap();
    assert!(back.conditions.last().unwrap().lhs.is_nan());
    assert_eq!(back.verdict(), Verdict::Inconclusive);
    assert_eq!(render_markdown(&back), render_markdown(&r));
}

/// The verdict says what parameter set it covers: nothing added for the declared box; "θ̂ only
/// (not robust)" for a point; the smallest share of a declared interval for a smaller box (here
/// m2 ∈ [1.9, 2.1] of [1.5, 3.5]: 10 %, the smaller of 10 % and 50 %); the JSON carries both
/// sets, and the index says which.
#[test]
fn the_verdict_names_the_parameter_set_it_covers() {
    let set = |verified: Vec<[f64; 2]>| Uncertainty {
        names: vec!["m1".into(), "m2".into()],
        declared: vec![[0.4, 1.2], [1.5, 3.5]],
        verified,
    };
    let mut r = sample();
    let plain = r.verdict_meaning();
    r.uncertainty = Some(set(vec![[0.4, 1.2], [1.5, 3.5]]));
    assert_eq!(r.verdict_meaning(), plain);
    let md = render_markdown(&r);
    assert!(
        md.contains("| Parameter set | the declared parameter box |"),
        "{md}"
    );
    assert!(
        md.contains("| `m2` | [1.5, 3.5] | [1.5, 3.5] | 100 % |"),
        "{md}"
    );
    assert!(render_index("two_link", &[ReportSummary::from(&r)]).contains("| declared box |"));

    r.uncertainty = Some(set(vec![[0.8, 0.8], [2.3, 2.3]]));
    assert!(
        r.verdict_meaning().ends_with(
            "for the model's parameters θ̂ only: no parameter error is covered (not robust)"
        ),
        "{}",
        r.verdict_meaning()
    );
    assert!(render_index("two_link", &[ReportSummary::from(&r)]).contains("| θ̂ only |"));
    assert!(render_markdown(&r).contains("| `m1` | [0.4, 1.2] | 0.8 | 0 % |"));

    r.uncertainty = Some(set(vec![[0.6, 1.0], [1.9, 2.1]]));
    match r.uncertainty.as_ref().unwrap().coverage() {
        Coverage::Smaller(share) => assert!((share - 0.1).abs() < 1e-12, "{share}"),
        other => panic!("{other:?}"),
    }
    assert!(
        r.verdict_meaning()
            .contains("at least 10 % of each declared interval"),
        "{}",
        r.verdict_meaning()
    );
    assert!(render_index("two_link", &[ReportSummary::from(&r)]).contains("| ≥ 10 % of declared |"));
    let json: serde_json::Value = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(json["uncertainty"]["verified"][1][0], 1.9);
    assert_eq!(json["uncertainty"]["declared"][0][1], 1.2);
    // Not PASS: nothing to qualify.
    r.implementation = Some(implementation(Verdict::Inconclusive));
    assert!(!r.verdict_meaning().contains("declared interval"));
}

/// A run whose command exceeded an effort limit is not PASS: the simulation decides, the line
/// says when and which joint, the index says the run was saturated, and the JSON round-trips.
#[test]
fn a_saturated_run_keeps_a_certified_report_from_pass() {
    let mut r = sample();
    assert_eq!(r.verdict(), Verdict::Pass);
    r.simulation.as_mut().unwrap().effort_exceeded = Some(EffortExceeded {
        t: 0.25,
        joint: 1,
        tau: -120.0,
        limit: 87.0,
    });
    assert_eq!(r.verdict(), Verdict::Inconclusive);
    assert_eq!(r.deciding_part(), Some("simulation"));
    let meaning = r.verdict_meaning();
    assert!(
        meaning.contains(
            "the command exceeded the effort limit of joint 2 at t = 0.25 s (|τ| = 120 > 87); the plant received at most the limits"
        ),
        "{meaning}"
    );
    let index = render_index("two_link", &[ReportSummary::from(&r)]);
    assert!(
        index.contains("saturated (joint 2 from t = 0.25 s)"),
        "{index}"
    );
    let back: Report = serde_json::from_str(&render_json(&r)).unwrap();
    assert_eq!(back.effort_exceeded().map(|x| x.limit), Some(87.0));
    // Without a stop nothing else changes: a FAIL still wins.
    r.implementation = Some(implementation(Verdict::Fail));
    assert_eq!(r.verdict(), Verdict::Fail);
}

/// The torque plot draws ±limit for each joint with an effort limit, within its y range; a plot
/// without limits has no such line.
#[test]
fn the_torque_plot_draws_the_effort_limits() {
    let mut r = sample();
    let plain = render_svgs(&r);
    assert!(plain.iter().all(|(_, svg)| !svg.contains("±limit")));
    r.simulation.as_mut().unwrap().effort_limits = Some(vec![Some(500.0), None]);
    let svgs = render_svgs(&r);
    let (_, torque) = svgs
        .iter()
        .find(|(f, _)| f.ends_with("-torque.svg"))
        .unwrap();
    assert!(
        torque.contains("±limit 1") && !torque.contains("±limit 2"),
        "{torque}"
    );
    // The axis reaches the limit (500), far above the sample's torques.
    assert!(torque.contains("\n500\n"), "{torque}");
    let (_, error) = svgs
        .iter()
        .find(|(f, _)| f.ends_with("-error.svg"))
        .unwrap();
    assert!(!error.contains("±limit"));
}

/// The claims are checked against the samples: for the sample's critically damped error,
/// ‖e(t)‖ = ‖e0‖(1 + 10t)e^(−10t) peaks at t = 0 and ‖ė(t)‖ = 100t‖e0‖e^(−10t) at t = 0.1 s with
/// 10‖e0‖/e (both on the 10 ms grid); a bound below a peak is FAIL under a PASS theorem,
/// INCONCLUSIVE under one that is not, and turns the report's verdict to FAIL with the time.
#[test]
fn claims_are_checked_against_the_run() {
    let mut r = sample();
    let e0 = (0.1f64.powi(2) + 0.05f64.powi(2)).sqrt();
    let sim = r.simulation.clone().expect("sample has a run");
    let [pe, te] = sim.peak(Signal::E).expect("e is sampled");
    assert!((pe - e0).abs() < 1e-15 && te == 0.0, "{pe} at {te}");
    let [pd, td] = sim.peak(Signal::Ed).expect("q̇ is sampled");
    assert!((pd - 10.0 * e0 / std::f64::consts::E).abs() < 1e-12 && (td - 0.1).abs() < 1e-12);
    let [px, _] = sim.peak(Signal::X).expect("x is sampled");
    assert!(px >= pd && px <= (pe * pe + pd * pd).sqrt());
    let check = |value: f64, theorem: Verdict| {
        ClaimCheck::of(
            Claim::sup("sup ‖ė‖", Signal::Ed, value),
            Some(&sim),
            theorem,
        )
        .verdict
    };
    assert_eq!(check(pd * 1.01, Verdict::Pass), Some(Verdict::Pass));
    assert_eq!(check(pd * 0.99, Verdict::Pass), Some(Verdict::Fail));
    assert_eq!(
        check(pd * 0.99, Verdict::Inconclusive),
        Some(Verdict::Inconclusive)
    );
    let ultimate = ClaimCheck::of(
        Claim::ultimate("lim", Signal::E, 1e-9),
        Some(&sim),
        Verdict::Pass,
    );
    assert_eq!(
        ultimate.verdict, None,
        "an ultimate bound is not checked on a finite run"
    );
    assert_eq!(
        ultimate.observed.map(|o| o[1]),
        Some(5.0),
        "its observation is the last sample"
    );
    // Without velocity samples the velocity claims are not observed.
    let mut no_qd = sim.clone();
    no_qd.qd.clear();
    assert_eq!(no_qd.peak(Signal::Ed), None);
    assert_eq!(no_qd.peak(Signal::E).map(|p| p[0]), Some(pe));

    assert_eq!(r.verdict(), Verdict::Pass);
    // The claims rest on the theorem and the implemented loop together: with the sampled loop
    // not certified, an exceeded bound was never claimed for the simulated loop.
    assert_eq!(r.claims_basis(), Verdict::Pass);
    let mut unsampled = r.clone();
    unsampled.implementation = Some(implementation(Verdict::Inconclusive));
    assert_eq!(unsampled.claims_basis(), Verdict::Inconclusive);
    assert_eq!(
        check(pd * 0.99, unsampled.claims_basis()),
        Some(Verdict::Inconclusive)
    );
    r.claims = vec![ClaimCheck::of(
        Claim::sup("sup ‖ė‖ on the invariant set", Signal::Ed, pd * 0.5),
        Some(&sim),
        r.claims_basis(),
    )];
    assert_eq!(r.verdict(), Verdict::Fail);
    assert_eq!(r.deciding_part(), Some("simulation"));
    let meaning = r.verdict_meaning();
    assert!(
        meaning.starts_with("contradicted:") && meaning.contains("t = 0.1 s"),
        "{meaning}"
    );
    let md = render_markdown(&r);
    assert!(
        md.contains("| sup ‖ė‖ on the invariant set | ‖ė‖ ≤ "),
        "{md}"
    );
    assert!(md.contains("**FAIL**"));
    let svgs = render_svgs(&r);
    let claims = svgs
        .iter()
        .find(|(f, _)| f.ends_with("-claims.svg"))
        .expect("a report with claims has the claims plot");
    assert!(claims.1.contains("sup ‖ė‖ ≤"), "the bound is labelled");
    let json: Value = serde_json::from_str(&render_json(&r)).expect("json");
    assert_eq!(json["claims"][0]["signal"], "ed");
    assert_eq!(json["claims"][0]["verdict"], "FAIL");
    let back: Report = serde_json::from_value(json).expect("reads back");
    assert_eq!(back.claims, r.claims);
}
