//! Issue 16 ("real missions") in the runner: required and scale-free gains, `[control.limits]`,
//! the flown-run warning.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{ScratchFile, export, export_ok, run_to, scenarios, scratch};
use gvcover_runner::{GainScale, Scenario};

fn case1() -> String {
    std::fs::read_to_string(scenarios().join("paper/5.2-case1-square.toml")).unwrap()
}

fn err(text: &str) -> String {
    Scenario::parse(text, "m.toml".as_ref())
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

/// Removes the `[control.gains]` table (its header and the key lines after it).
fn without_gains(text: &str) -> String {
    let mut out = Vec::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with("[control.gains]") {
            skipping = true;
            continue;
        }
        if skipping && (line.starts_with('[') || line.trim().is_empty()) {
            skipping = false;
        }
        if !skipping {
            out.push(line);
        }
    }
    out.join("\n")
}

#[test]
fn missing_gains_table_is_an_error_not_zero_gains() {
    let text = without_gains(&case1());
    assert!(!text.contains("[control.gains]"));
    let e = err(&text);
    assert!(
        e.contains("control.gains") && e.contains("is required"),
        "{e}"
    );
}

#[test]
fn missing_gains_exit_2_from_the_command() {
    let dir = scratch("nogains");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("nogains.toml");
    std::fs::write(&file, without_gains(&case1())).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", file.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("control.gains"));
    assert!(!dir.join("out").exists());
}

#[test]
fn gain_scale_and_limits_are_read_checked_and_written_back() {
    let text = case1().replace(
        "[control.gains]",
        "[control.limits]\nhorizontal_speed = 0.05\nclimb_rate = 0.02\ndescent_rate = 0.01\n\
         pan_rate_deg_s = 10.0\ntilt_rate_deg_s = 5.0\nzoom_rate_deg_s = 2.0\n\n[control.gains]\nscale = \"region\"",
    );
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let c = s.control().unwrap();
    assert_eq!(c.gain_scale(), GainScale::Region);
    let l = c.limits();
    assert_eq!(l.horizontal_speed_m_s, 0.05);
    assert_eq!(l.descent_m_s, 0.01);
    assert!((l.pan_rate_rad_s - 10f64.to_radians()).abs() < 1e-15);
    // Relative gains on the 6 m square: lengths times D²/M = 72/36, angles times 1/36.
    let g = c.stepper_gains(s.region(), s.density()).unwrap();
    assert!((g.xy - 0.25 * 2.0).abs() < 1e-12, "{g:?}");
    assert!((g.pan - 0.0005 / 36.0).abs() < 1e-15, "{g:?}");
    // final.toml keeps both.
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    let b = back.control().unwrap();
    assert_eq!(b.gain_scale(), GainScale::Region);
    assert_eq!(b.limits().horizontal_speed_m_s, 0.05);
    assert!((b.limits().zoom_rate_rad_s - l.zoom_rate_rad_s).abs() < 1e-15);

    let e = err(&text.replace("climb_rate = 0.02", "climb_rate = 0.0"));
    assert!(
        e.contains("control.limits.climb_rate = 0") && e.contains("positive"),
        "{e}"
    );
    let e = err(&text.replace("climb_rate = 0.02", "climb_rate = nan"));
    assert!(e.contains("control.limits.climb_rate"), "{e}");
    let e = err(&text.replace("scale = \"region\"", "scale = \"metres\""));
    assert!(e.contains("scale"), "{e}");
    let e = err(&text.replace("climb_rate = 0.02", "climb = 0.02"));
    assert!(e.contains("unknown field") && e.contains("climb"), "{e}");
}

#[test]
fn a_run_never_moves_faster_than_its_limits() {
    let text = case1()
        .replace("duration = 150.0", "duration = 4.0")
        .replace(
            "[control.gains]",
            "[control.limits]\nhorizontal_speed = 0.02\npan_rate_deg_s = 10.0\ntilt_rate_deg_s = 5.0\n\n[control.gains]",
        );
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let dir = scratch("limits");
    let summary = run_to(&s, &dir);
    assert_eq!(summary.steps, 20);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let n = s.swarm().len();
    let mut fastest = 0.0f64;
    for w in rows.windows(n + 1).filter(|w| w[0][1] as usize == 0) {
        let (a, b) = (&w[0], &w[n]);
        let speed = (b[2] - a[2]).hypot(b[3] - a[3]) / (b[0] - a[0]);
        fastest = fastest.max(speed);
        assert!(speed <= 0.02 * (1.0 + 1e-9), "{speed} m/s at t = {}", b[0]);
        assert!((b[5] - a[5]).abs() / (b[0] - a[0]) <= 10.0 * (1.0 + 1e-9));
        assert!((b[6] - a[6]).abs() / (b[0] - a[0]) <= 5.0 * (1.0 + 1e-9));
    }
    // The cap binds: the paper's gains move the first agent faster than that at the start.
    assert!(fastest > 0.0199, "{fastest}");
}

