//! The README's scenario reference states the allowed range of every key that has a fixed one:
//! each row of `moving_mass::scenario::validate::ranges::RANGES` appears, as the library prints
//! it in its error messages, in that key's row of the README table.

use moving_mass::scenario::validate::ranges::RANGES;

#[test]
fn readme_states_every_fixed_range() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    for (key, range) in RANGES {
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}` |")))
            .unwrap_or_else(|| panic!("the README's key table has no row for {key}"));
        let allowed = row.split(" | ").nth(3).unwrap_or("");
        let want = range.to_string();
        assert!(
            allowed.contains(&want),
            "{key}: the README says `{allowed}`, the library checks {want}"
        );
    }
}
