//! The `gvcover` command (stub).
fn main() {}
