//! docs/contact-models.md's table of sub-models is the registry's, row for row and in order.

use forcechain_core::contact::registry;

#[test]
fn the_table_of_docs_contact_models_is_the_registry() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/contact-models.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let rows: Vec<Vec<String>> = doc
        .lines()
        .skip_while(|l| !l.starts_with("| slot | name |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| {
                    let c = c.trim();
                    // a cell that is one code span (`name`) is its text
                    match c.strip_prefix('`').and_then(|c| c.strip_suffix('`')) {
                        Some(inner) if !inner.contains('`') => inner.to_string(),
                        _ => c.to_string(),
                    }
                })
                .collect()
        })
        .collect();
    let expected: Vec<Vec<String>> = registry::all()
        .map(|s| {
            vec![
                s.slot.name().to_string(),
                s.name.to_string(),
                s.summary.to_string(),
                s.lammps.unwrap_or("none").to_string(),
            ]
        })
        .collect();
    assert_eq!(
        rows, expected,
        "docs/contact-models.md's table against the registry"
    );
}
