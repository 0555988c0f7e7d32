//! Every key, column and file that the commands write is named in docs/outputs.md.
//!
//! Runs small piles, analyses one, runs a one-pile `paper` sweep, and collects
//! - the configuration keys: every `[table]` and `table.key` of `config default`, commented
//!   keys included, and every key of `config check` (the resolved JSON) of the default and of
//!   a rain, rough-floor and a gas configuration (whose `[deposit]` and `floor.roughness` are
//!   recorded only when used);
//! - every dotted key path of run.json (its `config.<key>` checked as the configuration key
//!   `<key>`), analysis.json, summary.json and bench-free outputs (arrays of objects as
//!   `name[].key`; the members of a fit object, one with `formula` and `converged`, as
//!   `<fit>.key`, and of an angle fit, one with `formula` and `k_rad_per_f`, as
//!   `<angle_fit>.key`, since a dozen fits share them);
//! - every CSV header column of the run (grains, contacts, traces), of analyze and of
//!   summary.csv, every array name of the VTP files, every figure, every file written;
//!
//! and asserts that docs/outputs.md documents each one in the section whose heading names its
//! file (from a heading line containing e.g. `` `run.json` `` to the next heading of the same
//! or a higher level): in backticks in the first cell of a table row, or in a heading (a
//! mention in prose does not count), failing with the list of every missing one.
//!
//! Data rather than names: analysis.json has no map keyed by values (`units`, `<fit>.stderr`
//! and `<fit>.extra` are keyed by names, checked as such). summary.json's `runs[].run` and
//! `runs[].analysis` are whole run.json and analysis.json files (checked above, not again);
//! its `ensembles[].mean|sd|n` and `laws.ensembles[].mean|sd|n` are maps keyed by the
//! numbers of a pile (summary.csv's columns and the laws' `steps_to_static`, `wall_time_s`):
//! their keys are checked as names anywhere in the `forcechain paper` section.

use crate::common;

use common::{bin, write_config};
use forcechain_run::config::edit::Edit;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// docs/outputs.md.
fn doc() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/outputs.md");
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The section of `doc` whose heading line contains `needle`: from that heading to the
/// next heading of the same or a higher level (fenced code blocks are not headings).
fn section<'a>(doc: &'a str, needle: &str) -> Option<&'a str> {
    let mut fenced = false;
    let mut start: Option<(usize, usize)> = None;
    let mut offset = 0;
    for line in doc.split_inclusive('\n') {
        let here = offset;
        offset += line.len();
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let level = line.chars().take_while(|&c| c == '#').count();
        if fenced || level == 0 || !line[level..].starts_with(' ') {
            continue;
        }
        match start {
            None if line.contains(needle) => start = Some((here, level)),
            Some((s, l)) if level <= l => return Some(&doc[s..here]),
            _ => {}
        }
    }
    start.map(|(s, _)| &doc[s..])
}

/// The names a section defines: the backticked names of its heading lines and of the first
/// cell of each table row (prose merely mentions a name; it does not document it).
fn defined(section: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut fenced = false;
    for line in section.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        let cell = if fenced {
            continue;
        } else if line.starts_with('#') {
            line
        } else if let Some(row) = line.strip_prefix('|') {
            // up to the first unescaped `|`
            let mut end = row.len();
            let mut prev = ' ';
            for (k, ch) in row.char_indices() {
                if ch == '|' && prev != '\\' {
                    end = k;
                    break;
                }
                prev = ch;
            }
            &row[..end]
        } else {
            continue;
        };
        out.extend(cell.split('`').skip(1).step_by(2).map(String::from));
    }
    out
}

/// What was checked and what is missing.
struct Checks<'a> {
    doc: &'a str,
    /// (heading, name) pairs checked, each once.
    checked: BTreeSet<(String, String)>,
    /// Headings not found.
    no_section: BTreeSet<String>,
    missing: Vec<String>,
}

