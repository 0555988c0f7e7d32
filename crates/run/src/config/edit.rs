//! Structured edits of a configuration's TOML text (`toml_edit`, which keeps every
//! comment and the layout of the keys it leaves alone): how `paper` and `bench`
//! derive their piles from the commented default configuration, never by
//! replacing substrings of it.

use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

/// A configuration being edited.
pub struct Edit(DocumentMut);

impl Edit {
    /// Parses `text` (fails only on text that is not TOML).
    pub fn parse(text: &str) -> Result<Edit, toml_edit::TomlError> {
        text.parse().map(Edit)
    }

    /// The default configuration ([`super::DEFAULT_TOML`]).
    pub fn default_config() -> Edit {
        Edit::parse(super::DEFAULT_TOML).expect("the default configuration is TOML")
    }

    /// Sets `[table] key = v`, creating the table after the others if it is absent; a
    /// key already equal to `v` is left as written, a changed one keeps its comment.
    pub fn set(&mut self, table: &str, key: &str, v: impl Into<Value>) -> &mut Self {
        let v = v.into();
        let t = self
            .0
            .entry(table)
            .or_insert_with(|| {
                let mut t = Table::new();
                t.set_implicit(false);
                Item::Table(t)
            })
            .as_table_like_mut();
        let Some(t) = t else { return self };
        if let Some(Item::Value(old)) = t.get_mut(key) {
            if !same(old, &v) {
                let decor = old.decor().clone();
                *old = v;
                *old.decor_mut() = decor;
            }
            return self;
        }
        t.insert(key, Item::Value(v));
        self
    }

    /// Removes `[table] key` (nothing if absent).
    pub fn remove(&mut self, table: &str, key: &str) -> &mut Self {
        if let Some(t) = self.0.get_mut(table).and_then(Item::as_table_like_mut) {
            t.remove(key);
        }
        self
    }

    /// Removes the whole `[table]` (nothing if absent).
    pub fn remove_table(&mut self, table: &str) -> &mut Self {
        self.0.remove(table);
        self
    }

    /// `[table] key` as a string, if it is one.
    pub fn get_str(&self, table: &str, key: &str) -> Option<&str> {
        self.0.get(table)?.get(key)?.as_str()
    }

    /// The edited text.
    pub fn text(&self) -> String {
        self.0.to_string()
    }
}

impl Edit {
    /// Sets the dotted key `path` (`grains.count`, `deposit.protocol`, `wall.0.friction`
    /// for the first `[[wall]]`) to `v`, creating missing tables; an error names what in
    /// the path is not a table.
    pub fn set_path(&mut self, path: &str, v: Value) -> Result<&mut Self, String> {
        let parts: Vec<&str> = path.split('.').map(str::trim).collect();
        if parts.len() < 2 || parts.iter().any(|p| p.is_empty()) {
            return Err("expected a dotted key TABLE.KEY, e.g. grains.count".into());
        }
        set_in(self.0.as_table_mut(), &parts, "", v)?;
        Ok(self)
    }

    /// Applies each `KEY=VALUE` of `sets` in order ([`Edit::set_path`]). VALUE is read as
    /// a TOML value (`500`, `0.051`, `true`, `"gas"`, `[0.0, 1.0]`) and otherwise taken as
    /// a string (`gas`, `linear-coulomb`).
    pub fn apply_sets(&mut self, sets: &[String]) -> Result<&mut Self, String> {
        for s in sets {
            let Some((k, v)) = s.split_once('=') else {
                return Err(format!(
                    "--set {s}: expected KEY=VALUE with a dotted key, e.g. --set grains.count=500"
                ));
            };
            let v = v.trim();
            let value = v
                .parse::<Value>()
                .unwrap_or_else(|_| Value::from(v.to_string()));
            self.set_path(k.trim(), value)
                .map_err(|e| format!("--set {s}: {e}"))?;
        }
        Ok(self)
    }
}

/// Sets `path` (tables, an index after an array of tables, then a key) inside `t`, which
/// `at` names.
fn set_in(t: &mut dyn TableLike, path: &[&str], at: &str, v: Value) -> Result<(), String> {
    let [name, rest @ ..] = path else {
        return Err(format!("`{at}`: expected a key"));
    };
    if rest.is_empty() {
        put(t, name, v);
        return Ok(());
    }
    let here = if at.is_empty() {
        name.to_string()
    } else {
        format!("{at}.{name}")
    };
    if t.get(name).is_none() {
        let mut new = Table::new();
        new.set_implicit(false);
        t.insert(name, Item::Table(new));
    }
    match t.get_mut(name).expect("present or inserted") {
        Item::ArrayOfTables(a) => {
            let n = a.len();
            let [index, rest @ ..] = rest else {
                unreachable!("rest is not empty")
            };
            let table = index
                .parse::<usize>()
                .ok()
                .and_then(|k| a.get_mut(k))
                .ok_or_else(|| {
                    format!("`{here}` is an array of {n} tables: give an index 0..{n}, e.g. {here}.0.KEY")
                })?;
            set_in(table, rest, &format!("{here}.{index}"), v)
        }
        other => {
            let sub = other
                .as_table_like_mut()
                .ok_or_else(|| format!("`{here}` is not a table"))?;
            set_in(sub, rest, &here, v)
        }
    }
}

