//! Preparation protocols (issue 14): Cundall local damping against its closed
//! form, the damped-then-undamped settling of a pile, the rain and gas deposits.

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::deposit::{self, Rain, RainState};
use forcechain_core::protocol::{Phase, PhaseEnd, Runner, Verdict};
use forcechain_core::stop::StaticRule;
use forcechain_core::{
    Diagnostics, Domain, Floor, GrainInit, LocalDamping, Material, MindlinDeresiewicz, Particles,
    Settings, World,
};
use proptest::prelude::*;

const D: f64 = 2.5e-3;
const G: f64 = 9.8;

fn material(mu: f64) -> Material {
    Material {
        friction: mu,
        ..Material::PAPER_SAND
    }
}

fn settings(m: Material) -> Settings {
    Settings {
        dt: 0.2 * forcechain_core::timestep::rayleigh_time(0.5 * D, &m),
        skin: 0.1 * D,
        damping: NormalDamping::from_restitution(0.5),
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: None,
    }
}

fn world(grains: &[GrainInit], width: Option<f64>, floor: Floor) -> World<MindlinDeresiewicz> {
    let m = material(0.5);
    World::new(
        MindlinDeresiewicz,
        Domain {
            width,
            floor,
            gravity: G,
            height: None,
            motion: Default::default(),
        },
        settings(m),
        Particles::from_grains(grains, m.density),
    )
}

fn grain(x: f64, y: f64, vy: f64, omega: f64) -> GrainInit {
    GrainInit {
        x,
        y,
        vx: 0.0,
        vy,
        omega,
        radius: 0.5 * D,
        fixed: false,
    }
}

/// A lone grain under gravity with local damping γ: the first half kick uses the
/// undamped initial force (−m g), every later one the damped net force. Falling
/// (v < 0) the net force −m g is reduced to −(1 − γ) m g, so after n steps
/// v_n = −½Δt g − (n − ½) Δt (1 − γ) g; rising (v > 0) it grows to −(1 + γ) m g,
/// v_n = v₀ − ½Δt g − (n − ½) Δt (1 + γ) g. A spin without torque is untouched
/// (|τ| = 0). Tolerance 1e-12 relative (round-off of n additions).
#[test]
fn local_damping_of_a_free_grain_matches_the_closed_form() {
    let gamma = 0.3;
    for (v0, factor) in [(0.0, 1.0 - gamma), (1.0, 1.0 + gamma)] {
        let mut w = world(&[grain(0.0, 1.0, v0, 7.0)], None, Floor::None);
        w.local_damping = Some(LocalDamping { gamma });
        let dt = w.settings.dt;
        for n in 1..=50u64 {
            w.step();
            let want = v0 - 0.5 * dt * G - (n as f64 - 0.5) * dt * factor * G;
            let got = w.particles.vy[0];
            assert!(
                ((got - want) / want).abs() < 1e-12,
                "v0 = {v0}, step {n}: v = {got}, closed form {want}"
            );
        }
        assert!(w.particles.vy[0] * v0 >= 0.0, "still moving the same way");
        assert_eq!(w.particles.omega[0], 7.0);
        // the diagnostics see the undamped force: a free grain's net force is m g
        let d = w.diagnostics();
        assert!(d.unbalanced_force_ratio.is_infinite() || d.contacts == 0);
    }
}

/// A grain resting on the floor is in equilibrium with or without local damping:
/// damping a balanced force changes nothing that matters (|F_net| ≈ 0).
#[test]
fn local_damping_leaves_a_resting_grain_at_rest() {
    let m = material(0.5);
    let mut w = world(&[grain(0.0, 0.5 * D, 0.0, 0.0)], None, Floor::Flat(m));
    w.local_damping = Some(LocalDamping { gamma: 0.7 });
    w.advance(20_000);
    let d = w.diagnostics();
    assert!(
        d.kinetic_per_grain_mgd < 1e-12,
        "KE {:e}",
        d.kinetic_per_grain_mgd
    );
    let mg = w.particles.mass[0] * G;
    assert!(
        (w.particles.fy[0] - mg).abs() < 1e-9 * mg,
        "floor carries m g"
    );
}

