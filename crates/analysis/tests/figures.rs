//! Must show 6: figures are valid PNG/SVG of the stated size, and the force-chain PNG has black
//! pixels exactly when some contact has f > 3 (both ways). Also the analysis.json contract keys.

use crate::common;

use forcechain_analysis::{analyze, write_outputs, AnalyzeOptions, Frame};

fn lattice(strong: Option<f64>) -> Frame {
    let r = 1.25e-3;
    let mut frame = common::hex_lattice(24, 20, r, 2.0 * r - 1e-6, r, 1.0);
    if let Some(f) = strong {
        for k in [100, 101, 350] {
            frame.contacts[k].fn_ = f;
        }
    }
    frame
}

fn decode(path: &std::path::Path) -> (u32, u32, Vec<[u8; 3]>) {
    let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    assert!(ch == 3 || ch == 4, "colour type {:?}", info.color_type);
    let px = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, px)
}

fn black_pixels(frame: &Frame, name: &str) -> (usize, forcechain_analysis::Analysis) {
    let out = common::scratch(name);
    let a = analyze(frame, &AnalyzeOptions::default());
    write_outputs(&a, frame, &out).unwrap();
    let info = a
        .figures
        .iter()
        .find(|f| f.name == "force_network")
        .unwrap();
    let (w, h, px) = decode(&out.join("force_network.png"));
    assert_eq!((w, h), (info.width_px, info.height_px));
    (px.iter().filter(|p| **p == [0, 0, 0]).count(), a)
}

#[test]
fn network_has_black_pixels_iff_strong_contact() {
    // Uniform forces (f = 1) plus three contacts of 2.6 N: mean ≈ 1.003 N, f ≈ 2.59 ≤ 3: no black.
    let (n, a) = black_pixels(&lattice(Some(2.6)), "fig_noblack");
    assert!(a.forces.f.iter().all(|&f| f <= 3.0));
    assert!(
        a.forces.f.iter().any(|&f| f > 1.3),
        "dark grey class present"
    );
    assert_eq!(n, 0, "black pixels without any f > 3");
    // Three contacts of 10 N: f ≈ 9.8 > 3: black pixels.
    let (n, a) = black_pixels(&lattice(Some(10.0)), "fig_black");
    assert!(a.forces.f.iter().any(|&f| f > 3.0));
    assert!(n > 10, "only {n} black pixels");
}

#[test]
fn all_figures_are_valid_png_and_svg_of_the_stated_size() {
    let frame = lattice(Some(10.0));
    let out = common::scratch("fig_all");
    let a = analyze(&frame, &AnalyzeOptions::default());
    let written = write_outputs(&a, &frame, &out).unwrap();
    assert_eq!(a.figures.len(), 12);
    for info in &a.figures {
        let png = out.join(format!("{}.png", info.name));
        let (w, h, px) = decode(&png);
        assert_eq!((w, h), (info.width_px, info.height_px), "{}", info.name);
        // Not blank: more than one colour.
        assert!(px.iter().any(|p| *p != px[0]), "{} is blank", info.name);
        let svg = std::fs::read_to_string(out.join(format!("{}.svg", info.name))).unwrap();
        assert!(svg.trim_start().starts_with("<svg"), "{}", info.name);
        assert!(svg.trim_end().ends_with("</svg>"), "{}", info.name);
        let head = &svg[..svg.find('>').unwrap()];
        assert!(
            head.contains(&format!("width=\"{}\"", info.width_px)),
            "{head}"
        );
        assert!(
            head.contains(&format!("height=\"{}\"", info.height_px)),
            "{head}"
        );
        // Text is outlined: no <text> element, which would need a font on the viewer's machine.
        assert!(!svg.contains("<text"), "{} has <text>", info.name);
        assert!(
            svg.contains("<path fill="),
            "{} has no outlined text",
            info.name
        );
        assert!(written.files.contains(&png));
    }
}

#[test]
fn analysis_json_has_contract_keys_and_csvs() {
    let frame = lattice(Some(10.0));
    let out = common::scratch("contract");
    let opts = AnalyzeOptions {
        figures: false,
        ..Default::default()
    };
    let run = common::scratch("contract_run");
    forcechain_analysis::io::write_run_dir(&frame, &run).unwrap();
    forcechain_analysis::analyze_dir(&run, &out, &opts).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    for path in forcechain_analysis::CONTRACT_KEYS {
        assert!(v.pointer(path).is_some(), "missing {path}");
    }
    for csv in [
        "pf.csv",
        "pf_weighted.csv",
        "chain_length.csv",
        "angle.csv",
        "coordination.csv",
        "chain_lengths.csv",
        "chains.csv",
        "stress_grid.csv",
        "stress_cg.csv",
        "contacts_f.csv",
    ] {
        let text = std::fs::read_to_string(out.join(csv)).unwrap();
        assert!(
            text.lines().count() >= 2 || csv == "chains.csv" || csv == "chain_lengths.csv",
            "{csv} empty"
        );
    }
}
