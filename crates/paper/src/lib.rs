//! `forcechain paper`: the friction sweep of Sun & Wang (2008) from one command —
//! runs, analyses, `summary.json`, `summary.csv` and `report/index.html`.
//!
//! Work already done in DIR is reused: a run whose `run.json` records the same
//! resolved configuration is not recomputed, an interrupted run resumes from
//! its checkpoint, and an analysis newer than its run is kept.

pub mod cells;
pub mod comparison;
pub mod ensemble;
pub mod laws;
pub mod preparation;
pub mod readings;
pub mod report;
pub mod slurm;
pub mod svgplot;

use forcechain_analysis::number::shortest;
use forcechain_run::checkpoint;
use forcechain_run::config::RunSpec;
use forcechain_run::error::RunError;
use forcechain_run::run::{run, ProgressHook, RunOptions, RunProgress};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The paper's friction sweep.
pub const DEFAULT_FRICTION: [f64; 6] = [0.0, 0.15, 0.3, 0.45, 0.6, 0.75];

/// `paper`'s default `--jobs`: one pile per core, each on one thread. On 2 vCPUs of an AMD
/// EPYC of family 26 the full sweep took 262 s against 298 s one pile at a time on two
/// threads (2026-12-25, the same steps and bits); on an Intel Xeon of family 6 model 85 two
/// one-thread piles gave as much as one two-thread pile (docs/results.md). A sweep of fewer
/// piles than cores gives each pile the cores left (see [`paper`]).
pub fn default_jobs() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Settings of a sweep.
#[derive(Clone, Debug, Serialize)]
pub struct PaperArgs {
    /// Output directory.
    pub out: PathBuf,
    /// Grains per pile.
    pub grains: usize,
    /// Friction values.
    pub friction: Vec<f64>,
    /// Seeds per μ (1, 2, …, seeds).
    pub seeds: u64,
    /// Tangential law.
    pub tangential: String,
    /// Piles run at once.
    pub jobs: usize,
    /// Threads per pile (default: the cores shared among the `jobs` piles); the
    /// results do not depend on it.
    #[serde(skip)]
    pub threads: Option<usize>,
    /// Wall-clock seconds between checkpoints of each pile.
    pub checkpoint_every: f64,
    /// Deposition protocol (`[deposit] protocol`, its keys at their defaults).
    pub protocol: String,
    /// Cundall local damping γ of a first settling phase (`[settle]`; 0 = none).
    pub local_damping: f64,
    /// The protocol's other keys and the floor (absent: the configuration's defaults).
    #[serde(flatten)]
    pub keys: preparation::ProtocolKeys,
    /// `--set KEY=VALUE` edits of every pile's configuration, applied last, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sets: Vec<String>,
    /// Recompute every analysis (the settled piles are still reused).
    #[serde(skip)]
    pub reanalyze: bool,
    /// No progress on stderr.
    #[serde(skip)]
    pub quiet: bool,
}

impl PaperArgs {
    /// Checks the settings as the command line gives them (exit code 2 naming the
    /// flag), then the first pile's configuration (which checks the protocol's keys
    /// and names the key).
    pub fn check(&self) -> Result<(), RunError> {
        use forcechain_run::analyze_flags::bad_flag as bad;
        use forcechain_run::config::{protocol::PROTOCOLS, LAWS};
        if self.threads == Some(0) {
            return Err(bad("threads", "expected at least 1".into()));
        }
        if self.grains < 50 {
            let n = self.grains;
            return Err(bad("grains", format!("expected at least 50, got {n}")));
        }
        let mu = &self.friction;
        if mu.is_empty() || mu.iter().any(|m| !(m.is_finite() && *m >= 0.0)) {
            let m = format!("expected friction values ≥ 0, got {mu:?}");
            return Err(bad("friction", m));
        }
        let every = self.checkpoint_every;
        if !(every.is_finite() && every > 0.0) {
            let m = format!("expected seconds > 0, got {every}");
            return Err(bad("checkpoint-every", m));
        }
        let protocol = &self.protocol;
        if !PROTOCOLS.contains(&protocol.as_str()) {
            let m = format!("expected one of {PROTOCOLS:?}, got {protocol}");
            return Err(bad("protocol", m));
        }
        let gamma = self.local_damping;
        if !(0.0..1.0).contains(&gamma) {
            let m = format!("expected a damping fraction γ in [0, 1), got {gamma}");
            return Err(bad("local-damping", m));
        }
        if self.seeds < 1 || self.jobs < 1 {
            return Err(bad("seeds", "seeds and jobs must be at least 1".into()));
        }
        let law = &self.tangential;
        if !LAWS.contains(&law.as_str()) {
            let m = format!("expected one of {LAWS:?}, got {law}");
            return Err(bad("tangential", m));
        }
        spec_with(self, self.friction[0], 1).map(|_| ())
    }
}

