//! The bi-periodic cell end to end: a pressure-servoed bidisperse cell gives the same
//! bits on 1 and 2 threads and after a SIGKILL and resume (cell.csv included), holds
//! its target pressure, records a stress that a virial recount from contacts.csv and
//! grains.csv reproduces, and `analyze` reads it as a cell (φ of the whole cell, pairs
//! across the y seam counted); a compressed and sheared cell (Lees–Edwards) does the
//! same mid-shear, its recount taking the shifted images.

use crate::common;

use common::{read_csv, run_json, run_ok, same_outputs, write_config};

const CELL: &str = r#"
[grains]
count = 240
distribution = "bidisperse"
size_ratio = 1.4
large_fraction = 0.5
seed = 3

[deposit]
protocol = "gas"

[domain]
periodic_y = true
width = 0.064
height = 0.064

[cell]
pressure = 2.0

[material]
friction = 0.3

[time]
max_time = 2.0

[output]
checkpoint_every = 0.05
"#;

/// Σ F ⊗ l over contacts.csv (l the minimum-image branch vector from grains.csv, the
/// image above displaced by `shift`) plus Σ m u ⊗ v with u = v_x − γ̇ (y − H/2), over
/// W H: [sxx, syy, sxy], and how many contacts cross the y seam.
fn recount(dir: &std::path::Path, w: f64, h: f64, shift: f64, gamma: f64) -> ([f64; 3], usize) {
    let (gh, grains) = read_csv(&dir.join("grains.csv"));
    let g = |name: &str| gh.iter().position(|c| c == name).unwrap();
    let (gx, gy, gvx, gvy, gm) = (g("x"), g("y"), g("vx"), g("vy"), g("mass"));
    let (ch, contacts) = read_csv(&dir.join("contacts.csv"));
    let c = |name: &str| ch.iter().position(|x| x == name).unwrap();
    let (ci, cj, cfn, cft, cnx, cny) = (c("i"), c("j"), c("fn"), c("ft"), c("nx"), c("ny"));
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    let mut seam = 0;
    for row in &contacts {
        let (i, j) = (row[ci] as usize, row[cj] as usize);
        let raw = grains[j][gy] - grains[i][gy];
        let k = -(raw / h).round();
        let ly = raw + k * h;
        let dx = grains[j][gx] - grains[i][gx] + k * shift;
        let lx = dx - w * (dx / w).round();
        seam += (k != 0.0) as usize;
        let (nx, ny) = (row[cnx], row[cny]);
        let fx = row[cfn] * nx - row[cft] * ny;
        let fy = row[cfn] * ny + row[cft] * nx;
        xx += fx * lx;
        yy += fy * ly;
        xy += fx * ly;
    }
    for gr in &grains {
        let u = gr[gvx] - gamma * (gr[gy] - 0.5 * h);
        xx += gr[gm] * u * u;
        yy += gr[gm] * gr[gvy] * gr[gvy];
        xy += gr[gm] * u * gr[gvy];
    }
    let a = w * h;
    ([xx / a, yy / a, xy / a], seam)
}

/// Runs `toml` on 1 and 2 threads and once killed mid-way then resumed, in `dir`, and
/// asserts the same grains.csv, contacts.csv and cell.csv from all three; returns the
/// one-thread run.
fn same_bits_on_threads_and_after_a_kill(dir: &std::path::Path, toml: &str) -> std::path::PathBuf {
    let cfg = write_config(dir, "cell.toml", toml);
    let (a, b, k) = (dir.join("a"), dir.join("b"), dir.join("k"));
    run_ok(&cfg, &a, &["--threads", "1"]);
    run_ok(&cfg, &b, &["--threads", "2"]);
    same_outputs(&a, &b);
    let cell_csv = |d: &std::path::Path| std::fs::read(d.join("cell.csv")).unwrap();
    assert_eq!(cell_csv(&a), cell_csv(&b), "cell.csv on 1 and 2 threads");
    common::kill_midway(&cfg, &k, &a);
    run_ok(&cfg, &k, &["--resume"]);
    same_outputs(&a, &k);
    assert_eq!(
        cell_csv(&a),
        cell_csv(&k),
        "cell.csv after a kill and resume"
    );
    a
}

