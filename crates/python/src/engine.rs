//! `run`: the command line's run loop on a worker thread, the calling Python thread kept free
//! to call the progress callback and to notice Ctrl-C.
//!
//! The engine never touches Python. The calling thread waits on a channel with the GIL
//! released, and every 50 ms (and at every progress report) takes it back briefly to run
//! Python's signal handlers. A KeyboardInterrupt there, or any exception from the progress
//! callback, asks the run for the command line's clean stop (finish the step, write the
//! checkpoint); the exception is raised once the run has returned, so `resume=True`
//! continues exactly where it stopped.

use crate::errors;
use forcechain_run::config::RunSpec;
use forcechain_run::error::RunError;
use forcechain_run::run::{ProgressHook, RunOptions, RunProgress, RunRecord};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender};
use std::sync::Arc;
use std::time::Duration;

/// How often the waiting thread looks at Python's signals.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The resolved configuration of `config`, given as `kind`: "path" (a TOML file), "toml"
/// (TOML text) or "json" (JSON text of the TOML file's tables, e.g. from a dict).
fn spec_of(config: &str, kind: &str) -> Result<RunSpec, PyErr> {
    match kind {
        "path" => RunSpec::from_file(Path::new(config)).map_err(errors::cli),
        "toml" => RunSpec::from_str(config, Path::new("<config string>")).map_err(errors::cli),
        "json" => {
            let name = "<config dict>";
            let v: serde_json::Value = serde_json::from_str(config)
                .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
            let text = toml::to_string(&v).map_err(|e| {
                PyValueError::new_err(format!("{name}: not expressible as TOML: {e}"))
            })?;
            RunSpec::from_str(&text, Path::new(name)).map_err(errors::cli)
        }
        _ => Err(PyValueError::new_err(format!(
            "config kind: expected \"path\", \"toml\" or \"json\", got {kind:?}"
        ))),
    }
}

/// Validates a configuration and returns it fully resolved, as JSON (`forcechain config check`).
#[pyfunction]
pub fn check_config(config: &str, kind: &str) -> PyResult<String> {
    let spec = spec_of(config, kind)?;
    serde_json::to_string(&spec).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// What the run's thread tells the waiting thread.
enum Msg {
    /// A check of the stop rule; the run waits for the reply.
    Progress(RunProgress, SyncSender<()>),
    /// The run returned.
    Done(Box<Result<RunRecord, RunError>>),
}

/// The progress quantities as a dict (those of the command line's progress bar).
fn progress_dict<'py>(
    py: Python<'py>,
    p: &RunProgress,
    max_steps: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("step", p.step)?;
    d.set_item("max_steps", max_steps)?;
    d.set_item("sim_time_s", p.sim_time_s)?;
    d.set_item("kinetic_per_grain_mgd", p.kinetic_per_grain_mgd)?;
    d.set_item("kinetic_threshold", p.kinetic_threshold)?;
    d.set_item("unbalanced_force_ratio", p.unbalanced_force_ratio)?;
    d.set_item("unbalanced_threshold", p.unbalanced_threshold)?;
    d.set_item("steps_per_s", p.steps_per_s)?;
    Ok(d)
}

/// Steps at most: ⌈max_time / Δt⌉, as the run loop computes it.
fn max_steps(spec: &RunSpec) -> u64 {
    let (_, _, particles) = forcechain_run::run::build(spec);
    let t = forcechain_run::run::timing(spec, &particles);
    (spec.time.max_time / t.dt).ceil() as u64
}

