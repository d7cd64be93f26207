//! Take-off (issue 16): `launch` / `launch_lonlat` place every agent on a grid around one point;
//! the run spreads them out, and the plans' take-off legs pass the export's checks.

use std::path::{Path, PathBuf};

use gvcover_geometry::Coord;
use gvcover_runner::{Scenario, Swarm};

use crate::common::{ScratchFile, export_ok, gvcover, gvcover_ok, scratch};

fn field_dir() -> PathBuf {
    crate::common::scenarios().join("missions")
}

/// The shipped field with its agents' positions replaced by a launch line (`launch`, put before
/// the first table) and, when `altitude` is set, each agent's `altitude_m`; the scenario's path,
/// which removes its directory when dropped.
fn field_with_launch(
    name: &str,
    launch: &str,
    altitude: bool,
    edit: impl Fn(String) -> String,
) -> ScratchFile {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(field_dir().join("field.geojson"), dir.join("field.geojson")).unwrap();
    let text = std::fs::read_to_string(field_dir().join("field.toml")).unwrap();
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("position = [") {
            if altitude {
                out.push("altitude_m = 40.0".to_string());
            }
            continue;
        }
        if line.starts_with("[region]") {
            out.push(launch.to_string());
            out.push(String::new());
        }
        out.push(line.to_string());
    }
    std::fs::write(dir.join("field.toml"), edit(out.join("\n"))).unwrap();
    ScratchFile::new(dir, "field.toml")
}

/// `gvcover run SCENARIO --quiet --out RUN_DIR`, which must succeed.
fn run_into(scenario: &Path, run_dir: &Path) {
    gvcover_ok(&[
        "run",
        scenario.to_str().unwrap(),
        "--quiet",
        "--out",
        run_dir.to_str().unwrap(),
    ]);
}

fn ptz_positions(s: &Scenario) -> Vec<(Coord<f64>, f64)> {
    let Swarm::Ptz { agents, .. } = s.swarm() else {
        panic!()
    };
    agents.iter().map(|a| (a.pose.q, a.pose.z_m)).collect()
}

#[test]
fn launch_places_the_agents_on_a_grid_and_the_run_spreads_them_out() {
    let p = field_with_launch("launch-run", "launch = [-150.0, -100.0]", true, |t| {
        t.replace("duration = 150.0", "duration = 10.0")
    });
    let s = Scenario::load(&p).unwrap();
    let start = ptz_positions(&s);
    assert_eq!(start.len(), 8);
    // r = 2 m, default margin max(r, extent / 100) = 5 m: spacing 9 m on a 3 × 3 grid.
    let extent = s.region().extent();
    let spacing = 2.0 * 2.0 + (0.01 * extent).max(2.0);
    let (cx, cy) = start
        .iter()
        .fold((0.0, 0.0), |(x, y), (q, _)| (x + q.x, y + q.y));
    // Eight of nine places: the centroid is off the point by a ninth of a corner place at most.
    assert!((cx / 8.0 + 150.0).abs() <= spacing && (cy / 8.0 + 100.0).abs() <= spacing);
    for (i, (a, z)) in start.iter().enumerate() {
        assert_eq!(*z, 40.0);
        assert!((a.x + 150.0).abs() <= spacing + 1e-9 && (a.y + 100.0).abs() <= spacing + 1e-9);
        for (b, _) in &start[i + 1..] {
            let d = (a.x - b.x).hypot(a.y - b.y);
            assert!(d >= spacing - 1e-9, "{d} < {spacing}");
        }
    }
    let run_dir = p.parent().unwrap().join("run");
    run_into(&p, &run_dir);
    let fin = Scenario::load(&run_dir.join("final.toml")).unwrap();
    let spread = |ps: &[(Coord<f64>, f64)]| {
        ps.iter()
            .map(|(q, _)| (q.x + 150.0).hypot(q.y + 100.0))
            .sum::<f64>()
            / ps.len() as f64
    };
    let (before, after) = (spread(&start), spread(&ptz_positions(&fin)));
    assert!(
        after > before + 5.0,
        "mean distance from the launch point {before} -> {after}"
    );
    // The plans take off on the launch grid and fly the trajectory: the export's separation,
    // leg and no-fly checks pass.
    let plans = p.parent().unwrap().join("plans");
    export_ok(&run_dir, "qgc-plan", &plans, &["--trajectory", "5"]);
    assert!(plans.join("uav-7.plan").exists());
    // Without --trajectory each plan holds the end station only, and still takes off where the
    // run started, on the launch grid (not below the station): the checks cover that leg.
    let ends = p.parent().unwrap().join("ends");
    export_ok(&run_dir, "qgc-plan", &ends, &[]);
    let frame = s.geo_frame().unwrap();
    for (i, (q, _)) in start.iter().enumerate() {
        let (take_off, station) = take_off_and_first_station(&ends.join(format!("uav-{i}.plan")));
        let t = frame.to_local(take_off[0], take_off[1]);
        assert!(
            (t.x - q.x).hypot(t.y - q.y) < 1e-6,
            "uav-{i} takes off at {t:?}, the run started at {q:?}"
        );
        let end = ptz_positions(&fin)[i].0;
        let e = frame.to_local(station[0], station[1]);
        assert!(
            (e.x - end.x).hypot(e.y - end.y) < 1e-6,
            "uav-{i}: station {e:?}, end {end:?}"
        );
    }
}

