//! Analysis of saved piles (see ARCHITECTURE.md): the force-chain statistics, stress maps and
//! figures of Sun & Wang 2008 §4 (definitions: docs/model.md §6), computed from a run directory
//! (grains.csv, contacts.csv, run.json), never from the live engine.
//!
//! Entry points: [`read_run_dir`] → [`analyze`] → [`write_outputs`], or [`analyze_dir`] for all three.
//! All quantities are SI; 2D stresses are forces per length (N/m) and packing fractions are area
//! fractions of the discs' cross-sections.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

pub mod angle_fits;
pub mod arches;
pub mod boundaries;
pub mod chains;
pub mod coordination;
mod error;
pub mod evolve;
pub mod figures;
pub mod fit;
pub mod forces;
pub mod frame;
pub mod grain_force;
pub mod heap;
pub mod io;
pub mod networks;
pub mod number;
mod output;
pub mod packing;
pub mod pf_weighted;
pub mod stress;
pub mod table;
pub mod topology;

pub use error::AnalysisError;
pub use frame::{Contact, Frame, Grain};
pub use io::read_run_dir;
pub use output::write_outputs;

use chains::Chains;
use coordination::Coordination;
use forces::{AngleCurve, BinScale, ChainLengthAnalysis, ContactForces, FBins, PfAnalysis};
use grain_force::GrainForce;
use packing::Packing;
use pf_weighted::PfWeighted;
use stress::{CgField, CgSpec, GridSpec, StressGrid, Tensor2};

/// Options of [`analyze`]. Lengths given in mean diameters d carry the suffix `_d`.
#[derive(Debug, Clone, Serialize)]
pub struct AnalyzeOptions {
    /// Use |F| = |f_n| instead of the resultant √(f_n² + f_t²).
    pub normal_only: bool,
    /// Number of f-bins for P(f), L(f), θ(f).
    pub bins: usize,
    /// Upper edge of the f-bins; `None`: the largest f (nothing overflows).
    pub f_max: Option<f64>,
    /// Spacing of the bins of the densities `pf`, `pf_weighted` and `pw` (L(f), θ(f) and
    /// `pf_layer` keep linear bins).
    pub pf_bins: BinScale,
    /// Friction coefficient μ of the pile, for the paper's fitted curve on the pf_weighted figure;
    /// `None`: [`analyze_dir`] reads `config.material.friction` from run.json.
    pub friction: Option<f64>,
    /// Packing window margin above the floor and below the top (d).
    pub packing_margin_d: f64,
    /// Explicit packing window [y₀, y₁] (m), overriding the margins.
    pub packing_window_m: Option<[f64; 2]>,
    /// Stress cell size (d); the cells are square and span the periodic width exactly.
    pub cell_size_d: f64,
    /// Coarse-graining Gaussian standard deviation w (d).
    pub cg_width_d: f64,
    /// Spacing of the coarse-grained field's points (d).
    pub cg_spacing_d: f64,
    /// Kernel cutoff (multiples of w).
    pub cg_cutoff: f64,
    /// Gauss–Legendre points along each branch vector (1..=5).
    pub cg_quad_points: usize,
    /// Layer height for the depth-normalised P(f), `pf_layer` (d).
    pub pf_layer_d: f64,
    /// Peters alignment threshold (deg).
    pub chain_angle_deg: f64,
    /// Minimum grains per Peters chain.
    pub chain_min_grains: usize,
    /// Width of the force-network and stress-map figures (px).
    pub figure_width_px: u32,
    /// Whether [`write_outputs`] draws the figures.
    pub figures: bool,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions {
            normal_only: false,
            bins: 40,
            f_max: None,
            pf_bins: BinScale::Linear,
            friction: None,
            packing_margin_d: 10.0,
            packing_window_m: None,
            cell_size_d: 10.0,
            cg_width_d: 2.0,
            cg_spacing_d: 1.0,
            cg_cutoff: 4.0,
            cg_quad_points: 5,
            pf_layer_d: 10.0,
            chain_angle_deg: 45.0,
            chain_min_grains: 3,
            figure_width_px: 1200,
            figures: true,
        }
    }
}