/// Drives a world with a runner: feed at each check, advance to the next check,
/// apply the rule. Returns the verdicts' phase changes and the final verdict.
fn drive(
    w: &mut World<MindlinDeresiewicz>,
    r: &mut Runner,
    max_steps: u64,
    mut on_feed: impl FnMut(&World<MindlinDeresiewicz>, usize),
) -> (Vec<u64>, Verdict) {
    const CHECK: u64 = 100;
    r.enter(w);
    let mut changes = Vec::new();
    let mut wall = 0.0;
    while w.step < max_steps {
        let before = w.particles.len();
        let n = r.feed(w);
        on_feed(w, before);
        assert_eq!(w.particles.len(), before + n);
        w.advance(CHECK);
        wall += 1.0;
        let d = w.diagnostics();
        match r.check(w, &d, wall) {
            Verdict::Static => return (changes, Verdict::Static),
            Verdict::NextPhase(_) => changes.push(w.step),
            Verdict::Continue => {}
        }
    }
    (changes, Verdict::Continue)
}

/// Per grain with two or more contacts, |ΣF + m g| / (m g), computed from the
/// contact rows (not from the engine's sums): the largest, and how many grains.
fn worst_imbalance(w: &World<MindlinDeresiewicz>) -> (f64, usize) {
    let p = &w.particles;
    let n = p.len();
    let mut f = vec![(0.0, 0.0); n];
    let mut count = vec![0; n];
    for c in w.contact_rows() {
        let (fx, fy) = (c.fn_ * c.nx - c.ft * c.ny, c.fn_ * c.ny + c.ft * c.nx);
        f[c.i].0 -= fx;
        f[c.i].1 -= fy;
        count[c.i] += 1;
        if c.j >= 0 {
            f[c.j as usize].0 += fx;
            f[c.j as usize].1 += fy;
            count[c.j as usize] += 1;
        }
    }
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for k in (0..n).filter(|&k| p.is_mobile(k) && count[k] >= 2) {
        let mg = p.mass[k] * G;
        worst = worst.max(f[k].0.hypot(f[k].1 - mg) / mg);
        checked += 1;
    }
    (worst, checked)
}

fn rule() -> StaticRule {
    StaticRule {
        kinetic: 1e-7,
        unbalanced: 1e-3,
        max_imbalance: Some(1e-3),
        window: 0.05,
    }
}

/// A 240-grain lattice pile with γ = 0.5: the damped phase reaches static, the
/// undamped phase that follows reaches static again, and in the final state every
/// grain with two or more contacts balances to 1e-3 m g, summed from the
/// contact rows.
#[test]
fn damped_then_undamped_pile_reaches_static_in_both_phases_and_balances() {
    let width = 12.0 * D;
    let g = deposit::lattice(240, D, width, 0.0, 0.1, 5);
    let m = material(0.5);
    let mut w = world(&g, Some(width), Floor::Flat(m));
    let mut r = Runner::new(Phase::settle(0.5), rule(), None);
    let (changes, verdict) = drive(&mut w, &mut r, 400_000, |_, _| {});
    assert_eq!(verdict, Verdict::Static, "static within the step limit");
    assert_eq!(changes.len(), 1, "one change of phase");
    assert!(w.local_damping.is_none(), "the last phase is undamped");
    let recs = r.records(&w, 0.0);
    assert_eq!(recs.len(), 2);
    assert_eq!(
        (recs[0].name.as_str(), recs[1].name.as_str()),
        ("damped", "undamped")
    );
    assert!(recs.iter().all(|p| p.static_reached && p.steps > 0));
    assert_eq!(recs[0].steps + recs[1].steps, w.step);
    assert_eq!(recs[0].local_damping, 0.5);
    let (worst, checked) = worst_imbalance(&w);
    assert!(
        checked > 200,
        "only {checked} grains with two or more contacts"
    );
    assert!(worst < 1e-3, "worst |ΣF + mg| = {worst:e} m g");
}

/// A rain of `count` grains over a flat floor, 20 grains per second per d of width, from 1 d
/// above the local top, at rest.
fn rain_of(count: usize, width: f64, seed: u64) -> Rain {
    Rain {
        count,
        diameter: D,
        width,
        drop_height: 1.0,
        entry_speed: 0.0,
        rate: 20.0 / D,
        floor_top: 0.0,
        seed,
        source: None,
        sizes: forcechain_core::deposit::Sizes::Mono,
    }
}

