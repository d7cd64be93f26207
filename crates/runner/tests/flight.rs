//! Flown runs: the vehicle layer between the planner and the coverage evaluation.

use crate::common::{run_to, scenarios, scratch};
use gvcover_runner::Scenario;

fn square_text() -> String {
    let path = scenarios().join("paper/5.2-case1-square-flown.toml");
    std::fs::read_to_string(path).unwrap()
}

/// The acceptance run: the Section 5.2 square scenario flown for its whole 150 s.
#[test]
fn flown_square_run_stays_within_the_uncertainty_radius_after_the_transient() {
    let scenario = Scenario::parse(&square_text(), "flown.toml".as_ref()).unwrap();
    assert!(scenario.vehicle().is_some());
    let dir = scratch("square");
    let summary = run_to(&scenario, &dir);
    let v = summary
        .vehicle
        .clone()
        .expect("a flown run reports its vehicles");
    assert_eq!(summary.steps, 750);
    // r^q = 0.05 m in the scenario.
    assert!(v.max_horizontal_deviation_m < 0.05, "{v:?}");
    assert!(v.max_tracking_error_after_transient_m < 0.05, "{v:?}");
    assert!(v.within_uncertainty);
    // The vehicles move: coverage rises as in the kinematic run.
    assert!(summary.coverage > 0.3, "{}", summary.coverage);
    // trajectory.csv carries the reference and the error after the existing columns.
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg,ref_x,ref_y,ref_z,err_x,err_y,err_z")
    );
    let mut largest = 0.0f64;
    for line in lines {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 14);
        // err = actual − reference, column by column.
        for k in 0..3 {
            assert!((f[11 + k] - (f[2 + k] - f[8 + k])).abs() < 1e-12, "{line}");
        }
        if f[0] > 2.0 {
            largest = largest.max((f[11] * f[11] + f[12] * f[12] + f[13] * f[13]).sqrt());
        }
    }
    assert!(largest <= v.max_tracking_error_after_transient_m + 1e-12);
    // summary.json says so too.
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        s["vehicle"]["within_uncertainty"],
        serde_json::Value::Bool(true)
    );
    // final.toml keeps the vehicle table, so a flown run continues as a flown run.
    assert!(
        Scenario::load(&dir.join("final.toml"))
            .unwrap()
            .vehicle()
            .is_some()
    );
}

#[test]
fn a_slow_vehicle_falls_behind_and_says_so() {
    // A speed cap far below the planner's speed: the vehicles cannot keep up with the plan.
    let text = square_text()
        .replace("duration = 150.0", "duration = 20.0")
        .replace("xy = 0.25", "xy = 25.0")
        .replace("[vehicle]                              # our choice: the default vehicle (docs/model.md)", "[vehicle]\nmax_speed = 0.01");
    let scenario = Scenario::parse(&text, "slow.toml".as_ref()).unwrap();
    let dir = scratch("slow");
    let summary = run_to(&scenario, &dir);
    let v = summary.vehicle.expect("flown");
    assert!(!v.within_uncertainty, "{v:?}");
    assert!(v.max_horizontal_deviation_m > 0.05);
}

#[test]
fn vehicle_table_rules() {
    let flown = square_text();
    let parse = |t: &str| Scenario::parse(t, "v.toml".as_ref());
    let err = |t: &str| parse(t).map(|_| ()).unwrap_err().to_string();
    // An empty table flies the default vehicle; without one the run is kinematic.
    assert!(parse(&flown).unwrap().vehicle().is_some());
    let kinematic = flown.replace("[vehicle]", "# no vehicle");
    assert!(parse(&kinematic).unwrap().vehicle().is_none());
    let table =
        "[vehicle]                              # our choice: the default vehicle (docs/model.md)";
    let e = err(&flown.replace(table, "[vehicle]\nmass_kg = -1.0"));
    assert!(
        e.contains("vehicle.mass_kg = -1") && e.contains("positive"),
        "{e}"
    );
    let e = err(&flown.replace(table, "[vehicle]\ninner_dt = 0.003"));
    assert!(
        e.contains("vehicle.inner_dt") && e.contains("whole number"),
        "{e}"
    );
    let e = err(&flown.replace(table, "[vehicle]\ninertia_kg_m2 = [1e-5, 0.0, 1e-5]"));
    assert!(e.contains("vehicle.inertia_kg_m2"), "{e}");
    let e = err(&flown.replace(table, "[vehicle]\nwings = 2"));
    assert!(e.contains("unknown field") && e.contains("wings"), "{e}");
    let disk = "name = \"d\"\n[region]\nouter = [[0, 0], [2, 0], [2, 2], [0, 2]]\n[sensor]\nkind = \"disk\"\n\
                [control]\nlaw = \"centroid\"\ndt = 0.1\nduration = 1.0\n[vehicle]\n[[agents]]\nposition = [1, 1]\nradius = 0.5\n";
    let e = err(disk);
    assert!(e.contains("vehicle") && e.contains("ptz"), "{e}");
}
