//! `forcechain config default | check CONFIG`.

use forcechain_run::config::{RunSpec, DEFAULT_TOML};
use forcechain_run::error::RunError;
use std::path::PathBuf;

/// Configuration helpers.
#[derive(clap::Subcommand)]
pub enum Args {
    /// Print the commented default configuration (the paper's pile).
    Default,
    /// Check a configuration and print it fully resolved, as JSON.
    Check {
        /// The configuration file.
        config: PathBuf,
    },
}

/// Prints the default configuration, or the checked one resolved.
pub fn main(a: Args) -> Result<(), RunError> {
    match a {
        Args::Default => print!("{DEFAULT_TOML}"),
        Args::Check { config } => {
            let spec = RunSpec::from_file(&config)?;
            let json = serde_json::to_string_pretty(&spec).unwrap_or_default();
            println!("{json}");
        }
    }
    Ok(())
}
