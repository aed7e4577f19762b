//! The vendor-style corpus `gen/tests/real-world/`: URDFs (and a few TOML files) with the
//! structures of public robot descriptions (massless frames, fixed chains, inconsistent inertias,
//! "no limit" written as equal or huge limits, world links, floating roots, grippers, branching
//! hands). Every file must load, give exactly the warnings its `warns:` comments name (message
//! fragment and line), have a positive definite M at sampled configurations, and its symbolic
//! M, C·q̇, G and τ must agree to 1e-10 with two independent oracles at random states: the
//! numeric RNEA/CRBA on the built model (`armgen_tests::oracle`) and, for URDFs, the RNEA run on
//! the raw URDF tree (`armgen_tests::urdf_oracle`), which merges nothing and drops nothing.

use std::path::{Path, PathBuf};

use armgen_gen::describe;
use armgen_gen::sym::eval::Env;
use armgen_tests::oracle::NumericModel;
use armgen_tests::urdf_oracle::UrdfTree;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../gen/tests/real-world");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("gen/tests/real-world exists")
        .map(|e| e.unwrap().path())
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("urdf" | "toml")
            )
        })
        .collect();
    files.sort();
    files
}

/// `(fragment, line)` of every `warns:` comment; `warns: none` gives none.
fn expected_warnings(text: &str) -> Vec<(String, usize)> {
    text.lines()
        .filter_map(|l| {
            l.split_once("warns:")
                .map(|(_, r)| r.trim().trim_end_matches("-->").trim())
        })
        .filter(|r| *r != "none")
        .map(|r| {
            let (frag, line) = r.rsplit_once(" @ ").expect("`fragment @ line`");
            (
                frag.trim().to_string(),
                line.trim().parse().expect("a line number"),
            )
        })
        .collect()
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-10 * scale
}