/// θ(f) for the branch vector and for the force direction.
#[derive(Debug, Clone, Serialize)]
pub struct Angles {
    /// The reference: θ = arccos(|v̂·ĝ|), ĝ = (0, −1), folded into [0, π/2].
    pub reference: String,
    /// θ of the branch vector r_ij (the paper's eq. 10).
    pub branch: AngleCurve,
    /// θ of the contact force F (the paper's text).
    pub force: AngleCurve,
}

/// Summary of the coarse-grained field.
#[derive(Debug, Clone, Serialize)]
pub struct CgSummary {
    /// Kernel: "gaussian".
    pub kernel: String,
    /// Gaussian standard deviation w (m).
    pub width_m: f64,
    /// Point spacing (m).
    pub spacing_m: f64,
    /// Cutoff (multiples of w).
    pub cutoff: f64,
    /// Quadrature points along each branch vector.
    pub quad_points: usize,
    /// Σ_c F ⊗ r over all contacts (N·m).
    pub total_dyad_nm: Tensor2,
    /// ∫ σ dA over the field's grid (N·m): should equal `total_dyad_nm`.
    pub integral_nm: Tensor2,
    /// |∫σ dA − Σ F⊗r| / |Σ F⊗r| (Frobenius norms).
    pub integral_relative_error: Option<f64>,
    /// Max/min pressure of the field over points inside the packing window.
    pub range_ratio: Option<f64>,
}

/// Stress results.
#[derive(Debug, Clone, Serialize)]
pub struct StressSummary {
    /// Sign convention and units.
    pub convention: String,
    /// Cell size (m), square cells.
    pub cell_size_m: f64,
    /// Max/min of the cell pressure over interior cells (the paper quotes about 13).
    pub range_ratio: Option<f64>,
    /// Min interior cell pressure (N/m).
    pub pressure_min: Option<f64>,
    /// Max interior cell pressure (N/m).
    pub pressure_max: Option<f64>,
    /// Number of interior cells.
    pub n_interior_cells: usize,
    /// The interior rule.
    pub interior_rule: String,
    /// The grid (eq. 8).
    pub grid: StressGrid,
    /// The coarse-grained field's summary.
    pub coarse_grained: CgSummary,
}

/// The depth-normalised P(f): f_ℓ = |F|/⟨|F|⟩ of the contacts in the same horizontal layer.
#[derive(Debug, Clone, Serialize)]
pub struct PfLayer {
    /// Layer height (m).
    pub layer_height_m: f64,
    /// The distribution of f_ℓ and its fits, as for `pf`.
    #[serde(flatten)]
    pub pf: PfAnalysis,
}

/// A figure written by [`write_outputs`]: both formats share the pixel size.
#[derive(Debug, Clone, Serialize)]
pub struct FigureInfo {
    /// Base name (files NAME.png and NAME.svg).
    pub name: String,
    /// What it shows.
    pub description: String,
    /// Width (px).
    pub width_px: u32,
    /// Height (px).
    pub height_px: u32,
}

