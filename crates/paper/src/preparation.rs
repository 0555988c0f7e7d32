//! How a sweep's piles are prepared: the deposition protocol's keys and the floor,
//! as `forcechain paper` flags, written into each pile's configuration and
//! described in the report.
//!
//! Every key is optional and left at the configuration's default when absent, so
//! the default sweep's configuration (and so its reuse of finished piles) does not
//! change. The keys are checked by the configuration itself (`[deposit]`,
//! `[settle]`, `[domain] floor`, `[floor] roughness`): a bad value exits 2 naming
//! the key. The keys are written into the configuration as a structured edit of
//! its TOML document (`toml_edit`, which keeps every comment and the layout of
//! the keys it leaves alone), never by replacing substrings.

use forcechain_run::config::edit::Edit;
use forcechain_run::config::SettleSpec;
use serde::Serialize;

/// The protocol keys of a sweep beyond `--protocol` and `--local-damping`.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct ProtocolKeys {
    /// `[domain] floor`: "flat" (default), "rough" (a row of fixed grains) or "none".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<String>,
    /// `[floor] roughness`: the rough floor's fixed grains' diameter, in d.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roughness: Option<f64>,
    /// `[deposit] drop_height` (rain), in d above the local top of the pile.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drop_height: Option<f64>,
    /// `[deposit] entry_speed` (rain), m/s downwards.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub entry_speed: Option<f64>,
    /// `[deposit] rate` (rain), grains per second per metre of width.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rain_rate: Option<f64>,
    /// `[deposit] gas_fraction` (gas), the initial area fraction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_fraction: Option<f64>,
    /// `[settle] damping_start`: "release" or "arrest".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_start: Option<String>,
    /// `[settle] arrest_kinetic`, in m g d.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arrest_kinetic: Option<f64>,
}

/// The configuration text `text` (a TOML document: the paper's pile, from the
/// default configuration) with the sweep's preparation: the floor and its
/// roughness, `[deposit]` and `[settle]` set where they differ from what the text
/// says (a key already at the value keeps its line and comment; see
/// [`Edit`]). `local_damping` 0 removes `[settle]` (the undamped run, recorded as
/// before the table existed). Fails only on text that is not TOML.
pub fn apply(
    text: &str,
    protocol: &str,
    local_damping: f64,
    keys: &ProtocolKeys,
) -> Result<String, toml_edit::TomlError> {
    let mut e = Edit::parse(text)?;
    if let Some(floor) = &keys.floor {
        e.set("domain", "floor", floor.as_str());
    }
    if let Some(r) = keys.roughness {
        e.set("floor", "roughness", r);
    }
    let deposit = [
        ("drop_height", keys.drop_height),
        ("entry_speed", keys.entry_speed),
        ("rate", keys.rain_rate),
        ("gas_fraction", keys.gas_fraction),
    ];
    let listed = e.get_str("deposit", "protocol").unwrap_or("lattice");
    if protocol != listed || deposit.iter().any(|(_, v)| v.is_some()) {
        e.set("deposit", "protocol", protocol);
        for (k, v) in deposit {
            if let Some(v) = v {
                e.set("deposit", k, v);
            }
        }
    }
    if local_damping == 0.0 {
        e.remove_table("settle");
        return Ok(e.text());
    }
    e.set("settle", "local_damping", local_damping);
    match keys.damping_start.as_deref() {
        Some("release") => {
            e.remove("settle", "damping_start")
                .remove("settle", "arrest_kinetic");
        }
        Some(start) => {
            e.set("settle", "damping_start", start);
        }
        None => {}
    }
    if let Some(k) = keys.arrest_kinetic {
        e.set("settle", "arrest_kinetic", k);
    }
    Ok(e.text())
}

/// One sentence for the report: how the piles were made.
pub fn describe(protocol: &str, settle: &SettleSpec, keys: &ProtocolKeys) -> String {
    let local_damping = settle.local_damping;
    let mut s = match protocol {
        "rain" => format!(
            "rained in one by one at random x ({} grains/s per metre of width, {} d above the local top of the pile, entering at {} m/s)",
            fmt_or(keys.rain_rate, "8000"),
            fmt_or(keys.drop_height, "1"),
            fmt_or(keys.entry_speed, "0")
        ),
        "gas" => format!(
            "placed by random sequential addition at area fraction {} and released at rest",
            fmt_or(keys.gas_fraction, "0.34")
        ),
        _ => "deposited on a jittered lattice released at once".to_string(),
    };
    let floor = keys.floor.as_deref().unwrap_or("flat");
    s += &match floor {
        "rough" => format!(
            ", onto a rough floor (a row of fixed grains of diameter {} d)",
            fmt_or(keys.roughness, "1")
        ),
        "none" => ", with no floor".to_string(),
        _ => ", onto a flat floor".to_string(),
    };
    if let (true, Some(k)) = (local_damping != 0.0, settle.arrest()) {
        s += &format!(
            ", settled under gravity without damping until the pile arrested (the mean kinetic energy per grain, having risen above {k:e} m g d, fell back below it), then with Cundall local damping γ = {local_damping} until static, and then under the undamped laws until static again (every statistic is of that final undamped state)"
        );
    } else if local_damping != 0.0 {
        s += &format!(
            ", settled first with Cundall local damping γ = {local_damping} until static and then under the undamped laws until static again (every statistic is of that final undamped state)"
        );
    } else {
        s += ", settled under gravity until static";
    }
    s
}

fn fmt_or(v: Option<f64>, default: &str) -> String {
    v.map_or(default.to_string(), |v| v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcechain_run::config::DEFAULT_TOML;

    #[test]
    fn defaults_leave_the_configuration_unchanged() {
        let settle =
            forcechain_run::config::RunSpec::from_str(DEFAULT_TOML, std::path::Path::new("d"))
                .unwrap()
                .settle
                .local_damping;
        let t = apply(DEFAULT_TOML, "lattice", settle, &ProtocolKeys::default()).unwrap();
        assert_eq!(t, DEFAULT_TOML);
    }

    #[test]
    fn keys_land_in_their_tables() {
        let keys = ProtocolKeys {
            floor: Some("rough".into()),
            roughness: Some(1.5),
            rain_rate: Some(16000.0),
            drop_height: Some(2.0),
            ..Default::default()
        };
        let t = apply(DEFAULT_TOML, "rain", 0.2, &keys).unwrap();
        let v: toml::Value = toml::from_str(&t).expect("valid TOML");
        assert_eq!(v["domain"]["floor"].as_str(), Some("rough"));
        assert_eq!(v["floor"]["roughness"].as_float(), Some(1.5));
        assert_eq!(v["deposit"]["protocol"].as_str(), Some("rain"));
        assert_eq!(v["deposit"]["rate"].as_float(), Some(16000.0));
        assert_eq!(v["deposit"]["drop_height"].as_float(), Some(2.0));
        assert!(v["deposit"].get("gas_fraction").is_none());
        assert_eq!(v["settle"]["local_damping"].as_float(), Some(0.2));
        let d = describe(
            "rain",
            &forcechain_run::config::SettleSpec {
                local_damping: 0.2,
                ..Default::default()
            },
            &keys,
        );
        assert!(d.contains("16000 grains/s") && d.contains("rough floor") && d.contains("γ = 0.2"));
    }
}