/// Waits for the run, serving progress reports and Python's signals; returns the run's result
/// and the first Python exception raised meanwhile (after which the run was asked to stop).
fn wait(
    py: Python<'_>,
    mut rx: Receiver<Msg>,
    progress: Option<&Bound<'_, PyAny>>,
    max_steps: u64,
) -> (Result<RunRecord, RunError>, Option<PyErr>) {
    let mut pending: Option<PyErr> = None;
    let fail = |e: PyErr, pending: &mut Option<PyErr>| {
        if pending.is_none() {
            *pending = Some(e);
            forcechain_run::run::request_stop();
        }
    };
    loop {
        let (msg, back) = py.detach(move || (rx.recv_timeout(SIGNAL_POLL), rx));
        rx = back;
        match msg {
            Ok(Msg::Progress(p, ack)) => {
                if let (Some(cb), None) = (progress, &pending) {
                    let called = progress_dict(py, &p, max_steps).and_then(|d| cb.call1((d,)));
                    if let Err(e) = called {
                        fail(e, &mut pending);
                    }
                }
                let _ = ack.send(());
            }
            Ok(Msg::Done(r)) => return (*r, pending),
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                let e = RunError::Usage("the run's thread ended without a result".into());
                return (Err(e), pending);
            }
        }
        if let Err(e) = py.check_signals() {
            fail(e, &mut pending);
        }
    }
}

/// Settles a pile: the configuration `config` of kind `kind` (see [`spec_of`]) into `out`,
/// as `forcechain run CONFIG -o OUT [--resume] [--threads N]`; returns run.json's text.
/// `progress(dict)` is called at every check of the stop rule; `from_pile` starts a
/// loading run from a finished pile (`--from PILE_DIR`).
#[pyfunction]
#[pyo3(signature = (config, kind, out, threads=None, resume=false, progress=None, from_pile=None))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    config: &str,
    kind: &str,
    out: PathBuf,
    threads: Option<usize>,
    resume: bool,
    progress: Option<Bound<'_, PyAny>>,
    from_pile: Option<PathBuf>,
) -> PyResult<String> {
    let spec = spec_of(config, kind)?;
    let pool = match threads {
        Some(0) => {
            return Err(errors::bad_argument(
                "threads",
                "expected at least 1".into(),
            ))
        }
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
        ),
        None => None,
    };
    let limit = max_steps(&spec);
    let (tx, rx) = mpsc::channel::<Msg>();
    let hook = progress.is_some().then(|| {
        let tx = tx.clone();
        ProgressHook(Arc::new(move |p: &RunProgress| {
            let (ack, wait_ack) = mpsc::sync_channel(1);
            if tx.send(Msg::Progress(*p, ack)).is_ok() {
                let _ = wait_ack.recv();
            }
        }))
    });
    let opts = RunOptions {
        out,
        resume,
        quiet: true,
        stop_after_steps: None,
        checkpoint_every: None,
        progress: hook,
        from: from_pile,
    };
    forcechain_run::run::clear_stop_request();
    let worker = std::thread::spawn(move || {
        let go = || forcechain_run::run::run(&spec, &opts);
        let r = match &pool {
            Some(p) => p.install(go),
            None => go(),
        };
        drop(opts);
        let _ = tx.send(Msg::Done(Box::new(r)));
    });
    let (result, pending) = wait(py, rx, progress.as_ref(), limit);
    let joined = py.detach(move || worker.join());
    forcechain_run::run::clear_stop_request();
    if joined.is_err() {
        return Err(PyRuntimeError::new_err("the run's thread panicked"));
    }
    finish(result, pending)
}

/// The run's result, or the exception to raise: a KeyboardInterrupt with the command line's
/// message (and how to resume from Python), the callback's own exception, or the run's error.
fn finish(result: Result<RunRecord, RunError>, pending: Option<PyErr>) -> PyResult<String> {
    Python::attach(|py| match (result, pending) {
        (Err(RunError::Interrupted(m)), Some(e)) if e.is_instance_of::<PyKeyboardInterrupt>(py) => {
            Err(PyKeyboardInterrupt::new_err(format!(
                "{m} (from Python: forcechain.run(config, out, resume=True))"
            )))
        }
        (_, Some(e)) => Err(e),
        (Err(e), None) => Err(errors::cli(e)),
        (Ok(record), None) => {
            serde_json::to_string(&record).map_err(|e| PyRuntimeError::new_err(e.to_string()))
        }
    })
}
