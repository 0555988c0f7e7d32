//! `forcechain bench`: the JSON line, rounds, a second law timed in the same
//! process (`--against`), and LAMMPS timed on the identical pile in the same
//! rounds (`--lammps`; the LAMMPS part needs `lmp`, in README.md's install block, and
//! says SKIPPED without it, or fails with `CI` set).

use crate::common;

use common::bin;
use std::path::Path;

/// `forcechain bench` on a small, briefly settled pile cached in `cache`.
fn bench(cache: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .args([
            "bench",
            "--grains",
            "600",
            "--steps",
            "40",
            "--settle-time",
            "0.03",
        ])
        .arg("--cache")
        .arg(cache)
        .args(extra)
        .output()
        .unwrap()
}

/// A JSON array of numbers.
fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(
        o.status.success(),
        "bench failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON line")
}

#[test]
fn against_times_a_second_law_in_the_same_process() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(
        dir.path(),
        &[
            "--rounds",
            "3",
            "--threads",
            "1",
            "--against",
            "mindlin-no-slip",
        ],
    ));
    assert_eq!(v["law"], "mindlin-deresiewicz");
    assert_eq!(v["rounds"], 3);
    let a = &v["against"];
    assert_eq!(a["law"], "mindlin-no-slip");
    assert!(a["contacts"].as_u64().unwrap() > 0);
    let num = |x: &serde_json::Value| x.as_f64().expect("a number");
    for k in [
        "ns_per_contact",
        "ns_per_contact_cpu",
        "ns_per_contact_block_median",
    ] {
        assert!(num(&a[k]) > 0.0, "{k}: {}", a[k]);
    }
    // the ratios are the first law's ns per contact over the second's
    let ratio = num(&a["ratio"]);
    let want = num(&v["ns_per_contact"]) / num(&a["ns_per_contact"]);
    assert!((ratio / want - 1.0).abs() < 1e-12, "{ratio} vs {want}");
    let per = |r: f64, contacts: f64| 1e9 * 600.0 / (r * contacts);
    let first_block = per(
        num(&v["grain_steps_per_s_block_median"]),
        num(&v["contacts"]),
    );
    let block = num(&a["ratio_block_median"]);
    let want = first_block / num(&a["ns_per_contact_block_median"]);
    assert!((block / want - 1.0).abs() < 1e-9, "{block} vs {want}");
    // the reported round is the one of the median block ratio
    let mut rounds = floats(&a["ratio_block_median_rounds"]);
    assert_eq!(rounds.len(), 3);
    rounds.sort_by(f64::total_cmp);
    assert_eq!(block, rounds[1]);
    assert!(num(&a["ratio_cpu"]) > 0.0);
}

#[test]
fn against_an_unknown_law_or_with_lammps_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let o = bench(dir.path(), &["--against", "mindlin-deresiewic"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("mindlin-deresiewic"), "{err}");
    let o = bench(dir.path(), &["--against", "mindlin-no-slip", "--lammps"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--against"), "{err}");
}

#[test]
fn rounds_are_reported_with_their_median() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(dir.path(), &["--rounds", "3", "--threads", "1"]));
    let rounds: Vec<f64> = floats(&v["grain_steps_per_s_rounds"]);
    assert_eq!(v["rounds"], 3);
    assert_eq!(rounds.len(), 3);
    assert!(rounds.iter().all(|&r| r > 0.0), "{rounds:?}");
    let mut sorted = rounds.clone();
    sorted.sort_by(f64::total_cmp);
    assert_eq!(v["grain_steps_per_s"].as_f64().unwrap(), sorted[1]);
    assert_eq!(v["grains"], 600);
    assert_eq!(v["threads"], 1);
    assert!(v["contacts"].as_u64().unwrap() > 0);
    assert!(v.get("lammps").is_none());
    // the median of the round's 100-step blocks: 40 steps are one block, timed
    // inside the round's own timing, so its rate is the round's or above (the
    // round also times the block's bookkeeping)
    let block = v["grain_steps_per_s_block_median"].as_f64().unwrap();
    assert!(block >= sorted[1], "{block} vs {}", sorted[1]);
    // CPU time of the timed steps (Linux: schedstat, which lags by up to one
    // scheduler tick per thread, a few ms): not negative, at most the wall time
    // of the process's few threads plus that lag, and the rate it gives is
    // grains × steps / cpu_s of the median round
    let (cpu, wall) = (v["cpu_s"].as_f64().unwrap(), v["wall_s"].as_f64().unwrap());
    assert!(
        cpu >= 0.0 && cpu <= 4.0 * wall + 0.05,
        "cpu {cpu} s, wall {wall} s"
    );
    let got = v["grain_steps_per_cpu_s"].as_f64().unwrap();
    if cpu > 0.0 {
        let rate = 600.0 * v["steps"].as_f64().unwrap() / cpu;
        assert!((got - rate).abs() <= 1e-9 * rate, "{got} against {rate}");
    } else {
        assert_eq!(got, 0.0);
    }
}

