//! Piles through the command line: static state and force balance (issue 3,
//! test 4), determinism across runs, thread counts and interruptions (test 5).

use crate::common;

use common::{bin, read_csv, run, run_json, run_ok, same_outputs, write_config};
use std::path::Path;

/// A 500-grain pile: 16 columns × 32 rows of the lattice in a 20 d box.
fn pile_config(mu: f64, extra_time: &str) -> String {
    format!(
        r#"
[grains]
count = 500
seed = 3

[material]
friction = {mu}

[domain]
width = 0.05

[time]
max_time = 20.0
{extra_time}

[output]
checkpoint_every = 0.05
"#
    )
}

/// |Σ contact forces + m g| < 1e-3 m g for every grain with two or more contacts.
fn assert_balanced(out: &Path) {
    let (gh, grains) = read_csv(&out.join("grains.csv"));
    let (ch, contacts) = read_csv(&out.join("contacts.csv"));
    assert_eq!(gh, ["id", "x", "y", "vx", "vy", "omega", "radius", "mass"]);
    assert_eq!(
        ch,
        ["i", "j", "fn", "ft", "nx", "ny", "cx", "cy", "overlap", "sliding"]
    );
    let n = grains.len();
    let mut f = vec![(0.0, 0.0); n];
    let mut count = vec![0; n];
    for c in &contacts {
        let (i, j) = (c[0] as usize, c[1]);
        let (fx, fy) = (c[2] * c[4] - c[3] * c[5], c[2] * c[5] + c[3] * c[4]); // on j from i
        f[i].0 -= fx;
        f[i].1 -= fy;
        count[i] += 1;
        if j >= 0.0 {
            f[j as usize].0 += fx;
            f[j as usize].1 += fy;
            count[j as usize] += 1;
        }
    }
    let mut checked = 0;
    for k in 0..n {
        if count[k] >= 2 {
            let mg = grains[k][7] * 9.8;
            let net = f[k].0.hypot(f[k].1 - mg);
            assert!(net < 1e-3 * mg, "grain {k}: |ΣF + mg| = {:e} mg", net / mg);
            checked += 1;
        }
    }
    assert!(
        checked > 400,
        "only {checked} grains carry two or more contacts"
    );
}

#[test]
fn pile_of_500_reaches_static_and_balances_frictionless_and_frictional() {
    for mu in [0.0, 0.5] {
        let dir = tempfile::tempdir().unwrap();
        let cfg = write_config(
            dir.path(),
            "pile.toml",
            &pile_config(mu, "static_max_imbalance = 1e-3"),
        );
        let out = dir.path().join("out");
        run_ok(&cfg, &out, &[]);
        let r = run_json(&out);
        assert_eq!(r["static_reached"], true, "μ = {mu}: {r}");
        assert_eq!(r["stop_reason"], "static");
        assert_eq!(r["grains"], 500);
        for key in [
            "steps",
            "sim_time_s",
            "wall_time_s",
            "dt_s",
            "rayleigh_time_s",
            "kinetic_energy_J",
            "unbalanced_force_ratio",
            "contacts",
            "seed",
            "version",
            "config",
        ] {
            assert!(r.get(key).is_some(), "run.json lacks {key}");
        }
        assert_balanced(&out);
        for f in ["grains.vtp", "contacts.vtp"] {
            let s = std::fs::read_to_string(out.join(f)).unwrap();
            assert!(
                s.starts_with("<?xml")
                    && s.contains("<PolyData>")
                    && s.trim_end().ends_with("</VTKFile>")
            );
        }
    }
}

/// The SIMD kernels (AVX-512, AVX2) and the baseline build give the same bits:
/// the same pile run on each instruction set this CPU has (`FORCECHAIN_ISA`).
#[test]
fn same_bits_on_every_instruction_set() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "isa.toml",
        &pile_config(0.5, "stop = \"max_time\"\n").replace("max_time = 20.0", "max_time = 0.12"),
    );
    let mut outs = Vec::new();
    for isa in ["baseline", "avx2", "avx512"] {
        let out = dir.path().join(isa);
        let o = bin()
            .env("FORCECHAIN_ISA", isa)
            .arg("run")
            .arg(&cfg)
            .arg("-o")
            .arg(&out)
            .arg("--quiet")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{isa}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        outs.push(out);
    }
    assert!(run_json(&outs[0])["contacts"].as_u64().unwrap() > 100);
    same_outputs(&outs[0], &outs[1]);
    same_outputs(&outs[0], &outs[2]);
}

#[test]
fn same_bits_twice_on_any_thread_count_and_after_interruptions() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "det.toml",
        &pile_config(0.5, "stop = \"max_time\"\n").replace("max_time = 20.0", "max_time = 0.12"),
    );
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    let c = dir.path().join("c");
    let k = dir.path().join("k");
    run_ok(&cfg, &a, &["--threads", "2"]);
    run_ok(&cfg, &b, &["--threads", "1"]);
    same_outputs(&a, &b);
    assert!(run_json(&a)["contacts"].as_u64().unwrap() > 100);

    // stopped (checkpoint written) after 5000 steps, then resumed twice
    run_ok(&cfg, &c, &["--stop-after-steps", "5000"]);
    assert!(
        !c.join("grains.csv").exists(),
        "an interrupted run writes no final outputs"
    );
    run_ok(&cfg, &c, &["--resume", "--stop-after-steps", "4000"]);
    run_ok(&cfg, &c, &["--resume"]);
    same_outputs(&a, &c);
    assert_eq!(run_json(&a)["steps"], run_json(&c)["steps"]);

    // SIGKILL mid-way, after at least one checkpoint, then resume
    common::kill_midway(&cfg, &k, &a);
    assert!(!k.join("run.json").exists());
    let o = run(&cfg, &k, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_outputs(&a, &k);
}
