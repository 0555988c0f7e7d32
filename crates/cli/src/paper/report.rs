//! DIR/report/index.html: one self-contained page (figures embedded as data
//! URIs, plots as inline SVG) with the paper's figures, the trends against μ,
//! our values beside the published ones, and the run metadata.

use super::svgplot::{color, Plot, Series};
use super::{PaperArgs, RunEntry};
use crate::error::CliError;
use base64::Engine as _;
use serde_json::Value;
use std::fmt::Write as _;

/// Values of Sun & Wang (2008) (physics.md §6), at μ = 0 and μ = 0.75.
struct Published {
    name: &'static str,
    key: fn(&Value) -> Option<f64>,
    at0: Option<f64>,
    at075: Option<f64>,
    note: &'static str,
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn published() -> Vec<Published> {
    vec![
        Published {
            name: "packing (area) fraction",
            key: |a| num(&a["packing_fraction"]),
            at0: Some(0.82),
            at075: Some(0.74),
            note: "bulk window 10 d from floor and surface",
        },
        Published {
            name: "coordination, mean",
            key: |a| num(&a["coordination"]["mean"]),
            at0: Some(5.2),
            at075: Some(3.8),
            note: "rattlers included",
        },
        Published {
            name: "coordination, peak",
            key: |a| num(&a["coordination"]["peak"]),
            at0: Some(6.0),
            at075: Some(4.0),
            note: "",
        },
        Published {
            name: "P(f) peak position",
            key: |a| num(&a["pf"]["peak_f"]),
            at0: Some(1.1),
            at075: Some(1.1),
            note: "histogram maximum",
        },
        Published {
            name: "P(f) peak, f per 10 d layer",
            key: |a| num(&a["pf_layer"]["peak_f"]),
            at0: Some(1.1),
            at075: Some(1.1),
            note: "f normalised by the mean force of its depth layer (ours, beyond the paper)",
        },
        Published {
            name: "k (P = k f^α e^−βf, least squares)",
            key: |a| num(&a["pf"]["fit_least_squares"]["k"]),
            at0: Some(1.859),
            at075: Some(0.689),
            note: "",
        },
        Published {
            name: "α",
            key: |a| num(&a["pf"]["fit_least_squares"]["alpha"]),
            at0: Some(1.590),
            at075: Some(0.861),
            note: "",
        },
        Published {
            name: "β",
            key: |a| num(&a["pf"]["fit_least_squares"]["beta"]),
            at0: Some(1.498),
            at075: Some(0.794),
            note: "",
        },
        Published {
            name: "θ of the strongest contacts (deg, branch vector)",
            key: strongest_theta,
            at0: None,
            at075: Some(26.0),
            note: "paper: θ falls from 45° to 26° at μ = 0.75",
        },
    ]
}

/// Mean θ (degrees) over the strongest populated f-bins holding 5 % of the contacts.
fn strongest_theta(a: &Value) -> Option<f64> {
    let bins = a["angle"]["branch"]["bins"].as_array()?;
    let total: f64 = bins.iter().filter_map(|b| b["count"].as_f64()).sum();
    let (mut n, mut s) = (0.0, 0.0);
    for b in bins.iter().rev() {
        let (c, t) = (
            b["count"].as_f64().unwrap_or(0.0),
            b["mean_theta_deg"]
                .as_f64()
                .or_else(|| b["mean_theta"].as_f64().map(f64::to_degrees)),
        );
        if let (true, Some(t)) = (c > 0.0, t) {
            n += c;
            s += c * t;
        }
        if n >= 0.05 * total {
            break;
        }
    }
    (n > 0.0).then(|| s / n)
}

/// Mean and sample standard deviation.
fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

fn mus(entries: &[RunEntry]) -> Vec<f64> {
    let mut m: Vec<f64> = entries.iter().map(|e| e.mu).collect();
    m.sort_by(f64::total_cmp);
    m.dedup();
    m
}

fn stat(entries: &[RunEntry], mu: f64, key: fn(&Value) -> Option<f64>) -> Option<(f64, f64)> {
    let v: Vec<f64> = entries
        .iter()
        .filter(|e| e.mu == mu)
        .filter_map(|e| key(&e.analysis))
        .collect();
    (!v.is_empty()).then(|| mean_sd(&v))
}

fn fmt_ms(ms: Option<(f64, f64)>, seeds: u64) -> String {
    match ms {
        Some((m, s)) if seeds > 1 => format!("{m:.3} ± {s:.3}"),
        Some((m, _)) => format!("{m:.3}"),
        None => "n/a".into(),
    }
}

fn img(path: &std::path::Path, alt: &str) -> String {
    match std::fs::read(path) {
        Ok(bytes) => format!(
            r#"<img alt="{alt}" src="data:image/png;base64,{}">"#,
            base64::engine::general_purpose::STANDARD.encode(bytes)
        ),
        Err(_) => format!(r#"<img alt="{alt} (missing: {})" src="">"#, path.display()),
    }
}

/// Curves of one binned quantity, one series per μ (first seed).
fn overlay(
    entries: &[RunEntry],
    x: &str,
    y: &str,
    pick: fn(&Value) -> Option<&Vec<Value>>,
    scale: f64,
) -> Vec<Series> {
    mus(entries)
        .iter()
        .enumerate()
        .filter_map(|(k, &mu)| {
            let e = entries.iter().find(|e| e.mu == mu)?;
            let bins = pick(&e.analysis)?;
            let points = bins
                .iter()
                .filter(|b| b["count"].as_f64().unwrap_or(1.0) > 0.0)
                .filter_map(|b| Some((b[x].as_f64()?, b[y].as_f64()? * scale)))
                .collect();
            Some(Series {
                label: format!("μ = {mu}"),
                color: color(k),
                points,
                errors: vec![],
                markers: false,
            })
        })
        .collect()
}

fn trend(
    entries: &[RunEntry],
    title: &str,
    ylabel: &str,
    key: fn(&Value) -> Option<f64>,
    paper: Option<(f64, f64)>,
) -> String {
    let ms = mus(entries);
    let mut pts = Vec::new();
    let mut err = Vec::new();
    for &mu in &ms {
        if let Some((m, s)) = stat(entries, mu, key) {
            pts.push((mu, m));
            err.push(s);
        }
    }
    let mut series = vec![Series {
        label: "forcechain".into(),
        color: color(0),
        points: pts,
        errors: err,
        markers: true,
    }];
    if let Some((a, b)) = paper {
        series.push(Series {
            label: "Sun & Wang".into(),
            color: "#d62728".into(),
            points: vec![(0.0, a), (0.75, b)],
            errors: vec![],
            markers: true,
        });
    }
    Plot {
        title,
        xlabel: "μ",
        ylabel,
        log_y: false,
        series,
    }
    .svg(330.0, 230.0)
}

/// Writes DIR/report/index.html.
pub fn write(args: &PaperArgs, entries: &[RunEntry]) -> Result<(), CliError> {
    let dir = args.out.join("report");
    std::fs::create_dir_all(&dir).map_err(|e| CliError::write(&dir, e))?;
    let ms = mus(entries);
    let mut h = String::new();
    h.push_str(r#"<!doctype html><html lang="en"><head><meta charset="utf-8"><title>forcechain: Sun &amp; Wang (2008) reproduced</title><style>
body{font-family:system-ui,sans-serif;max-width:1400px;margin:auto;padding:1em;color:#222}
h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}
.row{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
figure{margin:0;flex:1 1 320px;max-width:680px}figure img{width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}
table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}
th{background:#f3f3f3}td:first-child{text-align:left}.bad{color:#b00}.note{font-size:.9em;color:#444}
#img-warning{background:#fdd;padding:.5em}
</style></head><body>
<div id="img-warning" hidden></div>
"#);
    let _ = write!(
        h,
        "<h1>Force distribution in static granular matter in two dimensions — reproduced by forcechain {}</h1>\
<p>{} grains per pile (the paper: 12000), tangential law <b>{}</b>, μ ∈ {{{}}}, {} seed(s) per μ. \
Each pile is the paper's sand (d = 2.5 mm, ρ = 2650 kg/m³, E = 100 MPa, ν = 0.3) deposited on a jittered lattice, \
settled under gravity between periodic side boundaries onto a flat floor until static, then analysed. \
Forces are f = |F|/⟨|F|⟩ over grain–grain contacts (resultant).</p>",
        env!("CARGO_PKG_VERSION"),
        args.grains,
        args.tangential,
        ms.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", "),
        args.seeds
    );

    // Fig. 4
    h.push_str("<h2>Force chains and stress (Fig. 4)</h2><div class=\"row\">");
    for &mu in [ms.first(), ms.last()].into_iter().flatten() {
        if let Some(e) = entries.iter().find(|e| e.mu == mu) {
            let an = args.out.join(&e.dir).join("analysis");
            let _ = write!(
                h,
                "<figure>{}<figcaption>μ = {mu}: contact network, light grey f ≤ 1.3, dark grey 1.3 < f ≤ 3, black f > 3, width ∝ force (Fig. 4a,b)</figcaption></figure>",
                img(&an.join("force_network.png"), &format!("force network, mu = {mu}"))
            );
            let _ = write!(
                h,
                "<figure>{}<figcaption>μ = {mu}: pressure (σxx+σyy)/2, N/m, coarse-grained (Gaussian, width 2 d; Goldhirsch 2010); the max/min ratio of eq. 8 on 10 d cells is {} (paper: ≈ 13×) (Fig. 4c,d)</figcaption></figure>",
                img(&an.join("stress_cg_pressure.png"), &format!("stress map, mu = {mu}")),
                e.analysis["stress"]["range_ratio"].as_f64().map(|r| format!("{r:.1}×")).unwrap_or("n/a".into())
            );
        }
        if ms.len() == 1 {
            break;
        }
    }
    h.push_str("</div>");

    // Figs. 5–7
    fn pf(a: &Value) -> Option<&Vec<Value>> {
        a["pf"]["histogram"].as_array()
    }
    fn pfl(a: &Value) -> Option<&Vec<Value>> {
        a["pf_layer"]["histogram"].as_array()
    }
    fn cl(a: &Value) -> Option<&Vec<Value>> {
        a["chain_length"]["bins"].as_array()
    }
    fn th(a: &Value) -> Option<&Vec<Value>> {
        a["angle"]["branch"]["bins"].as_array()
    }
    fn thf(a: &Value) -> Option<&Vec<Value>> {
        a["angle"]["force"]["bins"].as_array()
    }
    fn zh(a: &Value) -> Option<&Vec<Value>> {
        a["coordination"]["histogram"].as_array()
    }
    h.push_str("<h2>Distributions against f (Figs. 5–7)</h2><div class=\"row\">");
    for (title, ylabel, pick, y, log) in [
        (
            "P(f), every μ (Fig. 5b)",
            "P(f)",
            pf as fn(&Value) -> Option<&Vec<Value>>,
            "p",
            false,
        ),
        ("P(f), logarithmic", "P(f)", pf, "p", true),
        (
            "P(f), f normalised per 10 d depth layer",
            "P(f_ℓ)",
            pfl,
            "p",
            false,
        ),
        (
            "L(f) = Σ|r_ij| per bin (Fig. 6)",
            "L (m)",
            cl,
            "sum_length_m",
            false,
        ),
    ] {
        h.push_str(
            &Plot {
                title,
                xlabel: "f",
                ylabel,
                log_y: log,
                series: overlay(entries, "f_center", y, pick, 1.0),
            }
            .svg(450.0, 300.0),
        );
    }
    for (title, pick) in [
        (
            "θ(f), branch vector (Fig. 7)",
            th as fn(&Value) -> Option<&Vec<Value>>,
        ),
        ("θ(f), force direction", thf),
    ] {
        let mut s = overlay(entries, "f_center", "mean_theta_deg", pick, 1.0);
        if s.iter().all(|x| x.points.is_empty()) {
            s = overlay(
                entries,
                "f_center",
                "mean_theta",
                pick,
                180.0 / std::f64::consts::PI,
            );
        }
        h.push_str(
            &Plot {
                title,
                xlabel: "f",
                ylabel: "θ (deg)",
                log_y: false,
                series: s,
            }
            .svg(450.0, 300.0),
        );
    }
    h.push_str(
        &Plot {
            title: "coordination number histogram",
            xlabel: "z",
            ylabel: "fraction of grains",
            log_y: false,
            series: overlay(entries, "z", "fraction", zh, 1.0),
        }
        .svg(450.0, 300.0),
    );
    h.push_str("</div>");

    // Trends
    h.push_str("<h2>Trends against μ</h2><div class=\"row\">");
    h.push_str(&trend(
        entries,
        "packing fraction",
        "φ",
        |a| num(&a["packing_fraction"]),
        Some((0.82, 0.74)),
    ));
    h.push_str(&trend(
        entries,
        "mean coordination",
        "z",
        |a| num(&a["coordination"]["mean"]),
        Some((5.2, 3.8)),
    ));
    h.push_str(&trend(
        entries,
        "k",
        "k",
        |a| num(&a["pf"]["fit_least_squares"]["k"]),
        Some((1.859, 0.689)),
    ));
    h.push_str(&trend(
        entries,
        "α",
        "α",
        |a| num(&a["pf"]["fit_least_squares"]["alpha"]),
        Some((1.590, 0.861)),
    ));
    h.push_str(&trend(
        entries,
        "β",
        "β",
        |a| num(&a["pf"]["fit_least_squares"]["beta"]),
        Some((1.498, 0.794)),
    ));
    h.push_str(&trend(
        entries,
        "θ slope k (θ = π/4 + k f)",
        "k (rad)",
        |a| num(&a["angle"]["branch"]["fit_k"]),
        None,
    ));
    h.push_str("</div>");

    // Table
    h.push_str("<h2>Our values beside the paper's</h2><table><tr><th>quantity</th><th>μ</th><th>paper</th><th>forcechain</th><th>difference</th><th>note</th></tr>");
    for p in published() {
        for (mu, val) in [(0.0, p.at0), (0.75, p.at075)] {
            let Some(paper) = val else { continue };
            let ours = stat(entries, mu, p.key);
            let diff = ours
                .map(|(m, _)| format!("{:+.3} ({:+.0} %)", m - paper, 100.0 * (m - paper) / paper))
                .unwrap_or("—".into());
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{mu}</td><td>{paper}</td><td>{}</td><td>{diff}</td><td>{}</td></tr>",
                p.name,
                if ours.is_some() { fmt_ms(ours, args.seeds) } else { "not in this sweep".into() },
                p.note
            );
        }
    }
    h.push_str("</table>");
    h.push_str(&notes(entries, args));

    // Metadata
    h.push_str("<h2>Runs</h2><table><tr><th>μ</th><th>seed</th><th>static</th><th>steps</th><th>simulated (s)</th><th>wall (s)</th><th>grain-steps/s</th><th>Δt (s)</th><th>contacts</th><th>version</th></tr>");
    for e in entries {
        let r = &e.run;
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.1}</td><td>{:.3e}</td><td>{:.3e}</td><td>{}</td><td>{}</td></tr>",
            e.mu,
            e.seed,
            r["stop_reason"].as_str().unwrap_or("?"),
            r["steps"],
            r["sim_time_s"].as_f64().unwrap_or(f64::NAN),
            r["wall_time_s"].as_f64().unwrap_or(f64::NAN),
            r["grain_steps_per_s"].as_f64().unwrap_or(f64::NAN),
            r["dt_s"].as_f64().unwrap_or(f64::NAN),
            r["contacts"],
            r["version"].as_str().unwrap_or("?")
        );
    }
    h.push_str("</table>");
    if let Some(e) = entries.first() {
        let _ = write!(
            h,
            "<details><summary>resolved configuration (μ = {}, seed {})</summary><pre>{}</pre></details>",
            e.mu,
            e.seed,
            serde_json::to_string_pretty(&e.run["config"]).unwrap_or_default().replace('<', "&lt;")
        );
    }
    h.push_str(r#"<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  document.body.setAttribute('data-images', (imgs.length - bad.length) + '/' + imgs.length);
  if (bad.length) { var w = document.getElementById('img-warning'); w.hidden = false; w.textContent = bad.length + ' figure(s) failed to load'; }
});
</script></body></html>
"#);
    let p = dir.join("index.html");
    std::fs::write(&p, h).map_err(|e| CliError::write(&p, e))
}