/// JSON pointers that every analysis.json has: the interface other tools rely on (issue 4's
/// contract, extended by `pf_layer`). Extend this list; never rename an entry.
pub const CONTRACT_KEYS: &[&str] = &[
    "/units",
    "/mean_force_N",
    "/packing_fraction",
    "/coordination/mean",
    "/coordination/peak",
    "/coordination/mean_without_rattlers",
    "/coordination/rattler_fraction",
    "/coordination/histogram",
    "/coordination/by_gap/rule",
    "/coordination/by_gap/levels",
    "/pf/peak_f",
    "/pf/histogram",
    "/pf/fit_least_squares/k",
    "/pf/fit_least_squares/alpha",
    "/pf/fit_least_squares/beta",
    "/pf/fit_least_squares/stderr",
    "/pf/fit_least_squares/r2",
    "/pf/fit_mle/k",
    "/pf/fit_mle/alpha",
    "/pf/fit_mle/beta",
    "/pf/fit_mle/stderr",
    "/pf_weighted/peak_f",
    "/pf_weighted/peak_bin_f",
    "/pf_weighted/bin_width",
    "/pf_weighted/histogram",
    "/pf_weighted/fit_least_squares/k",
    "/pf_weighted/fit_least_squares/alpha",
    "/pf_weighted/fit_least_squares/beta",
    "/pf_weighted/fit_least_squares/stderr",
    "/pf_weighted/fit_least_squares/r2",
    "/pf_weighted/fit_mle/k",
    "/pf_weighted/fit_mle/alpha",
    "/pf_weighted/fit_mle/beta",
    "/pf_weighted/mean_f",
    "/pf_weighted/notes",
    "/pw/rule",
    "/pw/peak_f",
    "/pw/histogram",
    "/pw/fit_least_squares/alpha",
    "/pw/fit_mle/alpha",
    "/pf_layer/layer_height_m",
    "/pf_layer/peak_f",
    "/pf_layer/histogram",
    "/chain_length/bins",
    "/chain_length/fit/A",
    "/chain_length/fit/lambda",
    "/angle/branch/bins",
    "/angle/branch/fit_k",
    "/angle/force/bins",
    "/angle/force/fit_k",
    "/angle/branch/fits/fixed_intercept",
    "/angle/branch/fits/count_weighted",
    "/angle/branch/fits/free_intercept",
    "/angle/branch/mean_theta_f_ge_5_deg",
    "/angle/force/fits/fixed_intercept",
    "/angle/force/fits/count_weighted",
    "/angle/force/fits/free_intercept",
    "/angle/force/mean_theta_f_ge_5_deg",
    "/stress/cell_size_m",
    "/stress/range_ratio",
    "/chains/count",
    "/chains/length_histogram",
];

/// The grain–grain contacts in tension (f_n < 0), counted apart from the compressive ones.
#[derive(Clone, Debug, Serialize)]
pub struct Tension {
    /// How many.
    pub contacts: usize,
    /// Their share of the grain–grain contacts.
    pub share: f64,
    /// Their mean tension −⟨f_n⟩ (N).
    #[serde(rename = "mean_tension_N")]
    pub mean_tension_n: f64,
    /// The largest tension (N).
    #[serde(rename = "max_tension_N")]
    pub max_tension_n: f64,
    /// Their mean tension over the mean f_n of the compressive grain–grain contacts.
    pub over_mean_compression: f64,
}

impl Tension {
    /// The tensile grain–grain contacts of `frame`, or `None` when there is none.
    pub fn of(frame: &Frame) -> Option<Tension> {
        let gg: Vec<f64> = (frame.contacts.iter())
            .filter(|c| c.is_grain_grain())
            .map(|c| c.fn_)
            .collect();
        let pulled: Vec<f64> = gg.iter().filter(|&&f| f < 0.0).map(|f| -f).collect();
        if pulled.is_empty() {
            return None;
        }
        let pushed: Vec<f64> = gg.iter().copied().filter(|&f| f > 0.0).collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let t = mean(&pulled);
        Some(Tension {
            contacts: pulled.len(),
            share: pulled.len() as f64 / gg.len() as f64,
            mean_tension_n: t,
            max_tension_n: pulled.iter().copied().fold(0.0, f64::max),
            over_mean_compression: if pushed.is_empty() {
                0.0
            } else {
                t / mean(&pushed)
            },
        })
    }
}

