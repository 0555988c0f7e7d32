//! `paper`'s default settling (Cundall damping only after the pile has arrested, see
//! docs/protocols.md) against the undamped run (`--local-damping 0`) of the same
//! μ = 0.75 lattice pile: the same pile within φ ± 0.005, z ± 0.05 and the
//! force-weighted least-squares α and β within 5 %, in under a third of the steps.
//! 500 grains in the default test run (about 30 s; 60 800 against 227 600 steps on
//! 2026-12-18); the 1500-grain measurement of docs/protocols.md is `--ignored`
//! (about 4 minutes on 2 vCPUs).

use crate::common;

use common::bin;
use std::path::Path;

fn sweep(out: &Path, grains: usize, extra: &[&str]) -> serde_json::Value {
    let o = bin()
        .args([
            "paper",
            "--grains",
            &grains.to_string(),
            "--friction",
            "0.75",
            "--quiet",
            "-o",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    s["runs"][0].clone()
}

#[test]
fn damping_after_the_arrest_gives_the_undamped_pile_in_a_third_of_the_steps() {
    same_pile_in_a_third_of_the_steps(500);
}

#[test]
#[ignore = "the 1500-grain measurement, about 4 minutes"]
fn damping_after_the_arrest_gives_the_undamped_1500_grain_pile_in_a_third_of_the_steps() {
    same_pile_in_a_third_of_the_steps(1500);
}

fn same_pile_in_a_third_of_the_steps(grains: usize) {
    let dir = tempfile::tempdir().unwrap();
    let fast = sweep(&dir.path().join("default"), grains, &[]);
    let slow = sweep(
        &dir.path().join("undamped"),
        grains,
        &["--local-damping", "0"],
    );
    let names = |r: &serde_json::Value| -> Vec<String> {
        r["run"]["phases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names(&fast), ["undamped", "damped", "undamped"]);
    assert_eq!(names(&slow), ["undamped"]);
    assert!(slow["run"]["config"].get("settle").is_none());
    let steps = |r: &serde_json::Value| r["run"]["steps"].as_f64().unwrap();
    let (a, b) = (&fast["analysis"], &slow["analysis"]);
    let num = |v: &serde_json::Value, p: &str| v.pointer(p).and_then(|x| x.as_f64()).unwrap();
    let report = format!(
        "steps {} against {}; φ {} against {}; z {} against {}; force-weighted α {} against {}, β {} against {}",
        steps(&fast),
        steps(&slow),
        num(a, "/packing_fraction"),
        num(b, "/packing_fraction"),
        num(a, "/coordination/mean"),
        num(b, "/coordination/mean"),
        num(a, "/pf_weighted/fit_least_squares/alpha"),
        num(b, "/pf_weighted/fit_least_squares/alpha"),
        num(a, "/pf_weighted/fit_least_squares/beta"),
        num(b, "/pf_weighted/fit_least_squares/beta"),
    );
    eprintln!("{report}");
    assert!(steps(&fast) < steps(&slow) / 3.0, "{report}");
    let close = |p: &str, tol: f64, rel: bool| {
        let (x, y) = (num(a, p), num(b, p));
        let allowed = if rel { tol * y.abs() } else { tol };
        assert!(
            (x - y).abs() <= allowed,
            "{p}: {x} against {y} (± {allowed}); {report}"
        );
    };
    close("/packing_fraction", 0.005, false);
    close("/coordination/mean", 0.05, false);
    close("/pf_weighted/fit_least_squares/alpha", 0.05, true);
    close("/pf_weighted/fit_least_squares/beta", 0.05, true);
}