/// One finished (μ, seed).
#[derive(Clone, Debug, Serialize)]
pub struct RunEntry {
    /// Friction.
    pub mu: f64,
    /// Seed.
    pub seed: u64,
    /// run.json.
    pub run: Value,
    /// analysis.json.
    pub analysis: Value,
    /// The run's directory, relative to DIR.
    pub dir: String,
}

/// The pile of the paper at `grains` grains and friction `mu`: the default
/// configuration with the box width scaled as √(N/12000) (100 d at full size),
/// so that reduced piles keep the full pile's aspect ratio.
pub fn spec(grains: usize, mu: f64, seed: u64, law: &str) -> Result<RunSpec, RunError> {
    RunSpec::from_str(&spec_text(grains, mu, seed, law), Path::new("<paper pile>"))
}

/// The configuration text of [`spec`]: the default configuration with the five
/// keys set as a structured edit of its TOML document (comments kept).
fn spec_text(grains: usize, mu: f64, seed: u64, law: &str) -> String {
    let width = 0.25 * (grains as f64 / 12000.0).sqrt();
    forcechain_run::config::edit::Edit::default_config()
        .set("grains", "count", grains as i64)
        .set("grains", "seed", seed as i64)
        .set("material", "friction", mu)
        .set("contact", "tangential", law)
        .set("domain", "width", width)
        .text()
}

/// [`spec`] with the sweep's preparation ([`preparation::apply`]): the floor,
/// `[deposit]` and `[settle]` changed only when they differ from the defaults (so
/// that the default sweep's piles keep their configuration and are reused).
pub fn spec_with(args: &PaperArgs, mu: f64, seed: u64) -> Result<RunSpec, RunError> {
    let text = preparation::apply(
        &spec_text(args.grains, mu, seed, &args.tangential),
        &args.protocol,
        args.local_damping,
        &args.keys,
    )
    .map_err(|e| RunError::Invalid {
        path: PathBuf::from("<paper pile>"),
        key: "settle".into(),
        message: e.to_string(),
    })?;
    let path = Path::new("<paper pile>");
    RunSpec::from_str(
        &forcechain_run::config::with_sets(&text, &args.sets, path)?,
        path,
    )
}

/// Directory of one run, relative to DIR.
pub fn run_dir_name(law: &str, mu: f64, seed: u64) -> String {
    format!("runs/{law}/mu{mu:.3}-seed{seed}")
}

fn read_json(p: &Path) -> Option<Value> {
    serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
}

fn newer(a: &Path, b: &Path) -> bool {
    match (
        std::fs::metadata(a).and_then(|m| m.modified()),
        std::fs::metadata(b).and_then(|m| m.modified()),
    ) {
        (Ok(x), Ok(y)) => x >= y,
        _ => false,
    }
}

/// A progress line: above the bar on a terminal, a plain line otherwise (the bar
/// is hidden there), nothing with --quiet.
fn say(bar: &ProgressBar, args: &PaperArgs, line: String) {
    if args.quiet {
        return;
    }
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.println(line);
    } else {
        eprintln!("{line}");
    }
}

/// What every pile being settled reported last, shown on the sweep's bar (and, without a
/// terminal, as a plain line every minute).
#[derive(Default)]
struct SweepStatus {
    piles: std::collections::BTreeMap<usize, (f64, u64, RunProgress)>,
    last_line: Option<Instant>,
}

impl SweepStatus {
    fn line(&self) -> String {
        self.piles
            .values()
            .map(|(mu, seed, p)| {
                format!(
                    "μ = {mu} s{seed}: t = {:.2} s, KE {:.1e} (< {:.0e}), unbalanced {:.1e} (< {:.0e}), {:.0} steps/s",
                    p.sim_time_s,
                    p.kinetic_per_grain_mgd,
                    p.kinetic_threshold,
                    p.unbalanced_force_ratio,
                    p.unbalanced_threshold,
                    p.steps_per_s
                )
            })
            .collect::<Vec<_>>()
            .join(" | ")
    }
}

