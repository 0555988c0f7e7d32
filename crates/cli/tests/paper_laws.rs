//! `forcechain paper` with two tangential laws run into one directory (issue 18,
//! item 4): the second sweep's report gains a "Tangential laws compared" section
//! and summary.json a `laws` block with both laws' numbers on the same piles,
//! without recomputing the first law's pile.

use crate::common;

use common::bin;
use std::path::Path;

fn paper(out: &Path, law: &str) {
    let o = bin()
        .args([
            "paper",
            "--grains",
            "500",
            "--friction",
            "0.5",
            "--seeds",
            "1",
        ])
        .args(["--jobs", "1", "--quiet", "--tangential", law, "-o"])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{law}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn two_laws_in_one_directory_are_compared_side_by_side() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    paper(&out, "linear-coulomb");
    let first = out.join("runs/linear-coulomb/mu0.500-seed1/run.json");
    let before = std::fs::metadata(&first).unwrap().modified().unwrap();
    let html = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    assert!(
        !html.contains("Tangential laws compared"),
        "one law alone has no comparison"
    );

    paper(&out, "mindlin-no-slip");
    assert_eq!(
        std::fs::metadata(&first).unwrap().modified().unwrap(),
        before,
        "the other law's pile is reused, not rerun"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let laws = &s["laws"];
    assert_eq!(
        laws["compared"],
        serde_json::json!(["mindlin-no-slip", "linear-coulomb"])
    );
    let ens = laws["ensembles"].as_array().unwrap();
    assert_eq!(ens.len(), 2, "{laws}");
    for (e, law) in ens.iter().zip(["mindlin-no-slip", "linear-coulomb"]) {
        assert_eq!(e["law"], law);
        assert_eq!(
            (e["mu"].as_f64(), e["n_seeds"].as_u64()),
            (Some(0.5), Some(1))
        );
        assert_eq!(e["n_static"], 1, "{law} reached static");
        let m = &e["mean"];
        // physical ranges, not tuned values: a settled 2D pile of discs
        let phi = m["packing_fraction"].as_f64().unwrap();
        assert!((0.6..0.91).contains(&phi), "{law}: φ = {phi}");
        let z = m["coordination_mean"].as_f64().unwrap();
        assert!((2.0..6.0).contains(&z), "{law}: z = {z}");
        assert!(m["steps_to_static"].as_f64().unwrap() > 0.0);
        assert!(m["wall_time_s"].as_f64().unwrap() > 0.0);
        for k in ["alpha", "pf_weighted_alpha", "theta_branch_k"] {
            assert!(m[k].as_f64().is_some(), "{law}: {k} missing");
        }
    }
    // the two laws settle the same preparation into different piles
    assert_ne!(
        ens[0]["mean"]["steps_to_static"],
        ens[1]["mean"]["steps_to_static"]
    );

    let html = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    let at = html
        .find("Tangential laws compared")
        .expect("the report compares the laws");
    let sec = &html[at..];
    assert!(
        sec.contains("<th>mindlin-no-slip (1 pile(s))</th>"),
        "{sec}"
    );
    assert!(sec.contains("<th>linear-coulomb (1 pile(s))</th>"));
    // each law's φ is printed in the section, as summary.json has it (4 decimals)
    for e in ens {
        let phi = format!(
            "<td>{:.4}</td>",
            e["mean"]["packing_fraction"].as_f64().unwrap()
        );
        assert!(sec.contains(&phi), "{phi} not in the section");
    }
}