/// Everything [`analyze`] computes; serialises to OUT/analysis.json.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// Units of the numbers in this file.
    pub units: BTreeMap<String, String>,
    /// The options used.
    pub options: AnalyzeOptions,
    /// Number of grains.
    pub n_grains: usize,
    /// Number of contacts (all).
    pub n_contacts: usize,
    /// Grain–grain contacts.
    pub n_grain_grain_contacts: usize,
    /// Floor-wall contacts.
    pub n_wall_contacts: usize,
    /// Periodic width (m).
    pub width_m: f64,
    /// Mean diameter d (m).
    pub mean_diameter_m: f64,
    /// "resultant sqrt(fn^2+ft^2)" or "normal |fn|".
    pub force_measure: String,
    /// ⟨|F|⟩ over grain–grain contacts (N).
    #[serde(rename = "mean_force_N")]
    pub mean_force_n: f64,
    /// Packing fraction in the bulk window.
    pub packing_fraction: Option<f64>,
    /// The window and its rule.
    pub packing: Packing,
    /// Coordination numbers.
    pub coordination: Coordination,
    /// P(f) and its fits.
    pub pf: PfAnalysis,
    /// The force-weighted density p_w(f) = f P(f) on the same bins and the same f, with fits.
    pub pf_weighted: PfWeighted,
    /// The per-grain force w = Σ|F| over a grain's contacts / its mean, with the fits of `pf`.
    pub pw: GrainForce,
    /// P(f) with f normalised by the mean force of its horizontal layer (removes the growth of the
    /// mean force with depth under gravity); same fits.
    pub pf_layer: PfLayer,
    /// L(f) and its fit.
    pub chain_length: ChainLengthAnalysis,
    /// θ(f).
    pub angle: Angles,
    /// Stress grid and coarse-grained field.
    pub stress: StressSummary,
    /// Peters chains.
    pub chains: Chains,
    /// β₀ and β₁ of the force network's flag complex over f, and its 0-dimensional diagram.
    pub topology: topology::Topology,
    /// The weak and strong networks (Radjai et al.): their shares of the stress and their
    /// fabric anisotropies against the threshold (null without grain–grain contacts).
    pub networks: Option<networks::Networks>,
    /// Figures (drawn by [`write_outputs`]).
    pub figures: Vec<FigureInfo>,
    /// Remarks.
    pub notes: Vec<String>,
    /// What the floor, the walls and the bodies carry (a run directory on a flat floor
    /// or none; absent for LAMMPS dumps and rough floors).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_balance: Option<boundaries::ForceBalance>,
    /// The grain–grain contacts in tension (f_n < 0, with cohesion), counted apart; absent
    /// when there is none. P(f) and the other statistics take every contact's |F|.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tension: Option<Tension>,
    /// A heap from a source (run.json's `deposit.source_x`, no walls): the floor's load
    /// profile, its dip and the angle of repose ([`heap`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heap: Option<heap::Heap>,
    /// Over an outlet between two segment walls: the lowest arch of contacts spanning it
    /// ([`arches`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arches: Option<arches::Arches>,
    /// Per-contact forces (not serialised; see contacts_f.csv).
    #[serde(skip)]
    pub forces: ContactForces,
    /// The coarse-grained field (not serialised; see stress_cg.csv).
    #[serde(skip)]
    pub cg: CgField,
}