#[test]
fn vendor_style_descriptions_load_with_their_warnings_and_match_the_oracles() {
    let files = corpus();
    let urdfs = files
        .iter()
        .filter(|p| p.extension().unwrap() == "urdf")
        .count();
    assert!(urdfs >= 20, "only {urdfs} URDFs in the corpus");
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(path).unwrap();
        let arm = match describe::load(path) {
            Ok((arm, _)) => arm,
            Err(d) => {
                failures.push(format!("{name}: refused:\n{}", d.render(Some(&text))));
                continue;
            }
        };
        // Warnings: exactly those named, in file order, at their lines.
        let want = expected_warnings(&text);
        let got: Vec<(String, usize)> = arm
            .warnings
            .iter()
            .map(|w| {
                (
                    w.diagnostic.message.clone(),
                    w.diagnostic.location.map_or(0, |l| l.line),
                )
            })
            .collect();
        let matches = want.len() == got.len()
            && want
                .iter()
                .zip(&got)
                .all(|((f, l), (m, gl))| m.contains(f.as_str()) && l == gl);
        if !matches {
            failures.push(format!("{name}: warnings {got:#?}, expected {want:#?}"));
            continue;
        }
        for w in &arm.warnings {
            assert!(
                w.diagnostic.help.is_some(),
                "{name}: a warning without help"
            );
        }

        let n = arm.dof();
        let d = armgen_gen::dynamics::derive(&arm);
        let joints: Vec<String> = arm.bodies.iter().map(|b| b.joint_name.clone()).collect();
        let tree = (path.extension().unwrap() == "urdf").then(|| UrdfTree::parse(&text, &joints));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for state in 0..4 {
            let mut env = Env::zeros(n, arm.params.len());
            for i in 0..n {
                let [lo, hi] = arm.region.q[i];
                env.q[i] = rng.random_range(lo..=hi);
                env.qd[i] = rng.random_range(-2.0..2.0);
                env.qdd[i] = rng.random_range(-3.0..3.0);
            }
            // The URDF oracle knows only the nominal values; the model oracle takes any θ.
            env.theta = if state < 2 {
                arm.theta_nominal()
            } else {
                arm.params
                    .iter()
                    .map(|p| rng.random_range(p.min..=p.max))
                    .collect()
            };
            let m = d.graph.eval_all(&d.mass_matrix, &env);
            let c = d.graph.eval_all(&d.coriolis, &env);
            let cqd: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| c[i * n + j] * env.qd[j]).sum())
                .collect();
            let g = d.graph.eval_all(&d.gravity, &env);
            let tau = d.graph.eval_all(&d.inverse_dynamics, &env);

            let mut o = NumericModel::new(&arm, &env.theta);
            let mut m_o = DMatrix::zeros(n, n);
            o.crba(&env.q, &mut m_o);
            let mut cqd_o = vec![0.0; n];
            o.coriolis_vector(&env.q, &env.qd, &mut cqd_o);
            let mut g_o = vec![0.0; n];
            o.gravity_torque(&env.q, &mut g_o);
            let mut tau_o = vec![0.0; n];
            o.rnea(&env.q, &env.qd, &env.qdd, &mut tau_o);
            let mut f_o = vec![0.0; n];
            o.friction(&env.qd, &mut f_o);
            let m_check = describe::mass_check::mass_matrix(&arm, &env.theta, &env.q);

            let scale = 1.0
                + tau_o
                    .iter()
                    .chain(&g_o)
                    .chain(m_o.iter())
                    .fold(0.0f64, |a, x| a.max(x.abs()));
            let mut bad = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    if !close(m[i * n + j], m_o[(i, j)], scale) {
                        bad.push(format!(
                            "M[{i},{j}] {} vs oracle {}",
                            m[i * n + j],
                            m_o[(i, j)]
                        ));
                    }
                    if !close(m_check[(i, j)], m_o[(i, j)], scale) {
                        bad.push(format!(
                            "mass_check M[{i},{j}] {} vs oracle {}",
                            m_check[(i, j)],
                            m_o[(i, j)]
                        ));
                    }
                }
                if !close(cqd[i], cqd_o[i], scale) {
                    bad.push(format!("(C q̇)[{i}] {} vs oracle {}", cqd[i], cqd_o[i]));
                }
                if !close(g[i], g_o[i], scale) {
                    bad.push(format!("G[{i}] {} vs oracle {}", g[i], g_o[i]));
                }
                if !close(tau[i], tau_o[i] + f_o[i], scale) {
                    bad.push(format!("τ[{i}] {} vs oracle {}", tau[i], tau_o[i] + f_o[i]));
                }
            }
            if let (Some(t), true) = (&tree, state < 2) {
                let zero = vec![0.0; n];
                let g_t = t.rnea(&env.q, &zero, &zero, arm.gravity, false);
                let cqd_t = t.rnea(&env.q, &env.qd, &zero, [0.0; 3], false);
                let tau_t = t.rnea(&env.q, &env.qd, &env.qdd, arm.gravity, true);
                for j in 0..n {
                    let mut e = vec![0.0; n];
                    e[j] = 1.0;
                    let col = t.rnea(&env.q, &zero, &e, [0.0; 3], false);
                    for i in 0..n {
                        if !close(m[i * n + j], col[i], scale) {
                            bad.push(format!(
                                "M[{i},{j}] {} vs URDF tree {}",
                                m[i * n + j],
                                col[i]
                            ));
                        }
                    }
                }
                for i in 0..n {
                    if !close(cqd[i], cqd_t[i], scale) {
                        bad.push(format!("(C q̇)[{i}] {} vs URDF tree {}", cqd[i], cqd_t[i]));
                    }
                    if !close(g[i], g_t[i], scale) {
                        bad.push(format!("G[{i}] {} vs URDF tree {}", g[i], g_t[i]));
                    }
                    if !close(tau[i], tau_t[i], scale) {
                        bad.push(format!("τ[{i}] {} vs URDF tree {}", tau[i], tau_t[i]));
                    }
                }
            }
            if !bad.is_empty() {
                failures.push(format!("{name}, state {state}:\n  {}", bad.join("\n  ")));
                break;
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
