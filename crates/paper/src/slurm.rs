//! `forcechain paper --emit-slurm FILE`: the sweep as a Slurm job array, one task
//! per cell of [`super::cells`], and a gather job that runs after every task has
//! ended (`afterany`) and writes the summary and the report.
//!
//! The script submits itself: `bash FILE` runs `sbatch FILE` (the array) and then
//! `sbatch --dependency=afterany:<array> --wrap '<forcechain paper … --gather>'`.
//! Inside Slurm each task runs `forcechain paper … --cell $SLURM_ARRAY_TASK_ID`.
//! 120 s before its time limit Slurm sends the batch shell SIGUSR1
//! (`--signal=B:USR1@120`); the shell passes SIGTERM to forcechain, which writes
//! its checkpoint and exits 130, and the shell requeues the task
//! (`scontrol requeue`), which resumes the pile from that checkpoint. A task that
//! is cancelled or requeued by hand (`scancel`, `scontrol requeue`: SIGTERM to
//! every process of the task) checkpoints the same way; the shell then only
//! waits for forcechain and does not requeue.

use super::{cells::cells, PaperArgs};
use forcechain_run::error::RunError;
use std::fmt::Write as _;
use std::path::Path;

/// `--emit-slurm FILE`: writes the sbatch script of the sweep to `file`, with DIR made
/// absolute (tasks may start in another directory) and its log directory DIR/slurm
/// created; `opts` are the `--slurm-opt KEY=VALUE` words. Returns the number of cells.
pub fn emit(args: &PaperArgs, file: &Path, opts: &[String]) -> Result<usize, RunError> {
    let opts = opts
        .iter()
        .map(|o| parse_opt(o))
        .collect::<Result<Vec<_>, _>>()?;
    let logs = args.out.join("slurm");
    std::fs::create_dir_all(&logs).map_err(|e| RunError::write(&logs, e))?;
    let out = std::fs::canonicalize(&args.out).map_err(|e| RunError::Read {
        path: args.out.clone(),
        source: e,
    })?;
    let exe = std::env::current_exe()
        .map_err(|e| RunError::Usage(format!("cannot locate forcechain itself: {e}")))?;
    std::fs::write(file, script(args, &exe, &out, &opts)).map_err(|e| RunError::write(file, e))?;
    Ok(cells(args).len())
}

/// Steps to static assumed for the time limit: the undamped 12000-grain lattice
/// pile (`--local-damping 0`) ends after 1,844,600 steps, the default (damped after
/// its arrest) after 175,300; smaller piles take no more.
const STEPS: f64 = 1.85e6;
/// Grain-steps per second per thread assumed for the time limit: below the
/// 1.0–1.4e7 measured on one thread in README.md (12000 to 10⁶ grains), for slower nodes.
const RATE_PER_THREAD: f64 = 1.0e7;

/// The time limit of one task in minutes:
/// t = 3 · N · STEPS / (RATE_PER_THREAD · threads) / 60 + 10
/// (a factor 3 of margin over the estimate, plus 10 min for start-up and analysis).
pub fn time_limit_minutes(grains: usize, threads: usize) -> u64 {
    let s = 3.0 * grains as f64 * STEPS / (RATE_PER_THREAD * threads.max(1) as f64);
    (s / 60.0).ceil() as u64 + 10
}

/// `HH:MM:00` (hours may exceed 24; Slurm reads it as minutes and seconds from hours).
fn hms(minutes: u64) -> String {
    format!("{:02}:{:02}:00", minutes / 60, minutes % 60)
}