/// Explanations of where our numbers and the paper's part.
fn notes(entries: &[RunEntry], args: &PaperArgs) -> String {
    let mut n = Vec::new();
    let peak_low = entries
        .iter()
        .any(|e| e.analysis["pf"]["peak_f"].as_f64().is_some_and(|p| p < 0.5));
    if peak_low {
        n.push("Where our P(f) peaks near f = 0 rather than at 1.1: f is normalised by the mean over the whole pile, and with periodic side boundaries the pressure grows linearly with depth (no Janssen saturation), so P(f) is a mixture over depths of distributions whose scale is ∝ depth; such a mixture decreases monotonically whatever the local distribution. The paper does not say how it normalised.".to_string());
    }
    let layer: Vec<String> = entries
        .iter()
        .filter_map(|e| {
            e.analysis["pf_layer"]["peak_f"]
                .as_f64()
                .map(|p| format!("{p:.2} at μ = {}", e.mu))
        })
        .collect();
    if !layer.is_empty() {
        n.push(format!("Normalising f by the mean force of its own 10 d depth layer instead (the row and the plot marked \"per 10 d layer\") removes that gradient: the P(f) peak is then {}. Where it still sits in the first bins, the frictional pile carries many contacts far weaker than their neighbours (the weak network of Radjai et al. 1996, whose P(f) is flat or slowly decreasing below f = 1 in frictional 2D packings): that is physics of these piles, not normalisation.", layer.join(", ")));
    }
    if args.grains != 12000 {
        n.push(format!("These piles have {} grains, not the paper's 12000: finite-size effects (a thinner bulk window, fewer strong chains) are expected.", args.grains));
    }
    n.push("The paper names no dissipation; forcechain uses Tsuji viscous normal damping tuned to a coefficient of restitution e = 0.5. The packing fraction depends on the deposition protocol (here a jittered lattice released at once), which the paper does not describe in detail.".into());
    n.push("θ is measured from the vertical (gravity), folded into [0°, 90°], for the branch vector; the force-direction variant is plotted beside it.".into());
    let mut s = String::from("<h3>Why the numbers differ</h3><ul class=\"note\">");
    for x in n {
        let _ = write!(s, "<li>{x}</li>");
    }
    s.push_str("</ul>");
    s
}
