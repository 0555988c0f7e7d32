//! Grain files are read by column name through the one table reader (issue 15, item 5): a
//! run's grains.csv starts another run whatever the order of its columns, the LAMMPS export
//! reads grains.csv the same way, and a LAMMPS dump's atom columns are read by name.

use crate::common;

use common::{bin, run_ok, same_outputs, write_config};
use std::path::Path;

const PILE: &str =
    "[grains]\ncount = 40\nseed = 3\n[domain]\nwidth = 0.02\n[time]\nmax_time = 0.02\n";

/// grains.csv with its columns (header and every record) in the order `order` (indices).
fn permute_columns(src: &Path, dst: &Path, order: &[usize]) {
    let text = std::fs::read_to_string(src).unwrap();
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            order.iter().map(|&k| f[k]).collect::<Vec<_>>().join(",")
        })
        .collect();
    std::fs::write(dst, out.join("\n") + "\n").unwrap();
}

#[test]
fn a_runs_grains_start_another_run_in_any_column_order() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run_ok(&write_config(d, "pile.toml", PILE), &d.join("pile"), &[]);
    // as written (id and mass accepted, unread) and with the columns reversed
    std::fs::copy(d.join("pile/grains.csv"), d.join("as_written.csv")).unwrap();
    permute_columns(
        &d.join("pile/grains.csv"),
        &d.join("reversed.csv"),
        &[7, 6, 5, 4, 3, 2, 1, 0],
    );
    let rest = "[domain]\nwidth = 0.02\n[time]\nmax_time = 0.01\n[output]\ntrace = true\n";
    for name in ["as_written", "reversed"] {
        let cfg = format!("[grains]\nfile = \"{name}.csv\"\n{rest}");
        run_ok(
            &write_config(d, &format!("{name}.toml"), &cfg),
            &d.join(name),
            &[],
        );
    }
    same_outputs(&d.join("as_written"), &d.join("reversed"));
    // the run starts from the file's grains bit for bit: the trace's frame at t = 0
    // (t,id,x,y,vx,vy,omega) against grains.csv (id,x,y,vx,vy,omega,radius,mass)
    let (_, src) = common::read_csv(&d.join("pile/grains.csv"));
    let (_, trace) = common::read_csv(&d.join("reversed/trace_grains.csv"));
    let first: Vec<&Vec<f64>> = trace.iter().filter(|r| r[0] == 0.0).collect();
    assert_eq!(first.len(), src.len());
    for (t, g) in first.iter().zip(&src) {
        assert_eq!(t[1], g[0]);
        for k in 1..6 {
            assert_eq!(
                t[k + 1].to_bits(),
                g[k].to_bits(),
                "grain {}, column {k}",
                g[0]
            );
        }
    }
}

#[test]
fn lammps_export_reads_grains_by_column_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run_ok(&write_config(d, "pile.toml", PILE), &d.join("pile"), &[]);
    let export = |run: &Path, out: &Path| {
        bin()
            .arg("export-lammps")
            .arg(run)
            .arg("-o")
            .arg(out)
            .output()
            .unwrap()
    };
    assert!(export(&d.join("pile"), &d.join("lmp-a")).status.success());
    // the same run directory with grains.csv's columns shuffled
    std::fs::create_dir(d.join("shuffled")).unwrap();
    for f in ["run.json", "contacts.csv"] {
        std::fs::copy(d.join("pile").join(f), d.join("shuffled").join(f)).unwrap();
    }
    permute_columns(
        &d.join("pile/grains.csv"),
        &d.join("shuffled/grains.csv"),
        &[3, 0, 6, 2, 7, 1, 5, 4],
    );
    assert!(export(&d.join("shuffled"), &d.join("lmp-b"))
        .status
        .success());
    let data = |p: &Path| {
        let t = std::fs::read_to_string(p.join("pile.data")).unwrap();
        t.lines().skip(1).collect::<Vec<_>>().join("\n") // line 1 names the run directory
    };
    assert_eq!(data(&d.join("lmp-a")), data(&d.join("lmp-b")));
    // a misspelt column: exit 2, the file, the column and what was expected
    let g = std::fs::read_to_string(d.join("shuffled/grains.csv")).unwrap();
    std::fs::write(
        d.join("shuffled/grains.csv"),
        g.replacen("radius", "radious", 1),
    )
    .unwrap();
    let o = export(&d.join("shuffled"), &d.join("lmp-c"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("grains.csv:1:") && err.contains("`radius`") && err.contains("expected"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn lammps_atom_columns_are_read_by_name_in_any_order() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pairs = d.join("pairs.dump");
    std::fs::write(
        &pairs,
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n1\nITEM: ENTRIES c_ids[1] c_ids[2] c_pf[1] c_pf[2] c_pf[3] c_pf[4]\n1 2 0.0019 -0.5 0 0 \n",
    )
    .unwrap();
    let head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 0.01\n0 0.01\n-0.001 0.001\n";
    // LAMMPS's own layout (one blank, a trailing blank), and columns reordered and padded
    let a = d.join("a.dump");
    std::fs::write(
        &a,
        format!("{head}ITEM: ATOMS id type x y radius vx vy omegaz\n1 1 0.001 0.001 0.001 0 0 0 \n2 1 0.0029 0.001 0.001 0 0 0 \n"),
    )
    .unwrap();
    let b = d.join("b.dump");
    std::fs::write(
        &b,
        format!(
            "{head}ITEM: ATOMS radius   y x  id\n0.001  0.001 0.0029  2\n 0.001 0.001  0.001 1\n"
        ),
    )
    .unwrap();
    let fa = forcechain_run::lammps::read_frame(&a, &pairs).unwrap();
    let fb = forcechain_run::lammps::read_frame(&b, &pairs).unwrap();
    assert_eq!(fa, fb);
    assert_eq!(fa.contacts.len(), 1);
    // columns dist fx fy fz: the force on atom 1 is (−0.5, 0), so the force on j from i is
    // (0.5, 0) along n = (1, 0): f_n = 0.5 (compression), f_t = 0
    assert_eq!((fa.contacts[0].fn_, fa.contacts[0].ft), (0.5, 0.0));
    // a bad value: the file, its line (11: nine lines of head and header, then the records)
    std::fs::write(
        &b,
        format!("{head}ITEM: ATOMS radius y x id\n0.001 0.001 0.0029 2\n0.001 oops 0.001 1\n"),
    )
    .unwrap();
    let err = forcechain_run::lammps::read_frame(&b, &pairs)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("b.dump:11:") && err.contains("`y`") && err.contains("oops"),
        "{err}"
    );
    // a missing column
    std::fs::write(&b, format!("{head}ITEM: ATOMS id x y\n1 0.001 0.001\n")).unwrap();
    let err = forcechain_run::lammps::read_frame(&b, &pairs)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("b.dump:9:") && err.contains("`radius`"),
        "{err}"
    );
}