fn units() -> BTreeMap<String, String> {
    [
        ("length", "m"),
        ("force", "N"),
        ("stress", "N/m (2D: force per length)"),
        (
            "packing_fraction",
            "area fraction of the discs' cross-sections, pi R^2 / area",
        ),
        ("f", "|F| / <|F|> over grain-grain contacts (dimensionless)"),
        ("angle", "rad unless the key ends in _deg"),
        ("total_dyad_nm", "N m"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect()
}

fn frob(t: &Tensor2) -> f64 {
    (t.xx * t.xx + t.xy * t.xy + t.yx * t.yx + t.yy * t.yy).sqrt()
}

/// Computes every statistic of the frame (see the crate documentation and [`Analysis`]).
///
/// A frame that fails [`Frame::validate`] is not rejected: contacts that name missing grains (or
/// carry non-finite numbers) are dropped with a note; an empty frame gives empty statistics.
pub fn analyze(frame: &Frame, opts: &AnalyzeOptions) -> Analysis {
    let mut notes = Vec::new();
    let frame = &*valid_contacts(frame, &mut notes);
    let d = frame.mean_diameter();
    let forces = forces::contact_forces(frame, opts.normal_only);
    let gg = &forces.grain_grain;
    let fs: Vec<f64> = gg.iter().map(|&k| forces.f[k]).collect();
    let branches: Vec<[f64; 2]> = gg
        .iter()
        .map(|&k| frame.branch(&frame.contacts[k]).unwrap_or([0.0, 0.0]))
        .collect();
    let lengths: Vec<f64> = branches.iter().map(|r| r[0].hypot(r[1])).collect();
    let th_branch: Vec<f64> = branches
        .iter()
        .map(|&r| forces::angle_to_gravity(r))
        .collect();
    let th_force: Vec<f64> = gg
        .iter()
        .map(|&k| forces::angle_to_gravity(frame.contacts[k].force()))
        .collect();
    let f_top = fs.iter().copied().fold(0.0, f64::max);
    let bins = FBins::new(
        opts.bins,
        opts.f_max.unwrap_or(if f_top > 0.0 { f_top } else { 1.0 }),
    );
    if gg.is_empty() {
        notes.push("no grain-grain contacts: force statistics are empty".into());
    }

    let pbins = FBins::with_scale(opts.pf_bins, bins.n, bins.f_max);
    let pf = forces::pf_analysis(&fs, &pbins);
    let pf_weighted = pf_weighted::pf_weighted(&fs, &pbins);
    let pw = grain_force::grain_force(frame, &forces.magnitude_n, opts.bins, opts.pf_bins);
    let pf_layer = layer_pf(frame, &forces, opts, d);
    let chain_length = forces::chain_length(&fs, &lengths, &bins);
    let angle = Angles {
        reference: "theta = arccos(|v.g|/|v|), g = (0,-1), folded into [0, pi/2]".into(),
        branch: forces::angle_curve("branch vector r_ij", &fs, &th_branch, &bins),
        force: forces::angle_curve("contact force F", &fs, &th_force, &bins),
    };
    let coordination = coordination::coordination(frame);
    let packing = packing::packing(frame, opts.packing_margin_d, opts.packing_window_m);
    if packing.packing_fraction.is_none() {
        notes.push("the packing window is empty (pile too thin for the margins)".into());
    }

    let (stress, cg_field) = stress_summary(frame, opts, d, &packing);
    let chains = chains::peters_chains(frame, opts.chain_angle_deg, opts.chain_min_grains);
    let topology = topology::topology(frame, &forces.f);
    let networks = networks::networks(frame, &forces.f);
    notes.extend(pf.notes.iter().cloned());
    let figures = figures::plan(frame, opts);
    Analysis {
        units: units(),
        options: opts.clone(),
        n_grains: frame.grains.len(),
        n_contacts: frame.contacts.len(),
        n_grain_grain_contacts: gg.len(),
        n_wall_contacts: frame.contacts.len() - gg.len(),
        width_m: frame.width,
        mean_diameter_m: d,
        force_measure: if opts.normal_only {
            "normal |fn|"
        } else {
            "resultant sqrt(fn^2+ft^2)"
        }
        .into(),
        mean_force_n: forces.mean_force_n,
        packing_fraction: packing.packing_fraction,
        packing,
        coordination,
        pf,
        pf_weighted,
        pw,
        pf_layer,
        chain_length,
        angle,
        stress,
        chains,
        topology,
        networks,
        figures,
        notes,
        force_balance: None,
        tension: Tension::of(frame),
        heap: None,
        arches: None,
        forces,
        cg: cg_field,
    }
}

/// The frame itself, or (when it fails [`Frame::validate`]) a copy without the contacts
/// that name missing grains or carry non-finite numbers, with a note saying how many.
fn valid_contacts<'a>(frame: &'a Frame, notes: &mut Vec<String>) -> Cow<'a, Frame> {
    if frame.validate().is_ok() {
        return Cow::Borrowed(frame);
    }
    {
        let n = frame.grains.len();
        let mut f = frame.clone();
        f.contacts.retain(|c| {
            c.i < n
                && c.j.is_none_or(|j| j < n && j != c.i)
                && [c.fn_, c.ft, c.nx, c.ny, c.cx, c.cy]
                    .iter()
                    .all(|v| v.is_finite())
        });
        notes.push(format!(
            "the frame is inconsistent: {} invalid contacts were dropped",
            frame.contacts.len() - f.contacts.len()
        ));
        Cow::Owned(f)
    }
}

