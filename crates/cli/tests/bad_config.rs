//! Bad configurations give exit code 2 and a message naming the key or line
//! (issue 3, test 6). Each fixture in tests/bad_configs/ states on its first
//! line, `# expect: TEXT`, what the message must contain.

use crate::common;

use common::bin;
use std::path::Path;

#[test]
fn every_bad_config_fails_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_configs");
    let mut n = 0;
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap();
        let out = tempfile::tempdir().unwrap();
        let o = bin()
            .arg("run")
            .arg(&f)
            .arg("-o")
            .arg(out.path())
            .arg("--quiet")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}: exit {:?}, stderr {err}",
            f.display(),
            o.status
        );
        assert!(
            err.contains(expect),
            "{}: message lacks `{expect}`:\n{err}",
            f.display()
        );
        assert!(
            err.contains(f.file_name().unwrap().to_str().unwrap()) || expect.contains(".csv"),
            "{}: message must name the file:\n{err}",
            f.display()
        );
        assert!(!err.contains("panicked"), "{}: panic", f.display());
        n += 1;
    }
    assert!(n >= 10, "only {n} bad configurations");
}

#[test]
fn missing_config_file_and_bad_arguments() {
    let out = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["run", "/nonexistent/forcechain.toml", "-o"])
        .arg(out.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/forcechain.toml"));
    let o = bin().args(["run"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    // --resume without a checkpoint
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::write_config(dir.path(), "ok.toml", "[grains]\ncount = 10\n");
    let o = bin()
        .arg("run")
        .arg(&cfg)
        .arg("-o")
        .arg(dir.path().join("none"))
        .args(["--resume", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("without --resume"));
    // out-of-range flags are named, exit code 2, before any work is done
    for (args, key) in [
        (&["analyze", "x", "--pf-layer", "0"][..], "pf-layer"),
        (&["analyze", "x", "--cell-size=-1"][..], "cell-size"),
        (&["analyze", "x", "--bins", "1"][..], "bins"),
        (
            &["paper", "--checkpoint-every", "0"][..],
            "checkpoint-every",
        ),
        (&["paper", "--friction=-0.1"][..], "friction"),
        (&["paper", "--grains", "3"][..], "grains"),
    ] {
        let o = bin()
            .args(args)
            .arg("-o")
            .arg(dir.path().join("flags"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&format!("--{key}")), "{args:?}: {err}");
    }
}

#[test]
fn default_config_is_valid_and_is_the_papers_pile() {
    let o = bin().args(["config", "default"]).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::write_config(dir.path(), "default.toml", &text);
    let o = bin().args(["config", "check"]).arg(&cfg).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let spec: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(spec["grains"]["count"], 12000);
    assert_eq!(spec["grains"]["diameter"], 2.5e-3);
    assert_eq!(spec["material"]["density"], 2650.0);
    assert_eq!(spec["material"]["youngs_modulus"], 1e8);
    assert_eq!(spec["material"]["poisson_ratio"], 0.3);
    assert_eq!(spec["domain"]["gravity"], 9.8);
    assert_eq!(spec["contact"]["tangential"], "mindlin-deresiewicz");
}