/// A hook that records pile `k`'s progress in `status` and shows it.
fn progress_hook(
    status: &Arc<Mutex<SweepStatus>>,
    bar: &ProgressBar,
    quiet: bool,
    k: usize,
    mu: f64,
    seed: u64,
) -> ProgressHook {
    let (status, bar) = (Arc::clone(status), bar.clone());
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    ProgressHook(Arc::new(move |p: &RunProgress| {
        if quiet {
            return;
        }
        let Ok(mut st) = status.lock() else { return };
        st.piles.insert(k, (mu, seed, *p));
        let line = st.line();
        if terminal {
            bar.set_message(line);
        } else if st
            .last_line
            .is_none_or(|t| t.elapsed().as_secs_f64() >= 60.0)
        {
            st.last_line = Some(Instant::now());
            eprintln!(
                "[{}/{} piles done] {line}",
                bar.position(),
                bar.length().unwrap_or(0)
            );
        }
    }))
}

/// Runs (or reuses) one pile and its analysis.
fn one(
    args: &PaperArgs,
    mu: f64,
    seed: u64,
    bar: &ProgressBar,
    hook: ProgressHook,
) -> Result<RunEntry, RunError> {
    let spec = spec_with(args, mu, seed)?;
    let rel = run_dir_name(&args.tangential, mu, seed);
    let dir = args.out.join(&rel);
    let run_json = dir.join("run.json");
    let done = read_json(&run_json)
        .is_some_and(|r| r["config"] == serde_json::to_value(&spec).unwrap_or_default());
    if !done {
        let resume = checkpoint::path(&dir).exists();
        say(
            bar,
            args,
            format!(
                "μ = {mu}, seed {seed}: {} ({} grains)",
                if resume {
                    "resuming from its checkpoint"
                } else {
                    "settling"
                },
                spec.grains.count
            ),
        );
        let opts = |resume| RunOptions {
            out: dir.clone(),
            resume,
            quiet: true,
            stop_after_steps: None,
            checkpoint_every: Some(args.checkpoint_every),
            progress: Some(hook.clone()),
            from: None,
        };
        match run(&spec, &opts(resume)) {
            Err(RunError::Checkpoint { .. }) if resume => run(&spec, &opts(false))?,
            r => r?,
        };
    }
    let an_dir = dir.join("analysis");
    let an_json = an_dir.join("analysis.json");
    if args.reanalyze || !(an_json.exists() && newer(&an_json, &run_json)) {
        say(bar, args, format!("μ = {mu}, seed {seed}: analysing"));
        forcechain_analysis::analyze_dir(&dir, &an_dir, &Default::default())
            .map_err(|e| RunError::Analysis(e.to_string()))?;
    }
    Ok(RunEntry {
        mu,
        seed,
        run: read_json(&run_json).unwrap_or_default(),
        analysis: read_json(&an_json).unwrap_or_default(),
        dir: rel,
    })
}

