//! `[partition] kind = "awgv"` through validation, evaluation, writing back and a run.

use gvcover_runner::{Scenario, Swarm, evaluate, partition_name};

use crate::common::{run_to, scratch};

/// Table 1's first three agents, a large sensor among them, with a given partition kind.
fn disk(kind: &str) -> String {
    format!(
        r#"name = "awgv"
[region]
outer = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]]
[sensor]
kind = "disk"
[partition]
kind = "{kind}"
[control]
law = "gradient"
dt = 0.1
duration = 0.5
[control.gains]
xy = 0.5
[[agents]]
position = [1.0, 1.0]
radius = 1.0
uncertainty = {{ horizontal = 0.1 }}
[[agents]]
position = [1.8, 1.2]
radius = 0.4
uncertainty = {{ horizontal = 0.05 }}
[[agents]]
position = [1.2, 1.85]
radius = 0.5
uncertainty = {{ horizontal = 0.1 }}
"#
    )
}

#[test]
fn awgv_scenario_validates_evaluates_and_writes_back() {
    let aw = Scenario::parse(&disk("awgv"), "a.toml".as_ref()).unwrap();
    let gv = Scenario::parse(&disk("gv"), "g.toml".as_ref()).unwrap();
    assert_eq!(partition_name(aw.swarm()), "awgv");
    assert!(matches!(
        aw.swarm(),
        Swarm::Disk {
            partition: gvcover_partition::DiskPartitionKind::Awgv,
            ..
        }
    ));
    let (ea, eg) = (evaluate(&aw).unwrap(), evaluate(&gv).unwrap());
    // The large sensor keeps more of its disk: H rises; the union of disks is the same.
    assert!(ea.h > eg.h, "AWGV {} vs GV {}", ea.h, eg.h);
    assert!((ea.coverage - eg.coverage).abs() < 1e-12);
    let text = aw.to_toml();
    assert!(text.contains("kind = \"awgv\""), "{text}");
    let back = Scenario::parse(&text, "w.toml".as_ref()).unwrap();
    assert_eq!(partition_name(back.swarm()), "awgv");
    assert_eq!(evaluate(&back).unwrap().h, ea.h);
}

#[test]
fn awgv_is_refused_for_ptz_sensors() {
    let text = r#"name = "t"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
[sensor]
kind = "ptz"
altitude_range = [0.3, 2.3]
tilt_max_deg = 30.0
half_fov_range_deg = [15.0, 35.0]
[partition]
kind = "awgv"
[[agents]]
position = [1.0, 1.0, 0.5]
half_fov_deg = 20.0
"#;
    let e = Scenario::parse(text, "s.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.contains("partition.kind") && e.contains("quality"), "{e}");
    let unknown = disk("apollonius");
    let e = Scenario::parse(&unknown, "s.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.contains("awgv"), "the message lists the kinds: {e}");
}

#[test]
fn awgv_run_raises_h() {
    let s = Scenario::parse(&disk("awgv"), "a.toml".as_ref()).unwrap();
    let dir = scratch("awgv-run");
    let summary = run_to(&s, &dir);
    assert_eq!(summary.steps, 5);
    assert!(summary.h > summary.h_initial, "{summary:?}");
    let final_toml = std::fs::read_to_string(dir.join("final.toml")).unwrap();
    assert!(final_toml.contains("kind = \"awgv\""));
}
