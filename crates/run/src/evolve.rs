//! `forcechain evolve DIR -o OUT`: how the force network of a run with a frames store
//! (`[output] frames_every`) changes in time ([`forcechain_analysis::evolve`] holds the
//! definitions). Per frame, the paper's statistics (`analyze` of the frame: φ, z, the
//! Gamma-law MLE α and β of P(f), the slope of θ(f), the Peters chains); per interval
//! between frames, the contacts made and lost, the persistence of the strong network
//! (f > 1 and f > 3), the share of chain members still in a chain, and the non-affine
//! displacement; over the run, the lifetimes of contacts and of strong contacts; and for
//! each driver in drivers.csv, the drops of |F|.
//!
//! A frame is analysed from its grains and grain–grain and floor contacts (normals and
//! contact points from the centres, by the minimum image in a periodic box); the
//! contacts with walls and bodies count in the network's changes but not in a frame's
//! statistics.
//!
//! Writes OUT/evolve.json (everything), frames.csv, intervals.csv, spells.csv (every
//! contact's and strong contact's spells), drops.csv and player.html (the frame player,
//! [`crate::evolve_player`]).

use crate::error::RunError;
use crate::output::frames::{read_frame, read_index};
use forcechain_analysis::evolve::{self, FrameData, Interval, Spell};
use forcechain_analysis::number::Shortest;
use forcechain_analysis::{AnalyzeOptions, Contact, Frame, Grain};
use serde::Serialize;
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::Path;

/// The statistics of one frame.
#[derive(Clone, Debug, Serialize)]
pub struct FrameStats {
    /// Step.
    pub step: u64,
    /// Time (s).
    pub t: f64,
    /// Contacts in force (all).
    pub contacts: usize,
    /// Grain–grain contacts.
    pub grain_grain: usize,
    /// Packing fraction (analysis.json's).
    pub packing_fraction: Option<f64>,
    /// Mean coordination.
    pub z: Option<f64>,
    /// P(f) Gamma-law MLE α.
    pub pf_mle_alpha: Option<f64>,
    /// P(f) Gamma-law MLE β.
    pub pf_mle_beta: Option<f64>,
    /// Slope of θ(f) (rad per unit f).
    pub theta_k: Option<f64>,
    /// Peters chains.
    pub chains: usize,
    /// Share of grains in a chain.
    pub chain_grain_fraction: f64,
}

/// evolve.json.
#[derive(Clone, Debug, Serialize)]
pub struct Evolution {
    /// Frames read.
    pub n_frames: usize,
    /// Per frame.
    pub frames: Vec<FrameStats>,
    /// Per interval between consecutive frames.
    pub intervals: Vec<Interval>,
    /// Spells of contacts: counts, censored, mean and median of the complete ones.
    pub contact_lifetimes: evolve::SpellSummary,
    /// The same for strong contacts (f > 1).
    pub strong_lifetimes: evolve::SpellSummary,
    /// The drops of each driver's |F| (from drivers.csv): count, mean size (N).
    pub drops: Vec<DropSummary>,
}

/// The drops of one driver.
#[derive(Clone, Debug, Serialize)]
pub struct DropSummary {
    /// Driver index k.
    pub driver: usize,
    /// Drops.
    pub count: usize,
    /// Mean size (N).
    pub mean_size_n: Option<f64>,
    /// Largest (N).
    pub max_size_n: Option<f64>,
}

fn json_f(v: &serde_json::Value, p: &str) -> Option<f64> {
    v.pointer(p).and_then(|x| x.as_f64())
}

/// The analysis frame of a store frame: grains of density `rho`, grain–grain and floor
/// contacts (x periodic with width `width` when `periodic`).
fn analysis_frame(f: &FrameData, rho: f64, width: f64, periodic: bool) -> Frame {
    let grains: Vec<Grain> = (0..f.x.len())
        .map(|k| Grain {
            mass: rho * 4.0 / 3.0 * std::f64::consts::PI * f.radius[k].powi(3),
            ..Grain::at_rest(k, f.x[k], f.y[k], f.radius[k])
        })
        .collect();
    let mut contacts = Vec::new();
    for k in 0..f.i.len() {
        let (i, j) = (f.i[k] as usize, f.j[k]);
        if j >= 0 {
            let j = j as usize;
            let mut dx = f.x[j] - f.x[i];
            if periodic {
                dx -= width * (dx / width).round();
            }
            let dy = f.y[j] - f.y[i];
            let l = f.radius[i] / (f.radius[i] + f.radius[j]);
            let c = [f.x[i] + l * dx, f.y[i] + l * dy];
            contacts.push(Contact::new(i, Some(j), f.fn_[k], f.ft[k], [dx, dy], c));
        } else if j == -1 {
            contacts.push(Contact::new(
                i,
                None,
                f.fn_[k],
                f.ft[k],
                [0.0, -1.0],
                [f.x[i], 0.0],
            ));
        }
    }
    Frame {
        grains,
        contacts,
        width,
        gravity_m_s2: None,
    }
}