/// A word quoted for the POSIX shell.
pub fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// One `--slurm-opt KEY=VALUE`, checked: KEY is a long sbatch option name.
pub fn parse_opt(opt: &str) -> Result<(String, String), RunError> {
    let bad = |m: &str| {
        RunError::Invalid {
        path: "--slurm-opt".into(),
        key: "slurm-opt".into(),
        message: format!("expected KEY=VALUE with KEY an sbatch long option (e.g. partition=short), {m}, got {opt:?}"),
    }
    };
    let (k, v) = opt.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let k = k.trim_start_matches("--");
    if k.is_empty() || !k.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
        return Err(bad("a bad KEY"));
    }
    if v.contains(['\n', '\r']) {
        return Err(bad("a line break in VALUE"));
    }
    Ok((k.to_string(), v.to_string()))
}

/// The `forcechain paper` words that name the sweep (everything but the cell).
fn paper_words(args: &PaperArgs, out: &Path) -> Vec<String> {
    let fr: Vec<String> = args.friction.iter().map(|m| m.to_string()).collect();
    [
        "paper",
        "--out",
        &out.display().to_string(),
        "--grains",
        &args.grains.to_string(),
        "--friction",
        &fr.join(","),
        "--seeds",
        &args.seeds.to_string(),
        "--tangential",
        &args.tangential,
        "--protocol",
        &args.protocol,
        "--local-damping",
        &args.local_damping.to_string(),
        "--jobs",
        &args.jobs.to_string(),
        "--checkpoint-every",
        &args.checkpoint_every.to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(key_words(&args.keys))
    .chain(
        args.sets
            .iter()
            .flat_map(|s| ["--set".to_string(), s.clone()]),
    )
    .collect()
}

/// The protocol-key flags of the sweep that were given (absent ones stay absent).
fn key_words(k: &super::preparation::ProtocolKeys) -> Vec<String> {
    let mut w = vec![];
    if let Some(f) = &k.floor {
        w.extend(["--floor".to_string(), f.clone()]);
    }
    if let Some(s) = &k.damping_start {
        w.extend(["--damping-start".to_string(), s.clone()]);
    }
    for (flag, v) in [
        ("--roughness", k.roughness),
        ("--drop-height", k.drop_height),
        ("--entry-speed", k.entry_speed),
        ("--rain-rate", k.rain_rate),
        ("--gas-fraction", k.gas_fraction),
        ("--arrest-kinetic", k.arrest_kinetic),
    ] {
        if let Some(v) = v {
            w.extend([flag.to_string(), v.to_string()]);
        }
    }
    w
}

/// The `#SBATCH` options of the array: ours, each replaced by the `--slurm-opt`
/// of the same KEY, then the other `--slurm-opt`s.
fn directives(args: &PaperArgs, logs: &Path, opts: &[(String, String)]) -> Vec<(String, String)> {
    let n = cells(args).len();
    let threads = args.threads.unwrap_or(1);
    let minutes = time_limit_minutes(args.grains, threads);
    let mut own: Vec<(String, String)> = [
        ("job-name", "forcechain-paper".to_string()),
        ("array", format!("0-{}", n - 1)),
        ("cpus-per-task", threads.to_string()),
        ("time", hms(minutes)),
        ("signal", "B:USR1@120".into()),
        ("requeue", String::new()),
        ("open-mode", "append".into()),
        ("output", logs.join("cell-%a.log").display().to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    for (k, v) in opts {
        match own.iter_mut().find(|o| &o.0 == k) {
            Some(o) => o.1 = v.clone(),
            None => own.push((k.clone(), v.clone())),
        }
    }
    own
}

/// The sbatch script of the sweep. `exe` is the forcechain binary the tasks run;
/// `opts` (from `--slurm-opt`) replace the script's own option of the same KEY
/// and are added to the gather job too (e.g. partition, account).
pub fn script(args: &PaperArgs, exe: &Path, out: &Path, opts: &[(String, String)]) -> String {
    let n = cells(args).len();
    let logs = out.join("slurm");
    let own = directives(args, &logs, opts);
    let words = paper_words(args, out);
    let q = |w: &[String]| w.iter().map(|s| sh_quote(s)).collect::<Vec<_>>().join(" ");
    let exe_q = sh_quote(&exe.display().to_string());
    let user: Vec<String> = opts
        .iter()
        .map(|(k, v)| sh_quote(&format!("--{k}={v}")))
        .collect();
    let mut s = String::new();
    let _ = write!(
        s,
        "#!/bin/bash\n\
# forcechain paper as a Slurm job array (written by forcechain {ver} --emit-slurm).\n\
# {n} cells, one task each: task K runs cell K of `forcechain paper ... --list-cells`\n\
# (mu outer, seed inner: K = i_mu * {seeds} + seed - 1).\n\
# Submit with:   bash THIS_FILE\n\
#   it submits this file as the array, then the gather job (summary.json,\n\
#   summary.csv, report/) with --dependency=afterany on the array.\n\
# A task near its time limit gets SIGUSR1 120 s before it, checkpoints and requeues\n\
# itself; a requeued task resumes its pile from the checkpoint. Submitting again\n\
# reuses every finished pile. Logs: {logs}/cell-K.log, gather.log.\n",
        ver = env!("CARGO_PKG_VERSION"),
        seeds = args.seeds,
        logs = logs.display(),
    );
    for (k, v) in &own {
        let _ = if v.is_empty() {
            writeln!(s, "#SBATCH --{k}")
        } else {
            writeln!(s, "#SBATCH --{k}={v}")
        };
    }
    let _ = write!(
        s,
        r#"set -u
FORCECHAIN={exe_q}
PAPER=({words})
if [ -z "${{SLURM_ARRAY_TASK_ID:-}}" ]; then
  mkdir -p {logs_q} || exit 1
  array=$(sbatch --parsable "$0") || exit 1
  array=${{array%%;*}}
  gather=$(sbatch --parsable --job-name=forcechain-gather --dependency=afterany:"$array" \
    --cpus-per-task=1 --time=01:00:00 --output={gather_log} {user} \
    --wrap "$(printf '%q ' "$FORCECHAIN" "${{PAPER[@]}}")--gather") || exit 1
  echo "array job $array ({n} cells), gather job ${{gather%%;*}}"
  exit 0
fi
requeue=0
pid=
trap 'requeue=1; [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null' USR1
trap ':' TERM  # scancel and requeue signal forcechain too: it checkpoints, exits 130
"$FORCECHAIN" "${{PAPER[@]}}" --cell "$SLURM_ARRAY_TASK_ID" --threads "${{SLURM_CPUS_PER_TASK:-1}}" &
pid=$!
wait "$pid"; rc=$?
while kill -0 "$pid" 2>/dev/null; do wait "$pid"; rc=$?; done
if [ "$requeue" = 1 ] && [ "$rc" = 130 ]; then
  scontrol requeue "${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}"
fi
exit "$rc"
"#,
        words = q(&words),
        logs_q = sh_quote(&logs.display().to_string()),
        gather_log = sh_quote(&logs.join("gather.log").display().to_string()),
        user = user.join(" "),
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limit_follows_the_pile_size() {
        // 3 · 12000 · 1.85e6 / 1e7 = 6660 s = 111 min, + 10
        assert_eq!(time_limit_minutes(12000, 1), 121);
        // 3 · 1500 · 1.85e6 / 2e7 = 416.25 s → 7 min, + 10
        assert_eq!(time_limit_minutes(1500, 2), 17);
        assert_eq!(hms(121), "02:01:00");
    }

    #[test]
    fn slurm_opts_are_checked() {
        assert_eq!(
            parse_opt("partition=short").unwrap(),
            ("partition".into(), "short".into())
        );
        assert_eq!(parse_opt("--time=5").unwrap().0, "time");
        assert!(parse_opt("partition").is_err());
        assert!(parse_opt("a b=c").is_err());
        assert!(parse_opt("x=1\n#SBATCH --y").is_err());
    }

    #[test]
    fn quoting_survives_single_quotes() {
        assert_eq!(sh_quote("a'b"), r"'a'\''b'");
    }
}
