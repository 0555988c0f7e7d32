//! Structured edits of a configuration's TOML text (`toml_edit`, which keeps every
//! comment and the layout of the keys it leaves alone): how `paper` and `bench`
//! derive their piles from the commented default configuration, never by
//! replacing substrings of it.

use toml_edit::{DocumentMut, Item, Table, Value};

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
