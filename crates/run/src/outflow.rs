//! The outflow of a run with `[outflow]` (docs/flows.md): at every check of the stop
//! rule (every `time.check_every` steps, so that every split of the run removes alike)
//! the grains whose centre is below `outflow.below` leave. Each exit is a row of
//! outflow.csv, `t,id,x,vx,vy,present` (its time, its id at the start of the run, its x
//! and velocity as it left, and the grains present once it has gone: present + the rows
//! so far = the grains at the start, without reinsertion); without `reinsert` the grain is removed and the others are
//! renumbered in order (the files of the end list the grains present, id = row index);
//! with it the grain is put back at rest at `reinsert_height` (by default one layer of
//! 1.05 d_max above the column's top: the highest grain, leaving out the grains put back
//! that have not yet touched another), at an x drawn from the seed where it overlaps no
//! grain and no wall, and keeps its id.
//!
//! A clog is no exit for `outflow.clog_time` seconds; each clog closes an avalanche, a
//! row of avalanches.csv `start,end,grains`: when the flow started (the run's start, or
//! the first exit after the previous clog), its last exit, and how many grains left.
//! Both files are appended as the run goes and cut back to the checkpoint's length on
//! resume, as drivers.csv.

use crate::config::outflow::OutflowSpec;
use crate::error::RunError;
use forcechain_analysis::number::Shortest;
use forcechain_core::contact::tangential::TangentialLaw;
use forcechain_core::World;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// Header of outflow.csv.
pub const OUTFLOW_HEADER: &str = "t,id,x,vx,vy,present";
/// Header of avalanches.csv.
pub const AVALANCHES_HEADER: &str = "start,end,grains";
/// Draws of an x for one reinserted grain in one layer before the next layer up.
const REINSERT_TRIES: u32 = 200;
/// Layers of reinsertion, each 1.05 d_max above the last, before the column counts as full.
const REINSERT_LAYERS: u32 = 20;

/// What a checkpoint keeps of the outflow.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OutflowState {
    /// Each present grain's id at the start of the run, in index order.
    pub ids: Vec<u32>,
    /// Grains at the start.
    pub grains_start: u64,
    /// Exits so far (each reinserted grain's exits counted).
    pub exits: u64,
    /// Grains removed (0 with reinsertion).
    pub removed: u64,
    /// The time of the last exit (s).
    pub last_exit: Option<f64>,
    /// When the current avalanche started (s).
    pub flow_start: f64,
    /// Grains out in the current avalanche.
    pub avalanche: u64,
    /// Whether the flow is clogged now.
    pub clogged: bool,
    /// Clogs so far.
    pub clogs: u64,
    /// The height of a reinserted grain's centre (m) when the configuration fixes it.
    pub reinsert_height: Option<f64>,
    /// Bytes of outflow.csv and avalanches.csv covered by this state.
    pub bytes: (u64, u64),
    /// The grains put back that have not touched another grain since (still falling onto
    /// the column), by index: the column's top leaves them out.
    pub in_flight: Vec<u32>,
    /// With a jet: when the current jet started (s), while the flow is clogged.
    pub jet_start: Option<f64>,
    /// Jets blown so far.
    pub jets: u64,
}

/// The outflow's summary in run.json (`outflow`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutflowRecord {
    /// Grains at the start.
    pub grains_start: u64,
    /// Grains present at the end.
    pub grains_present: u64,
    /// Grains removed; present + removed = start.
    pub removed: u64,
    /// Exits (with reinsertion, the grains put back).
    pub exits: u64,
    /// Clogs.
    pub clogs: u64,
    /// With `unclog = "jet"`: jets blown (each clog's, and again after a jet that opened
    /// nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jets: Option<u64>,
    /// The time of the last exit (s).
    pub last_exit_s: Option<f64>,
    /// The height reinserted grains were put at (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reinsert_height_m: Option<f64>,
}

/// The grains' mean diameter (m; 0 without grains).
fn mean_diameter<L: TangentialLaw>(w: &World<L>) -> f64 {
    let p = &w.particles;
    2.0 * p.radius.iter().sum::<f64>() / p.len().max(1) as f64
}

