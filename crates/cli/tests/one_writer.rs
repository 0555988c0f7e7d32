//! One writer per run directory, and no partial output file: a second `forcechain run`
//! on a directory another run is writing exits 2 naming the directory and the holder's
//! PID, and the first run's pile is the uncontested one bit for bit; an output write that
//! fails part-way (an output file that is /dev/full) leaves no partial file, and a later
//! `--resume` writes the right bits.

use crate::common;

use common::{bin, run, run_json, run_ok, same_outputs, write_config};
use std::time::{Duration, Instant};

/// A 300-grain pile that takes a few seconds to settle.
const CONFIG: &str = "[grains]\ncount = 300\nseed = 3\n[material]\nfriction = 0.3\n\
                      [domain]\nwidth = 0.03\n[time]\nmax_time = 20.0\n";

#[test]
fn a_second_writer_of_a_directory_exits_2_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "pile.toml", CONFIG);
    let (out, alone) = (dir.path().join("out"), dir.path().join("alone"));
    let mut first = bin()
        .arg("run")
        .arg(&cfg)
        .arg("-o")
        .arg(&out)
        .args(["--quiet", "--threads", "1"])
        .spawn()
        .unwrap();
    let pid = first.id().to_string();
    let t0 = Instant::now();
    while std::fs::read_to_string(out.join(".lock")).ok().as_deref() != Some(pid.as_str()) {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "the first run never took its lock"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let second = run(&cfg, &out, &[]);
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run ended before the second started: lengthen the pile"
    );
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains(&out.display().to_string()), "{err}");
    assert!(err.contains(&format!("PID {pid}")), "{err}");
    assert!(first.wait().unwrap().success());
    run_ok(&cfg, &alone, &["--threads", "2"]);
    same_outputs(&out, &alone);
    assert_eq!(run_json(&out)["steps"], run_json(&alone)["steps"]);
    // the lock is the holder's only while it runs: a later run of the directory resumes it
    run_ok(&cfg, &out, &["--resume"]);
}

#[cfg(target_os = "linux")]
#[test]
fn an_output_write_failing_part_way_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "pile.toml", CONFIG);
    let (out, alone) = (dir.path().join("out"), dir.path().join("alone"));
    std::fs::create_dir_all(&out).unwrap();
    // contacts.csv is written through its temporary file: make that a full disk
    std::os::unix::fs::symlink("/dev/full", out.join("contacts.csv.tmp")).unwrap();
    let o = run(&cfg, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "the write to /dev/full succeeded");
    assert!(
        err.contains("contacts.csv") && err.contains("cannot write"),
        "{err}"
    );
    for f in [
        "contacts.csv",
        "contacts.csv.tmp",
        "run.json",
        "grains.vtp",
        "contacts.vtp",
    ] {
        assert!(
            !out.join(f).exists(),
            "{f} left behind after the failed write"
        );
    }
    // the checkpoint of the finished run was written before the outputs: resume writes them
    run_ok(&cfg, &out, &["--resume"]);
    run_ok(&cfg, &alone, &[]);
    same_outputs(&out, &alone);
}