impl Checks<'_> {
    /// Each of `names` must be defined (see [`defined`]) in the section headed by `heading`.
    fn names<'n>(&mut self, heading: &str, names: impl IntoIterator<Item = &'n str>) {
        let text = section(self.doc, heading);
        if text.is_none() {
            self.no_section.insert(heading.to_string());
        }
        let defined = defined(text.unwrap_or(""));
        for name in names {
            if !self.checked.insert((heading.to_string(), name.to_string())) {
                continue;
            }
            if !defined.contains(name) {
                self.missing.push(format!("{heading}: `{name}`"));
            }
        }
    }
}

/// Runs `cmd` to success and returns its stdout.
fn output(cmd: &mut Command) -> String {
    let o = cmd.output().unwrap();
    assert!(
        o.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Waits for a spawned command and asserts its success.
fn wait(name: &str, child: Child) {
    let o = child.wait_with_output().unwrap();
    assert!(
        o.status.success(),
        "{name} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `forcechain run CONFIG -o OUT --quiet --threads 1`, started.
fn spawn_run(config: &Path, out: &Path) -> Child {
    bin()
        .arg("run")
        .arg(config)
        .arg("-o")
        .arg(out)
        .args(["--quiet", "--threads", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn read_json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap()
}

/// The members of a fit object are documented once, under a template name.
fn template(v: &Value) -> Option<&'static str> {
    let m = v.as_object()?;
    if !m.contains_key("formula") {
        None
    } else if m.contains_key("converged") {
        Some("<fit>")
    } else if m.contains_key("k_rad_per_f") {
        Some("<angle_fit>")
    } else {
        None
    }
}

/// Every dotted key path of `v` under `at` into `out`; paths for which `opaque` holds are
/// listed but not entered.
fn paths(v: &Value, at: &str, opaque: &dyn Fn(&str) -> bool, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                out.insert(p.clone());
                if !opaque(&p) {
                    paths(x, template(x).unwrap_or(&p), opaque, out);
                }
            }
        }
        Value::Array(a) => {
            for x in a.iter().filter(|x| x.is_object() || x.is_array()) {
                paths(x, &format!("{at}[]"), opaque, out);
            }
        }
        _ => {}
    }
}

fn json_paths(v: &Value) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    paths(v, "", &|_| false, &mut out);
    out
}

/// `[table]` headers and `table.key` keys of a configuration's text, commented or not.
fn config_text_keys(text: &str) -> (Vec<String>, Vec<String>) {
    let (mut tables, mut keys) = (Vec::new(), Vec::new());
    let mut table = String::new();
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
            .collect()
    };
    for line in text.lines() {
        let l = line.strip_prefix('#').map_or(line, str::trim_start);
        if let Some(rest) = l.strip_prefix("[[") {
            // an array of tables: its keys are documented as `name[].key`
            let name = ident(rest);
            if !name.is_empty() && rest[name.len()..].starts_with("]]") {
                table = format!("{name}[]");
                tables.push(format!("[[{name}]]"));
            }
            continue;
        }
        if let Some(rest) = l.strip_prefix('[') {
            let name = ident(rest);
            if !name.is_empty() && rest[name.len()..].starts_with(']') {
                table = name;
                tables.push(format!("[{table}]"));
            }
            continue;
        }
        let key = ident(l);
        if !key.is_empty() && !table.is_empty() && l[key.len()..].trim_start().starts_with('=') {
            keys.push(format!("{table}.{key}"));
        }
    }
    (tables, keys)
}

/// The header columns of a CSV file.
fn csv_header(p: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    text.lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(String::from)
        .collect()
}

