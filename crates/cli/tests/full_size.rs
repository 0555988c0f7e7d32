//! Full-size workflows, too long for the default test run (`cargo test --release -- --ignored`).

use crate::common;

use common::{bin, run_json, run_ok, write_config};

/// Issue 3, test 7: the default configuration (the paper's 12000-grain pile, μ = 0.5)
/// runs to `static`. About 1.7e6 steps, ~50 minutes on one core of the 2-core VM.
#[test]
#[ignore = "full size: about 50 minutes"]
fn default_pile_reaches_static() {
    let o = bin().args(["config", "default"]).output().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "default.toml",
        &String::from_utf8(o.stdout).unwrap(),
    );
    let out = dir.path().join("run");
    run_ok(&cfg, &out, &[]);
    let r = run_json(&out);
    eprintln!(
        "steps {}, simulated {} s, wall {} s, {} grain-steps/s",
        r["steps"], r["sim_time_s"], r["wall_time_s"], r["grain_steps_per_s"]
    );
    assert_eq!(r["static_reached"], true);
    assert_eq!(r["grains"], 12000);
}
