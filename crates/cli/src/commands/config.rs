//! `forcechain config default | check CONFIG`.

use forcechain_run::config::{with_sets, RunSpec, DEFAULT_TOML};
use forcechain_run::error::RunError;
use std::path::{Path, PathBuf};

/// Configuration helpers.
#[derive(clap::Subcommand)]
pub enum Args {
    /// Print the commented default configuration (the paper's pile).
    Default {
        /// Set a key, e.g. `--set grains.count=500` (repeatable; comments are kept).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Check a configuration and print it fully resolved, as JSON.
    Check {
        /// The configuration file.
        config: PathBuf,
        /// Set a key before checking, e.g. `--set grains.count=500` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

/// Prints the default configuration, or the checked one resolved.
pub fn main(a: Args) -> Result<(), RunError> {
    match a {
        Args::Default { sets } => {
            let path = Path::new("<default configuration>");
            let text = with_sets(DEFAULT_TOML, &sets, path)?;
            // the edited default must itself be a valid configuration
            RunSpec::from_str(&text, path)?;
            print!("{text}");
        }
        Args::Check { config, sets } => {
            let spec = RunSpec::from_file_with(&config, &sets)?;
            let json = serde_json::to_string_pretty(&spec).unwrap_or_default();
            println!("{json}");
        }
    }
    Ok(())
}
