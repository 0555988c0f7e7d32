//! `forcechain paper` end to end at reduced size (issues 5 and 13): an interrupted
//! sweep resumes without recomputing finished piles; two seeds per μ give
//! ensembles whose means show the paper's trends under the force-weighted
//! reading; the report has sd, verdict columns and error bars, and loads in
//! headless Chromium with every figure present.

use crate::common;

use common::{bin, chromium};
use std::path::Path;
use std::time::{Duration, Instant};

const GRAINS: &str = "1500";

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
    // the report's checks in a browser need Chromium, Node.js and playwright-core: without
    // them the sweep's checks run and the browser's are SKIPPED (a failure with `CI` set)
    let browser = common::have_browser();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let args = [
        "paper",
        "--grains",
        GRAINS,
        "--friction",
        "0,0.75",
        "--seeds",
        "2",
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

    // 3. summary.json / summary.csv and physical sense, on the means over two seeds.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let r = s["runs"].as_array().unwrap();
    assert_eq!(r.len(), 4);
    assert!(s["settings"]["grains"] == 1500 && s["version"].is_string());
    for e in r {
        assert_eq!(
            e["run"]["static_reached"], true,
            "μ = {} seed {} did not reach static",
            e["mu"], e["seed"]
        );
    }
    let ens = s["ensembles"].as_array().unwrap();
    assert_eq!(ens.len(), 2);
    let (e0, e75) = (&ens[0], &ens[1]);
    assert_eq!(
        (e0["mu"].as_f64(), e75["mu"].as_f64()),
        (Some(0.0), Some(0.75))
    );
    let mean = |e: &serde_json::Value, k: &str| {
        e["mean"][k]
            .as_f64()
            .unwrap_or_else(|| panic!("ensemble μ = {} has no mean of {k}", e["mu"]))
    };
    for e in ens {
        assert_eq!(e["n_seeds"], 2);
        // two different piles: every sd is a number (sample sd of two values)
        assert!(e["sd"]["packing_fraction"]
            .as_f64()
            .is_some_and(|v| v > 0.0));
        let keys = [
            "packing_fraction",
            "coordination_mean",
            "pf_peak_f",
            "pf_weighted_peak_f",
            "pf_weighted_k",
            "pf_weighted_alpha",
            "pf_weighted_beta",
            "theta_branch_fixed_drop_deg",
        ];
        let line: Vec<String> = keys
            .iter()
            .map(|k| {
                format!(
                    "{k} {:.3} ± {:.3}",
                    mean(e, k),
                    e["sd"][k].as_f64().unwrap_or(f64::NAN)
                )
            })
            .collect();
        eprintln!("mu = {}: {}", e["mu"], line.join(", "));
    }
    let (phi0, phi75) = (mean(e0, "packing_fraction"), mean(e75, "packing_fraction"));
    assert!(
        phi0 > phi75,
        "packing fraction must fall with μ: {phi0} → {phi75}"
    );
    let (z0, z75) = (
        mean(e0, "coordination_mean"),
        mean(e75, "coordination_mean"),
    );
    assert!(z0 > z75, "mean coordination must fall with μ: {z0} → {z75}");
    // the number density's peak in [0.5, 1.5] holds for the frictionless pile only
    let peak0 = mean(e0, "pf_peak_f");
    assert!((0.5..=1.5).contains(&peak0), "μ = 0: P(f) peak at {peak0}");
    // the force-weighted reading (issue 13): peak near 1 and α > 0 at every μ, and
    // α, β fall from μ = 0 to μ = 0.75 as the paper's (1.590 → 0.861, 1.498 → 0.794)
    for e in ens {
        let (peak, alpha) = (mean(e, "pf_weighted_peak_f"), mean(e, "pf_weighted_alpha"));
        assert!(
            (0.8..=1.4).contains(&peak),
            "μ = {}: force-weighted peak at {peak}",
            e["mu"]
        );
        assert!(alpha > 0.0, "μ = {}: force-weighted α = {alpha}", e["mu"]);
    }
    for p in ["pf_weighted_alpha", "pf_weighted_beta"] {
        let (a, b) = (mean(e0, p), mean(e75, p));
        assert!(a > b, "{p} must fall with μ (the paper's trend): {a} → {b}");
    }
    // θ_fit(0) − θ_fit(8) of the fixed-intercept branch fit: the paper's 45° − 26° = 19°, ± 8°
    let drop = mean(e75, "theta_branch_fixed_drop_deg");
    assert!(
        (drop - 19.0).abs() <= 8.0,
        "μ = 0.75: θ drop {drop}° (paper 19°)"
    );
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "one row per pile");
    assert!(csv.starts_with("mu,seed,static_reached,steps"));
    assert!(csv.lines().next().unwrap().contains(",pf_weighted_alpha,"));

    // 4. The report loads with every figure present, and the check can fail.
    let page = out.join("report/index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(
        html.contains("<div id=\"headline\"><p><b>The paper's 16 numbers compared</b>"),
        "the report opens with its counts"
    );
    assert_eq!(
        html.matches("<li class=\"family\">").count(),
        5,
        "one line per reading family"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let head = &s["headline"];
    assert_eq!(head["families"].as_array().map(Vec::len), Some(5), "{head}");
    assert!(head["best_family"].is_string(), "{head}");
    assert!(
        head["any_reading"]["readings_tried"].as_u64() > Some(16),
        "{head}"
    );
    let table = &html[html
        .find("<table id=\"comparison\">")
        .expect("comparison table")..];
    let table = &table[..table.find("</table>").unwrap()];
    assert!(table.contains("<th>sd</th>") && table.contains("<th>verdict</th>"));
    assert!(table.contains("<th>reading</th>"));
    let verdicts = table.matches(">agrees (").count() + table.matches(">differs (").count();
    assert!(verdicts >= 16, "{verdicts} verdicts in the table");
    // sd cells are filled with two seeds: a row "…<td>mean</td><td>sd</td><td>2</td>"
    assert!(
        table.contains("</td><td>2</td><td>"),
        "no row with two seeds"
    );
    let bars = html.matches("class=\"errbar\"").count();
    assert!(bars >= 4, "{bars} error bars drawn in the trends");
    let n = html.matches("<img ").count();
    assert!(
        n >= 4,
        "the report has {n} images, expected the Fig. 4 panels for both μ"
    );
    if !browser {
        return;
    }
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

    // 5. As a reader sees it at 1280 and 1920 px: no two figures overlap, none is wider
    // than the page, legends inside their plots, every image loaded, map text legible.
    let (ok, said) = layout(&page);
    assert!(ok, "the report's layout check failed:\n{said}");
    // and the check fails on a page whose plots are wider than their cells
    let wide = tmp.path().join("wide.html");
    std::fs::write(
        &wide,
        html.replace(
            "figure svg{display:block;width:100%;height:auto}",
            "figure svg{width:720px}",
        )
        .replace("figure{margin:0;min-width:0}", "figure{margin:0}"),
    )
    .unwrap();
    let (ok, said) = layout(&wide);
    assert!(!ok && said.contains("overlap"), "{said}");
}

/// Runs tests/browser/layout.mjs (Playwright on the system Chromium) on `page` at 1280
/// and 1920 px: whether every check passed, and what it printed.
fn layout(page: &Path) -> (bool, String) {
    common::browser_check(
        "layout.mjs",
        &[page.as_os_str(), "1280".as_ref(), "1920".as_ref()],
    )
}