/// Evolves the run in `run_dir`, writing the files into `out` when given; `progress` is
/// called after each frame with (frames done, frames in all).
pub fn evolve(
    run_dir: &Path,
    out: Option<&Path>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Evolution, RunError> {
    let rows = read_index(run_dir)?;
    if rows.is_empty() {
        return Err(RunError::Invalid {
            path: run_dir.join("frames/index.csv"),
            key: "frames".into(),
            message: "the store has no frame: run with [output] frames_every".into(),
        });
    }
    let run_json = run_dir.join("run.json");
    let rec: serde_json::Value = std::fs::read_to_string(&run_json)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let c = &rec["config"];
    let rho = c["material"]["density"].as_f64().unwrap_or(2650.0);
    let width = c["domain"]["width"].as_f64().unwrap_or(1.0);
    let periodic = c["domain"]["periodic"].as_bool().unwrap_or(true);
    let opts = AnalyzeOptions {
        friction: c["material"]["friction"].as_f64(),
        ..AnalyzeOptions::default()
    };
    let mut frames = Vec::new();
    let mut stats = Vec::new();
    let mut members: Vec<BTreeSet<usize>> = Vec::new();
    for (n, row) in rows.iter().enumerate() {
        let f = read_frame(run_dir, row)?;
        let a = forcechain_analysis::analyze(&analysis_frame(&f, rho, width, periodic), &opts);
        let v = serde_json::to_value(&a).unwrap_or_default();
        members.push(
            a.chains
                .chains
                .iter()
                .flat_map(|ch| ch.grains.iter().copied())
                .collect(),
        );
        stats.push(FrameStats {
            step: f.step,
            t: f.t,
            contacts: f.i.len(),
            grain_grain: f.j.iter().filter(|&&j| j >= 0).count(),
            packing_fraction: json_f(&v, "/packing_fraction"),
            z: json_f(&v, "/coordination/mean"),
            pf_mle_alpha: json_f(&v, "/pf/fit_mle/alpha"),
            pf_mle_beta: json_f(&v, "/pf/fit_mle/beta"),
            theta_k: json_f(&v, "/angle/force/fit_k"),
            chains: a.chains.count,
            chain_grain_fraction: a.chains.grain_fraction,
        });
        frames.push(f);
        progress(n + 1, rows.len());
    }
    let width_opt = periodic.then_some(width);
    let intervals: Vec<Interval> = (1..frames.len())
        .map(|k| {
            evolve::interval(
                &frames[k - 1],
                &frames[k],
                width_opt,
                Some((&members[k - 1], &members[k])),
            )
        })
        .collect();
    let contact_spells = evolve::spells(&frames, None);
    let strong_spells = evolve::spells(&frames, Some(1.0));
    let (drops, drop_list, series) = driver_drops(run_dir)?;
    let e = Evolution {
        n_frames: frames.len(),
        frames: stats,
        intervals,
        contact_lifetimes: evolve::summary(&contact_spells),
        strong_lifetimes: evolve::summary(&strong_spells),
        drops,
    };
    if let Some(out) = out {
        write(out, &e, &contact_spells, &strong_spells, &drop_list)?;
        let (curves, unit) = if series.is_empty() {
            let points = e.frames.iter().map(|f| (f.t, f.contacts as f64)).collect();
            let c = crate::evolve_player::Curve {
                name: "contacts".into(),
                points,
            };
            (vec![c], "the number of contacts")
        } else {
            let c = series
                .into_iter()
                .map(|(k, (t, f))| crate::evolve_player::Curve {
                    name: format!("driver {k} |F|"),
                    points: t.into_iter().zip(f).collect(),
                })
                .collect();
            (c, "each driver's |F| (N)")
        };
        let html = crate::evolve_player::page(&frames, width, periodic, &curves, unit);
        let p = out.join("player.html");
        std::fs::write(&p, html).map_err(|x| RunError::write(&p, x))?;
    }
    Ok(e)
}

/// Each driver's |F| over time in drivers.csv, by driver.
type Series = std::collections::BTreeMap<usize, (Vec<f64>, Vec<f64>)>;

/// The drops of each driver's |F| in drivers.csv (none without it), and the series.
fn driver_drops(run_dir: &Path) -> Result<(Vec<DropSummary>, Vec<evolve::Drop>, Series), RunError> {
    let path = run_dir.join("drivers.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok((Vec::new(), Vec::new(), Series::new()));
    };
    let mut series = Series::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok());
        if let (Some(t), Some(k), Some(fx), Some(fy)) = (num(0), num(1), num(7), num(8)) {
            let e = series.entry(k as usize).or_default();
            e.0.push(t);
            e.1.push(fx.hypot(fy));
        }
    }
    let mut all = Vec::new();
    let mut sums = Vec::new();
    for (&k, (t, f)) in &series {
        let d = evolve::drops(k, t, f);
        let sizes: Vec<f64> = d.iter().map(|d| d.size_n).collect();
        sums.push(DropSummary {
            driver: k,
            count: d.len(),
            mean_size_n: (!sizes.is_empty())
                .then(|| sizes.iter().sum::<f64>() / sizes.len() as f64),
            max_size_n: sizes.iter().copied().reduce(f64::max),
        });
        all.extend(d);
    }
    Ok((sums, all, series))
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| Shortest(x).to_string()).unwrap_or_default()
}

