//! `forcechain paper` as a Slurm job array (issue 16).
//!
//! The fast tests check the cell listing, `--cell`, `--gather` and the emitted
//! script's content. `sweep_on_a_real_single_node_slurm` starts a real Slurm
//! (Debian's slurm-wlm and munge, in README.md's install block; it needs root, and
//! without either it prints SKIPPED and passes, or fails with `CI` set): munged, slurmctld and
//! slurmd with a generated slurm.conf in a temporary directory, stopped by their
//! pids at the end. It submits the emitted array for a 600-grain sweep of two μ,
//! signals the running μ = 0.75 task as Slurm does before its time limit (it
//! checkpoints, requeues itself and resumes from its checkpoint), and
//! asserts that every pile's grains.csv and contacts.csv are byte-identical to the
//! same sweep run locally with `--jobs 2`, and summary.json equal but for the
//! wall-clock fields and the output directory.

use crate::common;

use common::bin;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const SWEEP: [&str; 8] = [
    "--grains",
    "600",
    "--friction",
    "0,0.75",
    "--jobs",
    "2",
    "--checkpoint-every",
    "0.2",
];

fn paper(out: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .arg("paper")
        .arg("-o")
        .arg(out)
        .args(SWEEP)
        .args(extra)
        .arg("--quiet")
        .output()
        .unwrap()
}