/// P(f) of the depth-normalised force: each contact's force over the mean force of
/// its layer of `opts.pf_layer_d` mean diameters.
fn layer_pf(frame: &Frame, forces: &ContactForces, opts: &AnalyzeOptions, d: f64) -> PfLayer {
    let gg = &forces.grain_grain;
    let layer = opts.pf_layer_d * d;
    let mags: Vec<f64> = gg.iter().map(|&k| forces.magnitude_n[k]).collect();
    let ys: Vec<f64> = gg.iter().map(|&k| frame.contacts[k].cy).collect();
    let fl = forces::layer_normalised(&mags, &ys, layer);
    let top = fl.iter().copied().fold(0.0, f64::max);
    let lbins = FBins::new(opts.bins, if top > 0.0 { top } else { 1.0 });
    PfLayer {
        layer_height_m: layer,
        pf: forces::pf_analysis(&fl, &lbins),
    }
}

/// The stress of the frame: the grid of cells (paper eq. 8) with its interior and range,
/// and the coarse-grained field with its check against the total contact dyad.
fn stress_summary(
    frame: &Frame,
    opts: &AnalyzeOptions,
    d: f64,
    packing: &Packing,
) -> (StressSummary, CgField) {
    let (cell, grid_spec, cg_spec_grid, cg) = if frame.grains.is_empty() || d <= 0.0 {
        let g = GridSpec {
            x0: 0.0,
            y0: 0.0,
            nx: 1,
            ny: 1,
            dx: frame.width,
            dy: frame.width,
        };
        (
            frame.width,
            g,
            g,
            CgSpec {
                width: 1.0,
                cutoff: opts.cg_cutoff,
                quad_points: 1,
            },
        )
    } else {
        let cell = opts.cell_size_d * d;
        let cgw = opts.cg_width_d * d;
        let g = GridSpec::covering(frame, cell, 0.0);
        let gc = GridSpec::covering(frame, opts.cg_spacing_d * d, opts.cg_cutoff * cgw);
        (
            g.dx,
            g,
            gc,
            CgSpec {
                width: cgw,
                cutoff: opts.cg_cutoff,
                quad_points: opts.cg_quad_points,
            },
        )
    };
    let mut grid = stress::grid_stress(frame, &grid_spec);
    let range = stress::mark_interior(&mut grid, packing.packing_fraction);
    let n_interior = grid.cells.iter().filter(|c| c.interior).count();
    let cg_field = stress::coarse_grained_stress(frame, &cg_spec_grid, &cg);
    let total = stress::total_dyad(frame);
    let integral = cg_field.integral();
    let err = {
        let diff = Tensor2 {
            xx: integral.xx - total.xx,
            xy: integral.xy - total.xy,
            yx: integral.yx - total.yx,
            yy: integral.yy - total.yy,
        };
        (frob(&total) > 0.0).then(|| frob(&diff) / frob(&total))
    };
    let cg_range = {
        let [y0, y1] = packing.window_y_m;
        let ps: Vec<f64> = (0..cg_field.values.len())
            .filter(|&k| {
                let y = cg_spec_grid.center(0, k / cg_spec_grid.nx)[1];
                y >= y0 && y <= y1
            })
            .map(|k| cg_field.values[k].pressure())
            .collect();
        let lo = ps.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo > 0.0 && lo.is_finite()).then(|| hi / lo)
    };
    let stress = StressSummary {
        convention: "sigma_ab = (1/S) sum_c F_a r_b, F the force on j from i, r = r_j - r_i (minimum image); \
                     compression positive; floor contacts use r = c - r_i; a contact belongs to the cell of \
                     its contact point; N/m"
            .into(),
        cell_size_m: cell,
        range_ratio: range.map(|r| r.0),
        pressure_min: range.map(|r| r.1),
        pressure_max: range.map(|r| r.2),
        n_interior_cells: n_interior,
        interior_rule: stress::INTERIOR_RULE.into(),
        grid,
        coarse_grained: CgSummary {
            kernel: "gaussian exp(-r^2/(2 w^2))/(2 pi w^2), contact term spread along r_ij (Goldhirsch 2010)"
                .into(),
            width_m: cg.width,
            spacing_m: cg_spec_grid.dx,
            cutoff: cg.cutoff,
            quad_points: cg.quad_points.clamp(1, 5),
            total_dyad_nm: total,
            integral_nm: integral,
            integral_relative_error: err,
            range_ratio: cg_range,
        },
    };
    (stress, cg_field)
}