#[test]
fn a_flown_run_that_leaves_its_uncertainty_warns_on_stderr() {
    let text = std::fs::read_to_string(
        scenarios().join("paper/5.2-case1-square-flown.toml"),
    )
    .unwrap()
    .replace("duration = 150.0", "duration = 6.0")
    .replace("xy = 0.25", "xy = 25.0")
    .replace(
        "[vehicle]                              # our choice: the default vehicle (docs/model.md)",
        "[vehicle]\nmax_speed = 0.01",
    );
    let dir = scratch("warn");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("slow.toml");
    std::fs::write(&file, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", file.to_str().unwrap(), "--quiet", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("uncertainty"),
        "{stderr}"
    );
}

// ---- Geographic input and export -------------------------------------------------------------

fn field_dir() -> PathBuf {
    scenarios().join("missions")
}

/// The shipped field scenario and its GeoJSON, copied into a scratch directory with the GeoJSON
/// changed by `edit`; returns the scenario's path, which removes the directory when dropped.
fn field_copy(
    name: &str,
    toml_edit: impl Fn(String) -> String,
    geo_edit: impl Fn(String) -> String,
) -> ScratchFile {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let toml = std::fs::read_to_string(field_dir().join("field.toml")).unwrap();
    let geo = std::fs::read_to_string(field_dir().join("field.geojson")).unwrap();
    std::fs::write(dir.join("field.toml"), toml_edit(toml)).unwrap();
    std::fs::write(dir.join("field.geojson"), geo_edit(geo)).unwrap();
    ScratchFile::new(dir, "field.toml")
}

fn gvcover(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_field_reads_from_geojson_with_its_barn_as_a_hole() {
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    let frame = s.geo_frame().expect("a geographic scenario");
    let [lon, lat] = frame.origin_lonlat();
    assert!((8.540..8.5453).contains(&lon) && (47.376..47.3787).contains(&lat));
    // 0.0053° × 0.0027° at 47.377° N: 399.6 m × 300.2 m, less a 20.3 m × 30.0 m barn.
    let area = s.region().area();
    assert!(
        (area - (399.6 * 300.2 - 20.3 * 30.0)).abs() < 200.0,
        "{area}"
    );
    assert_eq!(s.region().polygon().interiors().len(), 1);
    // final.toml keeps the frame: a region in metres with origin_lonlat.
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    assert_eq!(back.geo_frame(), Some(frame));
    assert!((back.region().area() - area).abs() < 1e-6);
}

fn eval_error(path: &Path) -> String {
    let out = gvcover(&["eval", path.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn bad_geojson_exits_2_naming_the_file_feature_and_problem() {
    let keep = |t: String| t;
    // A self-intersecting exterior (two corners swapped: a bow tie).
    let p = field_copy("geo-bowtie", keep, |g| {
        g.replacen(
            "[8.5453, 47.3787], [8.5400, 47.3787]",
            "[8.5400, 47.3787], [8.5453, 47.3787]",
            1,
        )
    });
    let e = eval_error(&p);
    assert!(
        e.contains("field.geojson") && e.contains("feature 0") && e.contains("self-intersecting"),
        "{e}"
    );
    // A hole outside the area.
    let p = field_copy("geo-hole", keep, |g| {
        g.replace("47.37725", "47.39725")
            .replace("47.37752", "47.39752")
    });
    let e = eval_error(&p);
    assert!(
        e.contains("feature 0") && e.contains("ring 1") && e.contains("inside the area"),
        "{e}"
    );
    // Latitude out of range.
    let p = field_copy("geo-range", keep, |g| {
        g.replacen("[8.5453, 47.3760]", "[8.5453, 97.3760]", 1)
    });
    let e = eval_error(&p);
    assert!(
        e.contains("feature 0") && e.contains("position 1") && e.contains("[-90, 90]"),
        "{e}"
    );
    // Not a polygon.
    let p = field_copy("geo-point", keep, |_| {
        r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [8.54, 47.37]}}"#.into()
    });
    let e = eval_error(&p);
    assert!(e.contains("feature 0") && e.contains("Point"), "{e}");
    // An origin 111 km away.
    let p = field_copy(
        "geo-origin",
        |t| {
            t.replace(
                "geojson = \"field.geojson\"",
                "geojson = \"field.geojson\"\norigin_lonlat = [8.54, 48.38]",
            )
        },
        keep,
    );
    let e = eval_error(&p);
    assert!(
        e.contains("region.origin_lonlat") && e.contains("within 50000 m"),
        "{e}"
    );
    // A missing file.
    let p = field_copy(
        "geo-missing",
        |t| t.replace("field.geojson", "nowhere.geojson"),
        keep,
    );
    let e = eval_error(&p);
    assert!(
        e.contains("region.geojson") && e.contains("nowhere.geojson") && e.contains("cannot read"),
        "{e}"
    );
    // Both forms of region.
    let p = field_copy(
        "geo-both",
        |t| {
            t.replace(
                "geojson = \"field.geojson\"",
                "geojson = \"field.geojson\"\nouter = [[0, 0], [1, 0], [1, 1]]",
            )
        },
        keep,
    );
    let e = eval_error(&p);
    assert!(e.contains("not both"), "{e}");
}

#[test]
fn a_no_fly_feature_becomes_a_hole() {
    let p = field_copy(
        "geo-nofly",
        |t| t,
        |g| {
            g.replace(
                "  ]\n}",
                r#"  ,
    {"type": "Feature", "properties": {"gvcover": "no-fly"},
     "geometry": {"type": "Polygon", "coordinates": [[[8.5440, 47.3780], [8.5444, 47.3780], [8.5444, 47.3783], [8.5440, 47.3783], [8.5440, 47.3780]]]}}
  ]
}"#,
            )
        },
    );
    let s = Scenario::load(&p).unwrap();
    assert_eq!(s.region().polygon().interiors().len(), 2);
}

