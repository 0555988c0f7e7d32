//! Arbitrary input never panics (issue 7, test 3): configuration text, grain CSV
//! files, run directories for the analysis, LAMMPS dumps, and checkpoint bytes.
//! Bounded: a few hundred cases each.

use forcechain_run::config::{read_grain_csv, RunSpec};
use proptest::prelude::*;
use std::path::Path;

const KEYS: [&str; 16] = [
    "count",
    "diameter",
    "seed",
    "youngs_modulus",
    "poisson_ratio",
    "friction",
    "restitution",
    "tangential",
    "width",
    "floor",
    "gravity",
    "step_fraction",
    "max_time",
    "stop",
    "trace",
    "x",
];
const TABLES: [&str; 8] = [
    "grains", "material", "contact", "domain", "floor", "time", "output", "[grain]",
];
const VALUES: [&str; 12] = [
    "1",
    "-1",
    "0",
    "0.5",
    "1e300",
    "nan",
    "inf",
    "\"flat\"",
    "\"static\"",
    "true",
    "[1, 2]",
    "{ a = 1 }",
];

fn toml_like() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            0..TABLES.len(),
            prop::collection::vec((0..KEYS.len(), 0..VALUES.len()), 0..5),
        ),
        0..6,
    )
    .prop_map(|tables| {
        let mut s = String::new();
        for (t, kv) in tables {
            s.push_str(&format!("[{}]\n", TABLES[t]));
            for (k, v) in kv {
                s.push_str(&format!("{} = {}\n", KEYS[k], VALUES[v]));
            }
        }
        s
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn config_parser_never_panics_on_arbitrary_text(s in ".{0,400}") {
        let _ = RunSpec::from_str(&s, Path::new("fuzz.toml"));
    }

    #[test]
    fn config_parser_never_panics_on_structured_input(s in toml_like()) {
        if let Ok(spec) = RunSpec::from_str(&s, Path::new("fuzz.toml")) {
            // whatever validates must be usable
            prop_assert!(spec.grains.diameter > 0.0 && spec.time.step_fraction > 0.0);
            prop_assert!(spec.material.poisson_ratio < 0.5);
        }
    }

    #[test]
    fn grain_csv_reader_never_panics(
        body in prop::collection::vec(prop_oneof![
            Just("x,y,radius".to_string()),
            Just("x,y,vx,vy,omega,radius,fixed".to_string()),
            "[0-9eE.,+-]{0,40}",
            ".{0,40}",
        ], 0..8)
    ) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("g.csv");
        std::fs::write(&p, body.join("\n")).unwrap();
        let _ = read_grain_csv(&p);
    }

    #[test]
    fn analysis_reader_never_panics(
        grains in prop::collection::vec("[0-9.,e-]{0,50}", 0..6),
        contacts in prop::collection::vec("[0-9.,e-]{0,60}", 0..6),
        json in prop_oneof![Just("{\"config\":{\"domain\":{\"width\":0.05}}}".to_string()), ".{0,30}"],
    ) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("grains.csv"), format!("id,x,y,vx,vy,omega,radius,mass\n{}", grains.join("\n"))).unwrap();
        std::fs::write(dir.path().join("contacts.csv"), format!("i,j,fn,ft,nx,ny,cx,cy,overlap,sliding\n{}", contacts.join("\n"))).unwrap();
        std::fs::write(dir.path().join("run.json"), json).unwrap();
        if let Ok(frame) = forcechain_analysis::read_run_dir(dir.path()) {
            let opts = forcechain_analysis::AnalyzeOptions { figures: false, ..Default::default() };
            let _ = forcechain_analysis::analyze(&frame, &opts);
        }
    }

    #[test]
    fn lammps_dump_readers_never_panic(
        atoms in prop::collection::vec(prop_oneof![
            Just("ITEM: BOX BOUNDS pp ff pp".to_string()),
            Just("0 0.05".to_string()),
            Just("ITEM: ATOMS id x y radius".to_string()),
            Just("ITEM: ATOMS id type x y radius vx vy omegaz".to_string()),
            "[0-9 .e-]{0,40}",
            ".{0,30}",
        ], 0..10),
        pairs in prop::collection::vec(prop_oneof![
            Just("ITEM: ENTRIES c_ids[1] c_ids[2] c_pf[1] c_pf[2] c_pf[3] c_pf[4]".to_string()),
            Just("ITEM: ENTRIES a b fx fy".to_string()),
            "[0-9 .e-]{0,40}",
            ".{0,30}",
        ], 0..10),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let (a, p) = (dir.path().join("atoms.dump"), dir.path().join("pairs.dump"));
        std::fs::write(&a, atoms.join("\n")).unwrap();
        std::fs::write(&p, pairs.join("\n")).unwrap();
        let _ = forcechain_run::lammps::read_frame(&a, &p);
    }

    #[test]
    fn checkpoint_reader_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200), magic in any::<bool>()) {
        let dir = tempfile::tempdir().unwrap();
        let mut b = if magic { b"FCCKPT\0\0\x01\0\0\0".to_vec() } else { Vec::new() };
        b.extend(bytes);
        std::fs::write(forcechain_run::checkpoint::path(dir.path()), b).unwrap();
        let r: Result<forcechain_run::checkpoint::Payload<forcechain_core::MdHistory>, _> =
            forcechain_run::checkpoint::read(dir.path(), 0);
        prop_assert!(r.is_err());
    }
}