/// Diagnostics with only the kinetic energy set (and a balance that never passes
/// the static rule unless `quiet`).
fn ke(kinetic: f64, quiet: bool) -> Diagnostics {
    Diagnostics {
        kinetic_per_grain_mgd: kinetic,
        unbalanced_force_ratio: if quiet { 0.0 } else { 1.0 },
        ..Diagnostics::default()
    }
}

/// The arrest rule on a given sequence of checks: the first undamped phase ends at the
/// first check below the threshold after one at or above it (not at the low checks of
/// the fall before it); the damped phase then runs with γ; a pile that never rises is
/// never damped and ends static in its first phase.
#[test]
fn arrest_ends_the_first_phase_after_the_rise_only() {
    let g = deposit::lattice(4, D, 4.0 * D, 0.0, 0.1, 1);
    let mut w = world(&g, Some(4.0 * D), Floor::Flat(material(0.5)));
    let mut r = Runner::new(Phase::settle_after_arrest(0.3, 1e-3), rule(), None);
    assert_eq!(r.phases.len(), 3);
    assert_eq!(r.phases[0].end, PhaseEnd::Arrest { kinetic: 1e-3 });
    r.enter(&mut w);
    assert!(w.local_damping.is_none(), "no damping before the arrest");
    // released at rest: low, rising through, above, then below the threshold
    for (k, e) in [0.0, 1e-4, 9e-4, 1e-3, 5e-2, 2e-3].into_iter().enumerate() {
        w.advance(1);
        assert_eq!(
            r.check(&mut w, &ke(e, false), k as f64),
            Verdict::Continue,
            "check {k}"
        );
        assert!(w.local_damping.is_none());
    }
    assert!(r.state.risen);
    w.advance(1);
    assert_eq!(
        r.check(&mut w, &ke(9.9e-4, false), 6.0),
        Verdict::NextPhase(1)
    );
    assert_eq!(w.local_damping, Some(LocalDamping { gamma: 0.3 }));
    let rec = &r.state.closed[0];
    assert!(rec.arrest_reached && !rec.static_reached);
    assert_eq!((rec.name.as_str(), rec.steps), ("undamped", 7));
    assert!(!r.state.risen, "the next phase starts afresh");

    // never above the threshold: undamped until static, then the run ends
    let mut r = Runner::new(Phase::settle_after_arrest(0.3, 1.0), rule(), None);
    r.enter(&mut w);
    let t0 = w.time();
    let mut t = t0;
    let mut verdict = Verdict::Continue;
    while verdict == Verdict::Continue {
        assert!(t - t0 < 1.0, "never static");
        w.advance(1);
        t = w.time();
        verdict = r.check(&mut w, &ke(1e-9, true), 0.0);
        assert!(w.local_damping.is_none());
    }
    assert_eq!(verdict, Verdict::Static);
    assert_eq!(r.state.closed.len(), 1);
    assert!(r.state.closed[0].static_reached && !r.state.closed[0].arrest_reached);
    assert_eq!(r.records(&w, 0.0).len(), 1, "the damped phases never ran");

    // rain: arrest is looked for only once every grain has entered, and the rain was the
    // rise, so the first check below the threshold after that is the arrest
    let width = 8.0 * D;
    let mut w = world(&[], Some(width), Floor::Flat(material(0.5)));
    let rain = rain_of(3, width, 2);
    let mut r = Runner::new(Phase::settle_after_arrest(0.3, 1e-3), rule(), Some(rain));
    r.enter(&mut w);
    let mut checks = 0;
    loop {
        r.feed(&mut w);
        if r.all_entered() {
            break;
        }
        w.advance(100);
        assert_eq!(r.check(&mut w, &ke(1e-9, true), 0.0), Verdict::Continue);
        checks += 1;
        assert!(checks < 10_000, "the rain never ended");
    }
    assert!(checks > 1, "the grains entered over several checks");
    w.advance(1);
    assert_eq!(
        r.check(&mut w, &ke(9e-4, false), 0.0),
        Verdict::NextPhase(1)
    );
    assert!(r.state.closed[0].arrest_reached);
}

