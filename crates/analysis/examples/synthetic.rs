//! Writes the full analysis of a synthetic pile: a hexagonal lattice whose contact forces grow with
//! depth (hydrostatic-like) times a Gamma-distributed random factor.
//!
//! `cargo run -p forcechain-analysis --example synthetic -- OUT_DIR`

use forcechain_analysis::{analyze, write_outputs, AnalyzeOptions, Contact, Frame, Grain};

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "synthetic-out".into());
    let (ncol, nrow, r) = (60usize, 80usize, 1.25e-3);
    let a = 2.0 * r;
    let h = 3f64.sqrt() / 2.0 * a;
    let mut grains = Vec::new();
    for k in 0..nrow {
        let off = if k % 2 == 0 { 0.5 } else { 1.0 };
        for i in 0..ncol {
            grains.push(Grain::at_rest(
                k * ncol + i,
                (i as f64 + off) * a,
                r + k as f64 * h,
                r,
            ));
        }
    }
    let width = ncol as f64 * a;
    let mut frame = Frame {
        grains,
        contacts: Vec::new(),
        width,
        gravity_m_s2: Some(9.8),
        height: None,
        shift: 0.0,
    };
    let mut state = 12345u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 + 1e-12
    };
    let id = |i: usize, k: usize| k * ncol + i;
    for k in 0..nrow {
        for i in 0..ncol {
            let mut pairs = vec![(id(i, k), id((i + 1) % ncol, k))];
            if k + 1 < nrow {
                let (l, rr) = if k % 2 == 0 {
                    ((i + ncol - 1) % ncol, i)
                } else {
                    (i, (i + 1) % ncol)
                };
                pairs.push((id(i, k), id(l, k + 1)));
                pairs.push((id(i, k), id(rr, k + 1)));
            }
            for (p, q) in pairs {
                // Gamma(2) factor as the sum of two exponentials, times the depth.
                let g = -(uniform().ln()) - (uniform().ln());
                let depth = (nrow - k) as f64;
                let (gp, gq) = (&frame.grains[p], &frame.grains[q]);
                let dx = frame.min_image(gq.x - gp.x);
                let dy = gq.y - gp.y;
                let c = [frame.wrap_x(gp.x + dx / 2.0), gp.y + dy / 2.0];
                frame
                    .contacts
                    .push(Contact::new(p, Some(q), 0.01 * depth * g, 0.0, [dx, dy], c));
            }
        }
    }
    for i in 0..ncol {
        let g = &frame.grains[id(i, 0)];
        let c = Contact::new(g.id, None, 0.02 * nrow as f64, 0.0, [0.0, -1.0], [g.x, 0.0]);
        frame.contacts.push(c);
    }
    let analysis = analyze(&frame, &AnalyzeOptions::default());
    let written =
        write_outputs(&analysis, &frame, std::path::Path::new(&out)).expect("write outputs");
    println!("wrote {} files to {out}", written.files.len());
}