/// Runs the sweep and writes summary.json, summary.csv and report/index.html.
pub fn paper(args: &PaperArgs) -> Result<Vec<RunEntry>, RunError> {
    std::fs::create_dir_all(&args.out).map_err(|e| RunError::write(&args.out, e))?;
    let tasks: Vec<(f64, u64)> = cells::cells(args).iter().map(|c| (c.mu, c.seed)).collect();
    let bar = if args.quiet {
        ProgressBar::with_draw_target(Some(tasks.len() as u64), ProgressDrawTarget::hidden())
    } else {
        ProgressBar::new(tasks.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "paper [{elapsed_precise} ETA {eta_precise}] {bar:30} {pos}/{len} piles  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.tick();
    let queue = Mutex::new(tasks.iter().copied().enumerate().collect::<Vec<_>>());
    let results: Mutex<Vec<(usize, Result<RunEntry, RunError>)>> = Mutex::new(Vec::new());
    let status = Arc::new(Mutex::new(SweepStatus::default()));
    let jobs = args.jobs.max(1).min(tasks.len().max(1));
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let per_job = args.threads.unwrap_or((cores / jobs).max(1));
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(per_job).build();
                loop {
                    let next = queue.lock().ok().and_then(|mut q| {
                        if q.is_empty() {
                            None
                        } else {
                            Some(q.remove(0))
                        }
                    });
                    let Some((k, (mu, seed))) = next else { break };
                    if forcechain_run::run::stop_requested() {
                        break; // interrupted: start no further pile
                    }
                    bar.set_message(format!("running μ = {mu} seed {seed}"));
                    let hook = progress_hook(&status, &bar, args.quiet, k, mu, seed);
                    let r = match &pool {
                        Ok(p) => p.install(|| one(args, mu, seed, &bar, hook)),
                        Err(_) => one(args, mu, seed, &bar, hook),
                    };
                    if let Ok(mut st) = status.lock() {
                        st.piles.remove(&k);
                    }
                    bar.inc(1);
                    if let Ok(e) = &r {
                        let a = &e.analysis;
                        say(&bar, args, format!(
                            "μ = {mu}, seed {seed}: {} after {} steps; packing fraction {}, mean coordination {}",
                            e.run["stop_reason"].as_str().unwrap_or("?"),
                            e.run["steps"],
                            a["packing_fraction"].as_f64().map(|v| format!("{v:.3}")).unwrap_or("n/a".into()),
                            a["coordination"]["mean"].as_f64().map(|v| format!("{v:.2}")).unwrap_or("n/a".into()),
                        ));
                    }
                    if let Ok(mut v) = results.lock() {
                        v.push((k, r));
                    }
                }
            });
        }
    });
    bar.finish_and_clear();
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|r| r.0);
    if forcechain_run::run::stop_requested()
        || results
            .iter()
            .any(|r| matches!(r.1, Err(RunError::Interrupted(_))))
    {
        return Err(RunError::Interrupted(format!(
            "the sweep was interrupted: {} of {} piles finished, the others have checkpoints in {}. \
             Run the same `forcechain paper` command again to continue.",
            results.iter().filter(|r| r.1.is_ok()).count(),
            tasks.len(),
            args.out.display()
        )));
    }
    let mut entries = Vec::new();
    for (_, r) in results {
        entries.push(r?);
    }
    write_summary(args, &entries)?;
    report::write(args, &entries)?;
    Ok(entries)
}

/// Runs cell `k` of [`cells::cells`] only — its pile (resumed from its checkpoint
/// if it has one) and its analysis — into the sweep's directory layout; no summary.
pub fn run_cell(args: &PaperArgs, k: usize) -> Result<RunEntry, RunError> {
    let all = cells::cells(args);
    let cell = all.get(k).ok_or_else(|| RunError::Invalid {
        path: "--cell".into(),
        key: "cell".into(),
        message: format!(
            "expected a cell index in 0..={} (see --list-cells), got {k}",
            all.len() - 1
        ),
    })?;
    std::fs::create_dir_all(&args.out).map_err(|e| RunError::write(&args.out, e))?;
    let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::hidden());
    let status = Arc::new(Mutex::new(SweepStatus::default()));
    let hook = progress_hook(&status, &bar, args.quiet, k, cell.mu, cell.seed);
    let threads = args.threads.unwrap_or(0); // 0: rayon's default, every core
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p.install(|| one(args, cell.mu, cell.seed, &bar, hook)),
        Err(_) => one(args, cell.mu, cell.seed, &bar, hook),
    }
}

/// The gather step: summary.json, summary.csv and the report from the finished
/// cells, running no pile. Fails (naming them) when cells are not finished.
pub fn gather(args: &PaperArgs) -> Result<Vec<RunEntry>, RunError> {
    let mut entries = Vec::new();
    let mut missing = Vec::new();
    for c in cells::cells(args) {
        let dir = args.out.join(c.dir());
        let run = read_json(&dir.join("run.json"));
        let analysis = read_json(&dir.join("analysis/analysis.json"));
        let spec = serde_json::to_value(spec_with(args, c.mu, c.seed)?).unwrap_or_default();
        match (run, analysis) {
            (Some(run), Some(analysis)) if run["config"] == spec => entries.push(RunEntry {
                mu: c.mu,
                seed: c.seed,
                run,
                analysis,
                dir: c.dir(),
            }),
            _ => missing.push(c.index.to_string()),
        }
    }
    if !missing.is_empty() {
        return Err(RunError::Usage(format!(
            "{}: --gather: cells {} are not finished (no run.json of this sweep's pile with its \
             analysis); run them with --cell K, or run without --gather",
            args.out.display(),
            missing.join(", ")
        )));
    }
    write_summary(args, &entries)?;
    report::write(args, &entries)?;
    Ok(entries)
}