/// The outflow of a session: its rule, its state and its two open files.
pub struct Outflow {
    spec: OutflowSpec,
    /// The outlet, for the jet.
    outlet: Option<forcechain_analysis::arches::Outlet>,
    seed: u64,
    /// The box's width (m): the x range of reinsertion.
    width: f64,
    /// The simulated time between two checks (s).
    check_interval: f64,
    config: PathBuf,
    /// Its state (checkpointed).
    pub state: OutflowState,
    exits: Log,
    avalanches: Log,
}

/// An appended CSV file.
struct Log {
    file: BufWriter<File>,
    path: PathBuf,
}

impl Log {
    fn open(dir: &Path, name: &str, header: &str, resume_at: Option<u64>) -> Result<Log, RunError> {
        let path = dir.join(name);
        let f = crate::output::open_appended(&path, resume_at)?;
        let mut log = Log {
            file: BufWriter::new(f),
            path,
        };
        if resume_at.is_none() {
            writeln!(log.file, "{header}").map_err(|e| RunError::write(&log.path, e))?;
        }
        Ok(log)
    }

    fn line(&mut self, s: std::fmt::Arguments<'_>) -> Result<(), RunError> {
        self.file
            .write_fmt(s)
            .and_then(|_| self.file.write_all(b"\n"))
            .map_err(|e| RunError::write(&self.path, e))
    }

    fn flush(&mut self) -> Result<u64, RunError> {
        let fail = |e| RunError::write(&self.path, e);
        self.file.flush().map_err(fail)?;
        self.file.get_mut().sync_data().map_err(fail)?;
        self.file.get_mut().stream_position().map_err(fail)
    }
}

impl Outflow {
    /// Opens the outflow of a run into `dir`: new (its state from the world at the start)
    /// or, resuming, `resumed` with its files cut back to the state's lengths.
    pub fn start<L: TangentialLaw>(
        dir: &Path,
        spec: &crate::config::RunSpec,
        resumed: Option<OutflowState>,
        w: &World<L>,
    ) -> Result<Option<Outflow>, RunError> {
        let Some(o) = &spec.outflow else {
            return Ok(None);
        };
        let (state, at) = match resumed {
            Some(s) => {
                let at = s.bytes;
                (s, Some(at))
            }
            None => {
                let n = w.particles.len();
                let height = o.reinsert_height.filter(|_| o.reinsert);
                (
                    OutflowState {
                        ids: (0..n as u32).collect(),
                        grains_start: n as u64,
                        flow_start: w.time(),
                        reinsert_height: height,
                        ..OutflowState::default()
                    },
                    None,
                )
            }
        };
        let segments: Vec<forcechain_analysis::arches::Segment> = spec
            .walls
            .iter()
            .enumerate()
            .filter_map(|(k, w)| {
                w.to.map(|to| forcechain_analysis::arches::Segment {
                    wall: k,
                    from: w.point,
                    to,
                })
            })
            .collect();
        let d = mean_diameter(w);
        Ok(Some(Outflow {
            outlet: forcechain_analysis::arches::outlet(&segments, d),
            spec: o.clone(),
            seed: spec.grains.seed,
            width: spec.domain.width,
            check_interval: spec.time.check_every as f64 * w.settings.dt,
            config: spec.path.clone(),
            exits: Log::open(dir, "outflow.csv", OUTFLOW_HEADER, at.map(|b| b.0))?,
            avalanches: Log::open(dir, "avalanches.csv", AVALANCHES_HEADER, at.map(|b| b.1))?,
            state,
        }))
    }

