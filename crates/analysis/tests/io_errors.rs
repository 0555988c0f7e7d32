//! Reading run directories: a round trip, and malformed input gives an error naming the file,
//! the line and the column, never a panic.

use crate::common;

use std::path::Path;

use forcechain_analysis::io::write_run_dir;
use forcechain_analysis::{read_run_dir, AnalysisError};

fn run_dir(name: &str) -> std::path::PathBuf {
    let r = 1e-3;
    let mut frame = common::hex_lattice(4, 3, r, 2.0 * r, r, 1.5);
    let g0 = frame.grains[0].clone();
    frame.contacts.push(forcechain_analysis::Contact::new(
        0,
        None,
        2.0,
        0.1,
        [0.0, -1.0],
        [g0.x, 0.0],
    ));
    let dir = common::scratch(name);
    write_run_dir(&frame, &dir).unwrap();
    dir
}

fn edit(dir: &Path, file: &str, f: impl Fn(&str) -> String) {
    let p = dir.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, f(&text)).unwrap();
}

#[test]
fn round_trip() {
    let r = 1e-3;
    let frame = common::hex_lattice(4, 3, r, 2.0 * r, r, 1.5);
    let dir = common::scratch("io_roundtrip");
    write_run_dir(&frame, &dir).unwrap();
    let back = read_run_dir(&dir).unwrap();
    assert_eq!(back.grains, frame.grains);
    assert_eq!(back.width, frame.width);
    assert_eq!(back.contacts.len(), frame.contacts.len());
    for (a, b) in back.contacts.iter().zip(&frame.contacts) {
        assert_eq!((a.i, a.j, a.fn_, a.ft), (b.i, b.j, b.fn_, b.ft));
        assert!((a.nx - b.nx).abs() < 1e-15 && (a.ny - b.ny).abs() < 1e-15);
    }
}

#[test]
fn wall_contacts_and_boolean_sliding_are_read() {
    let dir = run_dir("io_wall");
    edit(&dir, "contacts.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        let last = lines.len() - 1;
        lines[last] = lines[last]
            .rsplit_once(',')
            .map(|(a, _)| format!("{a},true"))
            .unwrap();
        lines.join("\n") + "\n"
    });
    let f = read_run_dir(&dir).unwrap();
    let wall = f.contacts.last().unwrap();
    assert_eq!(wall.j, None);
    assert!(wall.sliding);
}

#[test]
fn bad_number_names_file_line_and_column() {
    let dir = run_dir("io_badnum");
    // Line 3 = the second contact; its column `fn` (third field) becomes "abc".
    edit(&dir, "contacts.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        let mut fields: Vec<String> = lines[2].split(',').map(String::from).collect();
        fields[2] = "abc".into();
        lines[2] = fields.join(",");
        lines.join("\n") + "\n"
    });
    let err = read_run_dir(&dir).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, AnalysisError::Parse { line: 3, .. }),
        "{err:?}"
    );
    assert!(
        msg.contains("contacts.csv")
            && msg.contains(":3:")
            && msg.contains("`fn`")
            && msg.contains("abc"),
        "{msg}"
    );
}

#[test]
fn missing_column_names_file_and_column() {
    let dir = run_dir("io_missingcol");
    edit(&dir, "grains.csv", |t| t.replacen("radius", "rad", 1));
    let err = read_run_dir(&dir).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, AnalysisError::MissingColumn { line: 1, .. }),
        "{err:?}"
    );
    assert!(
        msg.contains("grains.csv") && msg.contains("radius"),
        "{msg}"
    );
}

#[test]
fn short_record_and_bad_index_name_the_line() {
    let dir = run_dir("io_short");
    edit(&dir, "grains.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        lines[4] = lines[4].rsplit_once(',').unwrap().0.to_string(); // drop `mass`
        lines.join("\n") + "\n"
    });
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    assert!(
        msg.contains("grains.csv:5:") && msg.contains("mass"),
        "{msg}"
    );

    let dir = run_dir("io_badindex");
    edit(&dir, "contacts.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        let rest = lines[6]
            .split_once(',')
            .unwrap()
            .1
            .split_once(',')
            .unwrap()
            .1
            .to_string();
        lines[6] = format!("0,999,{rest}");
        lines.join("\n") + "\n"
    });
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    assert!(
        msg.contains("contacts.csv:7:") && msg.contains("`j`"),
        "{msg}"
    );
}

