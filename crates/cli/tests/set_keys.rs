//! `--set KEY=VALUE` on `config default`, `config check`, `run` and `paper`: any key of
//! the configuration through the same checks as the file.

use crate::common;

use common::{bin, run_json};

fn ok(args: &[&str]) -> String {
    let o = bin().args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {o:?}");
    String::from_utf8(o.stdout).unwrap()
}

fn bad(args: &[&str], says: &[&str]) {
    let o = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for s in says {
        assert!(err.contains(s), "{args:?}: `{s}` not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn set_edits_the_default_and_a_file_with_the_files_checks() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("pile.toml");
    let text = ok(&[
        "config",
        "default",
        "--set",
        "grains.count=60",
        "--set",
        "domain.width=0.021",
        "--set",
        "time.max_time=0.02",
    ]);
    // the commented default, edited in place
    let line = text.lines().find(|l| l.starts_with("count = 60 ")).unwrap();
    assert!(line.contains('#'), "{line}");
    std::fs::write(&cfg, &text).unwrap();
    let c = cfg.to_str().unwrap();
    let resolved: serde_json::Value = serde_json::from_str(&ok(&[
        "config",
        "check",
        c,
        "--set",
        "material.friction=0.3",
        "--set",
        "contact.tangential=linear-coulomb",
    ]))
    .unwrap();
    assert_eq!(resolved["grains"]["count"], 60);
    assert_eq!(resolved["material"]["friction"], 0.3);
    assert_eq!(resolved["contact"]["tangential"], "linear-coulomb");
    // run: the edit reaches run.json, and the file's own checks apply to it
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    ok(&[
        "run",
        c,
        "-o",
        o,
        "--quiet",
        "--set",
        "material.friction=0.25",
    ]);
    assert_eq!(run_json(&out)["config"]["material"]["friction"], 0.25);
    bad(
        &["run", c, "-o", o, "--set", "material.poisson_ratio=0.7"],
        &["pile.toml", "material.poisson_ratio"],
    );
    bad(
        &["run", c, "-o", o, "--set", "material.frction=0.3"],
        &["pile.toml", "frction"],
    );
    bad(
        &["config", "check", c, "--set", "contact.tangential=coulomb"],
        &["contact.tangential", "mindlin-deresiewicz"],
    );
    bad(
        &["run", c, "-o", o, "--set", "grains"],
        &["--set grains", "KEY=VALUE"],
    );
    bad(
        &["config", "default", "--set", "grains.count=-3"],
        &["<default configuration>", "grains.count"],
    );
}

#[test]
fn paper_sets_every_pile_and_passes_the_edits_to_its_slurm_cells() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    let o = out.to_str().unwrap();
    let file = tmp.path().join("sweep.sh");
    ok(&[
        "paper",
        "-o",
        o,
        "--grains",
        "300",
        "--friction",
        "0,0.5",
        "--set",
        "material.restitution=0.3",
        "--emit-slurm",
        file.to_str().unwrap(),
        "--quiet",
    ]);
    let script = std::fs::read_to_string(&file).unwrap();
    assert!(
        script.contains("'--set' 'material.restitution=0.3'"),
        "{script}"
    );
    bad(
        &[
            "paper",
            "-o",
            o,
            "--grains",
            "300",
            "--set",
            "material.restitution=2",
            "--list-cells",
        ],
        &["material.restitution"],
    );
}