#[test]
fn position_lonlat_places_an_agent_in_the_frame() {
    let p = field_copy(
        "geo-lonlat",
        |t| {
            t.replacen(
                "position = [-160.0, -100.0, 40.0]",
                "position_lonlat = [8.5410, 47.3765, 45.0]",
                1,
            )
        },
        |g| g,
    );
    let s = Scenario::load(&p).unwrap();
    let frame = s.geo_frame().unwrap();
    let gvcover_runner::Swarm::Ptz { agents, .. } = s.swarm() else {
        panic!()
    };
    let q = agents[0].pose.q;
    let back = frame.to_lonlat(q);
    assert!(
        (back[0] - 8.5410).abs() < 1e-9 && (back[1] - 47.3765).abs() < 1e-9,
        "{back:?}"
    );
    assert_eq!(agents[0].pose.z_m, 45.0);
    // Without a geographic region it is an error.
    let e = err(&case1().replacen(
        "position = [0.6, 1.0, 0.5]",
        "position_lonlat = [8.5, 47.3, 0.5]",
        1,
    ));
    assert!(
        e.contains("agents[0].position_lonlat") && e.contains("geographic region"),
        "{e}"
    );
}

#[test]
fn waypoints_come_back_to_the_planned_positions_within_a_centimetre() {
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    let frame = *s.geo_frame().unwrap();
    let out = scratch("wpl");
    export_ok(
        &field_dir().join("field.toml"),
        "waypoints",
        &out,
        &["--hold-s", "30"],
    );
    let gvcover_runner::Swarm::Ptz { agents, .. } = s.swarm() else {
        panic!()
    };
    for (i, a) in agents.iter().enumerate() {
        let text = std::fs::read_to_string(out.join(format!("uav-{i}.waypoints"))).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("QGC WPL 110"));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split('\t').collect()).collect();
        assert!(rows.iter().all(|r| r.len() == 12));
        let commands: Vec<&str> = rows.iter().map(|r| r[3]).collect();
        assert_eq!(commands, ["16", "22", "16", "1000", "531", "20"]);
        let wp = &rows[2];
        assert_eq!(wp[2], "3", "GLOBAL_RELATIVE_ALT");
        assert_eq!(wp[4].parse::<f64>().unwrap(), 30.0, "hold");
        let (lat, lon, alt): (f64, f64, f64) = (
            wp[8].parse().unwrap(),
            wp[9].parse().unwrap(),
            wp[10].parse().unwrap(),
        );
        let q = frame.to_local(lon, lat);
        let d = (q.x - a.pose.q.x).hypot(q.y - a.pose.q.y);
        assert!(d < 0.01, "uav {i}: {d} m");
        assert!((alt - a.pose.z_m).abs() < 0.01);
        // Nadir camera: pitch −90°, yaw 90 (the pan 0 points east).
        assert_eq!(rows[3][4].parse::<f64>().unwrap(), -90.0);
    }
}

