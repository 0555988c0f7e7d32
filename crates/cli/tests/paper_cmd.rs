//! `forcechain paper` end to end at reduced size (issue 5): an interrupted
//! sweep resumes without recomputing finished piles, the numbers make physical
//! sense, and the report loads in headless Chromium with every figure present.

mod common;

use common::bin;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const GRAINS: &str = "1500";

fn chromium() -> PathBuf {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        for dir in ["/usr/bin", "/usr/local/bin", "/snap/bin"] {
            let p = Path::new(dir).join(c);
            if p.exists() {
                return p;
            }
        }
    }
    panic!("no Chromium found: install it (Debian: apt-get install chromium), as README.md's set-up says");
}

/// Loads `page` in headless Chromium and returns the `data-images` attribute the
/// report's script sets on load: "loaded/total".
fn images_loaded(page: &Path, profile: &Path) -> String {
    let out = std::process::Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let key = "data-images=\"";
    let start = dom.find(key).unwrap_or_else(|| {
        panic!(
            "the page did not run its load check:\n{}",
            &dom[..dom.len().min(400)]
        )
    }) + key.len();
    dom[start..start + dom[start..].find('"').unwrap()].to_string()
}

fn mtime(p: &Path) -> std::time::SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

#[test]
fn paper_sweep_resumes_makes_sense_and_renders() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let args = [
        "paper",
        "--grains",
        GRAINS,
        "--friction",
        "0,0.75",
        // one pile at a time and a checkpoint every 0.2 s, so that the kill below
        // lands while μ = 0.75 is settling, however fast the machine
        "--jobs",
        "1",
        "--checkpoint-every",
        "0.2",
        "--quiet",
        "-o",
    ];
    let runs = out.join("runs/mindlin-deresiewicz");
    let mu0 = runs.join("mu0.000-seed1");
    let mu75 = runs.join("mu0.750-seed1");

    // 1. Interrupt the sweep once μ = 0 is finished and μ = 0.75 has a checkpoint.
    let mut child = bin().args(args).arg(&out).spawn().unwrap();
    let t0 = Instant::now();
    while !(mu0.join("analysis/analysis.json").exists() && mu75.join("checkpoint.bin").exists()) {
        assert!(
            t0.elapsed() < Duration::from_secs(600),
            "the sweep made no progress"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be interrupted"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !mu75.join("run.json").exists(),
        "μ = 0.75 finished before the kill: the test did not interrupt anything"
    );
    let finished = mtime(&mu0.join("run.json"));

    // 2. The same command again finishes the sweep without recomputing μ = 0.
    let o = bin().args(args).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        mtime(&mu0.join("run.json")),
        finished,
        "μ = 0 was recomputed"
    );
    // and a third time does nothing but rewrite the summary and the report
    let t = Instant::now();
    let o = bin().args(args).arg(&out).output().unwrap();
    assert!(o.status.success());
    assert!(
        t.elapsed() < Duration::from_secs(30),
        "a finished sweep took {:?}",
        t.elapsed()
    );

    // --reanalyze recomputes the analyses and nothing else
    let (run_before, an_before) = (
        mtime(&mu0.join("run.json")),
        mtime(&mu0.join("analysis/analysis.json")),
    );
    let o = bin()
        .args(args)
        .arg(&out)
        .arg("--reanalyze")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(mtime(&mu0.join("run.json")), run_before);
    assert!(mtime(&mu0.join("analysis/analysis.json")) > an_before);

    // 3. summary.json / summary.csv and physical sense.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let r = s["runs"].as_array().unwrap();
    assert_eq!(r.len(), 2);
    assert!(s["settings"]["grains"] == 1500 && s["version"].is_string());
    for e in r {
        assert_eq!(
            e["run"]["static_reached"], true,
            "μ = {} did not reach static",
            e["mu"]
        );
    }
    let (a0, a75) = (&r[0]["analysis"], &r[1]["analysis"]);
    assert_eq!(r[0]["mu"], 0.0);
    let phi = |a: &serde_json::Value| a["packing_fraction"].as_f64().unwrap();
    let z = |a: &serde_json::Value| a["coordination"]["mean"].as_f64().unwrap();
    for (mu, a) in [(0.0, a0), (0.75, a75)] {
        eprintln!(
            "mu = {mu}: packing fraction {:.4}, mean coordination {:.3}, P(f) peak {:.3}, k {:.3}, alpha {:.3}, beta {:.3}",
            phi(a),
            z(a),
            a["pf"]["peak_f"].as_f64().unwrap_or(f64::NAN),
            a["pf"]["fit_least_squares"]["k"].as_f64().unwrap_or(f64::NAN),
            a["pf"]["fit_least_squares"]["alpha"].as_f64().unwrap_or(f64::NAN),
            a["pf"]["fit_least_squares"]["beta"].as_f64().unwrap_or(f64::NAN),
        );
    }
    assert!(
        phi(a0) > phi(a75),
        "packing fraction must fall with μ: {} → {}",
        phi(a0),
        phi(a75)
    );
    assert!(
        z(a0) > z(a75),
        "mean coordination must fall with μ: {} → {}",
        z(a0),
        z(a75)
    );
    // P(f)'s peak in [0.5, 1.5] holds for the frictionless pile; for μ = 0.75 it
    // does not (see the report's notes), so it is not asserted there.
    let peak0 = a0["pf"]["peak_f"].as_f64().unwrap();
    assert!((0.5..=1.5).contains(&peak0), "μ = 0: P(f) peak at {peak0}");
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.starts_with("mu,seed,static_reached,steps"));

    // 4. The report loads with every figure present, and the check can fail.
    let page = out.join("report/index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let n = html.matches("<img ").count();
    assert!(
        n >= 4,
        "the report has {n} images, expected the Fig. 4 panels for both μ"
    );
    let profile = tmp.path().join("chromium-profile");
    assert_eq!(images_loaded(&page, &profile), format!("{n}/{n}"));
    let broken = tmp.path().join("broken.html");
    std::fs::write(
        &broken,
        html.replacen(
            "src=\"data:image/png;base64,",
            "src=\"data:image/png;base64,AAAA",
            1,
        ),
    )
    .unwrap();
    assert_eq!(images_loaded(&broken, &profile), format!("{}/{n}", n - 1));
}
