//! The `meniscus` command-line contract (issue 2 §5, §8): JSON fields, table columns, units,
//! and bad input that exits non-zero with a message naming the value and its valid range.
//! Built as a test of the `meniscus` package (crates/cli/Cargo.toml points here).

use serde_json::Value;
use std::process::{Command, Output};

fn meniscus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meniscus"))
        .args(args)
        .output()
        .expect("the meniscus binary runs")
}

/// Runs `meniscus` and asserts that it succeeded (the message shows its stderr).
fn meniscus_ok(args: &[&str]) -> Output {
    let out = meniscus(args);
    assert!(
        out.status.success(),
        "meniscus {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs `meniscus`, asserts that it failed, and returns its stderr.
fn refused(args: &[&str]) -> String {
    let out = meniscus(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "meniscus {args:?} was accepted");
    err
}

fn json(args: &[&str]) -> Value {
    let out = meniscus_ok(args);
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing or not a number in {v}"))
}

const PAIR: [&str; 4] = ["--radii", "1.5,0.75", "--theta", "0,20"];

#[test]
fn bridge_json_has_the_contract_fields() {
    let b = json(
        &[
            &["bridge"],
            &PAIR[..],
            &["--volume", "0.01", "--separation", "0.05", "--json"],
        ]
        .concat(),
    );
    for key in [
        "F_star",
        "H_star",
        "beta_i_deg",
        "beta_j_deg",
        "y_neck",
        "S_B",
    ] {
        assert!(num(&b, key).is_finite(), "{key}");
    }
    assert_eq!(b["stable"], Value::Bool(true));
    // Eq. (14a) at the neck equals Eq. (14b) at the contact line (not imposed by the solve)
    assert!((num(&b, "F_star") - num(&b, "F_star_neck")).abs() < 1e-9 * num(&b, "F_star"));
    // r_ij = 2·1.5·0.75/2.25 = 1: S is s itself, to the corrector's tolerance on the gap
    // mismatch ((S_shot − S)/V^⅓ ≤ 1e-9 at the default)
    assert!((num(&b, "r_ij") - 1.0).abs() < 1e-15 && (num(&b, "S") - 0.05).abs() < 1e-9);
    let r = json(&[&["rupture"], &PAIR[..], &["--volume", "0.01", "--json"]].concat());
    for key in [
        "S_B",
        "TF_i",
        "F_star",
        "H_star",
        "beta_i_deg",
        "beta_j_deg",
    ] {
        assert!(num(&r, key).is_finite(), "{key}");
    }
    assert!((num(&r, "S_B") - num(&b, "S_B")).abs() < 1e-12 * num(&r, "S_B"));
    let tf = num(&r, "TF_i");
    assert!(tf > 0.0 && tf < 1.0);
    // the unstable branch at the same S has the thinner neck
    let u = json(
        &[
            &["bridge"],
            &PAIR[..],
            &[
                "--volume",
                "0.01",
                "--separation",
                "0.05",
                "--branch",
                "unstable",
                "--json",
            ],
        ]
        .concat(),
    );
    assert_eq!(u["stable"], Value::Bool(false));
    assert!(num(&u, "y_neck") < num(&b, "y_neck"));
}

/// Dimensional analysis: doubling every length (radii ×2, volume ×8, separation ×2) leaves
/// every dimensionless output unchanged, and F = F* γ r_ij scales with r_ij.
#[test]
fn results_are_dimensionless_by_r_ij() {
    let a = json(
        &[
            &["bridge"],
            &PAIR[..],
            &["--volume", "0.01", "--separation", "0.05", "--json"],
        ]
        .concat(),
    );
    let b = json(&[
        "bridge",
        "--radii",
        "3,1.5",
        "--theta",
        "0,20",
        "--volume",
        "0.08",
        "--separation",
        "0.1",
        "--gamma",
        "0.072",
        "--unit",
        "mm",
        "--json",
    ]);
    for key in ["F_star", "H_star", "S_B", "y_neck", "beta_i_deg"] {
        assert!(
            (num(&a, key) - num(&b, key)).abs() < 1e-9 * num(&a, key).abs(),
            "{key}"
        );
    }
    // r_ij = 2 mm: F = F* · 0.072 N/m · 2e-3 m
    let f = num(&b, "F_star") * 0.072 * 2e-3;
    assert!((num(&b, "F_N") - f).abs() < 1e-12 * f);
}

#[test]
fn wall_partner_uses_twice_the_radius() {
    let w = json(&[
        "bridge",
        "--radii",
        "1,wall",
        "--theta",
        "10,30",
        "--volume",
        "0.08",
        "--separation",
        "0.2",
        "--json",
    ]);
    assert!((num(&w, "r_ij") - 2.0).abs() < 1e-15);
    assert!(w["beta_j_deg"].is_null(), "a wall has no filling angle");
    assert!((num(&w, "V") - 0.01).abs() < 1e-15 && (num(&w, "S") - 0.1).abs() < 1e-15);
}

/// One grammar of ranges in every command: `A:B` takes the option's stated count (θ_j: 13
/// values, 5° steps over 0–60°), so `tabulate --theta-j 0:60` lists 0, 5, …, 60 (and `fit
/// --theta-j 0:60`, refused before, fits the same grid), and `models pareto` reads its bounds
/// from any list too.
#[test]
fn one_range_grammar_in_every_command() {
    let dir = std::env::temp_dir().join(format!("meniscus-cli-grammar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("table.csv");
    meniscus_ok(&[
        "tabulate",
        "--theta-j",
        "0:60",
        "--volumes",
        "1e-3",
        "--s-fractions",
        "0",
        "--out",
        path.to_str().unwrap(),
    ]);
    let mut rd = csv::Reader::from_path(&path).unwrap();
    let at = rd
        .headers()
        .unwrap()
        .iter()
        .position(|c| c == "theta_j_deg")
        .unwrap();
    let thetas: Vec<f64> = rd
        .records()
        .map(|r| r.unwrap()[at].parse().unwrap())
        .collect();
    let want: Vec<f64> = (0..13).map(|k| 5.0 * f64::from(k)).collect();
    assert_eq!(thetas.len(), 13);
    for (t, w) in thetas.iter().zip(&want) {
        assert!((t - w).abs() < 1e-12, "{thetas:?}");
    }
    let fits = dir.join("fit.toml");
    meniscus_ok(&[
        "fit",
        "--theta-j",
        "0:60",
        "--volumes",
        "1e-3:0.3",
        "--out",
        fits.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&fits).unwrap();
    assert!(text.contains("theta_j_deg = [0.0, 60.0]"), "{text}");
    // a refused range says which grammar it takes
    let err = refused(&[
        "tabulate",
        "--theta-j",
        "0:60:1",
        "--volumes",
        "1e-3",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(err.contains("--theta-j") && err.contains("≥ 2"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn tabulate_writes_one_row_per_state() {
    let dir = std::env::temp_dir().join(format!("meniscus-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("table.csv");
    meniscus_ok(&[
        "tabulate",
        "--radii",
        "1.5,0.75",
        "--theta-i",
        "0",
        "--theta-j",
        "0,20,40,60",
        "--volumes",
        "1e-4,1e-3,0.01",
        "--s-fractions",
        "0,0.25,0.5,0.9",
        "--out",
        path.to_str().unwrap(),
    ]);
    let mut rd = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "theta_i_deg",
        "theta_j_deg",
        "V",
        "S",
        "S_B",
        "F_star",
        "H_star",
        "beta_i_deg",
        "beta_j_deg",
        "y_neck",
        "TF_i",
    ] {
        assert!(
            header.iter().any(|h| h == col),
            "column {col} missing from {header:?}"
        );
    }
    let idx = |c: &str| header.iter().position(|h| h == c).unwrap();
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 4 * 3 * 4);
    for r in &rows {
        let f = |c: &str| r[idx(c)].parse::<f64>().unwrap();
        assert_eq!(&r[idx("status")], "ok");
        // S is the asked fraction of the family's S_B (to the corrector tolerance)
        assert!((f("S") - f("s_fraction") * f("S_B")).abs() < 1e-8 * f("S_B"));
    }
    // rows come in deterministic order: θ_j outermost, as listed
    let first = &rows[0];
    let last = &rows[rows.len() - 1];
    assert_eq!(
        (&first[idx("theta_j_deg")], &last[idx("theta_j_deg")]),
        ("0.0", "60.0")
    );
    // the sidecar names every column's normalisation
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(path.with_extension("json")).unwrap())
            .unwrap();
    for h in &header {
        assert!(meta["columns"][h].is_string(), "no description of {h}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Bad input: a non-zero exit and a message naming the value and the valid range.
#[test]
fn bad_input_is_refused_with_the_range() {
    let base = [
        "bridge",
        "--radii",
        "1,1",
        "--theta",
        "0,0",
        "--volume",
        "0.01",
        "--separation",
        "0.1",
    ];
    let with = |key: &str, value: &str| {
        let mut v: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        match v.iter().position(|s| s == key) {
            Some(k) => v[k + 1] = value.into(),
            None => v.extend([key.to_string(), value.to_string()]),
        }
        v
    };
    for (key, value, expect) in [
        ("--volume", "-1", ["-1", "valid range"]),
        ("--volume", "0", ["0", "valid range"]),
        ("--volume", "NaN", ["NaN", "valid range"]),
        ("--theta", "95,0", ["theta_i = 95", "[0, 90)"]),
        ("--theta", "0,inf", ["inf", "[0, 90)"]),
        ("--separation", "-0.1", ["-0.1", "[0, inf)"]),
        ("--radii", "1,x", ["x", "--radii"]),
        ("--radii", "1", ["1", "--radii"]),
        ("--radii", "-1,1", ["r_i", "(0, inf)"]),
        ("--tolerance", "1", ["tolerance", "[1e-12, 1e-3]"]),
    ] {
        let args = with(key, value);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = meniscus(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        for e in expect {
            assert!(err.contains(e), "{args:?}: message {err:?} lacks {e:?}");
        }
        assert!(out.stdout.is_empty(), "nothing is printed as a result");
    }
    // beyond rupture
    let args = with("--separation", "5");
    let out = meniscus(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("no bridge") && err.contains("S_B ="),
        "{err}"
    );
}

fn tmp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("meniscus-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn models_list_names_every_model_with_reference_and_range() {
    let out = meniscus_ok(&["models", "list"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "paper",
        "mikami",
        "willett-full",
        "willett-simple",
        "lian",
        "soulie",
        "rabinovich",
        "lambert",
        "weigert",
        "lian-seville",
        "toroidal",
    ] {
        assert!(text.lines().any(|l| l == name), "{name} missing");
    }
    assert_eq!(text.matches("reference:").count(), 11);
    assert_eq!(text.matches("validity:").count(), 11);
}

/// Willett's Eq. 12 by hand: S⁺ = (s/2)/√(v/R) with R = r_ij.
#[test]
fn models_eval_reports_the_closed_form() {
    let e = json(&[
        "models",
        "eval",
        "--model",
        "willett-simple",
        "--radii",
        "1,1",
        "--volume",
        "1e-3",
        "--separation",
        "0.01",
        "--json",
    ]);
    let s_plus = 0.005 / 1e-3f64.sqrt();
    let f = 2.0 * std::f64::consts::PI / (1.0 + 2.1 * s_plus + 10.0 * s_plus * s_plus);
    assert!((num(&e, "F_star") - f).abs() < 1e-12 * f);
    assert!(e["TF_i"].is_null(), "Willett has no transfer ratio");
    assert_eq!(e["in_validity_range"], Value::Bool(true));
    let s = json(&[
        "models", "eval", "--model", "soulie", "--radii", "1,2", "--volume", "1e-3", "--json",
    ]);
    assert!(s["S_B"].is_null() && num(&s, "F_star") > 0.0);
    // the fits file and the built-in paper model agree
    let args = [
        "--radii",
        "2,1",
        "--theta",
        "0,30",
        "--volume",
        "0.02",
        "--separation",
        "0.05",
        "--json",
    ];
    let a = json(&[&["models", "eval", "--model", "paper"], &args[..]].concat());
    let b = json(
        &[
            &[
                "models",
                "eval",
                "--model",
                "../../fits/paper-published.toml",
            ],
            &args[..],
        ]
        .concat(),
    );
    for k in ["F_star", "S_B", "TF_i"] {
        assert_eq!(num(&a, k), num(&b, k), "{k}");
    }
}

#[test]
fn models_eval_outside_the_range_warns_or_fails() {
    let args = [
        "models", "eval", "--model", "mikami", "--radii", "1,1", "--volume", "0.5", "--json",
    ];
    let out = meniscus_ok(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning") && err.contains("v/R^3") && err.contains("= 0.5 "),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["in_validity_range"], Value::Bool(false));
    let out = meniscus(&[&args[..], &["--strict"]].concat());
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("validity range"));
    let err = refused(&[
        "models", "eval", "--model", "nope", "--radii", "1,1", "--volume", "0.01",
    ]);
    assert!(
        err.contains("nope") && err.contains("willett-full"),
        "{err}"
    );
}

#[test]
fn malformed_fits_file_is_refused_with_file_and_line() {
    let dir = tmp_dir("fits");
    let good = std::fs::read_to_string("../../fits/paper-published.toml").unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, good.replace("s_b_exp = 0.32", "s_b_exp = [0.32")).unwrap();
    let err = refused(&[
        "models",
        "eval",
        "--model",
        bad.to_str().unwrap(),
        "--radii",
        "2,1",
        "--volume",
        "0.01",
    ]);
    assert!(err.contains("bad.toml") && err.contains("line"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn models_compare_writes_table_plot_and_maps() {
    let dir = tmp_dir("compare");
    let out = meniscus_ok(&[
        "models",
        "compare",
        "--radii",
        "1,1",
        "--theta",
        "20,20",
        "--volume",
        "1e-3",
        "--points",
        "11",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("mikami") && text.contains("RMS"), "{text}");
    let mut rd = csv::Reader::from_path(dir.join("compare.csv")).unwrap();
    let h: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(&h[..2], ["S", "F_star_yl"]);
    assert!(h.iter().any(|c| c == "F_star_mikami"));
    assert_eq!(rd.records().count(), 11);
    for f in ["compare.png", "error_map_mikami.png"] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The Willett path with a measured file the test writes itself: the solver's own curve at
/// three separations, so its reported deviation must be at round-off.
#[test]
fn validate_willett_with_a_measured_file() {
    let dir = tmp_dir("willett");
    let base = [
        "validate",
        "willett",
        "--config",
        "../../data/willett2000/config.toml",
        "--fits",
        "../../fits",
        "--points",
        "11",
    ];
    meniscus_ok(&[&base[..], &["--out", dir.to_str().unwrap()]].concat());
    let mut rd = csv::Reader::from_path(dir.join("willett.csv")).unwrap();
    let h: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(&h[..2], ["s_mm", "F_yl_mN"]);
    assert!(h.iter().any(|c| c == "F_willett-full_mN") && h.iter().any(|c| c == "F_paper_mN"));
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    let picks: Vec<(f64, f64)> = [0usize, 4, 8]
        .iter()
        .map(|&k| (rows[k][0].parse().unwrap(), rows[k][1].parse().unwrap()))
        .collect();
    // F in uN and s in um, to exercise the unit columns
    let measured = dir.join("measured.csv");
    let mut text = String::from("s_um,F_uN\n");
    for (s, f) in &picks {
        text.push_str(&format!("{},{}\n", s * 1e3, f * 1e3));
    }
    std::fs::write(&measured, text).unwrap();
    let with_measured = || {
        let (d, m) = (dir.to_str().unwrap(), measured.to_str().unwrap());
        meniscus(&[&base[..], &["--out", d, "--measured", m]].concat())
    };
    let out = with_measured();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let yl = text
        .lines()
        .find(|l| l.starts_with("young-laplace"))
        .expect("a young-laplace row against the measured file");
    let cols: Vec<&str> = yl.split_whitespace().collect();
    let max: f64 = cols[1].parse().unwrap();
    assert!(max < 1e-6, "the solver against its own points: {yl}");
    assert_eq!(cols[3], "3");
    // a file without the unit columns is refused by name
    std::fs::write(&measured, "s,F\n0.1,0.1\n").unwrap();
    let out = with_measured();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("s_<unit>"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn mix_refuses_bad_scenes_before_running() {
    let err = refused(&["mix", "--scene", "no/such/scene.toml", "--out", "unused"]);
    assert!(err.contains("no/such/scene.toml"), "{err}");
    let dir = tmp_dir("scene");
    let text = std::fs::read_to_string("../../data/scenes/quick-dry-36rpm.toml")
        .unwrap()
        .replace("rayleigh_fraction = 0.2", "rayleigh_fraction = 2.0");
    let bad = dir.join("fast.toml");
    std::fs::write(&bad, text).unwrap();
    let out = meniscus(&[
        "mix",
        "--scene",
        bad.to_str().unwrap(),
        "--out",
        dir.join("run").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "accepted");
    assert!(
        err.contains("time.rayleigh_fraction = 2") && err.contains("valid range"),
        "{err}"
    );
    assert!(
        !dir.join("run").exists(),
        "nothing written for a refused scene"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `meniscus rsd` plots several runs' mixing.csv in one PNG, and names the file, row and
/// column of a malformed value.
#[test]
fn rsd_plots_several_runs_and_refuses_a_malformed_series() {
    let dir = tmp_dir("rsd");
    let header =
        "t_s,RSD,RSD_r,kinetic_energy_J,contacts,max_overlap_rel,mean_overlap_rel,peak_overlap_rel";
    for (name, slope) in [("a", 0.1), ("b", 0.2)] {
        let run = dir.join(name);
        std::fs::create_dir_all(&run).unwrap();
        let rows: String = (0..5)
            .map(|k| {
                format!(
                    "{},{},0.04,0.001,100,0.01,0.002,0.01\n",
                    0.1 * k as f64,
                    1.0 - slope * k as f64
                )
            })
            .collect();
        std::fs::write(run.join("mixing.csv"), format!("{header}\n{rows}")).unwrap();
    }
    let png = dir.join("rsd.png");
    let (a, b) = (dir.join("a"), dir.join("b"));
    meniscus_ok(&[
        "rsd",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    let bytes = std::fs::read(&png).expect("the plot is written");
    assert_eq!(&bytes[1..4], b"PNG");
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(
        bad.join("mixing.csv"),
        format!("{header}\n0,0.9,0.04,0,1,0,0,0\n0.1,oops,0.04,0,1,0,0,0\n"),
    )
    .unwrap();
    let out = meniscus(&["rsd", bad.to_str().unwrap(), "--out", png.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "accepted");
    assert!(
        err.contains("row 3, column RSD: 'oops' is not a number"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `meniscus fit --form poly` writes a fits file that `models eval` reads back, whose force
/// between the table's nodes (θ_j = 25°, V = 0.02, S = S_B/2: off every node of the default
/// grid) agrees with the solver to the held-out error the file states, and which warns
/// outside its domain (θ_j = 70°).
#[test]
fn fit_writes_a_fits_file_that_reads_back_and_keeps_its_word() {
    let d = tmp_dir("fit");
    let out = d.join("case.toml");
    meniscus_ok(&["fit", "--form", "poly", "--out", out.to_str().unwrap()]);
    let file: toml::Value = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let held_out = file["errors"]["force_held_out_max_rel"].as_float().unwrap();
    assert!(held_out < 0.02, "held-out force error {held_out}");
    assert!(d.join("case.table.csv").exists() && d.join("case.table.json").exists());
    let point = [
        "--radii",
        "1.5,0.75",
        "--theta",
        "0,25",
        "--volume",
        "0.02",
        "--separation",
    ];
    let s_b = num(
        &json(&[
            "rupture", "--radii", "1.5,0.75", "--theta", "0,25", "--volume", "0.02", "--json",
        ]),
        "S_B",
    );
    let s = format!("{}", 0.5 * s_b);
    let solver = num(
        &json(&[&["bridge"][..], &point, &[&s, "--json"]].concat()),
        "F_star",
    );
    let model = json(
        &[
            &["models", "eval", "--model", out.to_str().unwrap()][..],
            &point,
            &[&s, "--json"],
        ]
        .concat(),
    );
    let f = num(&model, "F_star");
    assert!((f / solver - 1.0).abs() <= held_out, "{f} vs {solver}");
    let outside = meniscus_ok(&[
        "models",
        "eval",
        "--model",
        out.to_str().unwrap(),
        "--radii",
        "1.5,0.75",
        "--theta",
        "0,70",
        "--volume",
        "0.02",
        "--separation",
        "0.01",
    ]);
    let text = String::from_utf8_lossy(&outside.stdout).to_string()
        + &String::from_utf8_lossy(&outside.stderr);
    assert!(text.contains("outside its validity range"), "{text}");
}

/// A table missing a column, or holding NaN where a solved row needs a number, is refused
/// with the file, the column (and row), and no fits file is written.
#[test]
fn fit_refuses_bad_tables_and_writes_nothing() {
    let d = tmp_dir("fit-bad");
    let good = d.join("good.toml");
    meniscus_ok(&[
        "fit",
        "--volumes",
        "1e-3:0.1:4log",
        "--theta-j",
        "0:60:4",
        "--out",
        good.to_str().unwrap(),
    ]);
    let table = std::fs::read_to_string(d.join("good.table.csv")).unwrap();
    let missing: String = table
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let mut lines: Vec<String> = table.lines().map(String::from).collect();
    let cols: Vec<&str> = lines[0].split(',').collect();
    let f_col = cols.iter().position(|c| *c == "F_star").unwrap();
    let mut cells: Vec<String> = lines[3].split(',').map(String::from).collect();
    cells[f_col] = "NaN".into();
    lines[3] = cells.join(",");
    for (name, text, want) in [
        ("missing.csv", missing, "status"),
        ("nan.csv", lines.join("\n") + "\n", "F_star"),
    ] {
        let path = d.join(name);
        std::fs::write(&path, text).unwrap();
        let out_toml = d.join(format!("{name}.toml"));
        let err = refused(&[
            "fit",
            "--table",
            path.to_str().unwrap(),
            "--out",
            out_toml.to_str().unwrap(),
        ]);
        assert!(err.contains(name) && err.contains(want), "{err}");
        assert!(!out_toml.exists(), "{} was written", out_toml.display());
    }
}

// What a new user hits (the user-facing issue): each item's class, by its example.

/// `meniscus ... | head` ends quietly: no panic on the closed pipe.
#[test]
fn piping_into_head_ends_quietly() {
    let bin = env!("CARGO_BIN_EXE_meniscus");
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("'{bin}' models list | head -1"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
}

/// Sizes that would run for hours or exhaust memory are refused with their range.
#[test]
fn absurd_thread_counts_and_profile_sizes_are_refused() {
    let d = tmp_dir("absurd");
    let table = d.join("t.csv");
    for (args, range) in [
        (
            vec![
                "tabulate",
                "--volumes",
                "1e-3",
                "--threads",
                "100000",
                "--out",
                table.to_str().unwrap(),
            ],
            "[0, 256]",
        ),
        (
            vec![
                "bridge",
                "--volume",
                "0.01",
                "--separation",
                "0.01",
                "--profile",
                "10000000",
            ],
            "[2, 100000]",
        ),
    ] {
        let out = meniscus(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(range),
            "{args:?}: {err}"
        );
    }
    assert!(!table.exists());
}

/// The profile starts and ends on the contact lines exactly, for any number of points (the
/// state's own y_i, x_j, y_j; 2 points used to miss the end by 10 %).
#[test]
fn profiles_end_on_both_contact_lines() {
    for n in ["2", "3", "50"] {
        let v = json(
            &[
                &["bridge"][..],
                &PAIR,
                &[
                    "--volume",
                    "0.01",
                    "--separation",
                    "0.05",
                    "--profile",
                    n,
                    "--json",
                ],
            ]
            .concat(),
        );
        let p = v["profile"].as_array().unwrap();
        assert_eq!(p.len().to_string(), n);
        let (first, last) = (&p[0], &p[p.len() - 1]);
        assert_eq!(num(first, "x"), 0.0);
        assert_eq!(num(first, "y"), num(&v, "y_i"));
        assert_eq!(num(last, "x"), num(&v, "x_j"));
        assert_eq!(num(last, "y"), num(&v, "y_j"));
    }
}

/// A table with no solved row is an error and writes nothing.
#[test]
fn a_table_with_no_solved_row_is_an_error() {
    let d = tmp_dir("unsolved");
    let table = d.join("t.csv");
    let err = refused(&[
        "tabulate",
        "--volumes",
        "20",
        "--out",
        table.to_str().unwrap(),
    ]);
    assert!(err.contains("no row"), "{err}");
    assert!(!table.exists());
}

/// Inputs given in a length unit get errors in that unit, with short numbers.
#[test]
fn errors_speak_the_users_unit_with_short_numbers() {
    let out = meniscus(&[
        "bridge",
        "--radii",
        "3,1.5",
        "--volume",
        "0.08",
        "--separation",
        "1.0",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    // r_ij = 2: S = 0.5, and s_B = 2 S_B
    assert!(
        !out.status.success() && err.contains("s = 1 exceeds") && err.contains("s_B = 0.42"),
        "{err}"
    );
    let out = meniscus(&[
        "bridge",
        "--radii",
        "3,1.5",
        "--volume",
        "1e-300",
        "--separation",
        "0.01",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("v = 1e-300") && err.len() < 300, "{err}");
}

/// Past a model's own rupture distance there is no bridge: F* = 0 and a note (an error with
/// `--strict`), in `eval` and in `compare`'s JSON.
#[test]
fn models_past_their_rupture_distance_give_no_force() {
    let args = [
        "models",
        "eval",
        "--model",
        "willett-full",
        "--radii",
        "1,1",
        "--theta",
        "20,20",
        "--volume",
        "1e-3",
        "--separation",
        "5",
        "--json",
    ];
    let v = json(&args);
    assert_eq!(num(&v, "F_star"), 0.0);
    assert!(num(&v, "S_B") < 5.0 && v["ruptured"] == true, "{v}");
    let out = meniscus(&[&args[..], &["--strict"]].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("past its rupture distance"),
        "{err}"
    );
    let d = tmp_dir("compare-json");
    let v = json(&[
        "models",
        "compare",
        "--radii",
        "1.5,0.75",
        "--theta",
        "0,20",
        "--volume",
        "0.01",
        "--no-maps",
        "--json",
        "--out",
        d.to_str().unwrap(),
    ]);
    let models = v["models"].as_array().unwrap();
    assert!(
        models.iter().all(|m| m["max_rel_err"].as_f64().is_some()),
        "{v}"
    );
}

/// The toroidal model covers walls: at θ = 0 on a wall it evaluates (it used to print
/// "(none)"), within 5 % of the solver at a small gap.
#[test]
fn the_toroidal_model_evaluates_on_a_wall() {
    let pair = [
        "--radii",
        "1,wall",
        "--theta",
        "0,0",
        "--volume",
        "1e-3",
        "--separation",
        "0.01",
        "--json",
    ];
    let model = num(
        &json(&[&["models", "eval", "--model", "toroidal"][..], &pair].concat()),
        "F_star",
    );
    let solver = num(&json(&[&["bridge"][..], &pair].concat()), "F_star");
    assert!((model / solver - 1.0).abs() < 0.05, "{model} vs {solver}");
}

/// `validate willett` finds its data from any folder, and checks its inputs before it
/// computes or writes anything.
#[test]
fn validate_finds_its_data_and_checks_inputs_first() {
    let d = tmp_dir("validate-anywhere");
    let out_dir = d.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_meniscus"))
        .args(["validate", "willett", "--out", out_dir.to_str().unwrap()])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "s_mm,F_mN\n0.1,abc\n").unwrap();
    let fresh = d.join("fresh");
    for (flag, value, want) in [
        ("--measured", bad.to_str().unwrap(), "bad.csv"),
        ("--fits", "/no/such/fits", "/no/such/fits"),
    ] {
        let err = refused(&[
            "validate",
            "willett",
            flag,
            value,
            "--out",
            fresh.to_str().unwrap(),
        ]);
        assert!(err.contains(want), "{err}");
        assert!(!fresh.exists(), "{} was written", fresh.display());
    }
}

/// `bench dem --film` outside [0, 50] % of a bead's volume (or not a number) is refused
/// before any work, naming the option and the range.
#[test]
fn bench_refuses_a_bad_film() {
    for bad in ["60", "-1", "x"] {
        let err = refused(&["bench", "dem", "--wet", "--film", bad]);
        assert!(err.contains("--film"), "{err}");
    }
    assert!(refused(&["bench", "dem", "--film", "60"]).contains("valid range [0, 50] %"));
}

/// A mixing run resumes from its own folder (`--resume DIR`, no `--scene`), as the run's
/// hint says.
#[test]
fn a_mixing_run_resumes_from_its_folder() {
    let d = tmp_dir("resume");
    let tiny = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/tiny-scene.toml"),
    )
    .unwrap();
    let scene = d.join("tiny.toml");
    std::fs::write(&scene, tiny).unwrap();
    let run = d.join("runs").join("tiny");
    meniscus_ok(&[
        "mix",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
        "--for-s",
        "0.006",
    ]);
    std::fs::remove_file(&scene).unwrap();
    meniscus_ok(&["mix", "--resume", run.to_str().unwrap(), "--for-s", "0.004"]);
    let rows = std::fs::read_to_string(run.join("mixing.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(rows >= 3, "{rows} rows");
    // a dry run has no bridges: no agglomerates, no additive bonded, its 150 additive beads
    let v = json(&["agglomerates", run.to_str().unwrap(), "--json"]);
    assert_eq!(num(&v[0], "components"), 0.0);
    assert_eq!(num(&v[0], "bed_bonded_share"), 0.0);
    assert_eq!(num(&v[0], "bed_additive"), 150.0);
}

/// Figures come as SVG beside PNG, with Greek letters in their titles (the anti-aliasing is
/// tested on a bare line in `plot.rs`, where text cannot supply grey levels of its own).
#[test]
fn figures_come_as_svg_beside_png_with_greek_titles() {
    let d = tmp_dir("figures");
    meniscus_ok(&[
        "models",
        "compare",
        "--radii",
        "1.5,0.75",
        "--theta",
        "0,20",
        "--volume",
        "0.01",
        "--out",
        d.to_str().unwrap(),
    ]);
    let svg = std::fs::read_to_string(d.join("compare.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("θ_j"), "compare.svg");
    assert!(d.join("error_map_paper.svg").exists() && d.join("compare.png").exists());
}

/// `validate dem-willett`: the DEM's bridge force (System + liquid, the mixer's path) is the
/// model's force at the same separation to round-off, and the bridge ruptures at the model's
/// rupture distance (one step of travel is 1e-5 mm at the defaults; both are printed to
/// 1e-4 mm).
#[test]
fn the_dem_bridge_is_its_model_from_contact_to_rupture() {
    let d = tmp_dir("dem-willett");
    let out = meniscus_ok(&[
        "validate",
        "dem-willett",
        "--points",
        "50",
        "--out",
        d.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(d.join("dem-willett.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("s_mm,F_dem_mN,F_model_mN,F_yl_mN"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 50);
    for r in rows.iter().filter(|r| r[2] > 0.0) {
        assert!((r[1] / r[2] - 1.0).abs() < 1e-10, "{r:?}");
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let grab = |key: &str| -> f64 {
        let i = stdout.find(key).unwrap() + key.len();
        stdout[i..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let (seen, model) = (grab("the DEM at s = "), grab("the model's s_B = "));
    assert!(
        (seen - model).abs() < 1e-3,
        "rupture at {seen} mm vs s_B {model} mm"
    );
}

/// The tiny scene made wet: 5 wt % water on the filler, the additive at `theta` degrees,
/// filler–additive bridges by `cross` (a fits file).
/// The tiny scene wet at additive angle `theta`, its filler–additive bridges by `cross`, the
/// filler's wall bridges by the shipped sphere–wall fit (half a 5 wt % film is beyond
/// Mikami's V_R = 0.1) and the additive's by Mikami et al.
fn wet_tiny(dir: &std::path::Path, theta: f64, cross: &std::path::Path) -> std::path::PathBuf {
    let tiny = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/tiny-scene.toml"),
    )
    .unwrap();
    let path = dir.join(format!("wet-{theta}.toml"));
    std::fs::write(
        &path,
        format!(
            "{tiny}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
             contact_angle_deg = [0.0, {theta}]\nloading_wt_percent = [5.0, 0.0]\n\
             cross_model = \"{}\"\nsame_model = \"mikami\"\n\
             wall_model = [\"{}\", \"mikami\"]\n",
            cross.display(),
            repository_fits("wall-theta0.toml").display()
        ),
    )
    .unwrap();
    path
}

fn repository_fits(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fits")
        .join(name)
}

/// A wet scene whose models do not cover its bridges (Mikami et al.'s regression stops at
/// 40°; the additive's own and wall bridges are at 60°) is refused before anything is
/// written, naming each pair, its key, the model's range and the scene's volumes; with
/// `--allow-extrapolation` it runs, and reports the volumes its bridges formed with.
#[test]
fn mix_checks_that_the_models_cover_the_scene() {
    let d = tmp_dir("domain");
    let scene = wet_tiny(&d, 60.0, &repository_fits("paper-case-best.toml"));
    let out = d.join("runs").join("wet");
    let args = [
        "mix",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--for-s",
        "0.002",
    ];
    let err = refused(&args);
    for want in [
        "additive–additive bridges (liquid.same_model = \"mikami\")",
        "additive–wall bridges (liquid.wall_model = \"mikami\")",
        "theta_i [deg] = 60 is outside its validity range [0, 40]",
        "this scene's bridges reach V =",
        "--allow-extrapolation",
    ] {
        assert!(err.contains(want), "{want}: {err}");
    }
    assert!(!err.contains("filler–additive"), "the fit covers it: {err}");
    assert!(!d.join("runs").exists(), "something was written");
    let mut with = args.to_vec();
    with.push("--allow-extrapolation");
    let ran = meniscus_ok(&with);
    let log = String::from_utf8_lossy(&ran.stderr);
    assert!(
        log.contains("warning: extrapolating: additive–additive"),
        "{log}"
    );
    assert!(
        log.contains("filler–additive bridges formed with V ="),
        "{log}"
    );
    // the run's agglomerates, read from its checkpoint without touching its files: the
    // tiny scene's 150 + 150 particles, its 150 additive ones, shares within [0, 1]
    let before = std::fs::read(out.join("mixing.csv")).unwrap();
    let v = json(&["agglomerates", out.to_str().unwrap(), "--json"]);
    let row = &v[0];
    assert_eq!(
        (num(row, "particles"), num(row, "bed_additive")),
        (300.0, 150.0)
    );
    let share = num(row, "bed_bonded_share");
    assert!((0.0..=1.0).contains(&share), "{share}");
    assert!(num(row, "largest_component") <= 300.0);
    assert!((num(row, "t_s") - 0.002).abs() < 1e-4, "{row}");
    assert_eq!(std::fs::read(out.join("mixing.csv")).unwrap(), before);
}

/// `fit --for-scene` fits the scene's own pair: its radii and the filler's angle, θ_j from
/// 10° below to 10° above the additive's, and V around the volumes of Eqs. 18–19; with that
/// fits file (and an additive inside Mikami et al.'s range) the run needs no extrapolation.
#[test]
fn fit_for_scene_fits_what_the_scene_needs() {
    let d = tmp_dir("for-scene");
    let scene = wet_tiny(&d, 30.0, &repository_fits("paper-case-best.toml"));
    let fits = d.join("scene-fit.toml");
    meniscus_ok(&[
        "fit",
        "--for-scene",
        scene.to_str().unwrap(),
        "--form",
        "poly",
        "--out",
        fits.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&fits).unwrap();
    let domain: toml::Value = toml::from_str::<toml::Value>(&text).unwrap()["domain"].clone();
    let range = |k: &str| -> Vec<f64> {
        domain[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect()
    };
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert!(close(&range("theta_j_deg"), &[20.0, 40.0]), "{domain}");
    assert!(close(&range("size_ratio"), &[2.0, 2.0]), "{domain}");
    let v = range("volume");
    assert!(v[0] < 0.01 && v[1] > 0.05 && v[1] < 0.2, "{domain}");
    let own = wet_tiny(&d, 30.0, &fits);
    let ran = meniscus_ok(&[
        "mix",
        "--scene",
        own.to_str().unwrap(),
        "--out",
        d.join("runs").join("own").to_str().unwrap(),
        "--for-s",
        "0.012",
    ]);
    let log = String::from_utf8_lossy(&ran.stderr);
    assert!(!log.contains("warning"), "{log}");
    assert!(
        log.contains("filler–additive bridges formed with V ="),
        "{log}"
    );
    // a wet run in `rsd` adds the additive's share of the liquid beside the RSD
    let png = d.join("rsd.png");
    meniscus_ok(&[
        "rsd",
        d.join("runs").join("own").to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(png.exists() && d.join("rsd-liquid.png").exists());
}

/// A build without the `mpi` feature, started as one of several MPI processes (Open MPI's
/// `mpirun` sets `OMPI_COMM_WORLD_SIZE`), refuses before it reads or writes anything, rather
/// than run the same job once per process into the same folder; `bench ranks` says how to
/// build with MPI. (The build with the feature runs the rank tests: `tests/ranks_mpi.rs`.)
#[cfg(not(feature = "mpi"))]
#[test]
fn without_mpi_a_run_under_mpirun_is_refused() {
    let out_dir = std::env::temp_dir().join(format!("meniscus-no-mpi-{}", std::process::id()));
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/tiny-scene.toml"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_meniscus"))
        .args(["mix", "--scene", scene, "--out"])
        .arg(&out_dir)
        .env("OMPI_COMM_WORLD_SIZE", "2")
        .output()
        .expect("the meniscus binary runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a run under mpirun without MPI was accepted"
    );
    assert!(
        err.contains("among 2 processes") && err.contains("--features mpi"),
        "{err}"
    );
    assert!(
        !out_dir.exists(),
        "the refused run wrote {}",
        out_dir.display()
    );
    let err = refused(&["bench", "ranks"]);
    assert!(
        err.contains("built without MPI") && err.contains("mpirun -np N"),
        "{err}"
    );
}
