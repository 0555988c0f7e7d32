//! Flows through an outlet (docs/flows.md): a flat silo of 2000 grains 40 d wide clogs
//! with D = 3 d, and `analyze` finds an arch of contacts spanning the outlet; with
//! D = 12 d it drains. The mass balances (grains present + removed = grains at the
//! start, at a pause and at the end), removed grains never return, reinserted grains
//! overlap nothing where they are put, and a discharge gives the same bits on 1 and 2
//! threads and after a kill and resume; bad outflows exit 2 naming the key.

use crate::common;
use common::{analyze, read_csv, run, run_json, run_ok, same_outputs, write_config};
use std::collections::HashSet;
use std::path::Path;

const D: f64 = 2.5e-3;

/// A flat-bottomed silo `width_d` d wide between side walls, its floor two segments at
/// y = 0 with an outlet `outlet_d` d wide in the middle, grains leaving 3 d below.
fn silo(count: usize, width_d: f64, outlet_d: f64, extra: &str) -> String {
    let w = width_d * D;
    let (l, r) = (0.5 * (w - outlet_d * D), 0.5 * (w + outlet_d * D));
    format!(
        r#"
[grains]
count = {count}
seed = 1

[material]
friction = 0.5

[domain]
width = {w}
floor = "none"
sides = "walls"

[[wall]]
from = [0.0, 0.0]
to = [{l}, 0.0]

[[wall]]
from = [{r}, 0.0]
to = [{w}, 0.0]

[outflow]
below = {below}
{extra}
"#,
        below = -3.0 * D
    )
}

/// The ids of outflow.csv, checked distinct (a removed grain never returns), with the
/// mass balance at every row: present + the rows so far = `start`.
fn exits(dir: &Path, start: u64) -> Vec<u32> {
    let (head, rows) = read_csv(&dir.join("outflow.csv"));
    assert_eq!(head, ["t", "id", "x", "vx", "vy", "present"]);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(
            r[5] as u64 + k as u64 + 1,
            start,
            "row {k}: present + removed"
        );
    }
    let ids: Vec<u32> = rows.iter().map(|r| r[1] as u32).collect();
    let distinct: HashSet<u32> = ids.iter().copied().collect();
    assert_eq!(distinct.len(), ids.len(), "a removed grain left twice");
    assert!(ids.iter().all(|&i| (i as u64) < start));
    ids
}

/// Present + removed = at the start, from run.json, grains.csv and outflow.csv.
fn balanced(dir: &Path, start: u64) -> u64 {
    let rec = run_json(dir);
    let o = &rec["outflow"];
    let present = read_csv(&dir.join("grains.csv")).1.len() as u64;
    let removed = o["removed"].as_u64().unwrap();
    assert_eq!(o["grains_start"].as_u64(), Some(start));
    assert_eq!(o["grains_present"].as_u64(), Some(present));
    assert_eq!(present + removed, start, "present + removed = start");
    let ids = exits(dir, start);
    assert_eq!(
        ids.len() as u64,
        removed,
        "one outflow.csv row per removed grain"
    );
    removed
}

