//! Preparation protocols as phases: what a run does between advances.
//!
//! A [`Runner`] drives a [`World`] through a list of [`Phase`]s. Each phase
//! sets the world's local damping (none, or Cundall's with some γ, see
//! [`LocalDamping`]) and ends when the `static` rule ([`StaticRule`]) has held
//! over its window; the next phase then starts with a fresh tracker. The
//! settling aid of `[settle] local_damping = γ` is two phases — "damped"
//! (γ) then "undamped" — so every statistic is taken on a final state of the
//! undamped laws; without it there is the one phase "undamped", the run of
//! before. With `damping_start = "arrest"` ([`Phase::settle_after_arrest`]) a
//! first undamped phase runs until the pile has arrested ([`PhaseEnd::Arrest`]:
//! its mean kinetic energy per grain, having risen above a threshold, has
//! fallen back below it), so that the collapse itself is never damped. A rain deposit ([`Rain`]) feeds grains in between advances; while
//! grains are still to enter, the stop rule is not applied (its tracker stays
//! reset).
//!
//! The runner owns no grain state: its [`RunnerState`] (phase, tracker, the
//! phases already closed, the rain's counter) is all a checkpoint needs beside
//! the world's, so a resumed run continues with the same bits. The caller
//! (the CLI, or another driver) keeps bars, signals and files, and calls
//! [`Runner::feed`] before each advance and [`Runner::check`] at each check of
//! the stop rule.

use crate::contact::tangential::TangentialLaw;
use crate::deposit::{Rain, RainState};
use crate::integrate::LocalDamping;
use crate::stop::{StaticRule, StaticTracker};
use crate::world::{Diagnostics, World};
use serde::{Deserialize, Serialize};

/// What ends a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseEnd {
    /// The `static` rule has held over its window.
    Static,
    /// The pile has arrested: at a check of the stop rule, the mean kinetic
    /// energy per grain E_k/(N m g d), having been above `kinetic` at an earlier
    /// check of the phase, is below it. A pile released at rest first gains
    /// energy as it falls, so the rise is what tells the collapse from its start.
    /// For a rain deposit the rain itself is the rise: once the last grain has
    /// entered, the first check below `kinetic` is the arrest. A pile that never
    /// rises above `kinetic` is never arrested; if the `static` rule holds first,
    /// the run is static there (its later phases are not run).
    Arrest {
        /// The threshold of E_k/(N m g d).
        kinetic: f64,
    },
}

/// One phase of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Name recorded in the run record ("damped", "undamped").
    pub name: String,
    /// Local damping during the phase, if any.
    pub local_damping: Option<LocalDamping>,
    /// What ends it.
    pub end: PhaseEnd,
}

impl Phase {
    /// The phases of a run with local damping γ (γ = 0: the one undamped phase).
    pub fn settle(gamma: f64) -> Vec<Phase> {
        let undamped = Phase {
            name: "undamped".into(),
            local_damping: None,
            end: PhaseEnd::Static,
        };
        if gamma > 0.0 {
            vec![
                Phase {
                    name: "damped".into(),
                    local_damping: Some(LocalDamping { gamma }),
                    end: PhaseEnd::Static,
                },
                undamped,
            ]
        } else {
            vec![undamped]
        }
    }

    /// The phases of a run damped with γ only after it has arrested at the
    /// threshold `kinetic` of E_k/(N m g d): "undamped" to arrest, "damped" to
    /// static, "undamped" to static (γ = 0: the one undamped phase).
    pub fn settle_after_arrest(gamma: f64, kinetic: f64) -> Vec<Phase> {
        let mut phases = Phase::settle(gamma);
        if gamma > 0.0 {
            phases.insert(
                0,
                Phase {
                    name: "undamped".into(),
                    local_damping: None,
                    end: PhaseEnd::Arrest { kinetic },
                },
            );
        }
        phases
    }
}

/// What a closed (or the current) phase took.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseRecord {
    /// The phase's name.
    pub name: String,
    /// Its local damping γ (0 for none).
    pub local_damping: f64,
    /// Steps taken in the phase.
    pub steps: u64,
    /// Simulated time of the phase (s).
    pub sim_time_s: f64,
    /// Wall time of the phase over all sessions (s).
    pub wall_time_s: f64,
    /// Whether it ended because the static rule held.
    pub static_reached: bool,
    /// Whether it ended because the pile arrested ([`PhaseEnd::Arrest`]).
    #[serde(default)]
    pub arrest_reached: bool,
}

/// Everything of a runner that a checkpoint must hold.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunnerState {
    /// Index of the current phase.
    pub phase: usize,
    /// The stop rule's tracker in the current phase.
    pub tracker: StaticTracker,
    /// Step at which the current phase started.
    pub phase_start_step: u64,
    /// Wall time (over all sessions) at which the current phase started (s).
    pub phase_start_wall_s: f64,
    /// The phases closed so far.
    pub closed: Vec<PhaseRecord>,
    /// The rain's progress, for a rain deposit.
    pub rain: Option<RainState>,
    /// In a phase that ends at arrest: whether the kinetic energy has risen
    /// above the threshold at a check of the phase.
    pub risen: bool,
}

/// What a check of the stop rule decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Keep going in the same phase.
    Continue,
    /// The phase ended; the next one has started (its index).
    NextPhase(usize),
    /// The last phase ended: the run is static.
    Static,
}

