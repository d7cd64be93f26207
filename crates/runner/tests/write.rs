use crate::common::scenarios;
use gvcover_runner::{Scenario, evaluate};

#[test]
fn shipped_scenarios_survive_writing_and_reading_back() {
    let dir = scenarios();
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        seen += 1;
        let s = Scenario::load(&path).unwrap();
        let text = s.to_toml();
        let back = Scenario::parse(&text, "written.toml".as_ref()).unwrap_or_else(|e| {
            panic!(
                "{}: the written file is invalid: {e}\n{text}",
                path.display()
            )
        });
        assert_eq!(back.name(), s.name());
        assert_eq!(back.region(), s.region());
        assert_eq!(back.density(), s.density());
        assert_eq!(back.control(), s.control());
        assert_eq!(back.swarm().len(), s.swarm().len());
        // Angles go through degrees and back: the evaluations agree to rounding.
        let (a, b) = (evaluate(&s).unwrap(), evaluate(&back).unwrap());
        assert!(
            (a.h - b.h).abs() <= 1e-12 * a.h.abs().max(1.0),
            "{}: H {} vs {}",
            path.display(),
            a.h,
            b.h
        );
        // Writing again gives the same text.
        assert_eq!(back.to_toml(), text);
    }
    assert!(seen >= 4);
}

#[test]
fn angles_at_their_limits_are_written_as_the_files_limits() {
    let text = r#"name = "edge"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
[sensor]
kind = "ptz"
altitude_range = [0.3, 2.3]
tilt_max_deg = 30.0
half_fov_range_deg = [15.0, 35.0]
[[agents]]
position = [1.0, 1.0, 0.5]
tilt_deg = -30.0
half_fov_deg = 15.0
[[agents]]
position = [2.0, 1.0, 0.5]
tilt_deg = 30.0
half_fov_deg = 35.0
"#;
    let s = Scenario::parse(text, "edge.toml".as_ref()).unwrap();
    let written = s.to_toml();
    assert!(
        Scenario::parse(&written, "w.toml".as_ref()).is_ok(),
        "{written}"
    );
    for value in [
        "tilt_deg = -30.0",
        "tilt_deg = 30.0",
        "half_fov_deg = 15.0",
        "half_fov_deg = 35.0",
    ] {
        assert!(written.contains(value), "no {value:?} in\n{written}");
    }
}