/// The `Name="…"` of every data array of a VTP file but VTK's own (points, cells).
fn vtp_arrays(p: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(p).unwrap();
    text.split("Name=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .filter(|n| !["Points", "connectivity", "offsets"].contains(n))
        .map(String::from)
        .collect()
}

/// Every file under `dir`, as paths relative to it (`/`-separated), except under `skip`.
fn files(dir: &Path, skip: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut todo = vec![PathBuf::new()];
    while let Some(rel) = todo.pop() {
        for e in std::fs::read_dir(dir.join(&rel)).unwrap() {
            let e = e.unwrap();
            let r = rel.join(e.file_name());
            let name = r.to_string_lossy().replace('\\', "/");
            if skip.contains(&name.as_str()) {
                continue;
            }
            if e.file_type().unwrap().is_dir() {
                todo.push(r);
            } else {
                out.push(name);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_output_key_and_column_is_documented() {
    let t0 = std::time::Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let default = output(bin().args(["config", "default"]));

    // the piles: the default's protocol at 300 grains (capped at 2 s simulated; static
    // after 0.44 s), a small rain on a rough floor (run.json's rain_complete_step), two
    // traced grains, and a one-pile paper sweep, all at once
    let pile = write_config(
        d,
        "pile.toml",
        &Edit::parse(&default)
            .unwrap()
            .set("grains", "count", 300i64)
            .set("domain", "width", 0.04)
            .set("time", "max_time", 2.0)
            .text(),
    );
    let rain = write_config(
        d,
        "rain.toml",
        "[grains]\ncount = 40\n[domain]\nwidth = 0.02\nfloor = \"rough\"\n\
         [floor]\nroughness = 1.0\n[deposit]\nprotocol = \"rain\"\n\
         [time]\nstop = \"max_time\"\nmax_time = 0.35\n",
    );
    let gas = write_config(
        d,
        "gas.toml",
        "[grains]\ncount = 300\n[domain]\nwidth = 0.04\n[deposit]\nprotocol = \"gas\"\n",
    );
    let trace = write_config(
        d,
        "trace.toml",
        "[[grain]]\nx = 0.005\ny = 0.00125\n[[grain]]\nx = 0.005\ny = 0.004\n\
         [domain]\nwidth = 0.01\n[time]\nstop = \"max_time\"\nmax_time = 0.002\n\
         [output]\ntrace = true\n",
    );
    // a silo with a servo lid, a servo body and a free body placed among the grains, with
    // rolling resistance and cohesion (the keys, columns and records they add)
    let drivers = write_config(
        d,
        "drivers.toml",
        "[grains]\ncount = 30\n[domain]\nwidth = 0.015\nsides = \"walls\"\n\
         [material]\nrolling_friction = 0.05\nsurface_energy = 0.01\n\
         [contact]\nrolling = \"epsd\"\ncohesion = \"dmt\"\n[floor]\nrolling_friction = 0.1\n\
         [side_walls]\nfriction = 0.3\nrolling_friction = 0.02\n[time]\nstop = \"max_time\"\nmax_time = 0.01\n\
         [output]\nrecord_every = 500\nframes_every = 0.005\n[start]\nremove_overlapping = true\n\
         [[wall]]\npoint = [0.0, 0.03]\nnormal = [0.0, -1.0]\nmotion = \"servo\"\n\
         target = 0.01\ngain = 0.5\nmax_speed = 0.01\n\
         [[body]]\ncentre = [0.0075, 0.005]\nradius = 0.002\nmotion = \"servo\"\n\
         direction = [0.0, -1.0]\ntarget = 0.01\ngain = 0.5\nmax_speed = 0.01\n\
         [[body]]\ncentre = [0.004, 0.01]\nradius = 0.002\nrigid = true\nmotion = \"free\"\nmass = 0.001\n",
    );
    // a refilled silo whose outlet clogs (segments, the outflow, its logs and arches)
    let silo = write_config(
        d,
        "silo.toml",
        "[grains]\ncount = 300\n[domain]\nwidth = 0.05\nfloor = \"none\"\nsides = \"walls\"\n\
         [[wall]]\nfrom = [0.0, 0.0]\nto = [0.0219, 0.0]\n[[wall]]\nfrom = [0.0281, 0.0]\nto = [0.05, 0.0]\n\
         [outflow]\nbelow = -0.005\nreinsert = true\nreinsert_height = 0.06\nclog_time = 0.05\n\
         [time]\nstop = \"clog\"\nmax_time = 1.0\n",
    );
    let silo_dir = d.join("silo");
    let default_file = write_config(d, "default.toml", &default);
    let (run_dir, rain_dir, trace_dir, paper_dir, drivers_dir) = (
        d.join("pile"),
        d.join("rain"),
        d.join("trace"),
        d.join("paper"),
        d.join("drivers"),
    );
    let children = [
        ("run pile.toml", spawn_run(&pile, &run_dir)),
        ("run rain.toml", spawn_run(&rain, &rain_dir)),
        ("run trace.toml", spawn_run(&trace, &trace_dir)),
        ("run drivers.toml", spawn_run(&drivers, &drivers_dir)),
        ("run silo.toml", spawn_run(&silo, &silo_dir)),
        (
            "paper",
            bin()
                .args([
                    "paper",
                    "--grains",
                    "100",
                    "--friction",
                    "0.3",
                    "--seeds",
                    "1",
                ])
                .args(["--threads", "1", "--quiet", "-o"])
                .arg(&paper_dir)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap(),
        ),
    ];
    let resolved: Vec<Value> = [&default_file, &rain, &gas, &trace, &drivers, &silo]
        .iter()
        .map(|c| serde_json::from_str(&output(bin().arg("config").arg("check").arg(c))).unwrap())
        .collect();
    let cells = output(
        bin()
            .args([
                "paper",
                "--grains",
                "100",
                "--friction",
                "0.3",
                "--list-cells",
                "-o",
            ])
            .arg(&paper_dir),
    );
    for (name, child) in children {
        wait(name, child);
    }
    let an_dir = run_dir.join("analysis");
    let drivers_an = drivers_dir.join("analysis");
    let silo_an = silo_dir.join("analysis");
    for (run, an, figures) in [
        (&run_dir, &an_dir, true),
        (&drivers_dir, &drivers_an, false),
        (&silo_dir, &silo_an, false),
    ] {
        let mut analyze = bin();
        analyze
            .arg("analyze")
            .arg(run)
            .arg("-o")
            .arg(an)
            .arg("--quiet");
        if !figures {
            analyze.arg("--no-figures");
        }
        output(&mut analyze);
    }

    let doc = doc();
    let mut c = Checks {
        doc: &doc,
        checked: BTreeSet::new(),
        no_section: BTreeSet::new(),
        missing: Vec::new(),
    };

    // configuration keys
    const CONFIG: &str = "Configuration keys";
    let (tables, keys) = config_text_keys(&default);
    c.names(CONFIG, tables.iter().map(String::as_str));
    c.names(CONFIG, keys.iter().map(String::as_str));
    let mut config_keys = BTreeSet::new();
    for r in &resolved {
        config_keys.extend(json_paths(r));
    }

    // run.json: its `config` is the resolved configuration
    let mut run_keys = BTreeSet::new();
    for dir in [&run_dir, &rain_dir, &trace_dir, &drivers_dir, &silo_dir] {
        for p in json_paths(&read_json(&dir.join("run.json"))) {
            match p.strip_prefix("config.") {
                Some(k) => config_keys.insert(k.to_string()),
                None => run_keys.insert(p),
            };
        }
    }
    let config_keys: BTreeSet<String> = config_keys
        .into_iter()
        .map(|k| match k.split_once('.') {
            Some(_) => k,
            None => format!("[{k}]"),
        })
        .collect();
    c.names(CONFIG, config_keys.iter().map(String::as_str));
    c.names("`run.json`", run_keys.iter().map(String::as_str));

    // analysis.json
    let analysis = read_json(&an_dir.join("analysis.json"));
    let mut analysis_keys = json_paths(&analysis);
    analysis_keys.extend(json_paths(&read_json(&drivers_an.join("analysis.json"))));
    let silo_analysis = read_json(&silo_an.join("analysis.json"));
    assert!(
        !silo_analysis["arches"]["arches"]
            .as_array()
            .unwrap()
            .is_empty(),
        "the silo clogged with an arch"
    );
    analysis_keys.extend(json_paths(&silo_analysis));
    c.names("`analysis.json`", analysis_keys.iter().map(String::as_str));
    let figures: Vec<&str> = analysis["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    c.names("Figures", figures.iter().copied());

    // CSV columns and VTP arrays, each in its file's section
    let mut csvs = 0;
    for (dir, skip) in [
        (&run_dir, "analysis"),
        (&an_dir, ""),
        (&trace_dir, ""),
        (&drivers_dir, "analysis"),
        (&silo_dir, "analysis"),
    ] {
        for f in files(dir, &[skip]) {
            if f.ends_with(".csv") {
                csvs += 1;
                let cols = csv_header(&dir.join(&f));
                c.names(&format!("`{f}`"), cols.iter().map(String::as_str));
            } else if f.ends_with(".vtp") {
                let arrays = vtp_arrays(&dir.join(&f));
                c.names(&format!("`{f}`"), arrays.iter().map(String::as_str));
            }
        }
    }
    assert!(csvs >= 15, "only {csvs} CSV files found");

    // every file written: by name, figures by their figure name
    let mut written = BTreeSet::new();
    for dir in [&run_dir, &trace_dir, &rain_dir, &drivers_dir, &silo_dir] {
        written.extend(files(dir, &["analysis"]));
    }
    for f in files(&an_dir, &[]) {
        match f.rsplit_once('.') {
            Some((stem, "png" | "svg")) => {
                assert!(
                    figures.contains(&stem),
                    "{f} is not in analysis.json's figures"
                )
            }
            _ => {
                written.insert(f);
            }
        }
    }
    written.extend(files(&paper_dir, &["runs"]));
    // the frames store's files by their pattern
    let written: BTreeSet<String> = written
        .into_iter()
        .map(|f| match f.strip_prefix("frames/step_") {
            Some(_) => "frames/step_SSSSSSSSSSSS.npz".to_string(),
            None => f,
        })
        .collect();
    c.names("Files", written.iter().map(String::as_str));

    // forcechain paper: summary.json, summary.csv, --list-cells
    let summary = read_json(&paper_dir.join("summary.json"));
    const RECORDS: [&str; 2] = ["runs[].run", "runs[].analysis"];
    const MAPS: [&str; 6] = [
        "ensembles[].mean",
        "ensembles[].sd",
        "ensembles[].n",
        "laws.ensembles[].mean",
        "laws.ensembles[].sd",
        "laws.ensembles[].n",
    ];
    let mut summary_keys = BTreeSet::new();
    let opaque = |p: &str| RECORDS.contains(&p) || MAPS.contains(&p);
    paths(&summary, "", &opaque, &mut summary_keys);
    c.names("`summary.json`", summary_keys.iter().map(String::as_str));
    let mut numbers = BTreeSet::new();
    for e in summary["ensembles"]
        .as_array()
        .unwrap()
        .iter()
        .chain(summary["laws"]["ensembles"].as_array().unwrap())
    {
        for m in ["mean", "sd", "n"] {
            numbers.extend(e[m].as_object().unwrap().keys().cloned());
        }
    }
    assert!(
        numbers.len() > 40,
        "only {} numbers in ensembles",
        numbers.len()
    );
    c.names("`forcechain paper`", numbers.iter().map(String::as_str));
    let cols = csv_header(&paper_dir.join("summary.csv"));
    c.names("`summary.csv`", cols.iter().map(String::as_str));
    let cell_cols: Vec<&str> = cells.lines().next().unwrap().split('\t').collect();
    c.names("`--list-cells`", cell_cols);

    eprintln!(
        "{} names checked against docs/outputs.md in {:.1} s",
        c.checked.len(),
        t0.elapsed().as_secs_f64()
    );
    assert!(
        c.missing.is_empty() && c.no_section.is_empty(),
        "docs/outputs.md lacks the sections headed {:?}, and does not document these {} of \
         the {} keys, columns and files the outputs hold (in backticks in the first cell of a \
         table row, or in a heading, in the section of their file):\n  {}",
        c.no_section,
        c.missing.len(),
        c.checked.len(),
        c.missing.join("\n  ")
    );
}