/// `[lon, lat]` of the take-off item and of the first waypoint of a `.plan` file.
fn take_off_and_first_station(plan: &Path) -> ([f64; 2], [f64; 2]) {
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(plan).unwrap()).unwrap();
    let items = v["mission"]["items"].as_array().unwrap();
    let at = |command: u64| {
        let it = items
            .iter()
            .find(|it| it["command"] == command)
            .unwrap_or_else(|| panic!("no command {command} in {}", plan.display()));
        let p = it["params"].as_array().unwrap();
        [p[5].as_f64().unwrap(), p[4].as_f64().unwrap()]
    };
    (at(22), at(16))
}

/// A launched run in which a UAV fails: its plans are those of the survivors, named by their
/// scenario indices, each taking off at its own place of the launch grid.
#[test]
fn a_launched_run_with_a_failure_exports_the_survivors_plans() {
    let p = field_with_launch("launch-failure", "launch = [-150.0, -100.0]", true, |t| {
        t.replace("duration = 150.0", "duration = 6.0") + "\n[[events]]\nat_s = 3.0\nfail = [3]\n"
    });
    let s = Scenario::load(&p).unwrap();
    let start = ptz_positions(&s);
    let run_dir = p.parent().unwrap().join("run");
    run_into(&p, &run_dir);
    let frame = s.geo_frame().unwrap();
    for extra in [&[][..], &["--trajectory", "5"][..]] {
        let plans = p.parent().unwrap().join(format!("plans-{}", extra.len()));
        export_ok(&run_dir, "qgc-plan", &plans, extra);
        assert!(
            !plans.join("uav-3.plan").exists(),
            "{extra:?}: the failed UAV gets no plan"
        );
        for i in [0, 1, 2, 4, 5, 6, 7] {
            let (take_off, _) = take_off_and_first_station(&plans.join(format!("uav-{i}.plan")));
            let t = frame.to_local(take_off[0], take_off[1]);
            let q = start[i].0;
            assert!(
                (t.x - q.x).hypot(t.y - q.y) < 1e-6,
                "{extra:?}: uav-{i} takes off at {t:?}, its grid place is {q:?}"
            );
        }
    }
}

#[test]
fn launch_lonlat_is_the_same_point_and_altitudes_default_to_the_lowest_kept() {
    let local = field_with_launch("launch-local", "launch = [-150.0, -100.0]", false, |t| t);
    let s = Scenario::load(&local).unwrap();
    let [lon, lat] = s.geo_frame().unwrap().to_lonlat(Coord {
        x: -150.0,
        y: -100.0,
    });
    let geo = field_with_launch(
        "launch-geo",
        &format!("launch_lonlat = [{lon}, {lat}]"),
        false,
        |t| t,
    );
    let g = Scenario::load(&geo).unwrap();
    for ((a, za), (b, zb)) in ptz_positions(&s).iter().zip(ptz_positions(&g)) {
        assert!(
            (a.x - b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6,
            "{a:?} {b:?}"
        );
        // z_min + r^z = 30 + 3 m.
        assert_eq!((*za, zb), (33.0, 33.0));
    }
    // A margin of 1 m: spacing 5 m.
    let tight = field_with_launch(
        "launch-margin",
        "launch = [-150.0, -100.0]\nlaunch_margin_m = 1.0",
        false,
        |t| t,
    );
    let t = ptz_positions(&Scenario::load(&tight).unwrap());
    let d = (t[0].0.x - t[1].0.x).hypot(t[0].0.y - t[1].0.y);
    assert!((d - 5.0).abs() < 1e-9, "{d}");
}

fn exit_2(path: &Path) -> String {
    let o = gvcover(&["eval", path.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{e}");
    e
}

#[test]
fn a_launch_in_the_barn_outside_the_field_or_with_positions_exits_2() {
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    let hole = &s.region().polygon().interiors()[0].0;
    let n = (hole.len() - 1) as f64;
    let (bx, by) = hole[..hole.len() - 1]
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x / n, y + p.y / n));
    let barn = field_with_launch(
        "launch-barn",
        &format!("launch = [{bx}, {by}]"),
        true,
        |t| t,
    );
    let e = exit_2(&barn);
    assert!(e.contains("launch") && e.contains("no-fly"), "{e}");
    let outside = field_with_launch("launch-out", "launch = [900.0, 0.0]", true, |t| t);
    let e = exit_2(&outside);
    assert!(
        e.contains("launch") && e.contains("outside the region"),
        "{e}"
    );
    // Two metres inside the field's south-west corner: the grid does not fit.
    let (min, _) = s.region().bounds();
    let edge = field_with_launch(
        "launch-edge",
        &format!("launch = [{}, {}]", min.x + 2.0, min.y + 2.0),
        true,
        |t| t,
    );
    let e = exit_2(&edge);
    assert!(
        e.contains("launch grid") && e.contains("move the launch point"),
        "{e}"
    );
    // Positions given as well.
    let both = field_with_launch("launch-both", "launch = [-150.0, -100.0]", false, |t| {
        t.replacen(
            "half_fov_deg = 20.0",
            "half_fov_deg = 20.0\nposition = [0.0, 0.0, 40.0]",
            1,
        )
    });
    let e = exit_2(&both);
    assert!(
        e.contains("agents[0].position") && e.contains("leave out position"),
        "{e}"
    );
}
