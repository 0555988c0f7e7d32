//! Tangential laws compared (issue 18, item 4): the same piles' statistics side by
//! side for every tangential law that has been run into the same DIR.
//!
//! `forcechain paper --tangential LAW` writes its piles to `DIR/runs/LAW/…`. A pile
//! of another law counts as *the same pile* when its `run.json` records exactly the
//! configuration [`super::spec_with`] gives for this sweep's settings (grains, μ,
//! seed, protocol, settling aid) with only `contact.tangential` replaced by that
//! law — so the laws are compared on identical preparations. Nothing is run or
//! analysed here: a pile counts only when its run and a newer `analysis.json`
//! are already on disk; the others are listed as missing.
//!
//! Each (law, μ) is summarised as an [`Ensemble`] over its seeds (mean ± sample sd)
//! of the numbers in [`KEYS`], plus the run's cost: steps to static (over the piles
//! that reached it) and wall time.

use super::ensemble::{ensembles, mean_sd, Ensemble};
use super::svgplot::esc;
use super::{read_json, run_dir_name, spec_with, PaperArgs, RunEntry};
use serde::Serialize;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::Path;

/// The numbers compared across laws: (key of [`super::readings::numbers`] or a run
/// metric, label, decimals shown).
pub const KEYS: [(&str, &str, usize); 19] = [
    ("packing_fraction", "packing fraction φ (bulk window)", 4),
    ("coordination_mean", "z, at contact, rattlers included", 3),
    ("k", "number density P(f): k (LS)", 3),
    ("alpha", "number density P(f): α (LS)", 3),
    ("beta", "number density P(f): β (LS)", 3),
    ("k_mle", "number density P(f): k (MLE)", 3),
    ("alpha_mle", "number density P(f): α (MLE)", 3),
    ("beta_mle", "number density P(f): β (MLE)", 3),
    ("pf_peak_f", "number density P(f): peak (fullest bin)", 3),
    ("pf_weighted_k", "force-weighted f·P(f): k (LS)", 3),
    ("pf_weighted_alpha", "force-weighted f·P(f): α (LS)", 3),
    ("pf_weighted_beta", "force-weighted f·P(f): β (LS)", 3),
    ("pf_weighted_peak_f", "force-weighted f·P(f): peak α/β", 3),
    ("theta_branch_k", "θ(f) slope k, θ = π/4 + k f (rad)", 4),
    ("theta_branch_fixed_8_deg", "θ_fit(8), branch (deg)", 2),
    (
        "theta_branch_weighted_8_deg",
        "θ_fit(8), branch, count-weighted bins (deg)",
        2,
    ),
    (
        "theta_branch_free_8_deg",
        "θ_fit(8), branch, free intercept (deg)",
        2,
    ),
    (STEPS, "steps to static", 0),
    (WALL, "wall time (s)", 1),
];

/// Key of the steps to static (run.json `steps` of the piles with `static_reached`).
pub const STEPS: &str = "steps_to_static";
/// Key of the wall time (run.json `wall_time_s`).
pub const WALL: &str = "wall_time_s";

/// The finished piles of one law.
#[derive(Clone, Debug)]
pub struct LawPiles {
    /// Tangential law (its directory under DIR/runs/).
    pub law: String,
    /// Its piles of this sweep's (μ, seed) with run and analysis on disk.
    pub entries: Vec<RunEntry>,
    /// Run directories (relative to DIR) of this sweep's (μ, seed) that are absent,
    /// unfinished, of another configuration, or not analysed.
    pub missing: Vec<String>,
}

/// One (law, μ): its ensemble over seeds, with the run metrics added.
#[derive(Clone, Debug, Serialize)]
pub struct LawEnsemble {
    /// Tangential law.
    pub law: String,
    /// Piles that reached the static criterion.
    pub n_static: usize,
    /// Seeds and numbers, as in summary.json's `ensembles`.
    #[serde(flatten)]
    pub ensemble: Ensemble,
}