/// A 240-grain lattice pile damped only after its arrest at 10⁻³ m g d: three phases
/// (undamped to arrest, damped to static, undamped to static), no damping before the
/// arrest, the arrest at the first check below the threshold after the peak, and a
/// final undamped state that balances to 1e-3 m g.
#[test]
fn pile_damped_after_its_arrest_settles_in_three_phases() {
    let width = 12.0 * D;
    let g = deposit::lattice(240, D, width, 0.0, 0.1, 5);
    let mut w = world(&g, Some(width), Floor::Flat(material(0.5)));
    let mut r = Runner::new(Phase::settle_after_arrest(0.5, 1e-3), rule(), None);
    r.enter(&mut w);
    let (mut peak, mut arrest_ke, mut changes) = (0.0f64, None, vec![]);
    let mut verdict = Verdict::Continue;
    while verdict != Verdict::Static {
        assert!(w.step < 600_000, "not static within the step limit");
        w.advance(100);
        let d = w.diagnostics();
        let before = r.state.phase;
        // the arrest: the first check below the threshold after one at or above it
        let expect_arrest = before == 0 && peak >= 1e-3 && d.kinetic_per_grain_mgd < 1e-3;
        if before == 0 {
            assert!(w.local_damping.is_none(), "damped before the arrest");
            peak = peak.max(d.kinetic_per_grain_mgd);
        }
        verdict = r.check(&mut w, &d, 0.0);
        assert_eq!(
            verdict == Verdict::NextPhase(1),
            expect_arrest,
            "step {}: E_k = {:e} m g d after a peak of {peak:e}",
            w.step,
            d.kinetic_per_grain_mgd
        );
        if let Verdict::NextPhase(_) = verdict {
            changes.push(w.step);
            if before == 0 {
                arrest_ke = Some(d.kinetic_per_grain_mgd);
            }
        }
    }
    assert!(peak >= 1e-3, "the fall reached {peak:e} m g d");
    assert!(arrest_ke.unwrap() < 1e-3);
    let recs = r.records(&w, 0.0);
    let names: Vec<&str> = recs.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["undamped", "damped", "undamped"]);
    assert!(recs[0].arrest_reached && !recs[0].static_reached);
    assert!(recs[1].static_reached && recs[2].static_reached);
    assert_eq!((recs[1].local_damping, recs[2].local_damping), (0.5, 0.0));
    assert_eq!(recs.iter().map(|p| p.steps).sum::<u64>(), w.step);
    assert_eq!(changes.len(), 2);
    assert!(w.local_damping.is_none(), "the last phase is undamped");
    let (worst, checked) = worst_imbalance(&w);
    assert!(
        checked > 200,
        "only {checked} grains with two or more contacts"
    );
    assert!(worst < 1e-3, "worst |ΣF + mg| = {worst:e} m g");
}

