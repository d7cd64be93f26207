//! Architecture invariant: `gvcover-vehicle` depends on no other gvcover crate.

#[test]
fn depends_on_no_other_gvcover_crate() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let deps: Vec<&str> = manifest
        .lines()
        .filter(|l| l.trim_start().starts_with("gvcover-"))
        .collect();
    assert!(
        deps.is_empty(),
        "gvcover-vehicle must stand alone, found {deps:?}"
    );
    // Only the two declared dependencies outside dev-dependencies.
    let normal = manifest
        .split("[dependencies]")
        .nth(1)
        .unwrap()
        .split("\n[")
        .next()
        .unwrap();
    let names: Vec<&str> = normal
        .lines()
        .filter_map(|l| l.split(['.', ' ', '=']).next())
        .filter(|n| !n.is_empty())
        .collect();
    assert_eq!(names, ["nalgebra", "thiserror"]);
}