    /// At a check: the grains below the line leave (removed or put back), and a clog
    /// is detected. Returns whether the flow clogged at this check.
    pub fn at_check<L: TangentialLaw>(&mut self, w: &mut World<L>) -> Result<bool, RunError> {
        let t = w.time();
        let p = &w.particles;
        let gone: Vec<usize> = (0..p.len())
            .filter(|&i| p.is_mobile(i) && p.y[i] < self.spec.below)
            .collect();
        for (k, &i) in gone.iter().enumerate() {
            let id = self.state.ids.get(i).copied().unwrap_or(i as u32);
            let present = match self.spec.reinsert {
                true => p.len(),
                false => p.len() - k - 1,
            };
            self.exits.line(format_args!(
                "{},{id},{},{},{},{present}",
                Shortest(t),
                Shortest(p.x[i]),
                Shortest(p.vx[i]),
                Shortest(p.vy[i])
            ))?;
        }
        let n = gone.len() as u64;
        if n > 0 {
            if self.spec.reinsert {
                let places = self.places(w, &gone)?;
                w.place_at_rest(&places);
                self.state
                    .in_flight
                    .extend(places.iter().map(|p| p.0 as u32));
                self.state.in_flight.sort_unstable();
                self.state.in_flight.dedup();
            } else {
                let new_id = w.remove_grains(&gone);
                let mut ids = vec![0; w.particles.len()];
                for (old, &new) in new_id.iter().enumerate() {
                    if new != u32::MAX {
                        ids[new as usize] = self.state.ids.get(old).copied().unwrap_or(old as u32);
                    }
                }
                self.state.ids = ids;
                self.state.removed += n;
            }
            if self.state.clogged {
                // the flow broke its clog: a new avalanche from this exit
                self.state.clogged = false;
                self.state.jet_start = None;
                self.state.flow_start = t;
            }
            self.state.exits += n;
            self.state.avalanche += n;
            self.state.last_exit = Some(t);
            return Ok(false);
        }
        if self.state.clogged {
            self.blow(w, t);
            return Ok(false);
        }
        let since = self.state.last_exit.unwrap_or(self.state.flow_start);
        if t - since < self.spec.clog_time {
            return Ok(false);
        }
        self.avalanches.line(format_args!(
            "{},{},{}",
            Shortest(self.state.flow_start),
            Shortest(
                self.state
                    .last_exit
                    .unwrap_or(self.state.flow_start)
                    .max(self.state.flow_start)
            ),
            self.state.avalanche
        ))?;
        self.state.clogged = true;
        self.state.clogs += 1;
        self.state.avalanche = 0;
        self.blow(w, t);
        Ok(true)
    }

    /// With a jet, while clogged at time `t`: a jet starts at the clog (and again
    /// `clog_time` after a jet that opened nothing), and during its `jet_time` each check
    /// kicks the grains in its reach upward by `jet_speed` × (the checks' interval /
    /// `jet_time`), the whole of `jet_speed` when `jet_time` is shorter than one interval.
    fn blow<L: TangentialLaw>(&mut self, w: &mut World<L>, t: f64) {
        let (Some(jet), Some(o)) = (self.spec.jet, self.outlet) else {
            return;
        };
        let start = match self.state.jet_start {
            Some(s) if t < s + jet.time + self.spec.clog_time => s,
            _ => {
                self.state.jets += 1;
                self.state.jet_start = Some(t);
                t
            }
        };
        if t >= start + jet.time && t > start {
            return;
        }
        let interval = self.check_interval;
        let kick = jet.speed * (interval / jet.time).min(1.0);
        let d = mean_diameter(w);
        let y0 = o.left[1].min(o.right[1]);
        let reach = jet.height.unwrap_or(4.0 * d);
        let (x0, x1) = (o.left[0] - d, o.right[0] + d);
        let p = &mut w.particles;
        for i in 0..p.len() {
            if p.is_mobile(i)
                && p.x[i] >= x0
                && p.x[i] <= x1
                && p.y[i] > y0 - d
                && p.y[i] < y0 + reach
            {
                p.vy[i] += kick;
            }
        }
    }

