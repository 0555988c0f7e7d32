//! The skip logic of the tests that need a program from outside the workspace
//! (common/outside.rs): each such test is run again in its own process with a PATH that
//! holds none of them. Without `CI` it prints `SKIPPED: <what>, install with <command>`
//! and passes; with `CI=true`, as in `.ci/run`, it fails naming what is missing.

/// (test, what its SKIPPED line says is missing, whether it is quick without CI too: the
/// report's test runs its whole sweep before the browser part it skips)
const CASES: [(&str, &str, bool); 6] = [
    (
        "lammps_interop::exported_pile_has_the_same_forces_in_lammps_and_the_same_analysis",
        "LAMMPS (`lmp`) is not on PATH",
        true,
    ),
    (
        "bench_cmd::lammps_is_timed_on_the_same_pile_in_the_same_rounds",
        "LAMMPS (`lmp`) is not on PATH",
        true,
    ),
    (
        "trust::a_kill_at_each_write_of_the_frame_index_then_resume_is_byte_identical",
        "strace is not on PATH",
        true,
    ),
    ("slurm::sweep_on_a_real_single_node_slurm", SLURM, true),
    (
        "evolve_cmd::evolve_follows_a_settling_pile_and_reads_a_torn_store",
        "Chromium is not on PATH",
        true,
    ),
    (
        "paper_cmd::paper_sweep_resumes_makes_sense_and_renders",
        "Chromium is not on PATH",
        false,
    ),
];

/// What the Slurm test says on an empty PATH: as root the programs are missing, otherwise
/// root is (see `common::have_slurm`); the case is chosen by who runs this test.
const SLURM: &str = "<slurm>";

fn slurm_what() -> &'static str {
    if crate::common::is_root() {
        "Slurm and munge (munged, slurmctld, slurmd, sbatch, sinfo, squeue) are not on PATH"
    } else {
        "the single-node Slurm cluster needs root (its slurmd launches the jobs)"
    }
}

/// This test binary run on the one test `name` with an empty PATH; `ci` sets `CI=true`.
fn rerun(name: &str, empty: &std::path::Path, ci: bool) -> (bool, String) {
    let mut c = std::process::Command::new(std::env::current_exe().unwrap());
    c.args([name, "--exact", "--test-threads", "1"])
        .env("PATH", empty)
        .env_remove("CI");
    if ci {
        c.env("CI", "true");
    }
    let o = c.output().unwrap();
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        said.contains("running 1 test"),
        "{name} is not one test of this binary:\n{said}"
    );
    (o.status.success(), said)
}

#[test]
fn a_missing_program_skips_without_ci_and_fails_with_ci() {
    let empty = tempfile::tempdir().unwrap();
    for (name, what, quick) in CASES {
        let what = if what == SLURM { slurm_what() } else { what };
        if quick {
            let (ok, said) = rerun(name, empty.path(), false);
            assert!(ok, "{name} failed without CI on an empty PATH:\n{said}");
            let line = said
                .lines()
                .find(|l| l.starts_with("SKIPPED: "))
                .unwrap_or_else(|| panic!("{name} printed no SKIPPED line:\n{said}"));
            assert!(
                line.starts_with(&format!("SKIPPED: {what}, install with `")),
                "{line}"
            );
            assert!(line.contains(name), "{line}");
            assert!(said.contains("1 passed"), "{said}");
        }
        let (ok, said) = rerun(name, empty.path(), true);
        assert!(!ok, "{name} passed with CI=true on an empty PATH:\n{said}");
        assert!(
            said.contains(&format!("{what}, install with `")) && said.contains("CI is set"),
            "{name}:\n{said}"
        );
        assert!(!said.contains("SKIPPED: "), "{name}:\n{said}");
    }
}

/// The one place that decides: `have` passes what is found and tells `CI` apart.
#[test]
fn ci_is_read_as_set_or_not() {
    assert!(crate::common::have(true, "x", "y"));
    for (v, set) in [
        ("true", true),
        ("1", true),
        ("", false),
        ("0", false),
        ("false", false),
    ] {
        let o = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["outside_programs::skip_probe", "--exact", "--ignored"])
            .env("CI", v)
            .output()
            .unwrap();
        assert_eq!(!o.status.success(), set, "CI={v:?}: {o:?}");
    }
}

/// Run only by `ci_is_read_as_set_or_not`: a program that is never there.
#[test]
#[ignore = "a probe run by ci_is_read_as_set_or_not"]
fn skip_probe() {
    crate::common::have(false, "a probe", "nothing");
}