/// Overlap of two grains, periodic in x.
fn overlapping(width: f64, a: (f64, f64, f64), b: (f64, f64, f64)) -> bool {
    let mut dx = (a.0 - b.0).abs() % width;
    dx = dx.min(width - dx);
    let s = a.2 + b.2;
    dx * dx + (a.1 - b.1).powi(2) < s * s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// A rain of N grains onto a flat or rough floor: exactly N grains enter,
    /// each at rest in x and spin, at −entry_speed, and none overlaps any grain
    /// present (in flight or in the pile) when it enters.
    #[test]
    fn rain_inserts_exactly_n_grains_none_overlapping(
        n in 20usize..60,
        seed in 0u64..1000,
        drop_height in 0.0f64..3.0,
        entry_speed in 0.0f64..0.3,
        rough in any::<bool>(),
        rate_per_d in 5.0f64..60.0,
    ) {
        let width = 8.0 * D;
        let m = material(0.5);
        let (floor_grains, floor, top) = if rough {
            (deposit::rough_floor(D, width), Floor::Rough, D)
        } else {
            (Vec::new(), Floor::Flat(m), 0.0)
        };
        let fixed = floor_grains.len();
        let mut w = world(&floor_grains, Some(width), floor);
        let rain = Rain {
            count: n,
            diameter: D,
            width,
            drop_height,
            entry_speed,
            rate: rate_per_d / D,
            floor_top: top,
            seed,
            source: None,
            sizes: forcechain_core::deposit::Sizes::Mono,
        };
        let mut r = Runner::new(Phase::settle(0.0), rule(), Some(rain));
        let mut bad = Vec::new();
        let (_, verdict) = drive(&mut w, &mut r, 400_000, |w, before| {
            let p = &w.particles;
            for k in before..p.len() {
                if p.vx[k] != 0.0 || p.omega[k] != 0.0 || p.vy[k] != -entry_speed {
                    bad.push(format!("grain {k} entered moving wrongly"));
                }
                for q in 0..k {
                    if overlapping(width, (p.x[k], p.y[k], p.radius[k]), (p.x[q], p.y[q], p.radius[q])) {
                        bad.push(format!("grain {k} overlaps {q} on entry"));
                    }
                }
                if p.y[k] - p.radius[k] < top + drop_height * D - 1e-12 {
                    bad.push(format!("grain {k} entered below the drop height"));
                }
            }
        });
        prop_assert!(bad.is_empty(), "{:?}", bad);
        prop_assert_eq!(w.particles.len(), fixed + n);
        prop_assert!(r.all_entered());
        prop_assert_eq!(r.state.rain.unwrap().inserted, n);
        if verdict == Verdict::Static {
            // the stop rule applied only once the last grain was in
            let done = r.state.rain.unwrap().complete_step.unwrap();
            prop_assert!(w.step >= done + (0.05 / w.settings.dt) as u64);
        } else {
            // Not static within the cap: on a *flat* periodic floor, without rolling
            // resistance, grains can roll for ever. Two such motions are known:
            // the whole pile of a few layers as one body (the bottom grains
            // rolling, the rest carried along: n = 20, seed 335, drop height
            // 0.56 d, entry speed 0.089 m/s, 52.5 grains/(s d), every grain at
            // 1.927e-3 m/s after 400 000 steps), and a single grain rolling on
            // the floor in a gap of the bottom layer, touching nothing else
            // (n = 28, seed 749: one grain at 7.8e-4 m/s with v_x + ω R at 1.1e-3
            // of it, the others below 2e-13 m/s). Anything else that never settles is a
            // failure.
            prop_assert!(!rough, "a pile on the rough floor did not settle");
            let p = &w.particles;
            let mean = p.vx.iter().sum::<f64>() / p.len() as f64;
            prop_assert!(mean.abs() > 0.0);
            let one_body = (0..p.len()).all(|k| {
                (p.vx[k] - mean).abs() < 1e-3 * mean.abs() && p.vy[k].abs() < 1e-3 * mean.abs()
            });
            if !one_body {
                for (k, &count) in w.contact_counts().iter().enumerate() {
                    let speed = p.vx[k].hypot(p.vy[k]);
                    if speed < 1e-9 {
                        continue;
                    }
                    let r = p.radius[k];
                    let rolling_on_floor = count == 1
                        && (p.y[k] - r).abs() < 1e-3 * r
                        && p.vy[k].abs() < 1e-6 * speed
                        // its contact point slower than 1 % of it (the tangential
                        // spring lets it rock a little: 1.1e-3 in the seed-749 case)
                        && (p.vx[k] + p.omega[k] * r).abs() < 1e-2 * speed;
                    prop_assert!(
                        rolling_on_floor,
                        "grain {} moves at ({:e}, {:e}) with {} contacts, y − R = {:e}, \
                         v_x + ωR = {:e}: neither the pile as one body nor a grain rolling \
                         on the floor alone",
                        k, p.vx[k], p.vy[k], count, p.y[k] - r, p.vx[k] + p.omega[k] * r
                    );
                }
            }
        }
    }

    /// The gas deposit: N grains, none overlapping (periodic x), inside the
    /// box, at rest, at the requested area fraction of the box they fill.
    #[test]
    fn gas_deposit_places_n_grains_without_overlap(
        n in 50usize..400,
        fraction in 0.05f64..0.45,
        seed in 0u64..1000,
    ) {
        let width = 10.0 * D;
        let g = deposit::gas(n, D, width, 0.0, fraction, seed).expect("room below jamming");
        prop_assert_eq!(g.len(), n);
        let height = n as f64 * std::f64::consts::PI * D * D / 4.0 / (fraction * width);
        for (k, a) in g.iter().enumerate() {
            prop_assert!(a.x >= 0.0 && a.x < width);
            prop_assert!(a.y >= 0.5 * D && a.y <= height - 0.5 * D + 1e-15);
            prop_assert!(a.vx == 0.0 && a.vy == 0.0 && a.omega == 0.0);
            for b in &g[..k] {
                prop_assert!(!overlapping(width, (a.x, a.y, a.radius), (b.x, b.y, b.radius)));
            }
        }
    }
}