    /// Where each grain of `gone` is put back: at the reinsertion height, at an x drawn
    /// from the seed (uniform over the box, a radius clear of its sides without
    /// periodicity) where it overlaps no grain (those placed before it included) and no
    /// wall; after [`REINSERT_TRIES`] draws without room, in the layer 1.05 d_max higher
    /// (a burst of exits fills a layer). No room in [`REINSERT_LAYERS`] layers is an error:
    /// the column is full.
    fn places<L: TangentialLaw>(
        &mut self,
        w: &World<L>,
        gone: &[usize],
    ) -> Result<Vec<(usize, f64, f64)>, RunError> {
        let p = &w.particles;
        let layer = 1.05 * 2.0 * p.max_radius();
        // the configuration's height, or one layer above the column's top
        let y0 = match self.state.reinsert_height {
            Some(h) => h,
            None => self.column_top(w) + layer,
        };
        let width = w.domain.width.unwrap_or(self.width);
        let periodic = w.domain.width.is_some();
        let mut placed: Vec<(usize, f64, f64)> = Vec::with_capacity(gone.len());
        for &i in gone {
            let r = p.radius[i];
            // one stream per exit: the draws depend on the exit count only
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
                self.seed
                    ^ 0x6f75_7466_6c6f_7700
                    ^ (self.state.exits + placed.len() as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15),
            );
            let (lo, hi) = if periodic {
                (0.0, width)
            } else {
                (r, width - r)
            };
            let mut found = None;
            'layers: for k in 0..REINSERT_LAYERS {
                let y = y0 + f64::from(k) * layer;
                for _ in 0..REINSERT_TRIES {
                    let x = rng.random_range(lo..hi.max(lo + f64::MIN_POSITIVE));
                    if self.free(w, i, x, y, &placed) {
                        found = Some((x, y));
                        break 'layers;
                    }
                }
            }
            let Some((x, y)) = found else {
                return Err(RunError::Invalid {
                    path: self.config.clone(),
                    key: "outflow.reinsert_height".into(),
                    message: format!(
                        "no room to put grain {i} back at y = {y0} m or in the {REINSERT_LAYERS} \
                         layers above: the column is full up to there ({REINSERT_TRIES} draws of \
                         x per layer all overlapped a grain or a wall); raise reinsert_height or \
                         use fewer grains"
                    ),
                });
            };
            placed.push((i, x, y));
        }
        Ok(placed)
    }

    /// The column's top: the highest centre of a grain that is not a reinserted grain still
    /// falling onto it. A grain put back falls until it touches a grain of the column (any
    /// grain not falling) or a wall; the list of falling grains is updated here from the
    /// contact table's records of the last evaluation (which a checkpoint keeps, so a
    /// resumed run finds the same top).
    fn column_top<L: TangentialLaw>(&mut self, w: &World<L>) -> f64 {
        let n = w.particles.len();
        let mut falling = vec![false; n];
        for &i in &self.state.in_flight {
            if let Some(f) = falling.get_mut(i as usize) {
                *f = true;
            }
        }
        let mut landed = vec![false; n];
        for (&(i, j), f) in w.pairs.keys.iter().zip(&w.pairs.force) {
            let (i, j) = (i as usize, j as usize);
            if f.active() && i < n && j < n {
                landed[i] |= falling[i] && !falling[j];
                landed[j] |= falling[j] && !falling[i];
            }
        }
        for (_, i, _) in w.boundaries.touching() {
            if let Some(l) = landed.get_mut(i) {
                *l = true;
            }
        }
        self.state
            .in_flight
            .retain(|&i| !landed.get(i as usize).copied().unwrap_or(true));
        let p = &w.particles;
        let flying = &self.state.in_flight;
        (0..n)
            .filter(|&i| flying.binary_search(&(i as u32)).is_err())
            .map(|i| p.y[i])
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Whether grain `i` at (`x`, `y`) overlaps no other grain (at its position, or at its
    /// place if already placed in `placed`) and no wall.
    fn free<L: TangentialLaw>(
        &self,
        w: &World<L>,
        i: usize,
        x: f64,
        y: f64,
        placed: &[(usize, f64, f64)],
    ) -> bool {
        let p = &w.particles;
        let d = &w.domain;
        let r = p.radius[i];
        let clear = |xj: f64, yj: f64, rj: f64| {
            let dx = d.min_image_dx(xj - x);
            let dy = yj - y;
            dx * dx + dy * dy >= (r + rj) * (r + rj)
        };
        let moved = |j: usize| placed.iter().any(|&(k, _, _)| k == j);
        let grains = (0..p.len())
            .filter(|&j| j != i && !moved(j))
            .all(|j| clear(p.x[j], p.y[j], p.radius[j]));
        let others = placed.iter().all(|&(j, xj, yj)| clear(xj, yj, p.radius[j]));
        let b = &w.boundaries;
        let t = w.time();
        let walls = b.walls.iter().enumerate().all(|(k, wall)| {
            let at = b.position(k, t);
            match wall.segment_vector() {
                Some(s) => {
                    forcechain_core::walls::segment_contact(d, at, s, wall.normal, x, y).2 >= r
                }
                None => (x - at[0]) * wall.normal[0] + (y - at[1]) * wall.normal[1] >= r,
            }
        });
        grains && others && walls
    }

    /// Flushes both files and records their lengths in the state (for the checkpoint).
    pub fn flush(&mut self) -> Result<OutflowState, RunError> {
        self.state.bytes = (self.exits.flush()?, self.avalanches.flush()?);
        Ok(self.state.clone())
    }

    /// The summary for run.json, with `present` grains at the end.
    pub fn record(&self, present: usize) -> OutflowRecord {
        let s = &self.state;
        OutflowRecord {
            grains_start: s.grains_start,
            grains_present: present as u64,
            removed: s.removed,
            exits: s.exits,
            clogs: s.clogs,
            jets: self.spec.jet.map(|_| s.jets),
            last_exit_s: s.last_exit,
            reinsert_height_m: s.reinsert_height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcechain_core::contact::damping::NormalDamping;
    use forcechain_core::{
        deposit, Domain, Floor, Material, MindlinDeresiewicz, Particles, Settings,
    };

    /// Grains put back into the top rows of a lattice 12 d wide between side walls
    /// (a height where about a third of each row is taken): each lands where it overlaps
    /// no grain, none of the others put back, and no wall; the same exits give the same
    /// places (the draws depend on the exit count only).
    #[test]
    fn reinserted_grains_overlap_nothing() {
        let d = 2.5e-3;
        let width = 12.0 * d;
        let m = Material::PAPER_SAND;
        let s = Settings {
            dt: 1e-6,
            skin: 0.1 * d,
            damping: NormalDamping::from_restitution(0.5),
            tangential_damping: 0.0,
            material: m,
            rolling: None,
            cohesion: None,
        };
        let mut grains = deposit::lattice(120, d, width, 0.0, 0.1, 3);
        // thin out the top row: room for some, not for all
        grains.retain(|g| g.y < 11.0 * d || g.x < 0.4 * width);
        let n = grains.len();
        let p = Particles::from_grains(&grains, m.density);
        let dom = Domain {
            width: None,
            floor: Floor::None,
            gravity: 0.0,
            height: None,
            motion: Default::default(),
        };
        let side = |x: f64, nx: f64| forcechain_core::Wall {
            point: [x, 0.0],
            normal: [nx, 0.0],
            end: None,
            material: m,
            motion: forcechain_core::WallMotion::Fixed,
        };
        let w = World::with_walls(
            MindlinDeresiewicz,
            dom,
            s,
            p,
            vec![side(0.0, 1.0), side(width, -1.0)],
        );
        let dir = tempfile::tempdir().unwrap();
        let top = grains.iter().map(|g| g.y).fold(0.0, f64::max);
        let mut o = Outflow {
            spec: OutflowSpec {
                below: -d,
                reinsert: true,
                reinsert_height: None,
                clog_time: 0.2,
                jet: None,
            },
            outlet: None,
            check_interval: 1e-4,
            seed: 7,
            width,
            config: PathBuf::from("test.toml"),
            state: OutflowState {
                reinsert_height: Some(top),
                exits: 5,
                ..OutflowState::default()
            },
            exits: Log::open(dir.path(), "outflow.csv", OUTFLOW_HEADER, None).unwrap(),
            avalanches: Log::open(dir.path(), "avalanches.csv", AVALANCHES_HEADER, None).unwrap(),
        };
        let gone: Vec<usize> = (0..3).collect();
        let places = o.places(&w, &gone).unwrap();
        assert_eq!(places.len(), gone.len());
        let g = &w.particles;
        let at = |i: usize| {
            places
                .iter()
                .find(|pl| pl.0 == i)
                .map_or((g.x[i], g.y[i]), |pl| (pl.1, pl.2))
        };
        for &(i, x, y) in &places {
            assert!(y >= top, "at or above the reinsertion height");
            let r = g.radius[i];
            assert!(x >= r && x <= width - r, "inside the walls: x = {x}");
            for j in (0..n).filter(|&j| j != i) {
                let (xj, yj) = at(j);
                let gap = (xj - x).hypot(yj - y) - r - g.radius[j];
                assert!(
                    gap >= 0.0,
                    "grain {i} put back overlapping grain {j} by {}",
                    -gap
                );
            }
        }
        assert_eq!(
            o.places(&w, &gone).unwrap(),
            places,
            "the same exits, the same places"
        );
    }
}
