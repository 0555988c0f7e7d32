//! The contact sub-models through the whole program.
//!
//! Rolling resistance (`[contact] rolling = "epsd"`): the configuration records it,
//! contacts.csv and contacts.vtp gain the `mr` column (and only then: a run without it
//! keeps its bytes), `analyze` reports the rolling mobilisation, the bits are the same on
//! 1 and 2 threads, and a run interrupted and resumed from its checkpoint ends with the
//! bits of an uninterrupted one (the rolling histories are in the checkpoint).
//!
//! Cohesion (`contact.cohesion = "dmt"`) with rolling: the same bits on 1 and 2 threads,
//! after a stop and resume and after a SIGKILL and resume, contacts in tension, run.json's Bond number, and the LAMMPS
//! script's `dmt` with γ = w/2 and `rolling sds`.

use crate::common;

use common::{read_csv, run_json, run_ok, same_outputs, write_config};

const PILE: &str = r#"
[grains]
count = 500
seed = 3

[material]
friction = 0.5
rolling_friction = 0.1

[contact]
rolling = "epsd"

[floor]
rolling_friction = 0.2

[domain]
width = 0.05

[time]
max_time = 0.06
stop = "max_time"

[output]
checkpoint_every = 0.05
"#;

#[test]
fn rolling_resistance_same_bits_on_threads_and_after_resume() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "rolling.toml", PILE);
    let (a, b, c) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("c"),
    );
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    same_outputs(&a, &b);
    let rec = run_json(&a);
    let k = &rec["config"]["contact"];
    assert_eq!(k["rolling"], "epsd");
    assert_eq!(k["rolling_damping"], 0.3);
    assert_eq!(rec["config"]["material"]["rolling_friction"], 0.1);
    assert_eq!(rec["config"]["floor"]["rolling_friction"], 0.2);

    // the moments: bounded by μ_r R_r F_n, many of them carried below it
    let (head, rows) = read_csv(&a.join("contacts.csv"));
    assert_eq!(head.last().map(String::as_str), Some("mr"));
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let (j, fn_, mr, ov) = (col("j"), col("fn"), col("mr"), col("overlap"));
    let r = 0.5 * 0.0025;
    let (mut carried, mut saturated) = (0, 0);
    for c in &rows {
        let (mu_r, r_r) = if c[j] < 0.0 { (0.2, r) } else { (0.1, 0.5 * r) };
        let limit = mu_r * r_r * c[fn_];
        assert!(
            c[mr].abs() <= limit * (1.0 + 1e-12),
            "|M_r| {} above μ_r R_r F_n {limit} (overlap {})",
            c[mr],
            c[ov]
        );
        if c[mr] != 0.0 {
            carried += 1;
        }
        if c[mr].abs() > 0.999 * limit {
            saturated += 1;
        }
    }
    assert!(
        carried > rows.len() / 2,
        "{carried} of {} contacts carry a moment",
        rows.len()
    );
    println!(
        "{carried} of {} contacts carry a rolling moment, {saturated} at the limit",
        rows.len()
    );
    // analyze: the rolling mobilisation |M_r| / (μ_r R_r f_n) of the grain–grain contacts,
    // against the same mean taken here from contacts.csv (equal grains: R_r = R/2)
    let v = common::analyze(&a, &dir.path().join("an"), &[]);
    let fb = &v["force_balance"];
    let interior: Vec<f64> = rows
        .iter()
        .filter(|c| c[j] >= 0.0 && c[fn_] > 0.0)
        .map(|c| c[mr].abs() / (0.1 * 0.5 * r * c[fn_]))
        .collect();
    let want = interior.iter().sum::<f64>() / interior.len() as f64;
    let got = fb["interior_rolling_mobilisation_mean"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-9 * want, "{got} against {want}");
    let floor = &fb["boundaries"][0];
    assert_eq!(floor["kind"], "floor");
    assert_eq!(floor["rolling_friction"], 0.2);
    let m = floor["rolling_mobilisation_mean"].as_f64().unwrap();
    assert!((0.0..=1.0 + 1e-9).contains(&m), "floor {m}");
    let vtp = std::fs::read_to_string(a.join("contacts.vtp")).unwrap();
    assert!(vtp.contains("Name=\"mr\""), "contacts.vtp has no mr array");

    common::run_ok(&cfg, &c, &["--threads", "2", "--stop-after-steps", "1500"]);
    assert!(!c.join("grains.csv").exists());
    run_ok(&cfg, &c, &["--resume", "--threads", "1"]);
    same_outputs(&a, &c);
    assert_eq!(rec["steps"], run_json(&c)["steps"]);

    // without the law: no mr column, and μ_r alone changes nothing
    let plain = write_config(
        dir.path(),
        "plain.toml",
        &PILE.replace("rolling = \"epsd\"", ""),
    );
    let none = write_config(
        dir.path(),
        "none.toml",
        &PILE
            .replace("rolling = \"epsd\"", "rolling = \"none\"")
            .replace("rolling_friction = 0.1", "")
            .replace("rolling_friction = 0.2", ""),
    );
    let (p, n) = (dir.path().join("p"), dir.path().join("n"));
    run_ok(&plain, &p, &[]);
    run_ok(&none, &n, &[]);
    same_outputs(&p, &n);
    let (head, _) = read_csv(&p.join("contacts.csv"));
    assert!(!head.iter().any(|h| h == "mr"), "{head:?}");
    assert!(run_json(&n)["config"]["contact"].get("rolling").is_none());
}

