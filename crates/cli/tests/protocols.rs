//! Preparation protocols through the command line (issue 14): a rain deposit
//! with a damped then an undamped phase gives the same bits on 1 and 2 threads
//! and after interruptions in the rain and in each phase; run.json records the
//! phases; the gas deposit and the rough floor's roughness run.

use crate::common;

use common::{bin, run, run_json, run_ok, write_config};
use std::path::{Path, PathBuf};

/// 120 grains raining into a 10 d box (rate 40 grains/s per d of width, from
/// 1 d above the local top), then γ = 0.5 until static, then undamped.
fn rain_config(extra: &str) -> String {
    format!(
        r#"
[grains]
count = 120
seed = 7

[domain]
width = 0.025

[deposit]
protocol = "rain"
drop_height = 1.0
entry_speed = 0.05
rate = 16000.0

[settle]
local_damping = 0.5

[time]
max_time = 20.0
{extra}

[output]
checkpoint_every = 0.02
"#
    )
}

fn same_outputs(a: &Path, b: &Path) {
    common::same_outputs(a, b);
    let (ra, rb) = (run_json(a), run_json(b));
    assert_eq!(ra["steps"], rb["steps"]);
    for (pa, pb) in ra["phases"]
        .as_array()
        .unwrap()
        .iter()
        .zip(rb["phases"].as_array().unwrap())
    {
        assert_eq!(pa["steps"], pb["steps"]);
        assert_eq!(pa["name"], pb["name"]);
    }
}

/// Writes `text` as `name` and runs it on 2 and on 1 thread: the same outputs, static.
/// Returns the configuration and the 2-thread run's directory.
fn static_on_1_and_2_threads(dir: &Path, name: &str, text: &str) -> (PathBuf, PathBuf) {
    let cfg = write_config(dir, name, text);
    let (a, b) = (dir.join("a"), dir.join("b"));
    run_ok(&cfg, &a, &["--threads", "2"]);
    run_ok(&cfg, &b, &["--threads", "1"]);
    same_outputs(&a, &b);
    assert_eq!(run_json(&a)["stop_reason"], "static");
    (cfg, a)
}

/// Runs `cfg` into `out` stopped (checkpoint written, no outputs) after each of `steps` in
/// turn, resuming each time, then resumed to the end on 2 threads.
fn stop_and_resume(cfg: &Path, out: &Path, steps: &[u64]) {
    for (k, n) in steps.iter().enumerate() {
        let resume: &[&str] = if k == 0 { &[] } else { &["--resume"] };
        let n = n.to_string();
        run_ok(cfg, out, &[resume, &["--stop-after-steps", &n]].concat());
        assert!(
            !out.join("grains.csv").exists(),
            "outputs written at a stop"
        );
    }
    run_ok(cfg, out, &["--resume", "--threads", "2"]);
}

