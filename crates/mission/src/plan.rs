//! QGroundControl's plan file (JSON, `"fileType": "Plan"`, version 1) and the plain-text
//! `QGC WPL 110` waypoint list, for one agent of a [`Mission`].
//!
//! Both hold the same items (docs/missions.md): take-off at the launch point to the first
//! station's altitude, then per station a `MAV_CMD_NAV_WAYPOINT` (frame `GLOBAL_RELATIVE_ALT`;
//! the hold time on the last station, the vehicle's yaw facing the camera's direction), a
//! `MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW` (pitch from the tilt, yaw from the pan, earth-frame yaw
//! lock) and a `MAV_CMD_SET_CAMERA_ZOOM` (the focal length in mm when the camera's sensor is
//! known, else the horizontal field of view `2δ` in degrees), and last `MAV_CMD_NAV_RETURN_TO_LAUNCH`.
//! The plan also carries the geofence: the region as an inclusion polygon, each hole and no-fly
//! zone as an exclusion polygon.

use serde_json::{Value, json};

use crate::mission::{AgentMission, Mission};

/// `MAV_CMD_NAV_WAYPOINT`.
pub const MAV_CMD_NAV_WAYPOINT: u32 = 16;
/// `MAV_CMD_NAV_RETURN_TO_LAUNCH`.
pub const MAV_CMD_NAV_RETURN_TO_LAUNCH: u32 = 20;
/// `MAV_CMD_NAV_TAKEOFF`.
pub const MAV_CMD_NAV_TAKEOFF: u32 = 22;
/// `MAV_CMD_SET_CAMERA_ZOOM`.
pub const MAV_CMD_SET_CAMERA_ZOOM: u32 = 531;
/// `MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW`.
pub const MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW: u32 = 1000;
/// `MAV_FRAME_GLOBAL` (absolute altitude; the home line of a WPL file).
pub const MAV_FRAME_GLOBAL: u32 = 0;
/// `MAV_FRAME_MISSION` (commands without a position).
pub const MAV_FRAME_MISSION: u32 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT` (altitude above home).
pub const MAV_FRAME_GLOBAL_RELATIVE_ALT: u32 = 3;
/// `GIMBAL_MANAGER_FLAGS_YAW_LOCK`: the yaw is relative to north, not to the vehicle.
pub const GIMBAL_MANAGER_FLAGS_YAW_LOCK: u32 = 16;
/// `ZOOM_TYPE_FOCAL_LENGTH`: the zoom value is a focal length in mm.
pub const ZOOM_TYPE_FOCAL_LENGTH: u32 = 3;
/// `ZOOM_TYPE_HORIZONTAL_FOV`: the zoom value is a horizontal field of view in degrees.
pub const ZOOM_TYPE_HORIZONTAL_FOV: u32 = 4;

/// One mission item: command, frame, the seven parameters (`None` is NaN, "ignore"), and
/// whether it is a navigation item with a position (params 5-7 latitude, longitude, altitude).
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The `MAV_CMD`.
    pub command: u32,
    /// The `MAV_FRAME`.
    pub frame: u32,
    /// Parameters 1-7.
    pub params: [Option<f64>; 7],
}

/// The items of agent `a`'s mission, in order (module docs), without the home position.
pub fn items(mission: &Mission, a: &AgentMission) -> Vec<Item> {
    let mut out = Vec::new();
    let first_z = a.stations.first().map_or(0.0, |s| s.z_m);
    let [lon, lat] = mission.lonlat(a.launch);
    out.push(Item {
        command: MAV_CMD_NAV_TAKEOFF,
        frame: MAV_FRAME_GLOBAL_RELATIVE_ALT,
        params: [
            Some(0.0),
            None,
            None,
            None,
            Some(lat),
            Some(lon),
            Some(first_z),
        ],
    });
    let last = a.stations.len().saturating_sub(1);
    for (k, s) in a.stations.iter().enumerate() {
        let [lon, lat] = mission.lonlat(s.q);
        let hold = if k == last { mission.hold_s } else { 0.0 };
        out.push(Item {
            command: MAV_CMD_NAV_WAYPOINT,
            frame: MAV_FRAME_GLOBAL_RELATIVE_ALT,
            params: [
                Some(hold),
                Some(0.0),
                Some(0.0),
                Some(s.gimbal_yaw_deg()),
                Some(lat),
                Some(lon),
                Some(s.z_m),
            ],
        });
        out.push(Item {
            command: MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW,
            frame: MAV_FRAME_MISSION,
            params: [
                Some(s.gimbal_pitch_deg()),
                Some(s.gimbal_yaw_signed_deg()),
                None,
                None,
                Some(f64::from(GIMBAL_MANAGER_FLAGS_YAW_LOCK)),
                Some(0.0),
                Some(0.0),
            ],
        });
        let (kind, value) = match s.focal_mm {
            Some(f) => (ZOOM_TYPE_FOCAL_LENGTH, f),
            None => (ZOOM_TYPE_HORIZONTAL_FOV, 2.0 * s.half_fov_rad.to_degrees()),
        };
        out.push(Item {
            command: MAV_CMD_SET_CAMERA_ZOOM,
            frame: MAV_FRAME_MISSION,
            params: [
                Some(f64::from(kind)),
                Some(value),
                None,
                None,
                None,
                None,
                None,
            ],
        });
    }
    out.push(Item {
        command: MAV_CMD_NAV_RETURN_TO_LAUNCH,
        frame: MAV_FRAME_MISSION,
        params: [None, None, None, None, None, None, None],
    });
    out
}

fn param(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |x| json!(x))
}

/// A polygon as QGC writes it: `[[lat, lon], …]`, not closed.
fn qgc_polygon(mission: &Mission, ring: &[gvcover_geometry::Coord<f64>]) -> Value {
    Value::Array(
        ring.iter()
            .map(|p| {
                let [lon, lat] = mission.lonlat(*p);
                json!([lat, lon])
            })
            .collect(),
    )
}

/// Agent `a`'s QGroundControl plan (module docs).
pub fn qgc_plan(mission: &Mission, a: &AgentMission) -> Value {
    let items: Vec<Value> = items(mission, a)
        .iter()
        .enumerate()
        .map(|(k, it)| {
            let mut v = json!({
                "type": "SimpleItem",
                "autoContinue": true,
                "command": it.command,
                "doJumpId": k + 1,
                "frame": it.frame,
                "params": it.params.iter().map(|p| param(*p)).collect::<Vec<_>>(),
            });
            if it.frame == MAV_FRAME_GLOBAL_RELATIVE_ALT {
                v["AMSLAltAboveTerrain"] = Value::Null;
                v["Altitude"] = param(it.params[6]);
                v["AltitudeMode"] = json!(1);
            }
            v
        })
        .collect();
    let [lon, lat] = mission.lonlat(a.launch);
    let mut polygons = vec![json!({
        "inclusion": true,
        "polygon": qgc_polygon(mission, &mission.outer),
        "version": 1,
    })];
    for h in &mission.holes {
        polygons.push(json!({
            "inclusion": false,
            "polygon": qgc_polygon(mission, h),
            "version": 1,
        }));
    }
    json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": 12,
            "vehicleType": 2,
            "cruiseSpeed": mission.speed_m_s,
            "hoverSpeed": mission.speed_m_s,
            "globalPlanAltitudeMode": 1,
            "plannedHomePosition": [lat, lon, 0.0],
            "items": items,
        },
        "geoFence": {
            "version": 2,
            "circles": [],
            "polygons": polygons,
        },
        "rallyPoints": {
            "version": 2,
            "points": [],
        },
    })
}

/// A number as a WPL field: NaN for "ignore", otherwise enough digits for 0.1 mm in latitude
/// and longitude.
fn field(v: Option<f64>) -> String {
    match v {
        None => "nan".to_string(),
        Some(x) => format!("{x:.10}"),
    }
}

/// Agent `a`'s mission as a `QGC WPL 110` file: the header, the home position (line 0, frame
/// `GLOBAL`, altitude 0), then the items of [`items`], tab-separated.
pub fn waypoints(mission: &Mission, a: &AgentMission) -> String {
    let mut out = String::from("QGC WPL 110\n");
    let [lon, lat] = mission.lonlat(a.launch);
    let line = |seq: usize, current: u32, it: &Item| -> String {
        let p: Vec<String> = it.params.iter().map(|v| field(*v)).collect();
        format!(
            "{seq}\t{current}\t{}\t{}\t{}\t1\n",
            it.frame,
            it.command,
            p.join("\t")
        )
    };
    out.push_str(&line(
        0,
        1,
        &Item {
            command: MAV_CMD_NAV_WAYPOINT,
            frame: MAV_FRAME_GLOBAL,
            params: [
                Some(0.0),
                Some(0.0),
                Some(0.0),
                Some(0.0),
                Some(lat),
                Some(lon),
                Some(0.0),
            ],
        },
    ));
    for (k, it) in items(mission, a).iter().enumerate() {
        out.push_str(&line(k + 1, 0, it));
    }
    out
}
