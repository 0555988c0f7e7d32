//! Helpers of the command-line tests: run the binary on a configuration
//! written into a temporary directory, and read its CSV outputs back.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The forcechain binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_forcechain"))
}

/// Writes `toml` as `dir/name` and returns its path.
pub fn write_config(dir: &Path, name: &str, toml: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, toml).unwrap();
    p
}

/// `forcechain run CONFIG -o OUT --quiet [extra…]`.
pub fn run(config: &Path, out: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("run")
        .arg(config)
        .arg("-o")
        .arg(out)
        .arg("--quiet")
        .args(extra)
        .output()
        .unwrap()
}

/// Runs and asserts success.
pub fn run_ok(config: &Path, out: &Path, extra: &[&str]) {
    let o = run(config, out, extra);
    assert!(
        o.status.success(),
        "forcechain run failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A CSV file as a header and rows of numbers.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        // a text column (drivers.csv's kind) or an empty cell reads as NaN
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// run.json as JSON.
pub fn run_json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap()
}

/// Asserts that two run directories hold byte-identical grains.csv and contacts.csv.
pub fn same_outputs(a: &Path, b: &Path) {
    for f in ["grains.csv", "contacts.csv"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// Starts `forcechain run CONFIG -o OUT --quiet`, waits for its first checkpoint (60 s at
/// most) and `settle_ms` more, SIGKILLs it and asserts it had not ended on its own.
pub fn kill_after_first_checkpoint(config: &Path, out: &Path, settle_ms: u64) {
    let mut child = bin()
        .arg("run")
        .arg(config)
        .arg("-o")
        .arg(out)
        .arg("--quiet")
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !out.join("checkpoint.bin").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::thread::sleep(std::time::Duration::from_millis(settle_ms));
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the run ended before it could be killed; lengthen it"
    );
}