#[test]
fn a_servoed_cell_same_bits_on_threads_and_after_a_kill_with_its_stress_recounted() {
    let dir = tempfile::tempdir().unwrap();
    let a = same_bits_on_threads_and_after_a_kill(dir.path(), CELL);

    // the servo held the target: the last rows within 1 %
    let rec = run_json(&a);
    assert_eq!(
        rec["stop_reason"], "static",
        "static at g = 0 on the p d² scale"
    );
    let cell = &rec["cell"];
    let (w, h) = (
        cell["width"].as_f64().unwrap(),
        cell["height"].as_f64().unwrap(),
    );
    assert!(w < 0.064 && h < 0.064, "the cell was compressed: {w} × {h}");
    let p = cell["pressure"].as_f64().unwrap();
    assert!((p / 2.0 - 1.0).abs() < 0.01, "final mean stress {p} N/m");
    let (head, rows) = read_csv(&a.join("cell.csv"));
    assert_eq!(head.join(","), "t,width,height,shift,phi,sxx,syy,sxy,z,ke");
    let last = rows.last().unwrap();
    assert_eq!(last[1], w);
    assert_eq!(last[2], h);

    // the virial recount from the written pile
    let (want, seam) = recount(&a, w, h, 0.0, 0.0);
    assert!(seam > 0, "some contacts cross the y seam");
    for (name, got, want) in [
        ("sxx", last[5], want[0]),
        ("syy", last[6], want[1]),
        ("sxy", last[7], want[2]),
    ] {
        assert!(
            (got - want).abs() <= 1e-9 * p,
            "{name}: cell.csv {got} against the recount {want}"
        );
    }
    let contacts = read_csv(&a.join("contacts.csv")).1;

    // analyze reads the cell: φ of the whole cell, every contact found by gap
    let an = common::analyze(&a, &dir.path().join("an"), &[]);
    let phi = an["packing"]["packing_fraction"].as_f64().unwrap();
    assert!(
        (phi - last[4]).abs() < 1e-12,
        "φ {phi} against cell.csv {}",
        last[4]
    );
    let by_gap = &an["coordination"]["by_gap"]["levels"][0];
    assert_eq!(
        by_gap["n_pairs"].as_u64().unwrap() as usize,
        contacts.len(),
        "pairs touching by gap (across both seams) are the listed contacts"
    );
}

const SHEARED: &str = r#"
[grains]
count = 240
distribution = "bidisperse"
size_ratio = 1.4
large_fraction = 0.5
seed = 3

[deposit]
protocol = "gas"

[domain]
periodic_y = true
width = 0.064
height = 0.064

[cell]
strain_rate = -0.41
shear_rate = 2.0

[material]
friction = 0.4

[time]
max_time = 0.8
stop = "max_time"

[output]
checkpoint_every = 0.05
"#;

#[test]
fn a_sheared_cell_same_bits_on_threads_and_after_a_kill_mid_shear_with_its_stress_recounted() {
    let dir = tempfile::tempdir().unwrap();
    let a = same_bits_on_threads_and_after_a_kill(dir.path(), SHEARED);

    let rec = run_json(&a);
    let cell = &rec["cell"];
    let (w, h, shift) = (
        cell["width"].as_f64().unwrap(),
        cell["height"].as_f64().unwrap(),
        cell["shift"].as_f64().unwrap(),
    );
    // the shift integrates dδ/dt = γ̇ H + ε̇ δ (the image advances at γ̇ H, and the remap
    // scales δ with the cell), wrapped into [0, W): the rows of cell.csv step by it
    let (_, rows) = read_csv(&a.join("cell.csv"));
    assert!(shift > 0.0 && shift < w);
    let moved: f64 = rows
        .windows(2)
        .map(|r| {
            let d = r[1][3] - r[0][3];
            d - r[1][1] * (d / r[1][1]).floor()
        })
        .sum();
    let expected: f64 = rows
        .windows(2)
        .map(|r| {
            let dt = r[1][0] - r[0][0];
            let d = r[1][3] - r[0][3];
            // δ midway, unwrapped across the seam
            let mid = r[0][3] + 0.5 * (d - r[1][1] * (d / r[1][1]).floor());
            (2.0 * 0.5 * (r[0][2] + r[1][2]) - 0.41 * mid) * dt
        })
        .sum();
    assert!(
        (moved / expected - 1.0).abs() < 1e-3,
        "the shift travelled {moved} m, γ̇ ∫ H dt = {expected} m"
    );
    let sxy = cell["sxy"].as_f64().unwrap();
    let syy = cell["syy"].as_f64().unwrap();
    assert!(
        sxy < 0.0 && syy > 0.0,
        "a sheared, compressed cell: sxy {sxy}, syy {syy}"
    );

    let (want, seam) = recount(&a, w, h, shift, 2.0);
    assert!(seam > 0, "some contacts cross the sheared seam");
    let last = rows.last().unwrap();
    for (name, got, want) in [
        ("sxx", last[5], want[0]),
        ("syy", last[6], want[1]),
        ("sxy", last[7], want[2]),
    ] {
        assert!(
            (got - want).abs() <= 1e-9 * syy,
            "{name}: cell.csv {got} against the recount {want}"
        );
    }
    // analyze takes the shifted images: every listed contact is found by its gap
    let an = common::analyze(&a, &dir.path().join("an"), &[]);
    let contacts = read_csv(&a.join("contacts.csv")).1;
    assert_eq!(
        an["coordination"]["by_gap"]["levels"][0]["n_pairs"]
            .as_u64()
            .unwrap() as usize,
        contacts.len()
    );
}

/// `evolve` refuses a bi-periodic cell's frames with exit 2 naming the key (the store has
/// no per-frame cell size or shift yet), rather than reading them as a pile's.
#[test]
fn evolve_refuses_a_cell_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let text = SHEARED
        .replace("max_time = 0.8", "max_time = 0.01")
        .replace("[output]", "[output]\nframes_every = 0.005");
    let cfg = write_config(dir.path(), "frames.toml", &text);
    let run = dir.path().join("run");
    run_ok(&cfg, &run, &[]);
    let out = dir.path().join("evolve");
    let o = common::bin()
        .args([
            "evolve",
            run.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("config.domain.periodic_y"), "{err}");
}