/// `t[key] = v`, keeping the comment of a value already there.
fn put(t: &mut dyn TableLike, key: &str, mut v: Value) {
    if let Some(Item::Value(old)) = t.get_mut(key) {
        if !same(old, &v) {
            *v.decor_mut() = old.decor().clone();
            *old = v;
        }
        return;
    }
    t.insert(key, Item::Value(v));
}

/// Whether two TOML values are equal as values (not as text).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Float(x), Value::Float(y)) => x.value() == y.value(),
        (Value::Integer(x), Value::Integer(y)) => x.value() == y.value(),
        (Value::Integer(x), Value::Float(y)) => (*x.value() as f64) == *y.value(),
        (Value::String(x), Value::String(y)) => x.value() == y.value(),
        (Value::Boolean(x), Value::Boolean(y)) => x.value() == y.value(),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--set` edits reach tables, new tables and the tables of an array; values are TOML
    /// or else strings; a malformed one is an error naming it.
    #[test]
    fn sets_edit_dotted_keys() {
        let mut e = Edit::parse("[grains]\ncount = 12000 # grains\n\n[[wall]]\nx = 0.0\n").unwrap();
        e.apply_sets(&[
            "grains.count=500".into(),
            "deposit.protocol=gas".into(),
            "wall.0.friction = 0.3".into(),
            "contact.tangential=\"linear-coulomb\"".into(),
            "output.frames_every=1e-3".into(),
        ])
        .unwrap();
        let t = e.text();
        assert!(t.contains("count = 500 # grains"), "{t}");
        let v: toml::Value = toml::from_str(&t).unwrap();
        assert_eq!(v["grains"]["count"].as_integer(), Some(500));
        assert_eq!(v["deposit"]["protocol"].as_str(), Some("gas"));
        assert_eq!(v["wall"][0]["friction"].as_float(), Some(0.3));
        assert_eq!(v["contact"]["tangential"].as_str(), Some("linear-coulomb"));
        assert_eq!(v["output"]["frames_every"].as_float(), Some(1e-3));
        for (bad, says) in [
            ("grains.count", "expected KEY=VALUE"),
            ("count=5", "expected a dotted key"),
            ("grains..count=5", "expected a dotted key"),
            ("wall.friction=0.3", "`wall` is an array of 1 tables"),
            ("wall.3.friction=0.3", "`wall` is an array of 1 tables"),
            ("grains.count.x=1", "`grains.count` is not a table"),
        ] {
            let err = Edit::parse(&t)
                .unwrap()
                .apply_sets(&[bad.into()])
                .err()
                .unwrap();
            assert!(
                err.starts_with(&format!("--set {bad}: ")) && err.contains(says),
                "{err}"
            );
        }
    }

    /// Setting keys to the values they have leaves the text byte for byte; a changed
    /// key keeps its comment; a new table is appended; a realigned comment does not
    /// hide a key (the edit finds keys, not text).
    #[test]
    fn edits_keep_comments_and_find_keys_not_text() {
        let d = super::super::DEFAULT_TOML;
        let mut e = Edit::default_config();
        e.set("grains", "count", 12000).set("domain", "width", 0.25);
        assert_eq!(e.text(), d);
        e.set("grains", "count", 300);
        let t = e.text();
        assert!(t.contains("count = 300"), "{t}");
        let line = t.lines().find(|l| l.starts_with("count = 300")).unwrap();
        assert!(line.contains("# grains deposited"), "{line}");
        let moved = "[grains]\ncount   =   12000      # realigned\n";
        let mut e = Edit::parse(moved).unwrap();
        e.set("grains", "count", 50)
            .set("deposit", "protocol", "gas");
        let v: toml::Value = toml::from_str(&e.text()).unwrap();
        assert_eq!(v["grains"]["count"].as_integer(), Some(50));
        assert_eq!(v["deposit"]["protocol"].as_str(), Some("gas"));
        assert!(e.text().contains("# realigned"));
    }
}