#[test]
fn plan_files_have_the_fields_qgroundcontrol_reads() {
    let out = scratch("plan");
    export_ok(&field_dir().join("field.toml"), "qgc-plan", &out, &[]);
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("uav-3.plan")).unwrap()).unwrap();
    // QGroundControl's plan file format: fileType, version 1, groundStation, mission (version 2,
    // firmwareType, vehicleType, cruiseSpeed, hoverSpeed, plannedHomePosition, items), geoFence
    // (version 2, polygons with inclusion and polygon of [lat, lon]), rallyPoints (version 2).
    assert_eq!(v["fileType"], "Plan");
    assert_eq!(v["version"], 1);
    assert_eq!(v["groundStation"], "QGroundControl");
    let m = &v["mission"];
    assert_eq!(m["version"], 2);
    for key in ["firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed"] {
        assert!(m[key].is_number(), "{key}");
    }
    assert_eq!(m["plannedHomePosition"].as_array().unwrap().len(), 3);
    let items = m["items"].as_array().unwrap();
    let commands: Vec<u64> = items
        .iter()
        .map(|i| i["command"].as_u64().unwrap())
        .collect();
    assert_eq!(commands, [22, 16, 1000, 531, 20]);
    for (k, it) in items.iter().enumerate() {
        assert_eq!(it["type"], "SimpleItem");
        assert_eq!(it["doJumpId"], k as u64 + 1);
        assert_eq!(it["autoContinue"], true);
        assert_eq!(it["params"].as_array().unwrap().len(), 7);
        assert!(it["frame"].is_u64());
    }
    assert_eq!(items[1]["frame"], 3);
    assert_eq!(items[1]["AltitudeMode"], 1);
    assert_eq!(items[1]["Altitude"], 40.0);
    assert_eq!(items[1]["params"][0], 60.0, "the default hold");
    let fence = &v["geoFence"];
    assert_eq!(fence["version"], 2);
    let polys = fence["polygons"].as_array().unwrap();
    assert_eq!(polys.len(), 2);
    assert_eq!(polys[0]["inclusion"], true);
    assert_eq!(polys[1]["inclusion"], false);
    let first = &polys[0]["polygon"][0];
    assert!(
        (first[0].as_f64().unwrap() - 47.376).abs() < 1e-6,
        "lat first: {first}"
    );
    assert_eq!(v["rallyPoints"]["version"], 2);
}

#[test]
fn export_refuses_uavs_too_close_naming_the_pair_and_writes_nothing() {
    let p = field_copy(
        "close",
        |t| {
            t.replacen(
                "position = [-130.0, -100.0, 40.0]",
                "position = [-156.0, -100.0, 40.0]",
                1,
            )
        },
        |g| g,
    );
    let out = scratch("close-out");
    let o = export(&p, "waypoints", &out, &[]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("UAVs 0 and 1") && e.contains("4.000 m apart") && e.contains("5.000 m"),
        "{e}"
    );
    assert!(!out.exists(), "nothing is written");
    // A smaller margin lets it through: 4 m ≥ 2 + 2 + 0.
    export_ok(&p, "waypoints", &out, &["--min-separation-m", "0"]);
}

#[test]
fn export_refuses_a_station_over_the_barn() {
    // The barn spans about x ∈ [-15, 5], y ∈ [-13, 17] around the centroid; put agent 2 on it.
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    let barn = &s.region().polygon().interiors()[0].0;
    let (cx, cy) = (barn[0].x + barn[2].x, barn[0].y + barn[2].y);
    let p = field_copy(
        "barn",
        |t| {
            t.replacen(
                "position = [-100.0, -100.0, 40.0]",
                &format!("position = [{}, {}, 40.0]", cx / 2.0, cy / 2.0),
                1,
            )
        },
        |g| g,
    );
    let out = scratch("barn-out");
    let o = export(&p, "qgc-plan", &out, &[]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("UAV 2") && e.contains("no-fly zone 0"), "{e}");
    assert!(!out.exists());
}