#[test]
fn list_cells_cell_and_gather_check_their_input() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    let o = paper(&out, &["--seeds", "2", "--list-cells"]);
    assert!(o.status.success());
    let list = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<&str> = list.lines().collect();
    assert_eq!(rows.len(), 5, "{list}");
    assert!(rows[3].starts_with("2\t0.75\t1\tmindlin-deresiewicz\tlattice\truns/"));
    let o = paper(&out, &["--seeds", "2", "--cell", "4"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--cell") && err.contains("0..=3"), "{err}");
    let o = paper(&out, &["--gather"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cells 0, 1 are not finished"), "{err}");
    let o = paper(&out, &["--emit-slurm", "s.sh", "--slurm-opt", "partition"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--slurm-opt"));
}

#[test]
fn emitted_script_has_the_array_the_signal_and_the_gather_job() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    let file = tmp.path().join("sweep.sh");
    let f = file.to_str().unwrap();
    let o = bin()
        .arg("paper")
        .arg("-o")
        .arg(&out)
        .args(["--seeds", "10", "--threads", "2", "--emit-slurm", f])
        .args([
            "--slurm-opt",
            "partition=short",
            "--slurm-opt",
            "time=3:00:00",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = std::fs::read_to_string(&file).unwrap();
    let out = std::fs::canonicalize(&out).unwrap();
    for line in [
        "#SBATCH --array=0-59",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --signal=B:USR1@120",
        "#SBATCH --requeue",
        "#SBATCH --open-mode=append",
        "#SBATCH --partition=short",
        // --slurm-opt time replaces the estimate (12000 grains on 2 threads: 66 min)
        "#SBATCH --time=3:00:00",
        &format!("#SBATCH --output={}/slurm/cell-%a.log", out.display()),
    ] {
        assert!(s.lines().any(|l| l == line), "no line {line:?} in\n{s}");
    }
    assert_eq!(s.matches("#SBATCH --time=").count(), 1, "{s}");
    assert!(s.contains("--dependency=afterany:\"$array\""), "{s}");
    assert!(s.contains("--gather"), "{s}");
    assert!(s.contains("--cell \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\""));
    assert!(s.contains("scontrol requeue"), "{s}");
    assert!(s.contains("'--seeds' '10'"), "{s}");
    let syntax = Command::new("bash").arg("-n").arg(&file).status().unwrap();
    assert!(syntax.success(), "bash -n rejects the script");
}

/// A Slurm cluster of this machine alone, in `dir`.
struct Cluster {
    dir: PathBuf,
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn must(c: &mut Command) -> String {
    let o = c.output().unwrap_or_else(|e| panic!("{c:?}: {e}"));
    assert!(
        o.status.success(),
        "{c:?} failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let m = dir.join("munge");
        std::fs::create_dir_all(&m).unwrap();
        std::fs::create_dir_all(dir.join("state")).unwrap();
        std::fs::create_dir_all(dir.join("spool")).unwrap();
        let key: Vec<u8> = (0..1024u32)
            .map(|i| (i.wrapping_mul(2654435761) >> 7) as u8)
            .collect();
        std::fs::write(m.join("munge.key"), key).unwrap();
        must(Command::new("chmod").arg("400").arg(m.join("munge.key")));
        let c = Cluster {
            dir: dir.to_path_buf(),
        };
        must(
            Command::new("munged")
                .arg("--force")
                .arg(format!("--socket={}", m.join("munge.socket").display()))
                .arg(format!("--key-file={}", m.join("munge.key").display()))
                .arg(format!("--pid-file={}", m.join("munged.pid").display()))
                .arg(format!("--log-file={}", m.join("munged.log").display()))
                .arg(format!("--seed-file={}", m.join("munged.seed").display())),
        );
        let host = must(Command::new("hostname").arg("-s")).trim().to_string();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let d = dir.display();
        let conf = format!(
            "ClusterName=forcechaintest\nSlurmctldHost={host}(127.0.0.1)\nSlurmUser=root\nSlurmdUser=root\n\
SlurmctldPort={p1}\nSlurmdPort={p2}\nAuthType=auth/munge\nCredType=cred/munge\n\
AuthInfo=socket={d}/munge/munge.socket\nStateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\nSlurmctldLogFile={d}/slurmctld.log\n\
SlurmdLogFile={d}/slurmd.log\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nSchedulerType=sched/backfill\n\
AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n\
JobAcctGatherType=jobacct_gather/none\nMpiDefault=none\nReturnToService=2\nKillWait=30\nMinJobAge=600\n\
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n\
PartitionName=local Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
            p1 = free_port(),
            p2 = free_port(),
        );
        std::fs::write(dir.join("slurm.conf"), conf).unwrap();
        must(c.cmd("slurmctld").arg("-i"));
        must(&mut c.cmd("slurmd"));
        let t = Instant::now();
        while !must(c.cmd("sinfo").args(["-h", "-o", "%t"])).contains("idle") {
            assert!(
                t.elapsed() < Duration::from_secs(60),
                "the node did not come up"
            );
            std::thread::sleep(Duration::from_millis(300));
        }
        c
    }

    fn cmd(&self, prog: &str) -> Command {
        let mut c = Command::new(prog);
        c.env("SLURM_CONF", self.dir.join("slurm.conf"));
        c
    }

    /// The states of the jobs still queued or running, e.g. "3_1 R".
    fn queue(&self) -> String {
        must(self.cmd("squeue").args(["-h", "-o", "%i %t"]))
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self.cmd("scancel").args(["--user", "root"]).status();
        for pid in ["slurmd.pid", "slurmctld.pid", "munge/munged.pid"] {
            if let Ok(p) = std::fs::read_to_string(self.dir.join(pid)) {
                let _ = Command::new("kill").arg(p.trim()).status();
            }
        }
    }
}

fn wall_clock(key: &str) -> bool {
    matches!(key, "wall_time_s" | "grain_steps_per_s" | "steps_per_s")
}

/// `v` without its wall-clock fields and settings.out.
fn strip(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.retain(|k, _| !wall_clock(k));
            m.values_mut().for_each(strip);
        }
        Value::Array(a) => a.iter_mut().for_each(strip),
        _ => {}
    }
}

/// Whether the sweep in `b` is the sweep in `a`: the same piles byte for byte and
/// the same summary.json but for wall-clock fields.
fn same_sweep(a: &Path, b: &Path) -> Result<(), String> {
    for cell in ["mu0.000-seed1", "mu0.750-seed1"] {
        for f in ["grains.csv", "contacts.csv"] {
            let rel = format!("runs/mindlin-deresiewicz/{cell}/{f}");
            let x = std::fs::read(a.join(&rel)).map_err(|e| format!("{rel}: {e}"))?;
            let y = std::fs::read(b.join(&rel)).map_err(|e| format!("{rel}: {e}"))?;
            if x != y {
                return Err(format!("{rel} differs"));
            }
        }
    }
    let read = |d: &Path| -> Result<Value, String> {
        let t = std::fs::read_to_string(d.join("summary.json")).map_err(|e| e.to_string())?;
        let mut v: Value = serde_json::from_str(&t).map_err(|e| e.to_string())?;
        v["settings"]["out"] = Value::Null;
        strip(&mut v);
        Ok(v)
    };
    if read(a)? != read(b)? {
        return Err("summary.json differs beyond its wall-clock fields".into());
    }
    Ok(())
}

#[test]
fn sweep_on_a_real_single_node_slurm() {
    if !common::have_slurm() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local");
    let t = Instant::now();
    let o = paper(&local, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let local_s = t.elapsed().as_secs_f64();

    let cluster = Cluster::start(&tmp.path().join("slurm"));
    let out = tmp.path().join("onslurm");
    let script = tmp.path().join("sweep.sh");
    let o = paper(
        &out,
        &[
            "--emit-slurm",
            script.to_str().unwrap(),
            "--slurm-opt",
            "partition=local",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = Instant::now();
    let said = must(cluster.cmd("bash").arg(&script));
    let array = said
        .split_whitespace()
        .nth(2)
        .unwrap_or_else(|| panic!("no job id in {said:?}"))
        .to_string();
    // requeue the μ = 0.75 task once it runs and has written a checkpoint
    let task = format!("{array}_1");
    let ckpt = out.join("runs/mindlin-deresiewicz/mu0.750-seed1/checkpoint.bin");
    while !(ckpt.exists() && cluster.queue().contains(&format!("{task} R"))) {
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "{task} never ran: {}",
            cluster.queue()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    // what Slurm sends 120 s before the time limit (--signal=B:USR1@120): the
    // script stops forcechain (checkpoint, exit 130) and requeues the task itself
    must(
        cluster
            .cmd("scancel")
            .args(["--batch", "--signal=USR1", &task]),
    );
    // Slurm holds a requeued job back for a while (its begin time is set ahead);
    // once it is pending again, let it start at once
    while !cluster.queue().contains(&format!("{task} PD")) {
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "{task} not requeued: {}",
            cluster.queue()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = cluster
        .cmd("scontrol")
        .args(["update", &format!("JobId={task}"), "StartTime=now"])
        .status();
    while !cluster.queue().trim().is_empty() {
        assert!(
            t.elapsed() < Duration::from_secs(900),
            "still queued: {}",
            cluster.queue()
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let slurm_s = t.elapsed().as_secs_f64();
    drop(cluster);
    let log = |n: &str| std::fs::read_to_string(out.join("slurm").join(n)).unwrap_or_default();
    let cell1 = log("cell-1.log");
    assert!(
        cell1.contains("μ = 0.75, seed 1: settling")
            && cell1.contains("resuming from its checkpoint"),
        "the requeued task did not resume from its checkpoint:\n{cell1}"
    );
    assert!(
        log("gather.log").contains("report:"),
        "gather: {}",
        log("gather.log")
    );
    eprintln!("600-grain sweep of two μ: {local_s:.1} s by `paper --jobs 2`, {slurm_s:.1} s on Slurm (with one requeue)");
    if let Err(e) = same_sweep(&local, &out) {
        panic!("Slurm's sweep differs from the local one: {e}");
    }

    // the comparison can fail: one byte changed in one cell's contacts.csv
    let f = out.join("runs/mindlin-deresiewicz/mu0.750-seed1/contacts.csv");
    let mut bytes = std::fs::read(&f).unwrap();
    let last = bytes.len() - 2;
    bytes[last] = if bytes[last] == b'1' { b'2' } else { b'1' };
    std::fs::write(&f, bytes).unwrap();
    assert_eq!(
        same_sweep(&local, &out),
        Err("runs/mindlin-deresiewicz/mu0.750-seed1/contacts.csv differs".into())
    );
}