/// summary.json (settings, every run with its analysis, one ensemble per μ, and
/// [`laws::summary_json`]: the tangential laws run into the same DIR)
/// and summary.csv (one row per pile: the run's columns, then every number of
/// [`readings::numbers`]).
fn write_summary(args: &PaperArgs, entries: &[RunEntry]) -> Result<(), RunError> {
    let summary = serde_json::json!({
        "settings": args,
        "version": env!("CARGO_PKG_VERSION"),
        "runs": entries.iter().map(|e| serde_json::json!({
            "mu": e.mu, "seed": e.seed, "run": e.run, "analysis": e.analysis, "dir": e.dir,
        })).collect::<Vec<_>>(),
        "headline": comparison::headline_counts(&comparison::rows(&ensemble::ensembles(entries))),
        "ensembles": ensemble::ensembles(entries),
        "laws": laws::summary_json(args, entries),
    });
    let p = args.out.join("summary.json");
    std::fs::write(
        &p,
        serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n",
    )
    .map_err(|e| RunError::write(&p, e))?;
    let p = args.out.join("summary.csv");
    std::fs::write(&p, summary_csv(entries)).map_err(|e| RunError::write(&p, e))
}

/// The columns of summary.csv that come from run.json, in order.
const RUN_COLUMNS: [&str; 5] = [
    "steps",
    "sim_time_s",
    "wall_time_s",
    "grain_steps_per_s",
    "contacts",
];

fn summary_csv(entries: &[RunEntry]) -> String {
    let nums = readings::numbers();
    let mut csv = String::from("mu,seed,static_reached");
    for c in &RUN_COLUMNS {
        csv.push(',');
        csv.push_str(c);
    }
    for n in &nums {
        csv.push(',');
        csv.push_str(n.key);
    }
    csv.push('\n');
    let f = |v: Option<f64>| v.map(shortest).unwrap_or_default();
    for e in entries {
        let mut row = vec![
            shortest(e.mu),
            e.seed.to_string(),
            e.run["static_reached"].to_string(),
        ];
        row.extend(RUN_COLUMNS.iter().map(|c| f(e.run[*c].as_f64())));
        row.extend(nums.iter().map(|n| f((n.get)(&e.analysis))));
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    csv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's pile records the fields of the default configuration (values aside):
    /// it is the default configuration with structured edits, no key added or lost.
    #[test]
    fn the_paper_pile_has_the_default_configurations_fields() {
        let keys = |v: serde_json::Value| -> Vec<String> {
            let mut k: Vec<String> = v
                .as_object()
                .unwrap()
                .iter()
                .flat_map(|(t, s)| {
                    s.as_object()
                        .unwrap()
                        .keys()
                        .map(move |f| format!("{t}.{f}"))
                })
                .collect();
            k.sort();
            k
        };
        let default =
            RunSpec::from_str(forcechain_run::config::DEFAULT_TOML, Path::new("d")).unwrap();
        let paper = spec(1500, 0.3, 2, "mindlin-deresiewicz").unwrap();
        assert_eq!(
            keys(serde_json::to_value(paper).unwrap()),
            keys(serde_json::to_value(default).unwrap())
        );
    }

    #[test]
    fn summary_csv_keeps_its_columns_and_appends_new_ones() {
        // the header of earlier versions (a contract): new columns only after it
        const OLD: &str = "mu,seed,static_reached,steps,sim_time_s,wall_time_s,grain_steps_per_s,contacts,\
packing_fraction,coordination_mean,coordination_peak,coordination_mean_without_rattlers,pf_peak_f,k,alpha,beta,\
k_mle,alpha_mle,beta_mle,chain_length_lambda,theta_branch_k,theta_force_k,stress_range_ratio,chains,\
pf_layer_peak_f,";
        let e = RunEntry {
            mu: 0.75,
            seed: 2,
            run: serde_json::json!({"static_reached": true, "steps": 10}),
            analysis: serde_json::json!({"packing_fraction": 0.8, "pf_weighted": {"peak_f": 1.1}}),
            dir: String::new(),
        };
        let csv = summary_csv(&[e]);
        let mut lines = csv.lines();
        let head = lines.next().unwrap();
        assert!(head.starts_with(OLD), "{head}");
        assert!(head.contains(",pf_weighted_peak_f,"));
        let row: Vec<&str> = lines.next().unwrap().split(',').collect();
        let cols: Vec<&str> = head.split(',').collect();
        assert_eq!(row.len(), cols.len());
        let col = |name| row[cols.iter().position(|c| *c == name).unwrap()];
        assert_eq!(
            (col("mu"), col("seed"), col("static_reached")),
            ("0.75", "2", "true")
        );
        assert_eq!((col("steps"), col("packing_fraction")), ("10", "0.8"));
        assert_eq!((col("pf_weighted_peak_f"), col("k")), ("1.1", ""));
    }
}