/// The heap of a run from a source without walls or bodies (see [`heap`]), else `None`.
fn heap_of(run_dir: &Path, frame: &Frame) -> Option<heap::Heap> {
    let v: serde_json::Value = std::fs::read_to_string(run_dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())?;
    let c = &v["config"];
    let centre = c["deposit"]["source_x"].as_f64()?;
    let none = |k: &str| c[k].as_array().is_none_or(|a| a.is_empty());
    (none("walls") && none("bodies") && c["domain"]["floor"] == "flat")
        .then(|| heap::heap(frame, centre))
}

/// The arches over the outlet of a run whose walls include two segments (see
/// [`arches`]), else `None`. The segments are run.json's `config.walls[k]` with `to`, at
/// their place at t = 0; each contact's wall is contacts.csv's j = −2 − k.
fn arches_of(
    run_dir: &Path,
    frame: &Frame,
    mean_force: f64,
) -> Result<Option<arches::Arches>, AnalysisError> {
    let Some(v) = std::fs::read_to_string(run_dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    else {
        return Ok(None);
    };
    let pair = |x: &serde_json::Value| Some([x.get(0)?.as_f64()?, x.get(1)?.as_f64()?]);
    let segments: Vec<arches::Segment> = v["config"]["walls"]
        .as_array()
        .map(|ws| {
            ws.iter()
                .enumerate()
                .filter_map(|(k, w)| {
                    Some(arches::Segment {
                        wall: k,
                        from: pair(&w["point"])?,
                        to: pair(&w["to"])?,
                    })
                })
                .collect()
        })
        .unwrap_or_default();
    let d =
        frame.grains.iter().map(|g| 2.0 * g.radius).sum::<f64>() / frame.grains.len().max(1) as f64;
    let Some(outlet) = arches::outlet(&segments, d) else {
        return Ok(None);
    };
    // the wall of each contact, from contacts.csv's j (rows in the frame's order)
    let mut walls = Vec::with_capacity(frame.contacts.len());
    let mut t = table::Table::open(&run_dir.join("contacts.csv"), io::CONTACT_COLUMNS)?;
    t.for_each(|r| {
        let j = r.int("j")?;
        walls.push((j <= -2).then(|| (-2 - j) as usize));
        Ok(())
    })?;
    let g = frame.gravity_m_s2.unwrap_or(9.8);
    Ok(Some(arches::arches(frame, &walls, &outlet, mean_force, g)))
}

/// What an analysis of `frame` takes from its run directory beside the frame: what the
/// boundaries carry (run.json, contacts.csv), a heap's profile and an outlet's arches.
pub fn from_run_files(
    analysis: &mut Analysis,
    run_dir: &Path,
    frame: &Frame,
) -> Result<(), AnalysisError> {
    analysis.force_balance = boundaries::force_balance(run_dir)?;
    analysis.heap = heap_of(run_dir, frame);
    analysis.arches = arches_of(run_dir, frame, analysis.mean_force_n)?;
    Ok(())
}

/// Reads `run_dir`, analyses it and writes everything into `out_dir` (see [`write_outputs`]).
pub fn analyze_dir(
    run_dir: &Path,
    out_dir: &Path,
    opts: &AnalyzeOptions,
) -> Result<Analysis, AnalysisError> {
    let frame = read_run_dir(run_dir)?;
    let mut opts = opts.clone();
    if opts.friction.is_none() {
        opts.friction = io::read_friction(&run_dir.join("run.json"));
    }
    let mut analysis = analyze(&frame, &opts);
    from_run_files(&mut analysis, run_dir, &frame)?;
    write_outputs(&analysis, &frame, out_dir)?;
    Ok(analysis)
}

/// The files [`write_outputs`] wrote.
#[derive(Debug, Clone, Serialize)]
pub struct Written {
    /// All files, in writing order.
    pub files: Vec<PathBuf>,
}
