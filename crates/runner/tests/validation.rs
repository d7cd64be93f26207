//! One test per validation rule: the message names the field (and, where the value is in the
//! file, its line and column).

use gvcover_runner::Scenario;

const PTZ: &str = r#"name = "t"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
[sensor]
kind = "ptz"
altitude_range = [0.3, 2.3]
tilt_max_deg = 30.0
half_fov_range_deg = [15.0, 35.0]
[[agents]]
position = [1.0, 1.0, 0.5]
half_fov_deg = 20.0
"#;

const DISK: &str = r#"name = "t"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
[sensor]
kind = "disk"
[[agents]]
position = [1.0, 1.0]
radius = 0.5
"#;

/// The error message of an invalid scenario.
fn error(text: &str) -> String {
    match Scenario::parse(text, "s.toml".as_ref()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Asserts that `text` is refused with a message holding every one of `words` (also used by
/// the `[noise]` and `[communication]` tests).
pub fn assert_names(text: &str, words: &[&str]) {
    let e = error(text);
    for w in words {
        assert!(e.contains(w), "no {w:?} in {e:?}");
    }
}

#[test]
fn the_templates_are_valid() {
    assert!(Scenario::parse(PTZ, "s.toml".as_ref()).is_ok());
    assert!(Scenario::parse(DISK, "s.toml".as_ref()).is_ok());
}

#[test]
fn missing_name_is_reported() {
    assert_names(
        &PTZ.replace("name = \"t\"\n", ""),
        &["s.toml:", "name", "required"],
    );
}

#[test]
fn missing_region_and_sensor_are_both_reported() {
    let text = "name = \"t\"\n[[agents]]\nposition = [1.0, 1.0]\nradius = 0.5\n";
    assert_names(text, &["region", "sensor", "required"]);
}

#[test]
fn infinite_number_is_reported_with_its_position() {
    assert_names(
        &PTZ.replace("[1.0, 1.0, 0.5]", "[1.0, inf, 0.5]"),
        &["s.toml:10:18:", "agents[0].position[1] = inf"],
    );
}

#[test]
fn ring_with_two_vertices_is_reported() {
    let text = PTZ.replace(
        "[[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]",
        "[[0.0, 0.0], [6.0, 0.0], [0.0, 0.0]]",
    );
    assert_names(&text, &["s.toml:3:9:", "region.outer", "at least 3"]);
}

#[test]
fn zero_area_ring_is_reported() {
    let text = PTZ.replace(
        "[[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]",
        "[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]",
    );
    assert_names(&text, &["region.outer", "area"]);
}

#[test]
fn hole_outside_the_outer_ring_is_reported() {
    let text = PTZ.replace(
        "[0.0, 6.0]]\n",
        "[0.0, 6.0]]\nholes = [[[7.0, 7.0], [8.0, 7.0], [8.0, 8.0]]]\n",
    );
    assert_names(&text, &["region.holes[0]", "inside region.outer"]);
}

#[test]
fn overlapping_holes_are_reported() {
    let text = PTZ.replace(
        "[0.0, 6.0]]\n",
        "[0.0, 6.0]]\nholes = [[[1.0, 1.0], [3.0, 1.0], [3.0, 3.0]], [[2.0, 1.5], [4.0, 1.5], [4.0, 4.0]]]\n",
    );
    assert_names(&text, &["region.holes", "overlap"]);
}

#[test]
fn covariance_that_is_not_positive_definite_is_reported() {
    let text = PTZ.replace(
        "[sensor]",
        "[density]\nkind = \"gaussian\"\nmean = [3.0, 3.0]\ncovariance = [[1.0, 2.0], [2.0, 1.0]]\n[sensor]",
    );
    assert_names(&text, &["density.covariance", "positive definite"]);
    let asym = PTZ.replace(
        "[sensor]",
        "[density]\nkind = \"gaussian\"\nmean = [3.0, 3.0]\ncovariance = [[1.0, 0.1], [0.0, 1.0]]\n[sensor]",
    );
    assert_names(&asym, &["density.covariance", "symmetric"]);
}

#[test]
fn gaussian_without_mean_is_reported() {
    let text = PTZ.replace(
        "[sensor]",
        "[density]\nkind = \"gaussian\"\ncovariance = [[1.0, 0.0], [0.0, 1.0]]\n[sensor]",
    );
    assert_names(&text, &["density.mean"]);
}

#[test]
fn inverted_range_is_reported() {
    assert_names(
        &PTZ.replace("[0.3, 2.3]", "[2.3, 0.3]"),
        &["s.toml:6:", "sensor.altitude_range"],
    );
}

#[test]
fn tilt_beyond_its_limit_is_reported() {
    let text = PTZ.replace(
        "half_fov_deg = 20.0",
        "tilt_deg = -31.0\nhalf_fov_deg = 20.0",
    );
    assert_names(
        &text,
        &["s.toml:11:", "agents[0].tilt_deg = -31", "[-30, 30]"],
    );
}

#[test]
fn half_fov_at_its_upper_limit_is_accepted_and_beyond_it_is_not() {
    assert!(
        Scenario::parse(
            &PTZ.replace("half_fov_deg = 20.0", "half_fov_deg = 35.0"),
            "s.toml".as_ref()
        )
        .is_ok()
    );
    assert!(
        Scenario::parse(
            &PTZ.replace("half_fov_deg = 20.0", "half_fov_deg = 15.0"),
            "s.toml".as_ref()
        )
        .is_ok()
    );
    assert_names(
        &PTZ.replace("half_fov_deg = 20.0", "half_fov_deg = 35.5"),
        &["agents[0].half_fov_deg", "[15, 35]"],
    );
}

#[test]
fn negative_radius_and_uncertainty_are_reported() {
    assert_names(
        &DISK.replace("radius = 0.5", "radius = -0.5"),
        &["agents[0].radius = -0.5", "negative"],
    );
    let text = format!("{DISK}uncertainty = {{ horizontal = -0.2 }}\n");
    assert_names(
        &text,
        &["agents[0].uncertainty.horizontal = -0.2", "negative"],
    );
}

#[test]
fn fields_of_the_other_sensor_are_reported() {
    assert_names(
        &format!("{DISK}half_fov_deg = 20.0\n"),
        &["agents[0].half_fov_deg", "ptz"],
    );
    assert_names(
        &format!("{PTZ}radius = 0.3\n"),
        &["agents[0].radius", "disk"],
    );
    let text = PTZ.replace("[[agents]]", "[partition]\nkind = \"gv\"\n[[agents]]");
    assert_names(&text, &["partition.kind", "quality"]);
}

#[test]
fn ptz_position_needs_an_altitude() {
    assert_names(
        &PTZ.replace("[1.0, 1.0, 0.5]", "[1.0, 1.0]"),
        &["agents[0].position", "3 values"],
    );
}

#[test]
fn non_positive_step_is_reported() {
    let text = format!("{DISK}[control]\nlaw = \"gradient\"\ndt = 0.0\nduration = 10.0\n");
    assert_names(&text, &["control.dt = 0", "positive"]);
}

#[test]
fn duration_that_is_not_a_multiple_of_the_step_is_reported() {
    let text = format!("{DISK}[control]\nlaw = \"gradient\"\ndt = 0.3\nduration = 1.0\n");
    assert_names(&text, &["control.duration = 1", "multiple of control.dt"]);
    let ok = format!(
        "{DISK}[control]\nlaw = \"gradient\"\ndt = 0.2\nduration = 150.0\n[control.gains]\nxy = 1.0\n"
    );
    let s = Scenario::parse(&ok, "s.toml".as_ref()).unwrap();
    assert_eq!(s.control().unwrap().steps(), 750);
}

#[test]
fn unknown_law_is_reported() {
    let text = format!("{DISK}[control]\nlaw = \"lloyd\"\ndt = 0.1\nduration = 1.0\n");
    assert_names(&text, &["control.law", "gradient"]);
}

#[test]
fn vertical_uncertainty_that_leaves_no_altitude_room_is_reported_for_simulations() {
    let text = PTZ.replace("[[agents]]", "[uncertainty]\nvertical = 1.0\n[[agents]]");
    // Evaluation alone is fine; a simulation has no altitude to keep the agents in.
    assert!(Scenario::parse(&text, "s.toml".as_ref()).is_ok());
    let with_control = text.replace(
        "[[agents]]",
        "[control]\nlaw = \"gradient\"\ndt = 0.2\nduration = 1.0\n[control.gains]\nz = 0.25\n[[agents]]",
    );
    assert_names(
        &with_control,
        &[
            "agents[0]",
            "vertical uncertainty 1",
            "below half of sensor.altitude_range",
        ],
    );
}

#[test]
fn hole_crossing_the_outer_ring_is_reported() {
    let text = PTZ.replace(
        "[0.0, 6.0]]\n",
        "[0.0, 6.0]]\nholes = [[[5.0, 1.0], [7.0, 1.0], [7.0, 2.0], [5.0, 2.0]]]\n",
    );
    assert_names(&text, &["region.holes[0]", "inside region.outer"]);
}

#[test]
fn self_intersecting_ring_is_reported() {
    let text = PTZ.replace(
        "[[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]",
        "[[0.0, 0.0], [6.0, 6.0], [6.0, 0.0], [0.0, 6.0]]",
    );
    assert_names(&text, &["s.toml:3:9:", "region.outer", "intersect"]);
}

#[test]
fn oversized_agent_list_states_the_limit() {
    let mut text = DISK.to_owned();
    for k in 0..gvcover_runner::MAX_AGENTS {
        text.push_str(&format!(
            "[[agents]]\nposition = [{}, 1.0]\nradius = 0.1\n",
            0.001 * (k % 1000) as f64
        ));
    }
    // One more than the limit (the template has one agent already).
    assert_names(
        &text,
        &["agents", "100001 entries", "at most 100000 agents"],
    );
}

#[test]
fn unknown_field_and_malformed_toml_are_reported_with_positions() {
    assert_names(
        &PTZ.replace("half_fov_deg = 20.0", "half_fov_deg = 20.0\nzoom = 2"),
        &["s.toml:12:1:", "agents[0].zoom", "unknown field"],
    );
    assert_names(
        &PTZ.replace("[1.0, 1.0, 0.5]", "[1.0, 1.0, 0.5"),
        &["s.toml:", "TOML syntax error"],
    );
}