#[test]
fn a_flat_silo_clogs_with_an_arch_at_3_d_and_drains_at_12_d() {
    let dir = tempfile::tempdir().unwrap();
    let stop = "\n[time]\nstop = \"clog\"\nmax_time = 8.0\n";
    let cfg = write_config(
        dir.path(),
        "silo3.toml",
        &(silo(2000, 40.0, 3.0, "") + stop),
    );
    let out = dir.path().join("d3");
    // paused midway: the mass balances at every row written so far
    run_ok(&cfg, &out, &["--stop-after-steps", "8000"]);
    let paused = exits(&out, 2000).len() as u64;
    assert!(paused > 0, "grains left before the pause");
    run_ok(&cfg, &out, &["--resume"]);
    let rec = run_json(&out);
    assert_eq!(rec["stop_reason"], "clog");
    let removed = balanced(&out, 2000);
    assert!(
        removed >= paused && removed < 200,
        "{removed} grains left before the clog"
    );
    let (head, av) = read_csv(&out.join("avalanches.csv"));
    assert_eq!(head, ["start", "end", "grains"]);
    assert_eq!(av.len(), 1);
    assert_eq!(av[0][2] as u64, removed);
    // no exit during the last clog_time (0.2 s) before the stop
    let t_stop = rec["sim_time_s"].as_f64().unwrap();
    assert!(t_stop - av[0][1] >= 0.2 - 1e-9);

    let a = analyze(&out, &dir.path().join("a3"), &[]);
    let arches = &a["arches"];
    let o = &arches["outlet"];
    assert!((o["width_d"].as_f64().unwrap() - 3.0).abs() < 1e-6);
    let arch = &arches["arches"][0];
    let grains: Vec<usize> = arch["grains"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g.as_u64().unwrap() as usize)
        .collect();
    assert!(grains.len() >= 3, "an arch of {} grains", grains.len());
    // consecutive grains in contact, the ends on the two edges' segments
    let (_, contacts) = read_csv(&out.join("contacts.csv"));
    let touch = |i: usize, j: i64| {
        contacts.iter().any(|c| {
            let (a, b) = (c[0] as i64, c[1] as i64);
            (a == i as i64 && b == j) || (j >= 0 && a == j && b == i as i64)
        })
    };
    for w in grains.windows(2) {
        assert!(touch(w[0], w[1] as i64), "{} and {} in contact", w[0], w[1]);
    }
    let (lw, rw) = (
        o["left_wall"].as_i64().unwrap(),
        o["right_wall"].as_i64().unwrap(),
    );
    assert!(touch(grains[0], -2 - lw) && touch(*grains.last().unwrap(), -2 - rw));
    assert!(arch["span_d"].as_f64().unwrap() >= 3.0);

    let cfg = write_config(
        dir.path(),
        "silo12.toml",
        &(silo(2000, 40.0, 12.0, "") + stop),
    );
    let out = dir.path().join("d12");
    run_ok(&cfg, &out, &[]);
    let removed = balanced(&out, 2000);
    assert!(removed >= 1900, "only {removed} of 2000 grains drained");
}

/// Runs `cfg` on 1 and 2 threads and killed midway then resumed, in `dir`; asserts the same
/// grains.csv, contacts.csv, outflow.csv and avalanches.csv in all three; returns the
/// one-thread run.
fn same_bits_on_threads_and_after_a_kill(cfg: &Path, dir: &Path) -> std::path::PathBuf {
    let (a, b, k) = (dir.join("a"), dir.join("b"), dir.join("k"));
    run_ok(cfg, &a, &["--threads", "1"]);
    run_ok(cfg, &b, &["--threads", "2"]);
    same_outputs(&a, &b);
    common::kill_midway(cfg, &k, &a);
    run_ok(cfg, &k, &["--resume"]);
    same_outputs(&a, &k);
    for f in ["outflow.csv", "avalanches.csv"] {
        let r = |d: &Path| std::fs::read(d.join(f)).unwrap();
        assert_eq!(r(&a), r(&b), "{f} on 1 and 2 threads");
        assert_eq!(r(&a), r(&k), "{f} after a kill and resume");
    }
    a
}

