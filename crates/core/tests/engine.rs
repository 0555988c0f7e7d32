//! The engine's integration tests, one test binary (one link instead of one per file).
//! Each file below is a module; `cargo test --release -p forcechain-core --test engine FILE::` runs one.

#[path = "cell.rs"]
mod cell;
#[path = "cohesion.rs"]
mod cohesion;
mod common;
#[path = "engine_conservation.rs"]
mod engine_conservation;
#[path = "exact_law_threads.rs"]
mod exact_law_threads;
#[path = "hertz_impact.rs"]
mod hertz_impact;
#[path = "law_properties.rs"]
mod law_properties;
#[path = "md_deviation.rs"]
mod md_deviation;
#[path = "mdr_oracle.rs"]
mod mdr_oracle;
#[path = "mindlin_deresiewicz.rs"]
mod mindlin_deresiewicz;
#[path = "protocols.rs"]
mod protocols;
#[path = "registry_documented.rs"]
mod registry_documented;
#[path = "rolling.rs"]
mod rolling;
#[path = "segments.rs"]
mod segments;
#[path = "size_distributions.rs"]
mod size_distributions;
#[path = "walls.rs"]
mod walls;
