//! `mindlin-deresiewicz-exact` through the whole program: accepted by the
//! configuration, the same bits on 1 and 2 threads, and a run interrupted and
//! resumed from its checkpoint ends with the bits of an uninterrupted one.

use crate::common;

use common::{bin, read_csv, run_json, run_ok, same_outputs, write_config};

const PILE: &str = r#"
[grains]
count = 500
seed = 3

[material]
friction = 0.5

[contact]
tangential = "mindlin-deresiewicz-exact"

[domain]
width = 0.05

[time]
max_time = 0.06
stop = "max_time"

[output]
checkpoint_every = 0.05
"#;

#[test]
fn exact_law_same_bits_on_threads_and_after_resume() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "exact.toml", PILE);
    let o = bin().args(["config", "check"]).arg(&cfg).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let (a, b, c) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("c"),
    );
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    same_outputs(&a, &b);
    let rec = run_json(&a);
    assert_eq!(
        rec["config"]["contact"]["tangential"],
        "mindlin-deresiewicz-exact"
    );
    assert!(
        rec["contacts"].as_u64().unwrap() > 100,
        "the grains must touch"
    );
    // some contacts carry a tangential force below the Coulomb limit (stuck or micro-slip)
    let (_, contacts) = read_csv(&a.join("contacts.csv"));
    let stuck = contacts
        .iter()
        .filter(|c| c[3] != 0.0 && c[9] == 0.0)
        .count();
    assert!(stuck > 50, "only {stuck} contacts carry a sub-Coulomb T");

    run_ok(&cfg, &c, &["--threads", "2", "--stop-after-steps", "1500"]);
    assert!(!c.join("grains.csv").exists());
    run_ok(&cfg, &c, &["--resume", "--threads", "1"]);
    same_outputs(&a, &c);
    assert_eq!(rec["steps"], run_json(&c)["steps"]);
}

/// `forcechain bench --tangential mindlin-deresiewicz-exact` times that law
/// (the JSON names it) on a small, briefly settled pile.
#[test]
fn bench_accepts_the_exact_law() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args([
            "bench",
            "--grains",
            "600",
            "--steps",
            "40",
            "--settle-time",
            "0.03",
        ])
        .args([
            "--threads",
            "1",
            "--tangential",
            "mindlin-deresiewicz-exact",
            "--cache",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON line");
    assert_eq!(v["law"], "mindlin-deresiewicz-exact");
    assert!(v["grain_steps_per_s"].as_f64().unwrap() > 0.0);
    assert!(v["contacts"].as_u64().unwrap() > 0);
}