#[test]
fn lammps_is_timed_on_the_same_pile_in_the_same_rounds() {
    if !common::have_lammps() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(dir.path(), &["--rounds", "2", "--lammps"]));
    let l = &v["lammps"];
    let ours: Vec<f64> = floats(&v["grain_steps_per_s_rounds"]);
    let theirs: Vec<f64> = floats(&l["grain_steps_per_s_rounds"]);
    assert_eq!(theirs.len(), 2);
    assert!(theirs.iter().all(|&r| r > 0.0), "{theirs:?}");
    assert_eq!(l["processes"], 1);
    // the ratio is the median (upper of two) of the per-round ratios; within 1e-12
    // because serde_json's default float parsing may be an ulp off the printed value
    let mut ratios: Vec<f64> = ours.iter().zip(&theirs).map(|(a, b)| a / b).collect();
    ratios.sort_by(f64::total_cmp);
    let got = l["ratio"].as_f64().unwrap();
    assert!(
        (got - ratios[1]).abs() <= 1e-12 * ratios[1],
        "ratio {got} against the median of {ratios:?}"
    );
}

#[test]
fn lammps_on_a_tiled_pile_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["bench", "--grains", "20000", "--lammps", "--cache"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--grains must be at most 12000"), "{err}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no pile built"
    );
}

#[test]
fn a_missing_lammps_binary_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let o = bench(
        dir.path(),
        &["--lammps", "--lammps-cmd", "/nonexistent/lmp"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot run `/nonexistent/lmp`"), "{err}");
}

/// `--bidisperse` benches a pile of the cell's mixture (its own cached pile, recorded in the
/// JSON line), and `--cell` the sheared cell of the same grains: both run, and the
/// bidisperse pile's grains are two sizes in the ratio 1.4.
#[test]
fn a_bidisperse_pile_and_a_sheared_cell_are_benched() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(dir.path(), &["--bidisperse", "--threads", "1"]));
    assert_eq!(v["bidisperse"], true);
    assert!(v["contacts"].as_u64().unwrap() > 0);
    assert!(v.get("cell_shear_rate").is_none());
    let mono = json(&bench(dir.path(), &["--threads", "1"]));
    assert!(mono.get("bidisperse").is_none());
    let piles: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    assert_eq!(piles.len(), 2, "its own cached pile: {piles:?}");
    let radii: std::collections::BTreeSet<u64> = piles
        .iter()
        .flat_map(|p| {
            let (_, rows) = common::read_csv(&p.join("grains.csv"));
            rows.into_iter().map(|r| (r[6] * 1e9).round() as u64)
        })
        .collect();
    assert_eq!(
        radii.into_iter().collect::<Vec<_>>(),
        vec![1_250_000, 1_750_000],
        "the mono pile's 1.25 mm and the mixture's 1.25 and 1.75 mm"
    );
    let c = json(&bench(dir.path(), &["--cell", "--threads", "1"]));
    assert_eq!(c["cell_shear_rate"].as_f64().unwrap(), 2.0);
    assert!(c["contacts"].as_u64().unwrap() > 0);
}

/// `--cell --against-pile` times the sheared cell and the pile of its mixture in one
/// process: "against" names the pile, and the ratio is the cell's cost per contact over
/// the pile's; without `--cell`, or with `--against`, it exits 2 naming the flag.
#[test]
fn the_cell_is_timed_against_the_pile_of_its_mixture() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(
        dir.path(),
        &[
            "--cell",
            "--against-pile",
            "--threads",
            "1",
            "--rounds",
            "2",
        ],
    ));
    assert_eq!(v["cell_shear_rate"].as_f64().unwrap(), 2.0);
    let a = &v["against"];
    assert_eq!(a["bidisperse"], true);
    assert_eq!(a["law"], v["law"]);
    let (cell, pile) = (
        v["ns_per_contact"].as_f64().unwrap(),
        a["ns_per_contact"].as_f64().unwrap(),
    );
    assert!(cell > 0.0 && pile > 0.0);
    assert!((a["ratio"].as_f64().unwrap() - cell / pile).abs() < 1e-9 * cell / pile);
    assert_eq!(floats(&a["ratio_block_median_rounds"]).len(), 2);
    for extra in [
        &["--against-pile"][..],
        &["--cell", "--against-pile", "--against", "no-slip"][..],
    ] {
        let o = bench(dir.path(), extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--against-pile"), "{err}");
    }
}

/// `--silo` times a refilled silo of the pile's grains, discharging through a 10 d outlet,
/// against the static pile in one process: the line names the outlet, "against" carries
/// the pile's throughput and the ratio of the two; with `--cell` it exits 2 naming both.
#[test]
fn a_discharging_silo_is_timed_against_the_static_pile() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&bench(dir.path(), &["--silo", "--threads", "1"]));
    assert_eq!(v["silo_outlet_d"].as_f64(), Some(10.0));
    let a = &v["against"];
    let (silo, pile) = (
        v["grain_steps_per_s_block_median"].as_f64().unwrap(),
        a["grain_steps_per_s_block_median"].as_f64().unwrap(),
    );
    assert!(silo > 0.0 && pile > 0.0);
    assert!((a["throughput_ratio"].as_f64().unwrap() - silo / pile).abs() < 1e-9 * silo / pile);
    assert_eq!(
        v["grains"].as_u64(),
        Some(600),
        "the refilled silo keeps its grains"
    );
    let o = bench(dir.path(), &["--silo", "--cell"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--silo") && err.contains("--cell"), "{err}");
}
