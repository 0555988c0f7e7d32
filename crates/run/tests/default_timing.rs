//! The default configuration resolves its fastest expected collision well enough not
//! to warn about itself (`MIN_STEPS_PER_COLLISION`, justified by the restitution error
//! measured in forcechain-core `tests/hertz_impact.rs`).

use forcechain_run::config::{RunSpec, DEFAULT_TOML};
use forcechain_run::run::{build, timing, MIN_STEPS_PER_COLLISION};
use std::path::Path;

#[test]
fn the_default_pile_does_not_warn_about_its_time_step() {
    let spec = RunSpec::from_str(DEFAULT_TOML, Path::new("default.toml")).unwrap();
    let (_, _, particles) = build(&spec);
    let t = timing(&spec, &particles);
    // 11.8 steps for the 12000-grain lattice pile at step_fraction 0.2 (to 0.1 step)
    assert!(
        (t.steps_per_collision - 11.8).abs() < 0.1,
        "{} steps per collision",
        t.steps_per_collision
    );
    assert!(t.steps_per_collision >= MIN_STEPS_PER_COLLISION);
    // a step twice as long resolves it by half as many steps, and would warn
    let mut coarse = spec.clone();
    coarse.time.step_fraction = 0.4;
    let tc = timing(&coarse, &particles);
    assert!(tc.steps_per_collision < MIN_STEPS_PER_COLLISION);
}
