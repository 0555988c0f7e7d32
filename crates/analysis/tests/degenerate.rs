//! Degenerate inputs (no grains, no contacts, a single wall contact) give empty statistics and
//! still write every output: nothing panics.

use crate::common;

use forcechain_analysis::{analyze, write_outputs, AnalyzeOptions, Contact, Frame, Grain};

#[test]
fn empty_and_contactless_frames_do_not_panic() {
    let cases = vec![
        ("empty", Frame::new(vec![], vec![], 0.01).unwrap()),
        (
            "no_contacts",
            Frame::new(
                vec![
                    Grain::at_rest(0, 0.001, 0.001, 0.001),
                    Grain::at_rest(1, 0.004, 0.001, 0.001),
                ],
                vec![],
                0.01,
            )
            .unwrap(),
        ),
        (
            "wall_only",
            Frame::new(
                vec![Grain::at_rest(0, 0.001, 0.001, 0.001)],
                vec![Contact::new(0, None, 1.0, 0.0, [0.0, -1.0], [0.001, 0.0])],
                0.01,
            )
            .unwrap(),
        ),
    ];
    for (name, frame) in cases {
        let a = analyze(&frame, &AnalyzeOptions::default());
        assert_eq!(a.n_grain_grain_contacts, 0);
        assert_eq!(a.chains.count, 0);
        assert!(a.pf.fit_mle.is_none());
        let out = common::scratch(&format!("degenerate_{name}"));
        write_outputs(&a, &frame, &out).unwrap();
        assert!(out.join("analysis.json").exists() && out.join("force_network.png").exists());
    }
}

#[test]
fn invalid_contacts_are_dropped_not_panicking() {
    let grains = vec![
        Grain::at_rest(0, 0.001, 0.001, 0.001),
        Grain::at_rest(1, 0.003, 0.001, 0.001),
    ];
    let contacts = vec![
        Contact::new(0, Some(1), 1.0, 0.0, [1.0, 0.0], [0.002, 0.001]),
        Contact::new(0, Some(7), 1.0, 0.0, [1.0, 0.0], [0.002, 0.001]),
    ];
    let frame = Frame {
        grains,
        contacts,
        width: 0.01,
        gravity_m_s2: None,
        height: None,
        shift: 0.0,
    };
    assert!(frame.validate().is_err());
    let a = analyze(
        &frame,
        &AnalyzeOptions {
            figures: false,
            ..Default::default()
        },
    );
    assert_eq!(a.n_contacts, 1);
    assert!(a.notes.iter().any(|n| n.contains("1 invalid contacts")));
}
