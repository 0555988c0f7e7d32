//! `forcechain analyze` on a pile made by `forcechain run`: the contract keys of
//! analysis.json, the figures, and a clear error for a bad run directory.

use crate::common;

use common::{bin, run_ok, write_config};

#[test]
fn analyze_a_small_pile() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "p.toml",
        "[grains]\ncount = 500\n[domain]\nwidth = 0.05\n[time]\nstop = \"max_time\"\nmax_time = 0.3\n",
    );
    let run_dir = dir.path().join("run");
    run_ok(&cfg, &run_dir, &[]);
    let out = dir.path().join("an");
    let o = bin()
        .arg("analyze")
        .arg(&run_dir)
        .arg("-o")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    for path in forcechain_analysis::CONTRACT_KEYS {
        assert!(a.pointer(path).is_some(), "analysis.json lacks {path}");
    }
    // the depth-normalised P(f) is a density too: Σ P Δf = 1 (tolerance 1e-9)
    let sum: f64 = a["pf_layer"]["histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            b["p"].as_f64().unwrap() * (b["f_hi"].as_f64().unwrap() - b["f_lo"].as_f64().unwrap())
        })
        .sum();
    assert!((sum - 1.0).abs() < 1e-9, "pf_layer integrates to {sum}");
    let phi = a["packing_fraction"].as_f64().unwrap();
    assert!(phi > 0.6 && phi < 0.92, "packing fraction {phi}");
    for f in [
        "force_network.png",
        "force_network.svg",
        "pf.png",
        "pf_weighted.png",
        "pf_weighted.svg",
        "stress_cg_pressure.png",
    ] {
        assert!(
            std::fs::metadata(out.join(f)).unwrap().len() > 1000,
            "{f} missing or empty"
        );
    }
    // μ for the paper's curve comes from run.json.
    let run_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(
        a["options"]["friction"],
        run_json["config"]["material"]["friction"]
    );
    // --pf-bins log: both densities on log bins, still normalised (Σ p Δf = 1, tolerance 1e-9).
    let out_log = dir.path().join("an_log");
    let o = bin()
        .args([
            "analyze",
            "--pf-bins",
            "log",
            "--no-figures",
            "--quiet",
            "-o",
        ])
        .arg(&out_log)
        .arg(&run_dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let l: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_log.join("analysis.json")).unwrap())
            .unwrap();
    for key in ["pf", "pf_weighted"] {
        assert_eq!(l[key]["bin_scale"], "log");
        assert!(l[key]["bin_width"].is_null());
        let sum: f64 = l[key]["histogram"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| {
                b["p"].as_f64().unwrap()
                    * (b["f_hi"].as_f64().unwrap() - b["f_lo"].as_f64().unwrap())
            })
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "{key} integrates to {sum}");
    }
    // Bad values: exit code 2 and the flag named.
    for (flag, value) in [
        ("--pf-bins", "cubic"),
        ("--friction", "-1"),
        ("--f-max", "-1"),
        ("--f-max", "0"),
    ] {
        let o = bin()
            .arg("analyze")
            .arg(&run_dir)
            .arg("-o")
            .arg(dir.path().join("bad"))
            .arg(format!("{flag}={value}"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(
            err.contains(&flag[2..]) && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn analyze_refuses_a_missing_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .arg("analyze")
        .arg(dir.path().join("nothing"))
        .arg("-o")
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nothing") && !err.contains("panicked"),
        "{err}"
    );
}