#[test]
fn missing_width_and_missing_file() {
    let dir = run_dir("io_nowidth");
    std::fs::write(dir.join("run.json"), "{\"config\": {\"domain\": {}}}").unwrap();
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    assert!(msg.contains("run.json") && msg.contains("width"), "{msg}");
    std::fs::write(dir.join("run.json"), "{\"domain_width_m\": 0.008}").unwrap();
    assert!((read_run_dir(&dir).unwrap().width - 0.008).abs() < 1e-15);
    std::fs::write(dir.join("run.json"), "{not json").unwrap();
    assert!(read_run_dir(&dir)
        .unwrap_err()
        .to_string()
        .contains("run.json"));
    std::fs::remove_file(dir.join("contacts.csv")).unwrap();
    std::fs::write(dir.join("run.json"), "{\"domain_width_m\": 0.008}").unwrap();
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    assert!(msg.contains("contacts.csv"), "{msg}");
}

#[test]
fn column_order_is_free() {
    let dir = run_dir("io_order");
    let before = read_run_dir(&dir).unwrap();
    // reverse the columns of both files, header and records alike
    for file in ["grains.csv", "contacts.csv"] {
        edit(&dir, file, |t| {
            t.lines()
                .map(|l| l.split(',').rev().collect::<Vec<_>>().join(","))
                .collect::<Vec<_>>()
                .join("\n")
                + "\n"
        });
    }
    let after = read_run_dir(&dir).unwrap();
    assert_eq!(after, before);
}

#[test]
fn unknown_columns_are_ignored_and_repeated_ones_named() {
    let dir = run_dir("io_unknown");
    let before = read_run_dir(&dir).unwrap();
    edit(&dir, "grains.csv", |t| {
        t.lines()
            .enumerate()
            .map(|(k, l)| format!("{l},{}", if k == 0 { "colour" } else { "1" }))
            .collect::<Vec<_>>()
            .join("\n")
    });
    // a column the contract does not name is skipped (a later version may add columns)
    assert_eq!(read_run_dir(&dir).unwrap(), before);
    // names match without regard to case, so `FN` repeats `fn`
    let dir = run_dir("io_twice");
    edit(&dir, "contacts.csv", |t| {
        t.lines()
            .enumerate()
            .map(|(k, l)| format!("{l},{}", if k == 0 { "FN" } else { "1" }))
            .collect::<Vec<_>>()
            .join("\n")
    });
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    assert!(
        msg.contains("contacts.csv:1:") && msg.contains("`FN`") && msg.contains("twice"),
        "{msg}"
    );
}

#[test]
fn blank_separated_sections_keep_the_file_lines() {
    use forcechain_analysis::table::{Columns, Separator, Table};
    const COLS: Columns = Columns {
        required: &["id", "x"],
        optional: &["vx"],
        unused: &[],
        others_allowed: true,
    };
    // a section whose header stands at line 9 of its file; runs of blanks separate fields
    let text = "type x  id\n1   0.5 3 \n\n2 zz 4\n";
    let p = Path::new("atoms.dump");
    let mut t = Table::from_text(p, text, Separator::Whitespace, 9, COLS).unwrap();
    let mut seen = Vec::new();
    let err = t
        .for_each(|r| {
            assert_eq!(r.get("vx"), None);
            seen.push((r.line(), r.int("id")?, r.f64("x")?));
            Ok(())
        })
        .unwrap_err()
        .to_string();
    assert_eq!(seen, vec![(10, 3, 0.5)]);
    assert!(
        err.contains("atoms.dump:12:") && err.contains("`x`") && err.contains("zz"),
        "{err}"
    );
}

#[test]
fn line_numbers_count_blank_lines_comments_and_crlf() {
    let dir = run_dir("io_lines");
    // a comment before the header, CRLF line ends, a blank line, a comment, then a bad `y`
    edit(&dir, "grains.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        let mut f: Vec<String> = lines[3].split(',').map(String::from).collect();
        f[2] = "bad".into();
        lines[3] = f.join(",");
        lines.insert(2, String::new());
        lines.insert(3, "# a comment".into());
        lines.insert(0, "# written by hand".into());
        lines.join("\r\n") + "\r\n"
    });
    let msg = read_run_dir(&dir).unwrap_err().to_string();
    // the bad record: line 4 of the original file, plus the three inserted lines above it
    assert!(
        msg.contains("grains.csv:7:") && msg.contains("`y`") && msg.contains("bad"),
        "{msg}"
    );
}