/// A rain's state is its counter: entering the same grains from a state saved
/// half-way gives the same grains (what a checkpoint relies on).
#[test]
fn rain_from_a_saved_state_enters_the_same_grains() {
    let width = 8.0 * D;
    let rain = rain_of(30, width, 4);
    let p = Particles::default();
    let mut s = RainState::default();
    let first = rain.enter(&mut s, &p, 0.05);
    assert!(!first.is_empty() && first.len() < 30);
    let saved = s;
    let a = rain.enter(&mut s, &p, 10.0);
    let mut t = saved;
    let b = rain.enter(&mut t, &p, 10.0);
    assert_eq!(a, b);
    assert_eq!(s, t);
}

/// A rain from a source (a heap): a narrow source over a box whose x is not periodic.
/// Every grain enters within [x_c − w_s/2, x_c + w_s/2], at the rate × w_s, none
/// overlapping another; the heap grows there, its grains spreading beyond the source
/// only by rolling down its flanks, never by wrapping around the box.
#[test]
fn a_rain_from_a_source_enters_within_it_and_builds_a_heap() {
    let width = 60.0 * D;
    let (c, ws) = (0.5 * width, 2.0 * D);
    let rain = Rain {
        source: Some([c, ws]),
        rate: 400.0 / ws,
        ..rain_of(150, width, 7)
    };
    assert!((rain.entry_time(10) - 10.0 / 400.0).abs() < 1e-15);
    // rolling resistance keeps the grains from rolling away over the flat floor
    let m = Material {
        rolling_friction: 0.2,
        ..material(0.5)
    };
    let s = Settings {
        rolling: Some(forcechain_core::contact::rolling::Rolling::Epsd { damping_ratio: 0.3 }),
        ..settings(m)
    };
    let dom = Domain {
        width: None,
        floor: Floor::Flat(m),
        gravity: G,
        height: None,
        motion: Default::default(),
    };
    let mut w = World::new(MindlinDeresiewicz, dom, s, Particles::default());
    let mut r = Runner::new(Phase::settle(0.0), rule(), Some(rain));
    let (_, _) = drive(&mut w, &mut r, 200_000, |w, before| {
        let p = &w.particles;
        for k in before..p.len() {
            assert!(
                (p.x[k] - c).abs() <= 0.5 * ws,
                "grain {k} entered at x = {} outside the source",
                p.x[k]
            );
            for q in 0..k {
                assert!(!overlapping(
                    width,
                    (p.x[k], p.y[k], p.radius[k]),
                    (p.x[q], p.y[q], p.radius[q])
                ));
            }
        }
    });
    let p = &w.particles;
    assert_eq!(p.len(), 150, "every grain entered");
    let spread = p.x.iter().map(|x| (x - c).abs()).fold(0.0, f64::max);
    let top = p.y.iter().fold(0.0_f64, |a, &y| a.max(y));
    println!(
        "heap of 150: half-width {:.1} d, top {:.1} d",
        spread / D,
        top / D
    );
    assert!(
        spread > ws && spread < 0.5 * width,
        "half-width {} d",
        spread / D
    );
    assert!(top > 3.0 * D, "a heap, not a layer: top {} d", top / D);
}

/// A rain of two sizes: grain k enters with the k-th diameter of the distribution (their
/// order the seed's), none overlapping another.
#[test]
fn a_bidisperse_rain_enters_each_grain_with_its_size() {
    let width = 20.0 * D;
    let sizes = forcechain_core::deposit::Sizes::Bidisperse {
        size_ratio: 1.4,
        large_fraction: 0.5,
    };
    let rain = Rain {
        sizes,
        ..rain_of(80, width, 3)
    };
    let mut w = world(&[], Some(width), Floor::Flat(material(0.5)));
    let mut r = Runner::new(Phase::settle(0.0), rule(), Some(rain));
    drive(&mut w, &mut r, 60_000, |w, before| {
        let p = &w.particles;
        for k in before..p.len() {
            for q in 0..k {
                assert!(!overlapping(
                    width,
                    (p.x[k], p.y[k], p.radius[k]),
                    (p.x[q], p.y[q], p.radius[q])
                ));
            }
        }
    });
    let want: Vec<f64> = sizes.diameters(80, D, 3).iter().map(|d| 0.5 * d).collect();
    assert_eq!(w.particles.len(), 80, "every grain entered");
    assert_eq!(w.particles.radius, want);
    assert_eq!(want.iter().filter(|&&r| r > 0.5 * D).count(), 40);
}