/// OUT/evolve.json and its CSVs.
fn write(
    out: &Path,
    e: &Evolution,
    contacts: &[Spell],
    strong: &[Spell],
    drops: &[evolve::Drop],
) -> Result<(), RunError> {
    std::fs::create_dir_all(out).map_err(|x| RunError::write(out, x))?;
    let put = |name: &str, text: String| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|x| RunError::write(&p, x))
    };
    let json = serde_json::to_string_pretty(e).map_err(std::io::Error::other);
    put(
        "evolve.json",
        json.map_err(|x| RunError::write(out, x))? + "\n",
    )?;
    let mut s = String::from(
        "step,t,contacts,grain_grain,packing_fraction,z,pf_mle_alpha,pf_mle_beta,theta_k,chains,chain_grain_fraction\n",
    );
    for f in &e.frames {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            f.step,
            Shortest(f.t),
            f.contacts,
            f.grain_grain,
            opt(f.packing_fraction),
            opt(f.z),
            opt(f.pf_mle_alpha),
            opt(f.pf_mle_beta),
            opt(f.theta_k),
            f.chains,
            Shortest(f.chain_grain_fraction)
        );
    }
    put("frames.csv", s)?;
    let mut s = String::from(
        "t0,t1,contacts_before,made,lost,strong_before,strong_kept_share,strong3_before,strong3_kept_share,chain_members_before,chain_kept_share,nonaffine_rms_d,displacement_rms_d\n",
    );
    for i in &e.intervals {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            Shortest(i.t0),
            Shortest(i.t1),
            i.contacts_before,
            i.made,
            i.lost,
            i.strong_before,
            opt(i.strong_kept_share),
            i.strong3_before,
            opt(i.strong3_kept_share),
            i.chain_members_before
                .map(|n| n.to_string())
                .unwrap_or_default(),
            opt(i.chain_kept_share),
            opt(i.nonaffine_rms_d),
            opt(i.displacement_rms_d)
        );
    }
    put("intervals.csv", s)?;
    let mut s = String::from("kind,i,j,first_s,last_s,duration_s,censored,from_start\n");
    for (kind, list) in [("contact", contacts), ("strong", strong)] {
        for p in list {
            let _ = writeln!(
                s,
                "{kind},{},{},{},{},{},{},{}",
                p.i,
                p.j,
                Shortest(p.first_s),
                Shortest(p.last_s),
                Shortest(p.duration_s),
                p.censored as u8,
                p.from_start as u8
            );
        }
    }
    put("spells.csv", s)?;
    let mut s = String::from("driver,start_s,duration_s,from_N,size_N\n");
    for d in drops {
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            d.driver,
            Shortest(d.start_s),
            Shortest(d.duration_s),
            Shortest(d.from_n),
            Shortest(d.size_n)
        );
    }
    put("drops.csv", s)
}