#[test]
fn export_of_a_run_and_its_trajectory() {
    let p = field_copy(
        "traj",
        |t| t.replace("duration = 150.0", "duration = 2.0"),
        |g| g,
    );
    let run_dir = p.parent().unwrap().join("run");
    let o = gvcover(&[
        "run",
        p.to_str().unwrap(),
        "--quiet",
        "--out",
        run_dir.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = p.parent().unwrap().join("plans");
    export_ok(&run_dir, "waypoints", &out, &["--trajectory", "5"]);
    let text = std::fs::read_to_string(out.join("uav-0.waypoints")).unwrap();
    // Steps 0, 5 and 10 of the 10-step run: three waypoints, each with gimbal and zoom.
    let waypoints = text
        .lines()
        .filter(|l| l.split('\t').nth(3) == Some("16"))
        .count();
    assert_eq!(waypoints, 1 + 3, "{text}");
    // The last is the run's final pose.
    let fin = Scenario::load(&run_dir.join("final.toml")).unwrap();
    let frame = *fin.geo_frame().unwrap();
    let gvcover_runner::Swarm::Ptz { agents, .. } = fin.swarm() else {
        panic!()
    };
    let last = text
        .lines()
        .rfind(|l| l.split('\t').nth(3) == Some("16"))
        .unwrap();
    let f: Vec<f64> = last.split('\t').map(|x| x.parse().unwrap()).collect();
    let q = frame.to_local(f[9], f[8]);
    assert!((q.x - agents[0].pose.q.x).hypot(q.y - agents[0].pose.q.y) < 0.01);
    // A scenario has no trajectory.
    let o = export(&p, "waypoints", &out, &["--trajectory"]);
    assert_eq!(o.status.code(), Some(2));
    // A scenario without a frame cannot be exported.
    let o = export(
        &scenarios().join("paper/5.2-case1-square.toml"),
        "geojson",
        &out,
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("geographic frame"));
}

#[test]
fn coverage_geojson_has_every_kind_and_closed_counter_clockwise_rings() {
    let out = scratch("geojson");
    export_ok(&field_dir().join("field.toml"), "geojson", &out, &[]);
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("coverage.geojson")).unwrap()).unwrap();
    assert_eq!(v["type"], "FeatureCollection");
    let features = v["features"].as_array().unwrap();
    let count = |k: &str| {
        features
            .iter()
            .filter(|f| f["properties"]["kind"] == k)
            .count()
    };
    assert_eq!(count("region"), 1);
    assert_eq!(count("hole"), 1);
    for k in ["cell", "footprint", "guaranteed_footprint", "position"] {
        assert_eq!(count(k), 8, "{k}");
    }
    assert_eq!(count("neutral"), 1);
    for f in features {
        assert!(f["properties"].get("agent").is_some());
        let g = &f["geometry"];
        let polys: Vec<&serde_json::Value> = match g["type"].as_str() {
            Some("Polygon") => vec![&g["coordinates"]],
            Some("MultiPolygon") => g["coordinates"].as_array().unwrap().iter().collect(),
            _ => vec![],
        };
        for p in polys {
            for (r, ring) in p.as_array().unwrap().iter().enumerate() {
                let pts: Vec<(f64, f64)> = ring
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|c| (c[0].as_f64().unwrap(), c[1].as_f64().unwrap()))
                    .collect();
                assert_eq!(pts.first(), pts.last(), "closed");
                let a2: f64 = pts
                    .windows(2)
                    .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
                    .sum();
                assert_eq!(a2 > 0.0, r == 0, "right-hand rule: exterior ccw, holes cw");
            }
        }
    }
    let kml = out.join("k");
    let o = export(&field_dir().join("field.toml"), "kml", &kml, &[]);
    assert_eq!(o.status.code(), Some(0));
    let text = std::fs::read_to_string(kml.join("coverage.kml")).unwrap();
    assert!(
        text.starts_with("<?xml")
            && text.contains("<kml xmlns=\"http://www.opengis.net/kml/2.2\">")
    );
    assert_eq!(text.matches("<Placemark>").count(), 1 + 1 + 8 * 4 + 1);
}

