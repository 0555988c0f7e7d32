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
use forcechain_analysis::frame::min_image_in;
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
/// contacts (x periodic with width `width` when `periodic`; a bi-periodic cell's frame
/// takes its own size and Lees–Edwards shift, [`FrameData::cell`]).
fn analysis_frame(f: &FrameData, rho: f64, width: f64, periodic: bool) -> Frame {
    let grains: Vec<Grain> = (0..f.x.len())
        .map(|k| Grain {
            mass: rho * 4.0 / 3.0 * std::f64::consts::PI * f.radius[k].powi(3),
            ..Grain::at_rest(k, f.x[k], f.y[k], f.radius[k])
        })
        .collect();
    let (width, height, shift) = match f.cell {
        Some([w, h, s]) => (w, Some(h), s),
        None => (width, None, 0.0),
    };
    let mut contacts = Vec::new();
    for k in 0..f.i.len() {
        let (i, j) = (f.i[k] as usize, f.j[k]);
        if j >= 0 {
            let j = j as usize;
            let (dx, dy) = (f.x[j] - f.x[i], f.y[j] - f.y[i]);
            let [dx, dy] = if periodic || height.is_some() {
                min_image_in(width, height, shift, dx, dy)
            } else {
                [dx, dy]
            };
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
        height,
        shift,
    }
}

/// What `evolve` does beyond its defaults.
#[derive(Clone, Debug)]
pub struct EvolveOptions {
    /// Keep only the drops of a driver's |F| at least this share of the driver's mean |F|
    /// over the run (0: every maximal decrease, the default).
    pub min_drop: f64,
    /// Draw OUT's figures (PNG + SVG).
    pub figures: bool,
}

impl Default for EvolveOptions {
    fn default() -> Self {
        EvolveOptions {
            min_drop: 0.0,
            figures: true,
        }
    }
}

/// Evolves the run in `run_dir` with the default options ([`evolve_with`]).
pub fn evolve(
    run_dir: &Path,
    out: Option<&Path>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Evolution, RunError> {
    evolve_with(run_dir, out, &EvolveOptions::default(), progress)
}

/// Evolves the run in `run_dir`, writing the files (and, with `opts.figures`, the
/// figures) into `out` when given; `progress` is called after each frame with (frames
/// done, frames in all).
pub fn evolve_with(
    run_dir: &Path,
    out: Option<&Path>,
    eo: &EvolveOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Evolution, RunError> {
    if !(eo.min_drop.is_finite() && eo.min_drop >= 0.0) {
        return Err(RunError::Invalid {
            path: run_dir.to_path_buf(),
            key: "min_drop".into(),
            message: format!("expected a share >= 0, got {}", eo.min_drop),
        });
    }
    let rows = read_index(run_dir)?;
    if rows.is_empty() {
        return Err(RunError::Invalid {
            path: run_dir.join("frames/index.csv"),
            key: "frames".into(),
            message: "the store has no frame: run with [output] frames_every".into(),
        });
    }
    // the run's own record: a missing or foreign run.json is an error naming it, not a
    // silent default width or density
    let rec = crate::run::RunRecord::read(&run_dir.join("run.json"))?;
    let c = &rec.config;
    let rho = c.material.density;
    let width = c.domain.width;
    let diameter = c.grains.diameter;
    let periodic = c.domain.periodic;
    let opts = AnalyzeOptions {
        friction: Some(c.material.friction),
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
    let (drops, drop_list, series) = driver_drops(run_dir, eo.min_drop)?;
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
        if eo.figures {
            let f = Figures {
                e: &e,
                contacts: &contact_spells,
                strong: &strong_spells,
                drops: &drop_list,
                series: &series,
                diameter,
            };
            f.render(out)?;
        }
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
                .map(|(k, d)| crate::evolve_player::Curve {
                    name: format!("driver {k} |F|"),
                    points: d.t.into_iter().zip(d.f).collect(),
                })
                .collect();
            (c, "each driver's |F| (N)")
        };
        let shapes = shapes(c);
        let html = crate::evolve_player::page(&frames, width, periodic, &shapes, &curves, unit);
        let p = out.join("player.html");
        std::fs::write(&p, html).map_err(|x| RunError::write(&p, x))?;
    }
    Ok(e)
}

/// The drivers' shapes from run.json's resolved configuration: its walls (side walls
/// included), then its bodies.
fn shapes(config: &crate::config::RunSpec) -> Vec<crate::evolve_player::Shape> {
    use crate::evolve_player::Shape;
    let walls = config.walls.iter().map(|w| match w.to {
        Some(to) => Shape::Segment {
            vector: [to[0] - w.point[0], to[1] - w.point[1]],
        },
        None => Shape::Wall { normal: w.normal },
    });
    let bodies = config
        .bodies
        .iter()
        .map(|b| Shape::Disc { radius: b.radius });
    walls.chain(bodies).collect()
}

/// One driver's rows of drivers.csv: time, |F|, and its point (m).
#[derive(Clone, Debug, Default)]
struct DriverSeries {
    t: Vec<f64>,
    f: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl DriverSeries {
    /// The distance of the driver from its first point at each row (m).
    fn displacement(&self) -> Vec<f64> {
        let (x0, y0) = (self.x[0], self.y[0]);
        self.x
            .iter()
            .zip(&self.y)
            .map(|(x, y)| (x - x0).hypot(y - y0))
            .collect()
    }
}

/// Each driver's series in drivers.csv, by driver.
type Series = std::collections::BTreeMap<usize, DriverSeries>;

/// The drops of each driver's |F| in drivers.csv (none without it) of at least `min_drop`
/// times the driver's mean |F|, and the series.
fn driver_drops(
    run_dir: &Path,
    min_drop: f64,
) -> Result<(Vec<DropSummary>, Vec<evolve::Drop>, Series), RunError> {
    let path = run_dir.join("drivers.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok((Vec::new(), Vec::new(), Series::new()));
    };
    let mut series = Series::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok());
        if let (Some(t), Some(k), Some(x), Some(y), Some(fx), Some(fy)) =
            (num(0), num(1), num(3), num(4), num(7), num(8))
        {
            let e = series.entry(k as usize).or_default();
            e.t.push(t);
            e.f.push(fx.hypot(fy));
            e.x.push(x);
            e.y.push(y);
        }
    }
    let mut all = Vec::new();
    let mut sums = Vec::new();
    for (&k, s) in &series {
        let mean = s.f.iter().sum::<f64>() / s.f.len().max(1) as f64;
        let d: Vec<evolve::Drop> = evolve::drops(k, &s.t, &s.f)
            .into_iter()
            .filter(|d| d.size_n >= min_drop * mean)
            .collect();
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

/// What OUT's figures are drawn from.
struct Figures<'a> {
    e: &'a Evolution,
    contacts: &'a [Spell],
    strong: &'a [Spell],
    drops: &'a [evolve::Drop],
    series: &'a Series,
    diameter: f64,
}

impl Figures<'_> {
    /// OUT/evolve_frames, evolve_intervals, evolve_lifetimes and (with drivers)
    /// evolve_drivers, each as .png and .svg.
    fn render(&self, out: &Path) -> Result<(), RunError> {
        use forcechain_analysis::figures::lines::{ccdf, Panel, Series as S};
        use forcechain_analysis::figures::{render, Figure};
        let e = self.e;
        let per_frame = |g: &dyn Fn(&FrameStats) -> Option<f64>| -> Vec<(f64, f64)> {
            e.frames
                .iter()
                .filter_map(|f| g(f).map(|v| (f.t, v)))
                .collect()
        };
        let mid = |i: &Interval| 0.5 * (i.t0 + i.t1);
        let per_interval = |g: &dyn Fn(&Interval) -> Option<f64>| -> Vec<(f64, f64)> {
            e.intervals
                .iter()
                .filter_map(|i| g(i).map(|v| (mid(i), v)))
                .collect()
        };
        let panel = |title: &str, x: &str, y: &str, series: Vec<S>| Panel {
            title: title.into(),
            x_label: x.into(),
            y_label: y.into(),
            series,
            ..Panel::default()
        };
        let ts = "time t (s)";
        let frames = [
            panel(
                "mean coordination z",
                ts,
                "z",
                vec![S::line("z", per_frame(&|f| f.z))],
            ),
            panel(
                "packing fraction",
                ts,
                "φ",
                vec![S::line("φ", per_frame(&|f| f.packing_fraction))],
            ),
            panel(
                "P(f): Gamma-law MLE",
                ts,
                "α, β",
                vec![
                    S::line("α", per_frame(&|f| f.pf_mle_alpha)),
                    S::line("β", per_frame(&|f| f.pf_mle_beta)),
                ],
            ),
            panel(
                "θ(f): slope",
                ts,
                "dθ/df (rad)",
                vec![S::line("slope", per_frame(&|f| f.theta_k))],
            ),
            panel(
                "Peters chains",
                ts,
                "chains",
                vec![S::line("chains", per_frame(&|f| Some(f.chains as f64)))],
            ),
            panel(
                "grains in a chain",
                ts,
                "share",
                vec![S::line(
                    "share",
                    per_frame(&|f| Some(f.chain_grain_fraction)),
                )],
            ),
        ];
        let intervals = [
            panel(
                "contacts made and lost per interval",
                ts,
                "contacts",
                vec![
                    S::line("made", per_interval(&|i| Some(i.made as f64))),
                    S::line("lost", per_interval(&|i| Some(i.lost as f64))),
                ],
            ),
            panel(
                "still strong (or in a chain) one interval later",
                ts,
                "share",
                vec![
                    S::line("f > 1", per_interval(&|i| i.strong_kept_share)),
                    S::line("f > 3", per_interval(&|i| i.strong3_kept_share)),
                    S::line("chain members", per_interval(&|i| i.chain_kept_share)),
                ],
            ),
            panel(
                "displacement per interval",
                ts,
                "rms (d)",
                vec![
                    S::line("all", per_interval(&|i| i.displacement_rms_d)),
                    S::line("non-affine", per_interval(&|i| i.nonaffine_rms_d)),
                ],
            ),
        ];
        let complete = |s: &[Spell]| -> Vec<f64> {
            s.iter()
                .filter(|p| !p.censored)
                .map(|p| p.duration_s)
                .collect()
        };
        let loglog = |p: Panel| Panel {
            log_x: true,
            log_y: true,
            ..p
        };
        let lifetimes = [loglog(panel(
            "lifetimes of complete spells (CCDF)",
            "lifetime (s)",
            "share ≥ lifetime",
            vec![
                S::dots("contacts", ccdf(&complete(self.contacts))),
                S::dots("strong contacts (f > 1)", ccdf(&complete(self.strong))),
            ],
        ))];
        let fig = |panels: &[Panel], cols: usize, name: &str, size: (u32, u32)| {
            render(&Figure::Panels(panels, cols), out, name, size)
                .map(|_| ())
                .map_err(|x| RunError::write(&out.join(name), std::io::Error::other(x.to_string())))
        };
        fig(&frames, 3, "evolve_frames", (1500, 800))?;
        fig(&intervals, 3, "evolve_intervals", (1500, 420))?;
        fig(&lifetimes, 1, "evolve_lifetimes", (700, 500))?;
        if !self.series.is_empty() {
            let d = self.diameter;
            let mut curves = Vec::new();
            let mut marks = Vec::new();
            for (&k, s) in self.series {
                let u = s.displacement();
                curves.push(S::line(
                    format!("driver {k}"),
                    u.iter().map(|u| u / d).zip(s.f.iter().copied()).collect(),
                ));
                // each drop's start, at the driver's displacement then
                let at: Vec<(f64, f64)> = self
                    .drops
                    .iter()
                    .filter(|p| p.driver == k)
                    .filter_map(|p| {
                        let r = s.t.iter().position(|&t| t >= p.start_s)?;
                        Some((u[r] / d, p.from_n))
                    })
                    .collect();
                marks.push(S::crosses(format!("driver {k}: drops"), at));
            }
            curves.extend(marks);
            let sizes: Vec<f64> = self.drops.iter().map(|p| p.size_n).collect();
            let panels = [
                panel(
                    "force on each driver against its displacement",
                    "displacement from its start (d)",
                    "|F| (N)",
                    curves,
                ),
                loglog(panel(
                    "drop sizes (CCDF)",
                    "drop size (N)",
                    "share ≥ size",
                    vec![S::dots("all drivers", ccdf(&sizes))],
                )),
            ];
            fig(&panels, 2, "evolve_drivers", (1500, 550))?;
        }
        Ok(())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A drivers.csv of one driver moving 1 mm per row with |F| = 0, 5, 4, 6, 1, 2 N.
    fn run_dir() -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        let mut s = String::from(crate::output::drivers::DRIVERS_HEADER);
        s.push('\n');
        for (k, f) in [0.0, 5.0, 4.0, 6.0, 1.0, 2.0].iter().enumerate() {
            let x = 1e-3 * k as f64;
            s += &format!("{k},0,-2,{x},0,0,0,0,{f},0,,body\n");
        }
        std::fs::write(d.path().join("drivers.csv"), s).unwrap();
        d
    }

    #[test]
    fn drops_above_the_share_of_the_mean_are_kept() {
        let d = run_dir();
        // every maximal decrease: 5 → 4 and 6 → 1
        let (sum, all, series) = driver_drops(d.path(), 0.0).unwrap();
        let sizes: Vec<f64> = all.iter().map(|p| p.size_n).collect();
        assert_eq!(sizes, vec![1.0, 5.0]);
        assert_eq!((sum[0].count, sum[0].max_size_n), (2, Some(5.0)));
        assert_eq!(series[&0].displacement()[3], 3e-3);
        // the mean |F| is 3 N: a share of 0.5 keeps the drops of at least 1.5 N
        let (sum, all, _) = driver_drops(d.path(), 0.5).unwrap();
        assert_eq!(all.len(), 1);
        assert_eq!((all[0].start_s, all[0].size_n), (3.0, 5.0));
        assert_eq!(sum[0].mean_size_n, Some(5.0));
    }

    #[test]
    fn the_drivers_figure_is_drawn_from_drivers_csv() {
        let d = run_dir();
        let (drops, list, series) = driver_drops(d.path(), 0.0).unwrap();
        let e = Evolution {
            n_frames: 0,
            frames: Vec::new(),
            intervals: Vec::new(),
            contact_lifetimes: evolve::summary(&[]),
            strong_lifetimes: evolve::summary(&[]),
            drops,
        };
        let f = Figures {
            e: &e,
            contacts: &[],
            strong: &[],
            drops: &list,
            series: &series,
            diameter: 1e-3,
        };
        f.render(d.path()).unwrap();
        for name in ["evolve_drivers", "evolve_frames", "evolve_lifetimes"] {
            let png = std::fs::read(d.path().join(format!("{name}.png"))).unwrap();
            assert_eq!(&png[1..4], b"PNG", "{name}");
            assert!(d.path().join(format!("{name}.svg")).exists());
        }
    }
}
