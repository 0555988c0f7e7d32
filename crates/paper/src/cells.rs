//! The cells of a sweep: one pile (μ, seed, law, protocol) each, numbered in a
//! stable, documented order — μ outer (in the order given by `--friction`), seed
//! inner (1, 2, …) — so that `--cell K` and a Slurm array task K name the same
//! pile on every machine. The law and the protocol are one value per sweep; they
//! are listed so that a cell names its pile completely.

use super::{run_dir_name, PaperArgs};

/// One pile of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Index K of the cell (0-based; the Slurm array task id).
    pub index: usize,
    /// Friction μ.
    pub mu: f64,
    /// Seed.
    pub seed: u64,
    /// Tangential law.
    pub law: String,
    /// Deposition protocol.
    pub protocol: String,
}

impl Cell {
    /// The cell's run directory, relative to DIR.
    pub fn dir(&self) -> String {
        run_dir_name(&self.law, self.mu, self.seed)
    }
}

/// Every cell of the sweep, in order: K = i_μ · seeds + (seed − 1).
pub fn cells(args: &PaperArgs) -> Vec<Cell> {
    args.friction
        .iter()
        .flat_map(|&mu| (1..=args.seeds).map(move |seed| (mu, seed)))
        .enumerate()
        .map(|(index, (mu, seed))| Cell {
            index,
            mu,
            seed,
            law: args.tangential.clone(),
            protocol: args.protocol.clone(),
        })
        .collect()
}

/// The listing of `--list-cells`: a header, then one tab-separated line per
/// cell (cell, mu, seed, law, protocol, dir).
pub fn listing(args: &PaperArgs) -> String {
    let mut s = String::from("cell\tmu\tseed\tlaw\tprotocol\tdir\n");
    for c in cells(args) {
        s += &format!(
            "{}\t{}\t{}\t{}\t{}\t{}\n",
            c.index,
            c.mu,
            c.seed,
            c.law,
            c.protocol,
            c.dir()
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(friction: Vec<f64>, seeds: u64) -> PaperArgs {
        PaperArgs {
            out: "p".into(),
            grains: 1500,
            friction,
            seeds,
            tangential: "mindlin-deresiewicz".into(),
            jobs: 1,
            threads: None,
            checkpoint_every: 60.0,
            protocol: "lattice".into(),
            local_damping: 0.0,
            keys: Default::default(),
            reanalyze: false,
            quiet: true,
            sets: vec![],
        }
    }

    #[test]
    fn mu_is_outer_and_seed_inner() {
        let c = cells(&args(vec![0.3, 0.0], 3));
        assert_eq!(c.len(), 6);
        let order: Vec<(usize, f64, u64)> = c.iter().map(|c| (c.index, c.mu, c.seed)).collect();
        assert_eq!(
            order,
            [
                (0, 0.3, 1),
                (1, 0.3, 2),
                (2, 0.3, 3),
                (3, 0.0, 1),
                (4, 0.0, 2),
                (5, 0.0, 3)
            ]
        );
        assert_eq!(c[4].dir(), "runs/mindlin-deresiewicz/mu0.000-seed2");
    }

    #[test]
    fn listing_has_a_header_and_one_line_per_cell() {
        let l = listing(&args(vec![0.0, 0.75], 1));
        let lines: Vec<&str> = l.lines().collect();
        assert_eq!(lines[0], "cell\tmu\tseed\tlaw\tprotocol\tdir");
        assert_eq!(
            lines[2],
            "1\t0.75\t1\tmindlin-deresiewicz\tlattice\truns/mindlin-deresiewicz/mu0.750-seed1"
        );
        assert_eq!(lines.len(), 3);
    }
}
