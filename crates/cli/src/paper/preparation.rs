//! How a sweep's piles are prepared: the deposition protocol's keys and the floor,
//! as `forcechain paper` flags, written into each pile's configuration and
//! described in the report.
//!
//! Every key is optional and left at the configuration's default when absent, so
//! the default sweep's configuration (and so its reuse of finished piles) does not
//! change. The keys are checked by the configuration itself (`[deposit]`,
//! `[domain] floor`, `[floor] roughness`): a bad value exits 2 naming the key.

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
}

impl ProtocolKeys {
    /// The `[deposit]` lines these keys add (after `protocol = …`).
    fn deposit_lines(&self) -> String {
        [
            ("drop_height", self.drop_height),
            ("entry_speed", self.entry_speed),
            ("rate", self.rain_rate),
            ("gas_fraction", self.gas_fraction),
        ]
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} = {v:?}\n")))
        .collect()
    }
}

/// The configuration text `text` (the paper's pile, from the default
/// configuration) with the sweep's preparation: the floor and its roughness
/// edited in place, `[deposit]` and `[settle]` appended when they differ from the
/// defaults.
pub fn apply(text: &str, protocol: &str, local_damping: f64, keys: &ProtocolKeys) -> String {
    let mut text = text.to_string();
    if let Some(floor) = &keys.floor {
        text = text.replacen(
            "floor = \"flat\" ",
            &format!("floor = {} ", toml_string(floor)),
            1,
        );
    }
    if let Some(r) = keys.roughness {
        text = text.replacen("# roughness = 1.0 ", &format!("roughness = {r:?} "), 1);
    }
    let deposit = keys.deposit_lines();
    if protocol != "lattice" || !deposit.is_empty() {
        text += &format!(
            "\n[deposit]\nprotocol = {}\n{deposit}",
            toml_string(protocol)
        );
    }
    if local_damping != 0.0 {
        text += &format!("\n[settle]\nlocal_damping = {local_damping}\n");
    }
    text
}

/// `s` as a TOML basic string (quotes and backslashes escaped).
fn toml_string(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// One sentence for the report: how the piles were made.
pub fn describe(protocol: &str, local_damping: f64, keys: &ProtocolKeys) -> String {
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
    if local_damping != 0.0 {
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
    use crate::config::DEFAULT_TOML;

    #[test]
    fn defaults_leave_the_configuration_unchanged() {
        let t = apply(DEFAULT_TOML, "lattice", 0.0, &ProtocolKeys::default());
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
        let t = apply(DEFAULT_TOML, "rain", 0.2, &keys);
        let v: toml::Value = toml::from_str(&t).expect("valid TOML");
        assert_eq!(v["domain"]["floor"].as_str(), Some("rough"));
        assert_eq!(v["floor"]["roughness"].as_float(), Some(1.5));
        assert_eq!(v["deposit"]["protocol"].as_str(), Some("rain"));
        assert_eq!(v["deposit"]["rate"].as_float(), Some(16000.0));
        assert_eq!(v["deposit"]["drop_height"].as_float(), Some(2.0));
        assert!(v["deposit"].get("gas_fraction").is_none());
        assert_eq!(v["settle"]["local_damping"].as_float(), Some(0.2));
        let d = describe("rain", 0.2, &keys);
        assert!(d.contains("16000 grains/s") && d.contains("rough floor") && d.contains("γ = 0.2"));
    }
}
