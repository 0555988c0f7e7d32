//! Tests that need a program from outside the workspace (Chromium, Node.js with
//! playwright-core, LAMMPS, Slurm and munge, strace) or root. Such a test asks [`have`]
//! first: when what it needs is here it runs; when not, it prints one loud
//! `SKIPPED: <what>, install with <command>` line and passes, unless `CI` is set (as
//! `.ci/run` does), where it fails: CI proves that everything runs. Programs are looked
//! up on PATH only, so that a PATH without one makes it unavailable (the skip logic's own
//! test, `outside_programs`, does exactly that).

use std::io::Write;
use std::path::{Path, PathBuf};

/// README.md's install line for the Debian packages the tests use (its "Install" block).
pub const APT: &str = "sudo apt-get install -y chromium lammps slurm-wlm munge strace";

/// README.md's line for Node.js and npm (skipped there when an npm is already installed).
pub const NODE: &str = "sudo apt-get install -y nodejs npm";

/// Whether `CI` is set to anything but empty, `0` or `false` (`.ci/run` runs with `CI=true`).
pub fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

/// The first executable `name` in the directories of PATH.
pub fn on_path(name: &str) -> Option<PathBuf> {
    use std::os::unix::fs::PermissionsExt;
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| {
            std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
}

/// Whether this process runs as root (the owner of /proc/self is the effective user).
pub fn is_root() -> bool {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").is_ok_and(|m| m.uid() == 0)
}

/// `true` when `found`. Otherwise, with `CI` set, the test fails naming `what` and
/// `install`; without it, one `SKIPPED: <what>, install with <install>` line goes straight
/// to stderr (past the test harness's capture, so that it shows for a passing test) with
/// the test's name, and the caller returns (or skips the part that needs it) and passes.
pub fn have(found: bool, what: &str, install: &str) -> bool {
    if found {
        return true;
    }
    let test = std::thread::current().name().unwrap_or("?").to_string();
    assert!(
        !ci(),
        "{what}, install with {install} (CI is set, so a missing program fails the test {test})"
    );
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED: {what}, install with {install} [{test}; CI=true makes this a failure]"
    );
    false
}

/// The Chromium on PATH (`chromium`, `chromium-browser` or `google-chrome`).
pub fn find_chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find_map(on_path)
}

/// tests/browser, where `npm ci` installs playwright-core.
pub fn browser_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser")
}

/// Whether headless Chromium can be driven: Chromium on PATH (for the report's load check).
pub fn have_chromium() -> bool {
    have(
        find_chromium().is_some(),
        "Chromium is not on PATH",
        &format!("`{APT}` (README.md's install block)"),
    )
}

/// Whether the Playwright checks can run: Chromium and `node` on PATH and playwright-core
/// installed under tests/browser by `npm ci`.
pub fn have_browser() -> bool {
    if !have_chromium() {
        return false;
    }
    if !have(
        on_path("node").is_some(),
        "Node.js (`node`) is not on PATH",
        &format!("`{NODE}` (README.md's install block)"),
    ) {
        return false;
    }
    have(
        browser_dir().join("node_modules/playwright-core").exists(),
        "playwright-core is not installed under crates/cli/tests/browser",
        "`npm ci --prefix crates/cli/tests/browser` (README.md's install block)",
    )
}

/// Whether LAMMPS (`lmp`) is on PATH and answers `lmp -h`.
pub fn have_lammps() -> bool {
    let ok = on_path("lmp").is_some()
        && std::process::Command::new("lmp")
            .arg("-h")
            .output()
            .is_ok_and(|o| o.status.success());
    have(
        ok,
        "LAMMPS (`lmp`) is not on PATH",
        &format!("`{APT}` (README.md's install block)"),
    )
}

/// Whether strace is on PATH (to kill a run at a chosen system call).
pub fn have_strace() -> bool {
    have(
        on_path("strace").is_some(),
        "strace is not on PATH",
        &format!("`{APT}` (README.md's install block)"),
    )
}

/// The command that runs the Slurm test as root from a user's checkout: cargo builds as
/// the user and runs only the test binary through `sudo` (whose PATH has /usr/sbin).
pub const SLURM_AS_ROOT: &str =
    "CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER=sudo cargo test --release -p forcechain --test cli slurm::";

/// Whether a single-node Slurm can be started here: root, since slurmd launches the jobs
/// (asked first: for a user who is not root, installing Slurm would not help), then munged,
/// slurmctld, slurmd, sbatch, sinfo and squeue on PATH (root's PATH on Debian has /usr/sbin).
pub fn have_slurm() -> bool {
    if !have(
        is_root(),
        "the single-node Slurm cluster needs root (its slurmd launches the jobs)",
        &format!(
            "`{APT}`, then run this test as root: `{SLURM_AS_ROOT}` (README.md's Tests section)"
        ),
    ) {
        return false;
    }
    let missing: Vec<&str> = ["munged", "slurmctld", "slurmd", "sbatch", "sinfo", "squeue"]
        .into_iter()
        .filter(|b| on_path(b).is_none())
        .collect();
    have(
        missing.is_empty(),
        &format!("Slurm and munge ({}) are not on PATH", missing.join(", ")),
        &format!("`{APT}` (README.md's install block)"),
    )
}
