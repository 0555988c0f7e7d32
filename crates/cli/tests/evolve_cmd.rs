//! `forcechain evolve`: a settling pile with a frames store, its network's changes read
//! back consistently (what is made minus what is lost is the change in contacts, the
//! censored spells are the last frame's contacts), a store torn by a kill read to its last
//! whole frame, and a run without a store refused with exit 2.

use crate::common;

use common::{bin, read_csv, run_ok, write_config};
use std::path::Path;

/// Runs tests/browser/player.mjs on `page` with `frames` frames: whether it passed, what it said.
fn player(page: &Path, frames: usize) -> (bool, String) {
    let n = frames.to_string();
    common::browser_check("player.mjs", &[page.as_os_str(), n.as_ref()])
}

#[test]
fn evolve_follows_a_settling_pile_and_reads_a_torn_store() {
    // the frame player's check needs Chromium, Node.js and playwright-core: without them
    // the rest runs and the player's part is SKIPPED (a failure with `CI` set)
    let browser = common::have_browser();
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "pile.toml",
        "[grains]\ncount = 120\nseed = 3\n[domain]\nwidth = 0.03\n\
         [time]\nmax_time = 0.2\nstop = \"max_time\"\n[output]\nframes_every = 0.01\n",
    );
    let run = dir.path().join("run");
    run_ok(&cfg, &run, &[]);
    let out = dir.path().join("ev");
    let o = bin()
        .args(["evolve", run.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("contacts made"));
    let e: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evolve.json")).unwrap()).unwrap();
    let n = e["n_frames"].as_u64().unwrap() as usize;
    assert_eq!(n, 21);
    let frames = e["frames"].as_array().unwrap();
    let intervals = e["intervals"].as_array().unwrap();
    assert_eq!((frames.len(), intervals.len()), (n, n - 1));
    let num = |v: &serde_json::Value, k: &str| v[k].as_i64().unwrap();
    let made: i64 = intervals.iter().map(|i| num(i, "made")).sum();
    let lost: i64 = intervals.iter().map(|i| num(i, "lost")).sum();
    let (first, last) = (num(&frames[0], "contacts"), num(&frames[n - 1], "contacts"));
    assert_eq!(made - lost, last - first);
    assert!(
        made > 0 && lost > 0,
        "a settling pile makes and loses contacts"
    );
    // the last frame is the run's end: its contacts are contacts.csv's, and every one of
    // them is a censored spell
    let (_, rows) = read_csv(&run.join("contacts.csv"));
    assert_eq!(last as usize, rows.len());
    assert_eq!(e["contact_lifetimes"]["censored"].as_i64().unwrap(), last);
    // the figures, each a PNG and an SVG; no drivers, so no drivers' figure
    for name in ["evolve_frames", "evolve_intervals", "evolve_lifetimes"] {
        let png = std::fs::read(out.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{name}.png");
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("<path"), "{name}.svg");
    }
    assert!(!out.join("evolve_drivers.png").exists());
    // the frame player, used in a real browser: drawn, dragged to the end, played
    if browser {
        let (ok, said) = player(&out.join("player.html"), n);
        assert!(ok, "{said}");
        // and the check fails on a player whose slider does nothing
        let page = std::fs::read_to_string(out.join("player.html")).unwrap();
        let broken = out.join("broken.html");
        std::fs::write(
            &broken,
            page.replace(
                "slider.addEventListener(\"input\"",
                "slider.addEventListener(\"none\"",
            ),
        )
        .unwrap();
        let (ok, said) = player(&broken, n);
        assert!(!ok && said.contains("last frame is labelled"), "{said}");
    }
    let (h, spells) = read_csv(&out.join("spells.csv"));
    assert_eq!(h[0], "kind");
    assert_eq!(
        spells.len() as i64,
        e["contact_lifetimes"]["count"].as_i64().unwrap()
            + e["strong_lifetimes"]["count"].as_i64().unwrap()
    );
    // a kill while the next frame was written: a torn index line and a temporary file
    let index = run.join("frames/index.csv");
    let mut text = std::fs::read_to_string(&index).unwrap();
    text.push_str("21,99999,0.3,120,");
    std::fs::write(&index, text).unwrap();
    std::fs::write(run.join("frames/step_000000099999.npz.tmp"), b"PK partial").unwrap();
    let o = bin()
        .args([
            "evolve",
            run.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let e2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evolve.json")).unwrap()).unwrap();
    assert_eq!(e2["n_frames"].as_u64().unwrap() as usize, n);
    assert_eq!(e2["intervals"], e["intervals"]);
    // no store: exit 2, saying how to get one
    std::fs::remove_dir_all(run.join("frames")).unwrap();
    let o = bin()
        .args(["evolve", run.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("index.csv"), "{err}");
}