/// A refilled silo (`reinsert = true`) of 600 grains, 20 d wide with D = 4 d: the same
/// bits on 1 and 2 threads and after a SIGKILL and resume, outflow.csv and
/// avalanches.csv included; every grain stays (ids stable). That the grains put back
/// overlap nothing where they are put is the unit test of `outflow.rs`.
#[test]
fn a_refilled_discharge_same_bits_on_threads_and_after_a_kill() {
    let dir = tempfile::tempdir().unwrap();
    let toml = silo(
        600,
        20.0,
        4.0,
        "reinsert = true\nclog_time = 0.05\n\n[time]\nstop = \"max_time\"\nmax_time = 0.6\n\n[output]\ncheckpoint_every = 0.05\n",
    );
    let cfg = write_config(dir.path(), "refill.toml", &toml);
    let a = same_bits_on_threads_and_after_a_kill(&cfg, dir.path());
    let rec = run_json(&a);
    let o = &rec["outflow"];
    assert_eq!(o["grains_present"].as_u64(), Some(600));
    assert_eq!(o["removed"].as_u64(), Some(0));
    let exits = o["exits"].as_u64().unwrap();
    assert!(exits > 20, "{exits} exits");
    assert_eq!(read_csv(&a.join("outflow.csv")).1.len() as u64, exits);
}

#[test]
fn reinsertion_into_a_full_column_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    // the reinsertion height inside the packed column: no room there
    let toml = silo(
        600,
        20.0,
        6.0,
        "reinsert = true\nreinsert_height = 0.004\n\n[time]\nstop = \"max_time\"\nmax_time = 0.5\n",
    );
    let cfg = write_config(dir.path(), "full.toml", &toml);
    let o = run(&cfg, &dir.path().join("o"), &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("outflow.reinsert_height") && err.contains("full"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn export_lammps_refuses_a_segment_naming_the_wall() {
    let dir = tempfile::tempdir().unwrap();
    let toml = silo(
        100,
        20.0,
        4.0,
        "\n[time]\nstop = \"max_time\"\nmax_time = 0.01\n",
    );
    let cfg = write_config(dir.path(), "s.toml", &toml);
    let out = dir.path().join("o");
    run_ok(&cfg, &out, &[]);
    let o = common::bin()
        .args(["export-lammps"])
        .arg(&out)
        .arg("-o")
        .arg(dir.path().join("l"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("config.walls[2]") && err.contains("segment"),
        "{err}"
    );
}

/// Study a's script at a reduced size (600 grains, 30 d wide, three outlets, 0.5 s) end to
/// end: its table, its Beverloo fit and figure; and the arch figure of a clogged silo.
#[test]
fn the_flow_study_scripts_run_at_a_reduced_size() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_forcechain");
    let out = dir.path().join("study");
    let svg = dir.path().join("discharge.svg");
    let (o, s) = (out.to_str().unwrap(), svg.to_str().unwrap());
    let table = common::study_script(
        "flow_study",
        "discharge.py",
        &[
            bin,
            o,
            "--grains",
            "600",
            "--width-d",
            "30",
            "--outlets",
            "5,8,11",
            "--seeds",
            "1",
            "--time",
            "0.5",
            "--skip",
            "0.2",
            "--svg",
            s,
        ],
    );
    assert!(
        table.contains("| 11 |") && table.contains("Beverloo over"),
        "{table}"
    );
    common::assert_svg(&svg);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("discharge.json")).unwrap())
            .unwrap();
    let k = j["beverloo"]["k"].as_f64().unwrap();
    assert!(k.is_finite() && j["rows"].as_array().unwrap().len() == 4);

    let toml = silo(
        400,
        20.0,
        2.5,
        "clog_time = 0.05\n\n[time]\nstop = \"clog\"\nmax_time = 1.0\n",
    );
    let cfg = write_config(dir.path(), "clog.toml", &toml);
    let run_dir = dir.path().join("clog");
    run_ok(&cfg, &run_dir, &[]);
    let an = dir.path().join("clog_an");
    analyze(&run_dir, &an, &["--no-figures"]);
    let fig = dir.path().join("arch.svg");
    common::study_script(
        "flow_study",
        "arch_figure.py",
        &[
            run_dir.to_str().unwrap(),
            an.to_str().unwrap(),
            fig.to_str().unwrap(),
        ],
    );
    common::assert_svg(&fig);

    // studies b and c, reduced: two outlets, one short run or two seeds each
    let clog = dir.path().join("clogging");
    let table = common::study_script(
        "flow_study",
        "clogging.py",
        &[
            bin,
            clog.to_str().unwrap(),
            "--grains",
            "300",
            "--width-d",
            "15",
            "--outlets",
            "2.5,3",
            "--time",
            "1.0",
        ],
    );
    assert!(
        table.contains("| 2.5 |") && table.contains("| 3 |"),
        "{table}"
    );
    let arches = dir.path().join("arches");
    let asvg = dir.path().join("arches.svg");
    let table = common::study_script(
        "flow_study",
        "arches.py",
        &[
            bin,
            arches.to_str().unwrap(),
            "--grains",
            "300",
            "--width-d",
            "15",
            "--outlets",
            "2.5,3",
            "--seeds",
            "2",
            "--svg",
            asvg.to_str().unwrap(),
        ],
    );
    assert!(table.contains("2 of 2"), "{table}");
    common::assert_svg(&asvg);
}