/// Drives a world through its phases.
#[derive(Clone, Debug)]
pub struct Runner {
    /// The phases, in order (at least one).
    pub phases: Vec<Phase>,
    /// The stop rule that ends each phase.
    pub rule: StaticRule,
    /// The rain, for a rain deposit.
    pub rain: Option<Rain>,
    /// The state (checkpointed).
    pub state: RunnerState,
}

impl Runner {
    /// A runner at the start of its first phase.
    pub fn new(phases: Vec<Phase>, rule: StaticRule, rain: Option<Rain>) -> Self {
        assert!(!phases.is_empty(), "a run has at least one phase");
        let state = RunnerState {
            rain: rain.map(|_| RainState::default()),
            ..RunnerState::default()
        };
        Runner {
            phases,
            rule,
            rain,
            state,
        }
    }

    /// The current phase.
    pub fn phase(&self) -> &Phase {
        &self.phases[self.state.phase.min(self.phases.len() - 1)]
    }

    /// Sets the world up for the current phase (call after building or restoring it).
    pub fn enter<L: TangentialLaw>(&self, world: &mut World<L>) {
        world.local_damping = self.phase().local_damping;
    }

    /// Whether every grain of the deposit is in (always, without rain).
    pub fn all_entered(&self) -> bool {
        match (&self.rain, &self.state.rain) {
            (Some(r), Some(s)) => r.complete(s),
            _ => true,
        }
    }

    /// Before an advance: inserts the rain's grains that are due. Returns how
    /// many entered.
    pub fn feed<L: TangentialLaw>(&mut self, world: &mut World<L>) -> usize {
        let (Some(rain), Some(s)) = (&self.rain, &mut self.state.rain) else {
            return 0;
        };
        let grains = rain.enter(s, &world.particles, world.time());
        world.insert(&grains);
        if rain.complete(s) && s.complete_step.is_none() {
            s.complete_step = Some(world.step);
        }
        grains.len()
    }

    /// At a check of the stop rule, with the diagnostics `d` of the current state
    /// and the wall time so far `wall_s`: ends the phase when the rule has held for
    /// its window (once every grain has entered) and starts the next one.
    pub fn check<L: TangentialLaw>(
        &mut self,
        world: &mut World<L>,
        d: &Diagnostics,
        wall_s: f64,
    ) -> Verdict {
        if !self.all_entered() {
            self.state.tracker = StaticTracker::default();
            return Verdict::Continue;
        }
        let is_static = self.state.tracker.record(&self.rule, d, world.time());
        if let PhaseEnd::Arrest { kinetic } = self.phase().end {
            if self.rain.is_some() {
                // the rain was the rise: every grain has entered
                self.state.risen = true;
            }
            if d.kinetic_per_grain_mgd >= kinetic {
                self.state.risen = true;
            } else if self.state.risen {
                let rec = PhaseRecord {
                    arrest_reached: true,
                    ..self.current_record(world, wall_s, false)
                };
                self.state.closed.push(rec);
                return self.next_phase(world, wall_s);
            }
            if is_static {
                // never arrested (never rose): static without any damping
                self.close_phase(world, wall_s, true);
                return Verdict::Static;
            }
            return Verdict::Continue;
        }
        if !is_static {
            return Verdict::Continue;
        }
        self.close_phase(world, wall_s, true);
        self.next_phase(world, wall_s)
    }

    /// Starts the phase after the current one (or ends the run after the last).
    fn next_phase<L: TangentialLaw>(&mut self, world: &mut World<L>, wall_s: f64) -> Verdict {
        if self.state.phase + 1 >= self.phases.len() {
            return Verdict::Static;
        }
        self.state.phase += 1;
        self.state.risen = false;
        self.state.tracker = StaticTracker::default();
        self.state.phase_start_step = world.step;
        self.state.phase_start_wall_s = wall_s;
        self.enter(world);
        Verdict::NextPhase(self.state.phase)
    }

    /// Appends the current phase's record (at the end of a phase or of the run).
    pub fn close_phase<L: TangentialLaw>(
        &mut self,
        world: &World<L>,
        wall_s: f64,
        static_reached: bool,
    ) {
        let rec = self.current_record(world, wall_s, static_reached);
        self.state.closed.push(rec);
    }

    /// The record of the current phase so far.
    pub fn current_record<L: TangentialLaw>(
        &self,
        world: &World<L>,
        wall_s: f64,
        static_reached: bool,
    ) -> PhaseRecord {
        let p = self.phase();
        let steps = world.step - self.state.phase_start_step;
        PhaseRecord {
            name: p.name.clone(),
            local_damping: p.local_damping.map_or(0.0, |c| c.gamma),
            steps,
            sim_time_s: steps as f64 * world.settings.dt,
            wall_time_s: wall_s - self.state.phase_start_wall_s,
            static_reached,
            arrest_reached: false,
        }
    }

    /// The records of every phase: the closed ones, then the current one if the
    /// run stopped inside it.
    pub fn records<L: TangentialLaw>(&self, world: &World<L>, wall_s: f64) -> Vec<PhaseRecord> {
        let mut out = self.state.closed.clone();
        if out.len() < self.phases.len() && out.len() == self.state.phase {
            out.push(self.current_record(world, wall_s, false));
        }
        out
    }
}