#[test]
fn a_real_camera_gives_the_inscribed_cone_and_reports_focal_lengths() {
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    let o = s.optics().expect("[sensor.camera]");
    let gvcover_runner::Swarm::Ptz { camera, agents } = s.swarm() else {
        panic!()
    };
    // The cone inscribed in the 6.17 × 4.55 mm image: atan(2.275 / f).
    let lo = (2.275f64 / 108.0).atan();
    let hi = (2.275f64 / 4.5).atan();
    assert!((camera.limits.half_fov_min_rad - lo).abs() < 1e-12);
    assert!((camera.limits.half_fov_max_rad - hi).abs() < 1e-12);
    // δ = 20° is f = 2.275 / tan 20° = 6.2505 mm.
    let f = o.focal_mm(agents[0].pose.half_fov_rad);
    assert!((f - 2.275 / 20f64.to_radians().tan()).abs() < 1e-9, "{f}");
    let out = gvcover(&[
        "eval",
        field_dir().join("field.toml").to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let reported = v["agents"][0]["focal_mm"].as_f64().unwrap();
    assert!((reported - f).abs() < 1e-9);
    // The plan zooms by focal length (ZOOM_TYPE_FOCAL_LENGTH = 3).
    let dir = scratch("focal");
    let o2 = export(&field_dir().join("field.toml"), "waypoints", &dir, &[]);
    assert_eq!(o2.status.code(), Some(0));
    let text = std::fs::read_to_string(dir.join("uav-0.waypoints")).unwrap();
    let zoom: Vec<&str> = text
        .lines()
        .find(|l| l.split('\t').nth(3) == Some("531"))
        .unwrap()
        .split('\t')
        .collect();
    assert_eq!(zoom[4].parse::<f64>().unwrap(), 3.0);
    assert!((zoom[5].parse::<f64>().unwrap() - f).abs() < 1e-6);
    // Both forms, or a bad camera, are refused.
    let text = std::fs::read_to_string(field_dir().join("field.toml")).unwrap();
    let both = text.replace(
        "[sensor.camera]",
        "half_fov_range_deg = [5.0, 20.0]\n[sensor.camera]",
    );
    let e = Scenario::parse(&both, &field_dir().join("x.toml"))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not both"), "{e}");
    let bad = text.replace(
        "focal_mm_range = [4.5, 108.0]",
        "focal_mm_range = [108.0, 4.5]",
    );
    let e = Scenario::parse(&bad, &field_dir().join("x.toml"))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sensor.camera.focal_mm_range") && e.contains("shortest"),
        "{e}"
    );
    let bad = text.replace("sensor_mm = [6.17, 4.55]", "sensor_mm = [6.17, -4.55]");
    let e = Scenario::parse(&bad, &field_dir().join("x.toml"))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sensor.camera.sensor_mm") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn keep_in_region_moves_an_agent_off_the_barn_and_is_written_back() {
    let s = Scenario::load(&field_dir().join("field.toml")).unwrap();
    assert!(s.control().unwrap().keep_in_region());
    let back = Scenario::parse(&s.to_toml(), &field_dir().join("back.toml")).unwrap();
    assert!(back.control().unwrap().keep_in_region());
    let barn = s.region().polygon().interiors()[0].0.clone();
    let (cx, cy) = (0.5 * (barn[0].x + barn[2].x), 0.5 * (barn[0].y + barn[2].y));
    let p = field_copy(
        "keepin",
        |t| {
            t.replace("duration = 150.0", "duration = 1.0").replacen(
                "position = [-160.0, -100.0, 40.0]",
                &format!("position = [{cx}, {cy}, 40.0]"),
                1,
            )
        },
        |g| g,
    );
    let start = Scenario::load(&p).unwrap();
    let run_dir = p.parent().unwrap().join("run");
    let summary = run_to(&start, &run_dir);
    assert_eq!(summary.steps, 5);
    let fin = Scenario::load(&run_dir.join("final.toml")).unwrap();
    let gvcover_runner::Swarm::Ptz { agents, .. } = fin.swarm() else {
        panic!()
    };
    let q = agents[0].pose.q;
    let (x0, x1) = (barn[0].x.min(barn[2].x), barn[0].x.max(barn[2].x));
    let (y0, y1) = (barn[0].y.min(barn[2].y), barn[0].y.max(barn[2].y));
    let dx = (x0 - q.x).max(0.0).max(q.x - x1);
    let dy = (y0 - q.y).max(0.0).max(q.y - y1);
    assert!(
        dx.hypot(dy) >= 2.0 - 1e-6,
        "{q:?} is {} m from the barn",
        dx.hypot(dy)
    );
}