/// The experiments' protocol: a pile settled on a whole floor segment, then a loading run
/// (`--from`) whose floor is that segment with an outlet cut into it. The two pieces lie
/// on the pile's floor, so the grains resting there are in contact, not overlapping, and
/// the grains over the outlet leave.
#[test]
fn an_outlet_opens_under_a_settled_pile() {
    let dir = tempfile::tempdir().unwrap();
    let pile = write_config(
        dir.path(),
        "pile.toml",
        "[grains]\ncount = 300\n[domain]\nwidth = 0.05\nfloor = \"none\"\nsides = \"walls\"\n\
         [[wall]]\nfrom = [0.0, 0.0]\nto = [0.05, 0.0]\n[time]\nmax_time = 2.0\n",
    );
    let pile_dir = dir.path().join("pile");
    run_ok(&pile, &pile_dir, &[]);
    assert_eq!(run_json(&pile_dir)["stop_reason"], "static");
    let open = write_config(
        dir.path(),
        "open.toml",
        &silo(
            300,
            20.0,
            5.0,
            "\n[time]\nstop = \"max_time\"\nmax_time = 0.3\n",
        ),
    );
    let out = dir.path().join("open");
    run_ok(&open, &out, &["--from", pile_dir.to_str().unwrap()]);
    let removed = balanced(&out, 300);
    assert!(removed > 0, "grains left through the opened outlet");
}

/// The air jet (`unclog = "jet"`) blows each clog of a 3 d outlet open: several clogs and
/// avalanches in one run, at least a jet per clog; the same bits (avalanches.csv and the
/// jet's state included) on 1 and 2 threads and after a SIGKILL and resume.
#[test]
fn a_jet_reopens_clogs_with_the_same_bits_on_threads_and_after_a_kill() {
    let dir = tempfile::tempdir().unwrap();
    let toml = silo(
        600,
        20.0,
        3.0,
        "reinsert = true\nclog_time = 0.05\nunclog = \"jet\"\n\n[time]\nstop = \"max_time\"\nmax_time = 1.2\n\n[output]\ncheckpoint_every = 0.05\n",
    );
    let cfg = write_config(dir.path(), "jet.toml", &toml);
    let a = same_bits_on_threads_and_after_a_kill(&cfg, dir.path());
    let o = &run_json(&a)["outflow"];
    let (clogs, jets) = (o["clogs"].as_u64().unwrap(), o["jets"].as_u64().unwrap());
    assert!(clogs >= 2, "{clogs} clogs");
    assert!(jets >= clogs, "{jets} jets for {clogs} clogs");
    let (_, av) = read_csv(&a.join("avalanches.csv"));
    assert_eq!(av.len() as u64, clogs);
    // each avalanche after the first starts after the previous one ended
    for w in av.windows(2) {
        assert!(w[1][0] > w[0][1], "avalanches in order: {w:?}");
    }
}