/// This sweep's law (its `entries`, as run) first, then every other law found in
/// DIR/runs/ with at least one pile of the same configuration, in the order of
/// [`forcechain_run::config::LAWS`] (unknown directory names are skipped).
pub fn discover(args: &PaperArgs, entries: &[RunEntry]) -> Vec<LawPiles> {
    let mut out = vec![LawPiles {
        law: args.tangential.clone(),
        entries: entries.to_vec(),
        missing: vec![],
    }];
    let mut names: Vec<String> = std::fs::read_dir(args.out.join("runs"))
        .map(|d| {
            d.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default();
    let order = |n: &String| forcechain_run::config::LAWS.iter().position(|l| l == n);
    names.retain(|n| *n != args.tangential && order(n).is_some());
    names.sort_by_key(order);
    for law in names {
        let piles = piles_of(args, &law);
        if !piles.entries.is_empty() {
            out.push(piles);
        }
    }
    out
}

/// The piles of `law` that match this sweep's configuration.
fn piles_of(args: &PaperArgs, law: &str) -> LawPiles {
    let other = PaperArgs {
        tangential: law.to_string(),
        ..args.clone()
    };
    let mut piles = LawPiles {
        law: law.to_string(),
        entries: vec![],
        missing: vec![],
    };
    for &mu in &args.friction {
        for seed in 1..=args.seeds {
            let rel = run_dir_name(law, mu, seed);
            match finished(&args.out.join(&rel), &other, mu, seed) {
                Some((run, analysis)) => piles.entries.push(RunEntry {
                    mu,
                    seed,
                    run,
                    analysis,
                    dir: rel,
                }),
                None => piles.missing.push(rel),
            }
        }
    }
    piles
}

/// run.json and analysis.json of the pile in `dir` when its configuration is the
/// one `args` gives for (μ, seed) and its analysis is at least as new as the run.
fn finished(dir: &Path, args: &PaperArgs, mu: f64, seed: u64) -> Option<(Value, Value)> {
    let want = serde_json::to_value(spec_with(args, mu, seed).ok()?).ok()?;
    let run_json = dir.join("run.json");
    let an_json = dir.join("analysis").join("analysis.json");
    let run = read_json(&run_json)?;
    if run["config"] != want || !super::newer(&an_json, &run_json) {
        return None;
    }
    Some((run, read_json(&an_json)?))
}

/// The ensembles of every law, each with the steps to static and the wall time.
pub fn law_ensembles(laws: &[LawPiles]) -> Vec<LawEnsemble> {
    let mut out = Vec::new();
    for lp in laws {
        for mut ens in ensembles(&lp.entries) {
            let piles: Vec<&RunEntry> = lp.entries.iter().filter(|e| e.mu == ens.mu).collect();
            let at_rest: Vec<&&RunEntry> = piles
                .iter()
                .filter(|e| e.run["static_reached"].as_bool() == Some(true))
                .collect();
            let steps: Vec<f64> = at_rest
                .iter()
                .filter_map(|e| e.run["steps"].as_f64())
                .collect();
            let wall: Vec<f64> = piles
                .iter()
                .filter_map(|e| e.run["wall_time_s"].as_f64())
                .collect();
            for (key, v) in [(STEPS, steps), (WALL, wall)] {
                if let Some((m, sd)) = mean_sd(&v) {
                    ens.mean.insert(key.into(), m);
                    ens.sd.insert(key.into(), sd);
                    ens.n.insert(key.into(), v.len());
                }
            }
            out.push(LawEnsemble {
                law: lp.law.clone(),
                n_static: at_rest.len(),
                ensemble: ens,
            });
        }
    }
    out
}

/// summary.json's `laws` block: the laws compared, the rule that makes piles
/// comparable, one ensemble per (law, μ), and the piles not (yet) found.
pub fn summary_json(args: &PaperArgs, entries: &[RunEntry]) -> Value {
    let laws = discover(args, entries);
    serde_json::json!({
        "compared": laws.iter().map(|l| l.law.as_str()).collect::<Vec<_>>(),
        "same_piles": "run.json config equal to this sweep's except contact.tangential; \
                       analysis.json not older than run.json",
        "ensembles": law_ensembles(&laws),
        "missing": laws.iter().map(|l| serde_json::json!({"law": l.law, "dirs": l.missing}))
            .collect::<Vec<_>>(),
    })
}

/// The report's "Tangential laws compared" section; empty unless at least two laws
/// have piles.
pub fn section(args: &PaperArgs, entries: &[RunEntry]) -> String {
    let laws = discover(args, entries);
    if laws.len() < 2 {
        return String::new();
    }
    let ens = law_ensembles(&laws);
    let mut h = String::from(
        "<h2 id=\"laws\">Tangential laws compared</h2><p class=\"note\">The same piles (identical \
configuration but for <code>contact.tangential</code>: grains, μ, seeds, preparation) settled under each \
tangential law found in this directory. Cells are mean ± sample sd over seeds (n in brackets when fewer \
than the seeds asked for). “range” is the largest minus the smallest mean across laws; “max sd” the largest \
sd of one law: a range well beyond 2 max sd is a difference the seed scatter does not explain. Wall times \
come from separate runs (machine load may differ) and are only indicative.</p>",
    );
    let mut mus: Vec<f64> = ens.iter().map(|e| e.ensemble.mu).collect();
    mus.sort_by(f64::total_cmp);
    mus.dedup();
    for mu in mus {
        law_table(&mut h, &laws, &ens, mu, args.seeds);
    }
    for lp in laws.iter().filter(|l| !l.missing.is_empty()) {
        let _ = write!(
            h,
            "<p class=\"note\">{}: not found or not the same pile: {}</p>",
            esc(&lp.law),
            esc(&lp.missing.join(", "))
        );
    }
    h
}

/// One table at friction `mu`: a row per number of [`KEYS`], a column per law.
fn law_table(h: &mut String, laws: &[LawPiles], ens: &[LawEnsemble], mu: f64, seeds: u64) {
    let cols: Vec<Option<&LawEnsemble>> = laws
        .iter()
        .map(|l| ens.iter().find(|e| e.law == l.law && e.ensemble.mu == mu))
        .collect();
    let _ = write!(
        h,
        "<table class=\"laws\" data-mu=\"{mu}\"><tr><th>μ = {mu}</th>"
    );
    for (l, c) in laws.iter().zip(&cols) {
        let n = c.map_or(0, |c| c.ensemble.n_seeds);
        let _ = write!(h, "<th>{} ({n} pile(s))</th>", esc(&l.law));
    }
    h.push_str("<th>range</th><th>max sd</th></tr>");
    for (key, label, dp) in KEYS {
        let _ = write!(h, "<tr><td>{}</td>", esc(label));
        let mut means = Vec::new();
        let mut max_sd: Option<f64> = None;
        for c in &cols {
            match c.and_then(|c| c.ensemble.get(key)) {
                Some((m, sd, n)) => {
                    means.push(m);
                    max_sd = sd.map(|s| max_sd.map_or(s, |x: f64| x.max(s))).or(max_sd);
                    let sd = sd.map(|s| format!(" ± {s:.dp$}")).unwrap_or_default();
                    let short = if (n as u64) < seeds {
                        format!(" ({n})")
                    } else {
                        String::new()
                    };
                    let _ = write!(h, "<td>{m:.dp$}{sd}{short}</td>");
                }
                None => h.push_str("<td>—</td>"),
            }
        }
        let range = (means.len() > 1).then(|| {
            means.iter().copied().fold(f64::MIN, f64::max)
                - means.iter().copied().fold(f64::MAX, f64::min)
        });
        let f = |v: Option<f64>| v.map(|x| format!("{x:.dp$}")).unwrap_or("—".into());
        let _ = write!(h, "<td>{}</td><td>{}</td></tr>", f(range), f(max_sd));
    }
    h.push_str("</table>");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(out: &Path, law: &str) -> PaperArgs {
        PaperArgs {
            out: out.to_path_buf(),
            grains: 300,
            friction: vec![0.5],
            seeds: 2,
            tangential: law.into(),
            jobs: 1,
            threads: None,
            checkpoint_every: 60.0,
            protocol: "lattice".into(),
            local_damping: 0.0,
            keys: Default::default(),
            reanalyze: false,
            quiet: true,
            sets: vec![],
        }
    }

    /// Writes DIR/runs/LAW/mu…-seedS/{run.json, analysis/analysis.json} with the
    /// configuration of `cfg` (a sweep's settings) and packing fraction `phi`.
    fn pile(cfg: &PaperArgs, law: &str, seed: u64, steps: u64, phi: f64) {
        let a = PaperArgs {
            tangential: law.into(),
            ..cfg.clone()
        };
        let dir = cfg.out.join(run_dir_name(law, 0.5, seed));
        std::fs::create_dir_all(dir.join("analysis")).unwrap();
        let run = serde_json::json!({
            "config": serde_json::to_value(spec_with(&a, 0.5, seed).unwrap()).unwrap(),
            "static_reached": true, "steps": steps, "wall_time_s": 2.0,
        });
        std::fs::write(dir.join("run.json"), run.to_string()).unwrap();
        let an = serde_json::json!({"packing_fraction": phi});
        std::fs::write(dir.join("analysis/analysis.json"), an.to_string()).unwrap();
    }

    #[test]
    fn discover_groups_the_same_piles_by_law_and_skips_other_configurations() {
        let tmp = tempfile::tempdir().unwrap();
        let sweep = args(tmp.path(), "mindlin-deresiewicz");
        // linear-coulomb: both seeds of this sweep's piles
        pile(&sweep, "linear-coulomb", 1, 100, 0.80);
        pile(&sweep, "linear-coulomb", 2, 300, 0.82);
        // mindlin-no-slip: seed 1 of this sweep; seed 2 run at another grain count
        pile(&sweep, "mindlin-no-slip", 1, 500, 0.79);
        let other = PaperArgs {
            grains: 400,
            ..sweep.clone()
        };
        pile(&other, "mindlin-no-slip", 2, 700, 0.70);
        // a directory that names no law is ignored
        std::fs::create_dir_all(tmp.path().join("runs/not-a-law/mu0.500-seed1")).unwrap();
        let current = RunEntry {
            mu: 0.5,
            seed: 1,
            run: serde_json::json!({"static_reached": true, "steps": 200}),
            analysis: serde_json::json!({"packing_fraction": 0.81}),
            dir: String::new(),
        };
        let laws = discover(&sweep, &[current]);
        let names: Vec<&str> = laws.iter().map(|l| l.law.as_str()).collect();
        // this sweep's law first, then LAWS order
        assert_eq!(
            names,
            ["mindlin-deresiewicz", "mindlin-no-slip", "linear-coulomb"]
        );
        assert_eq!(laws[1].entries.len(), 1);
        assert_eq!(laws[1].missing, ["runs/mindlin-no-slip/mu0.500-seed2"]);
        assert_eq!(laws[2].entries.len(), 2);
        let ens = law_ensembles(&laws);
        assert_eq!(ens.len(), 3);
        let lc = &ens[2];
        assert_eq!((lc.law.as_str(), lc.n_static), ("linear-coulomb", 2));
        // mean 0.81, s = √(2·0.01²/1) = 0.014142, to 1e-12
        let (m, sd, n) = lc.ensemble.get("packing_fraction").unwrap();
        assert!((m - 0.81).abs() < 1e-12 && n == 2, "{m}");
        assert!((sd.unwrap() - 0.02f64.sqrt() * 0.1).abs() < 1e-12);
        let (s, ssd, sn) = lc.ensemble.get(STEPS).unwrap();
        // steps 100 and 300: mean 200, s = √(2·100²) = 141.42, to 1e-9
        assert!(s == 200.0 && sn == 2 && (ssd.unwrap() - 2f64.sqrt() * 100.0).abs() < 1e-9);
        let (w, _, _) = lc.ensemble.get(WALL).unwrap();
        assert_eq!(w, 2.0);
        // the section has one column per law and the values of each
        let html = section(&sweep, &laws[0].entries);
        assert!(html.contains("Tangential laws compared"));
        assert!(html.contains("linear-coulomb (2 pile(s))") && html.contains("0.8100 ± 0.0141"));
        assert!(html.contains("mindlin-no-slip (1 pile(s))") && html.contains("0.7900 (1)"));
        assert!(html.contains("runs/mindlin-no-slip/mu0.500-seed2"));
        // a row per number of KEYS, the MLE fits and the θ fit variants among them
        assert_eq!(html.matches("<tr><td>").count(), KEYS.len());
        assert!(html.contains("number density P(f): α (MLE)"));
        assert!(html.contains("θ_fit(8), branch, count-weighted bins (deg)"));
    }

    #[test]
    fn one_law_alone_has_no_section() {
        let tmp = tempfile::tempdir().unwrap();
        let sweep = args(tmp.path(), "linear-coulomb");
        assert_eq!(section(&sweep, &[]), "");
        let j = summary_json(&sweep, &[]);
        assert_eq!(j["compared"], serde_json::json!(["linear-coulomb"]));
    }
}