#[test]
fn rain_then_damped_then_undamped_same_bits_on_threads_and_after_interruptions() {
    let dir = tempfile::tempdir().unwrap();
    let (cfg, a) = static_on_1_and_2_threads(dir.path(), "rain.toml", &rain_config(""));
    let r = run_json(&a);
    assert_eq!(r["grains"], 120);
    let phases = r["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 2);
    assert_eq!(phases[0]["name"], "damped");
    assert_eq!(phases[0]["local_damping"], 0.5);
    assert_eq!(phases[1]["name"], "undamped");
    assert!(phases.iter().all(|p| p["static_reached"] == true));
    let (rain_end, damped) = (
        r["rain_complete_step"].as_u64().unwrap(),
        phases[0]["steps"].as_u64().unwrap(),
    );
    let total = r["steps"].as_u64().unwrap();
    assert_eq!(damped + phases[1]["steps"].as_u64().unwrap(), total);
    assert!(
        rain_end > 1000 && rain_end < damped,
        "rain ends inside the damped phase"
    );
    assert_eq!(r["config"]["deposit"]["protocol"], "rain");
    assert_eq!(r["config"]["settle"]["local_damping"], 0.5);

    // stopped (checkpoint written) in the middle of the rain, after it inside the
    // damped phase, and in the undamped phase; each time resumed
    let c = dir.path().join("c");
    let mid_rain = rain_end / 2 + 37;
    let mid_damped = (rain_end + damped) / 2 - mid_rain;
    let mid_undamped = damped + (total - damped) / 2 - mid_rain - mid_damped;
    stop_and_resume(&cfg, &c, &[mid_rain, mid_damped, mid_undamped]);
    same_outputs(&a, &c);

    // SIGKILL mid-way, after a checkpoint, then resume
    let k = dir.path().join("k");
    common::kill_midway(&cfg, &k, &a);
    let o = run(&cfg, &k, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_outputs(&a, &k);
}

/// The gas deposit on a rough floor of half-size grains runs to static; a
/// configuration naming only today's defaults (lattice, γ = 0) records the same
/// config as one naming nothing.
#[test]
fn gas_on_a_rough_floor_and_defaults_named_explicitly() {
    let dir = tempfile::tempdir().unwrap();
    let gas = write_config(
        dir.path(),
        "gas.toml",
        r#"
[grains]
count = 150
seed = 2
[domain]
width = 0.025
floor = "rough"
[floor]
roughness = 0.5
[deposit]
protocol = "gas"
gas_fraction = 0.3
[time]
max_time = 20.0
"#,
    );
    let out = dir.path().join("gas");
    run_ok(&gas, &out, &[]);
    let r = run_json(&out);
    assert_eq!(r["stop_reason"], "static");
    assert_eq!(r["config"]["deposit"]["gas_fraction"], 0.3);
    assert_eq!(r["config"]["floor"]["roughness"], 0.5);
    // 10 d / 0.5 d = 20 fixed floor grains of diameter d/2 beside the 150
    assert_eq!(r["grains"], 170);
    let (_, grains) = common::read_csv(&out.join("grains.csv"));
    let floor: Vec<_> = grains.iter().filter(|g| g[6] < 1.0e-3).collect();
    assert_eq!(floor.len(), 20);

    let base = "[grains]\ncount = 60\n[domain]\nwidth = 0.025\n[time]\nmax_time = 0.01\n";
    let plain = write_config(dir.path(), "plain.toml", base);
    let named = write_config(
        dir.path(),
        "named.toml",
        &format!("{base}[deposit]\nprotocol = \"lattice\"\n[settle]\nlocal_damping = 0.0\n"),
    );
    let (p, n) = (dir.path().join("p"), dir.path().join("n"));
    run_ok(&plain, &p, &[]);
    run_ok(&named, &n, &[]);
    assert_eq!(run_json(&p)["config"], run_json(&n)["config"]);
    assert!(run_json(&p)["config"].get("deposit").is_none());
    assert!(run_json(&p)["config"].get("settle").is_none());
}

/// `paper --protocol gas --local-damping 0.2` passes both into each pile's
/// configuration (damped after the arrest, the default) and records them in
/// summary.json; a bad name exits 2 naming the flag.
#[test]
fn paper_takes_the_protocol_and_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let o = bin()
        .args(["paper", "--grains", "60", "--friction", "0.5", "--quiet"])
        .args(["--protocol", "gas", "--local-damping", "0.2", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["settings"]["protocol"], "gas");
    assert_eq!(s["settings"]["local_damping"], 0.2);
    let run = &s["runs"][0]["run"];
    assert_eq!(run["config"]["deposit"]["protocol"], "gas");
    assert_eq!(run["config"]["settle"]["local_damping"], 0.2);
    // paper's default: damped only after the arrest (undamped, damped, undamped)
    assert_eq!(run["config"]["settle"]["damping_start"], "arrest");
    assert_eq!(run["phases"].as_array().unwrap().len(), 3);

    let o = bin()
        .args(["paper", "--grains", "60", "--protocol", "snow", "-o"])
        .arg(dir.path().join("bad"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("protocol"));
}

/// `paper` with the protocol's keys: every pile's configuration carries them,
/// summary.json's settings and the report record them, and the same sweep
/// rerun reuses its piles (their configuration is unchanged).
#[test]
fn paper_protocol_keys_reach_each_pile_summary_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let sweep = |extra: &[&str]| {
        let o = bin()
            .args(["paper", "-q", "--grains", "60", "--friction", "0.5"])
            .args([
                "--protocol",
                "rain",
                "--rain-rate",
                "40000",
                "--drop-height",
                "2",
            ])
            .args([
                "--floor",
                "rough",
                "--roughness",
                "1.5",
                "--local-damping",
                "0.2",
                "--damping-start",
                "release",
            ])
            .args(extra)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    sweep(&[]);
    let pile = out.join("runs/mindlin-deresiewicz/mu0.500-seed1");
    let r = run_json(&pile);
    let c = &r["config"];
    assert_eq!(c["deposit"]["protocol"], "rain", "{c}");
    assert_eq!(c["deposit"]["rate"], 40000.0);
    assert_eq!(c["deposit"]["drop_height"], 2.0);
    assert_eq!(c["domain"]["floor"], "rough");
    assert_eq!(c["floor"]["roughness"], 1.5);
    assert_eq!(r["phases"].as_array().map(Vec::len), Some(2), "{r}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let set = &s["settings"];
    assert_eq!(set["protocol"], "rain");
    assert_eq!(set["floor"], "rough");
    assert_eq!(set["rain_rate"], 40000.0);
    assert_eq!(set["local_damping"], 0.2);
    assert_eq!(set["damping_start"], "release");
    assert!(
        c["settle"].get("damping_start").is_none(),
        "release is recorded as absent"
    );
    let html = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    assert!(
        html.contains("rained in one by one"),
        "report names the protocol"
    );
    assert!(html.contains("rough floor (a row of fixed grains of diameter 1.5 d)"));
    assert!(html.contains("Cundall local damping γ = 0.2"));
    let before = std::fs::metadata(pile.join("run.json"))
        .unwrap()
        .modified()
        .unwrap();
    sweep(&[]);
    let after = std::fs::metadata(pile.join("run.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after, "the same sweep reuses its finished pile");
}

/// 200 grains on the jittered lattice (μ = 0.5, a 10 d box), damped with γ = 0.3
/// only once the pile has arrested at 10⁻³ m g d.
fn arrest_config() -> String {
    r#"
[grains]
count = 200
seed = 4

[domain]
width = 0.025

[settle]
local_damping = 0.3
damping_start = "arrest"
arrest_kinetic = 1e-3

[time]
max_time = 20.0

[output]
checkpoint_every = 0.02
"#
    .to_string()
}

/// Damping after the arrest: three phases in run.json (undamped to the arrest, damped
/// to static, undamped to static) whose steps add up to the run's; the same bits on 1
/// and 2 threads and after an interruption inside each phase; the configuration
/// records both keys.
#[test]
fn arrest_then_damped_then_undamped_same_bits_on_threads_and_after_interruptions() {
    let dir = tempfile::tempdir().unwrap();
    let (cfg, a) = static_on_1_and_2_threads(dir.path(), "arrest.toml", &arrest_config());
    let r = run_json(&a);
    let phases = r["phases"].as_array().unwrap();
    let names: Vec<&str> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["undamped", "damped", "undamped"]);
    assert_eq!(phases[0]["arrest_reached"], true);
    assert_eq!(phases[0]["static_reached"], false);
    assert_eq!(phases[0]["local_damping"], 0.0);
    assert_eq!(phases[1]["local_damping"], 0.3);
    assert!(phases[1..].iter().all(|p| p["static_reached"] == true));
    let steps: Vec<u64> = phases
        .iter()
        .map(|p| p["steps"].as_u64().unwrap())
        .collect();
    let total = r["steps"].as_u64().unwrap();
    assert_eq!(steps.iter().sum::<u64>(), total);
    assert!(steps.iter().all(|&s| s > 0), "{steps:?}");
    let s = &r["config"]["settle"];
    assert_eq!(s["damping_start"], "arrest");
    assert_eq!(s["arrest_kinetic"], 1e-3);

    // stopped inside each phase, resumed each time
    let c = dir.path().join("c");
    let first = steps[0] / 2 + 13;
    let second = steps[0] + steps[1] / 2 - first;
    let third = steps[0] + steps[1] + steps[2] / 2 - first - second;
    stop_and_resume(&cfg, &c, &[first, second, third]);
    same_outputs(&a, &c);
}

/// Bad `[settle]` keys exit 2 naming the key; `local_damping = 0` with the arrest keys
/// is the undamped run, recorded as one naming no `[settle]` at all.
#[test]
fn arrest_keys_are_checked_and_vanish_without_damping() {
    let dir = tempfile::tempdir().unwrap();
    let base = "[grains]\ncount = 60\n[domain]\nwidth = 0.02\n[time]\nmax_time = 2.0\n";
    for (settle, key) in [
        (
            "local_damping = 0.2\ndamping_start = \"late\"",
            "settle.damping_start",
        ),
        (
            "local_damping = 0.2\narrest_kinetic = 1e-3",
            "settle.arrest_kinetic",
        ),
        (
            "local_damping = 0.2\ndamping_start = \"release\"\narrest_kinetic = 1e-3",
            "settle.arrest_kinetic",
        ),
        (
            "local_damping = 0.2\ndamping_start = \"arrest\"\narrest_kinetic = 1e-8",
            "settle.arrest_kinetic",
        ),
        (
            "local_damping = 0.2\ndamping_start = \"arrest\"\narrest_kinetic = -1.0",
            "settle.arrest_kinetic",
        ),
    ] {
        let cfg = write_config(
            dir.path(),
            "bad.toml",
            &format!("{base}[settle]\n{settle}\n"),
        );
        let o = run(&cfg, &dir.path().join("bad"), &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{settle}: {err}");
        assert!(
            err.contains(key) && err.contains("bad.toml"),
            "{settle}: {err}"
        );
    }
    let off = write_config(
        dir.path(),
        "off.toml",
        &format!("{base}[settle]\nlocal_damping = 0\ndamping_start = \"arrest\"\narrest_kinetic = 1e-2\n"),
    );
    let none = write_config(dir.path(), "none.toml", base);
    let (p, n) = (dir.path().join("off"), dir.path().join("none"));
    run_ok(&off, &p, &[]);
    run_ok(&none, &n, &[]);
    assert_eq!(run_json(&p)["config"], run_json(&n)["config"]);
    assert!(run_json(&p)["config"].get("settle").is_none());
    common::same_outputs(&p, &n);
}

/// A heap from a point source (`deposit.source_x`, x not periodic, rolling resistance so
/// that the grains stay on the flat floor): static, same bits on 1 and 2 threads, and
/// `analyze`'s `heap`: the floor profile carries the grains' weight (Σ σ Δx = M g to the
/// static residual), the flanks have an angle, and the heap stands on the floor about the
/// source.
#[test]
fn a_heap_from_a_source_carries_its_weight_and_has_an_angle_of_repose() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "heap.toml",
        "[grains]\ncount = 150\nseed = 2\n[material]\nrolling_friction = 0.2\n\
         [contact]\nrolling = \"epsd\"\n[domain]\nwidth = 0.1\nperiodic = false\n\
         [deposit]\nprotocol = \"rain\"\nsource_x = 0.05\nsource_width = 0.005\nrate = 60000.0\n\
         [time]\nmax_time = 10.0\n",
    );
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    common::same_outputs(&a, &b);
    let rec = run_json(&a);
    assert_eq!(rec["stop_reason"], "static");
    let v = common::analyze(&a, &dir.path().join("an"), &["--no-figures"]);
    let h = &v["heap"];
    let fb = h["floor_bin_m"].as_f64().unwrap();
    let carried: f64 = h["floor_profile"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["load_N_per_m"].as_f64().unwrap() * fb)
        .sum();
    let (_, grains) = common::read_csv(&a.join("grains.csv"));
    let weight: f64 = grains.iter().map(|g| g[7] * 9.8).sum();
    assert!(
        (carried - weight).abs() < 1e-3 * weight,
        "the floor carries {carried} N of {weight} N"
    );
    let angle = h["repose_angle_deg"].as_f64().unwrap();
    println!("150-grain heap: angle {angle:.1}°, dip {}", h["dip"]);
    assert!((5.0..45.0).contains(&angle), "{angle}°");
    let far = grains
        .iter()
        .map(|g| (g[1] - 0.05).abs())
        .fold(0.0, f64::max);
    assert!(far < 0.045, "a grain {far} m from the source: rolled off");
}

/// `[grains] distribution = "bidisperse"`: the lattice deposit draws round(f N) large grains of
/// r d and the rest d from the seed, run.json records the distribution, the bits are the
/// same on 1 and 2 threads, and `analyze` takes the mean diameter.
#[test]
fn a_bidisperse_lattice_has_its_sizes_and_its_bits() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "bi.toml",
        "[grains]\ncount = 400\ndistribution = \"bidisperse\"\nsize_ratio = 1.4\n\
         large_fraction = 0.25\n[domain]\nwidth = 0.05\n[time]\nmax_time = 0.1\nstop = \"max_time\"\n",
    );
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    common::same_outputs(&a, &b);
    let rec = run_json(&a);
    let g = &rec["config"]["grains"];
    assert_eq!(g["distribution"], "bidisperse");
    assert_eq!(g["size_ratio"], 1.4);
    assert_eq!(g["large_fraction"], 0.25);
    let (_, grains) = common::read_csv(&a.join("grains.csv"));
    let r = 0.5 * 2.5e-3;
    let large = grains.iter().filter(|g| g[6] == 1.4 * 2.5e-3 * 0.5).count();
    let small = grains.iter().filter(|g| g[6] == r).count();
    assert_eq!((large, small), (100, 300));
    let v = common::analyze(&a, &dir.path().join("an"), &["--no-figures"]);
    let want = (100.0 * 1.4 * 2.5e-3 + 300.0 * 2.5e-3) / 400.0;
    let got = v["mean_diameter_m"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-15, "{got} against {want}");
}