const COHESIVE: &str = r#"
[grains]
count = 500
seed = 5

[material]
friction = 0.5
rolling_friction = 0.05
surface_energy = 0.02

[contact]
rolling = "epsd"
cohesion = "dmt"

[domain]
width = 0.05

[time]
max_time = 0.3
stop = "max_time"

[output]
checkpoint_every = 0.02
"#;

#[test]
fn cohesion_same_bits_on_threads_and_after_resume_with_tension_and_its_bond_number() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "dmt.toml", COHESIVE);
    let (a, b, c) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("c"),
    );
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    same_outputs(&a, &b);
    run_ok(&cfg, &c, &["--threads", "2", "--stop-after-steps", "2000"]);
    run_ok(&cfg, &c, &["--resume", "--threads", "1"]);
    same_outputs(&a, &c);
    // killed (SIGKILL) after a checkpoint, midway, then resumed
    let k = dir.path().join("k");
    common::kill_midway(&cfg, &k, &a);
    run_ok(&cfg, &k, &["--resume"]);
    same_outputs(&a, &k);

    let rec = run_json(&a);
    assert_eq!(rec["config"]["contact"]["cohesion"], "dmt");
    assert_eq!(rec["config"]["material"]["surface_energy"], 0.02);
    // Bo = 2π w (R/2) / (ρ (4/3) π R³ g)
    let r: f64 = 0.5 * 0.0025;
    let m = 2650.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let want = 2.0 * std::f64::consts::PI * 0.02 * 0.5 * r / (m * 9.8);
    let bo = rec["bond_number"].as_f64().unwrap();
    assert!((bo - want).abs() < 1e-12 * want, "Bo {bo} against {want}");

    // tension: some contacts pull, none beyond the pull-off F_c = 2π w R*
    let (head, rows) = read_csv(&a.join("contacts.csv"));
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let (j, fn_) = (col("j"), col("fn"));
    let fc = 2.0 * std::f64::consts::PI * 0.02 * 0.5 * r;
    let tensile = rows.iter().filter(|c| c[fn_] < 0.0).count();
    for c in &rows {
        let limit = if c[j] < 0.0 { 2.0 * fc } else { fc };
        assert!(
            c[fn_] >= -limit * (1.0 + 1e-12),
            "fn {} beyond the pull-off",
            c[fn_]
        );
    }
    println!(
        "{tensile} of {} contacts in tension, Bo = {bo:.3}",
        rows.len()
    );
    assert!(tensile > 0, "no contact in tension");
    // analyze counts the tensile grain–grain contacts apart
    let v = common::analyze(&a, &dir.path().join("an"), &["--no-figures"]);
    let pulled: Vec<f64> = rows
        .iter()
        .filter(|c| c[j] >= 0.0 && c[fn_] < 0.0)
        .map(|c| -c[fn_])
        .collect();
    assert_eq!(v["tension"]["contacts"], pulled.len());
    let max = pulled.iter().copied().fold(0.0, f64::max);
    assert_eq!(v["tension"]["max_tension_N"].as_f64(), Some(max));
    // the rolling mobilisation takes the limit's load f_n + 2 F_c (R_r = R/2 between grains)
    let mr = head.iter().position(|h| h == "mr").unwrap();
    let ratios: Vec<f64> = rows
        .iter()
        .filter(|c| c[j] >= 0.0)
        .map(|c| c[mr].abs() / (0.05 * 0.5 * r * (c[fn_] + 2.0 * fc)))
        .collect();
    let want = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let got = v["force_balance"]["interior_rolling_mobilisation_mean"]
        .as_f64()
        .unwrap();
    assert!((got - want).abs() < 1e-9 * want, "{got} against {want}");
    assert!(
        ratios.iter().all(|&x| x <= 1.0 + 1e-9),
        "a moment beyond its limit"
    );

    // the LAMMPS script: dmt with LAMMPS's surface energy γ = w/2, no limit_damping
    let lmp = dir.path().join("lmp");
    let o = common::bin()
        .arg("export-lammps")
        .arg(&a)
        .arg("-o")
        .arg(&lmp)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = std::fs::read_to_string(lmp.join("in.forcechain")).unwrap();
    let pair = script
        .lines()
        .find(|l| l.starts_with("pair_coeff"))
        .unwrap();
    assert!(pair.contains("pair_coeff * * dmt 1e8 "), "{pair}");
    assert!(pair.contains(" 0.3 0.01 tangential "), "{pair}");
    assert!(pair.contains(" rolling sds "), "{pair}");
    assert!(!script.contains("limit_damping"), "{pair}");
}
