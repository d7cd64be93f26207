//! Writing a [`Scenario`] back as a scenario file (format version 1), for `final.toml`.
//!
//! The written file is valid and reads back to the same scenario up to the rounding of angles
//! between radians and degrees. Every agent gets its own `uncertainty` table, so no default has to
//! be reconstructed. Angles at a limit are written as the file's own limit value (a clamped angle
//! equals its limit in radians exactly, but `to_degrees` of it can differ from the file's degrees
//! in the last bit, which would make the written file invalid).

use gvcover_geometry::{Coord, Density};
use gvcover_sensing::{ErosionMode, FootprintModel};
use toml::{Table, Value};

use crate::scenario::DegreeLimits;
use crate::{Scenario, Swarm};
use gvcover_partition::DiskPartitionKind;

fn float(v: f64) -> Value {
    Value::Float(v)
}

fn point(p: Coord<f64>) -> Value {
    Value::Array(vec![float(p.x), float(p.y)])
}

fn ring(points: &[Coord<f64>]) -> Value {
    Value::Array(points.iter().copied().map(point).collect())
}

fn table(entries: impl IntoIterator<Item = (&'static str, Value)>) -> Value {
    Value::Table(
        entries
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect(),
    )
}

/// `rad` in degrees, for an angle limited to `[lo_rad, hi_rad]`, which the file wrote as
/// `[lo_deg, hi_deg]`: an angle at a limit is written as the file's limit, and no angle is written
/// outside the file's limits.
fn degrees(rad: f64, (lo_rad, hi_rad): (f64, f64), (lo_deg, hi_deg): (f64, f64)) -> f64 {
    if rad <= lo_rad {
        lo_deg
    } else if rad >= hi_rad {
        hi_deg
    } else {
        rad.to_degrees().clamp(lo_deg, hi_deg)
    }
}

/// `[control.limits]` with the finite limits, in the file's units; `None` when nothing is limited.
fn limits_table(l: &crate::MotionLimits, ptz: bool) -> Option<Value> {
    let mut entries = Vec::new();
    let mut put = |name: &'static str, v: f64| {
        if v.is_finite() {
            entries.push((name, float(v)));
        }
    };
    put("horizontal_speed", l.horizontal_speed_m_s);
    if ptz {
        put("climb_rate", l.climb_m_s);
        put("descent_rate", l.descent_m_s);
        put("pan_rate_deg_s", l.pan_rate_rad_s.to_degrees());
        put("tilt_rate_deg_s", l.tilt_rate_rad_s.to_degrees());
        put("zoom_rate_deg_s", l.zoom_rate_rad_s.to_degrees());
    }
    (!entries.is_empty()).then(|| table(entries))
}

impl Scenario {
    /// The scenario as the text of a scenario file.
    ///
    /// ```
    /// use gvcover_runner::Scenario;
    /// let text = "name = \"one\"\n[region]\nouter = [[0, 0], [2, 0], [2, 2], [0, 2]]\n\
    ///             [sensor]\nkind = \"disk\"\n[[agents]]\nposition = [1, 1]\nradius = 0.5\n";
    /// let s = Scenario::parse(text, "one.toml".as_ref()).unwrap();
    /// let back = Scenario::parse(&s.to_toml(), "again.toml".as_ref()).unwrap();
    /// assert_eq!(back, s);
    /// ```
    pub fn to_toml(&self) -> String {
        // Serialising a table of plain values cannot fail; an empty string would still be an
        // invalid scenario rather than a panic.
        toml::to_string(&self.toml_table()).unwrap_or_default()
    }

    /// The scenario file as a TOML table, with its agents as `[[agents]]` tables.
    fn toml_table(&self) -> Table {
        let mut root = Table::new();
        root.insert("name".into(), Value::String(self.name.clone()));
        if let Some(d) = &self.description {
            root.insert("description".into(), Value::String(d.clone()));
        }
        let polygon = self.region.polygon();
        let holes: Vec<Value> = polygon
            .interiors()
            .iter()
            .map(|h| ring(&h.0[..h.0.len().saturating_sub(1)]))
            .collect();
        let mut region = vec![
            ("outer", ring(self.region.outer())),
            ("holes", Value::Array(holes)),
        ];
        if let Some(f) = &self.frame {
            let [lon, lat] = f.origin_lonlat();
            region.push(("origin_lonlat", Value::Array(vec![float(lon), float(lat)])));
        }
        root.insert("region".into(), table(region));
        let density = match &self.density {
            Density::Uniform => table([("kind", Value::String("uniform".into()))]),
            Density::Gaussian(g) => table([
                ("kind", Value::String("gaussian".into())),
                ("mean", point(g.mean)),
                (
                    "covariance",
                    Value::Array(
                        g.covariance
                            .iter()
                            .map(|row| Value::Array(row.iter().copied().map(float).collect()))
                            .collect(),
                    ),
                ),
            ]),
            // Importance maps (issue 16): the mixture's components, the raster's values inline
            // (rows from north to south), so that the file stands alone.
            Density::Mixture(m) => table([
                ("kind", Value::String("mixture".into())),
                (
                    "components",
                    Value::Array(
                        m.components()
                            .iter()
                            .map(|(w, g)| {
                                table([
                                    ("weight", float(*w)),
                                    ("mean", point(g.mean)),
                                    (
                                        "covariance",
                                        Value::Array(
                                            g.covariance
                                                .iter()
                                                .map(|row| {
                                                    Value::Array(
                                                        row.iter().copied().map(float).collect(),
                                                    )
                                                })
                                                .collect(),
                                        ),
                                    ),
                                ])
                            })
                            .collect(),
                    ),
                ),
            ]),
            Density::Raster(r) => {
                let l = r.lines();
                let rows: Vec<Value> = r
                    .values()
                    .chunks(l.columns)
                    .rev()
                    .map(|row| Value::Array(row.iter().copied().map(float).collect()))
                    .collect();
                table([
                    ("kind", Value::String("raster".into())),
                    (
                        "cell_m",
                        Value::Array(vec![float(l.cell.x), float(l.cell.y)]),
                    ),
                    ("origin", point(l.origin)),
                    ("values", Value::Array(rows)),
                ])
            }
        };
        root.insert("density".into(), density);

        let limits = self.degree_limits.unwrap_or(DegreeLimits {
            tilt_max: 90.0,
            half_fov: (0.0, 90.0),
        });
        let agents: Vec<Value> = match &self.swarm {
            Swarm::Ptz { camera, agents } => {
                let l = camera.limits;
                let model =
                    |exact: bool| Value::String(if exact { "exact" } else { "paper" }.into());
                root.insert(
                    "sensor".into(),
                    table([
                        ("kind", Value::String("ptz".into())),
                        (
                            "altitude_range",
                            Value::Array(vec![float(l.z_min_m), float(l.z_max_m)]),
                        ),
                        ("tilt_max_deg", float(limits.tilt_max)),
                        match &self.optics {
                            Some(o) => (
                                "camera",
                                table([
                                    (
                                        "sensor_mm",
                                        Value::Array(vec![
                                            float(o.sensor_mm[0]),
                                            float(o.sensor_mm[1]),
                                        ]),
                                    ),
                                    (
                                        "focal_mm_range",
                                        Value::Array(vec![
                                            float(o.focal_mm_range[0]),
                                            float(o.focal_mm_range[1]),
                                        ]),
                                    ),
                                ]),
                            ),
                            None => (
                                "half_fov_range_deg",
                                Value::Array(vec![
                                    float(limits.half_fov.0),
                                    float(limits.half_fov.1),
                                ]),
                            ),
                        },
                        (
                            "footprint",
                            model(camera.footprint == FootprintModel::Exact),
                        ),
                        ("erosion", model(camera.erosion == ErosionMode::Exact)),
                    ]),
                );
                root.insert(
                    "partition".into(),
                    table([("kind", Value::String("quality".into()))]),
                );
                agents
                    .iter()
                    .map(|a| {
                        let p = &a.pose;
                        table([
                            (
                                "position",
                                Value::Array(vec![float(p.q.x), float(p.q.y), float(p.z_m)]),
                            ),
                            ("pan_deg", float(p.pan_rad.to_degrees())),
                            (
                                "tilt_deg",
                                float(degrees(
                                    p.tilt_rad,
                                    (-l.tilt_max_rad, l.tilt_max_rad),
                                    (-limits.tilt_max, limits.tilt_max),
                                )),
                            ),
                            (
                                "half_fov_deg",
                                float(degrees(
                                    p.half_fov_rad,
                                    (l.half_fov_min_rad, l.half_fov_max_rad),
                                    limits.half_fov,
                                )),
                            ),
                            (
                                "uncertainty",
                                table([
                                    ("horizontal", float(a.uncertainty.horizontal_m)),
                                    ("vertical", float(a.uncertainty.vertical_m)),
                                ]),
                            ),
                        ])
                    })
                    .collect()
            }
            Swarm::Disk { partition, agents } => {
                root.insert(
                    "sensor".into(),
                    table([("kind", Value::String("disk".into()))]),
                );
                let kind = match partition {
                    DiskPartitionKind::Gv => "gv",
                    DiskPartitionKind::Voronoi => "voronoi",
                    DiskPartitionKind::Awgv => "awgv",
                };
                root.insert(
                    "partition".into(),
                    table([("kind", Value::String(kind.into()))]),
                );
                agents
                    .iter()
                    .map(|a| {
                        table([
                            ("position", point(a.q)),
                            ("radius", float(a.radius_m)),
                            (
                                "uncertainty",
                                table([("horizontal", float(a.uncertainty_m))]),
                            ),
                        ])
                    })
                    .collect()
            }
        };
        if let Some(c) = &self.control {
            let g = c.gains();
            let mut gains = vec![
                ("scale", Value::String(c.gain_scale().name().into())),
                ("xy", float(g.xy)),
            ];
            if matches!(self.swarm, Swarm::Ptz { .. }) {
                gains.extend([
                    ("z", float(g.z)),
                    ("pan", float(g.pan)),
                    ("tilt", float(g.tilt)),
                    ("zoom", float(g.zoom)),
                ]);
            }
            let law = c.law().name();
            let mut control = vec![
                ("law", Value::String(law.into())),
                ("dt", float(c.dt_s())),
                ("duration", float(c.duration_s())),
                ("monotone", Value::Boolean(c.monotone())),
                ("gains", table(gains)),
            ];
            let limits = limits_table(&c.limits(), matches!(self.swarm, Swarm::Ptz { .. }));
            if let Some(l) = limits {
                control.push(("limits", l));
            }
            if c.keep_in_region() {
                control.push(("keep_in_region", Value::Boolean(true)));
            }
            if c.avoid_collisions() {
                control.push(("avoid_collisions", Value::Boolean(true)));
            }
            if c.overlap() != gvcover_control::OverlapPolicy::Paper {
                control.push(("overlap", Value::String(c.overlap().name().into())));
            }
            root.insert("control".into(), table(control));
        }
        if let Some(v) = &self.vehicle {
            let p = &v.params;
            let i = p.inertia_kg_m2;
            let g = &v.gains;
            root.insert(
                "vehicle".into(),
                table([
                    ("mass_kg", float(p.mass_kg)),
                    (
                        "inertia_kg_m2",
                        Value::Array(vec![float(i[(0, 0)]), float(i[(1, 1)]), float(i[(2, 2)])]),
                    ),
                    ("max_thrust_n", float(p.max_thrust_n)),
                    ("inner_dt", float(v.inner_dt_s)),
                    ("max_speed", float(v.max_speed_m_s)),
                    ("max_acceleration", float(v.max_acceleration_m_s2)),
                    (
                        "gains",
                        table([
                            ("position", float(g.position)),
                            ("velocity", float(g.velocity)),
                            ("attitude", float(g.attitude)),
                            ("angular_rate", float(g.angular_rate)),
                        ]),
                    ),
                ]),
            );
        }
        if let Some(n) = &self.noise {
            root.insert(
                "noise".into(),
                table([(
                    "localisation",
                    table([
                        ("kind", Value::String(n.distribution.name().into())),
                        (
                            "seed",
                            Value::Integer(i64::try_from(n.seed).unwrap_or(i64::MAX)),
                        ),
                    ]),
                )]),
            );
        }
        if let Some(c) = &self.communication {
            root.insert(
                "communication".into(),
                table([("range_m", float(c.range_m))]),
            );
        }
        root.insert("agents".into(), Value::Array(agents));
        root
    }
}

// `agents_csv` (issue 15): a scenario whose agents came from a CSV file is written back as a
// scenario file naming a CSV file of its agents.

/// The name of the agents' CSV file a run writes beside `final.toml` for a scenario whose agents
/// came from `agents_csv`.
pub const FINAL_AGENTS_CSV: &str = "final-agents.csv";

impl Scenario {
    /// Whether the scenario's agents were read from an `agents_csv` file.
    pub fn agents_from_csv(&self) -> bool {
        self.agents_from_csv
    }

    /// The scenario as the text of a scenario file with `agents_csv = "<csv_name>"`, and the text
    /// of that CSV file: the agents [`Scenario::to_toml`] writes as `[[agents]]` tables (the same
    /// values, angles at a limit written as the limit), one row each.
    ///
    /// ```
    /// use gvcover_runner::Scenario;
    /// let text = "name = \"one\"\n[region]\nouter = [[0, 0], [2, 0], [2, 2], [0, 2]]\n\
    ///             [sensor]\nkind = \"disk\"\n[[agents]]\nposition = [1, 1]\nradius = 0.5\n";
    /// let s = Scenario::parse(text, "one.toml".as_ref()).unwrap();
    /// let (toml, csv) = s.to_toml_with_agents_csv("agents.csv");
    /// assert!(toml.contains("agents_csv = \"agents.csv\""));
    /// assert_eq!(csv, "x,y,radius,uncertainty_horizontal\n1,1,0.5,0\n");
    /// ```
    pub fn to_toml_with_agents_csv(&self, csv_name: &str) -> (String, String) {
        let mut table = self.toml_table();
        let agents = match table.remove("agents") {
            Some(Value::Array(agents)) => agents,
            _ => Vec::new(),
        };
        let rows: Vec<Vec<(&'static str, f64)>> = agents.iter().map(csv_row).collect();
        // `agents_csv` is a plain value: it goes before the tables.
        let mut root = Table::new();
        for key in ["name", "description"] {
            if let Some(v) = table.remove(key) {
                root.insert(key.into(), v);
            }
        }
        root.insert("agents_csv".into(), Value::String(csv_name.into()));
        root.extend(table);
        (
            toml::to_string(&root).unwrap_or_default(),
            crate::agents_csv::write_rows(&rows),
        )
    }
}

/// One `[[agents]]` table of [`Scenario::toml_table`] as the `(column, value)` pairs of its CSV
/// row.
fn csv_row(agent: &Value) -> Vec<(&'static str, f64)> {
    let number = |v: Option<&Value>| match v {
        Some(Value::Float(f)) => Some(*f),
        Some(Value::Integer(i)) => Some(*i as f64),
        _ => None,
    };
    let mut row = Vec::new();
    let Some(t) = agent.as_table() else {
        return row;
    };
    if let Some(Value::Array(p)) = t.get("position") {
        for (column, v) in ["x", "y", "z"].into_iter().zip(p) {
            row.extend(number(Some(v)).map(|v| (column, v)));
        }
    }
    for column in ["pan_deg", "tilt_deg", "half_fov_deg", "radius"] {
        row.extend(number(t.get(column)).map(|v| (column, v)));
    }
    if let Some(u) = t.get("uncertainty").and_then(Value::as_table) {
        for (column, key) in [
            ("uncertainty_horizontal", "horizontal"),
            ("uncertainty_vertical", "vertical"),
        ] {
            row.extend(number(u.get(key)).map(|v| (column, v)));
        }
    }
    row
}

/// Writes `final.toml` (and `final-agents.csv` for agents that came from a CSV file) into `dir`.
pub(crate) fn write_final_scenario(
    dir: &std::path::Path,
    scenario: &Scenario,
) -> std::io::Result<()> {
    if scenario.agents_from_csv() {
        let (toml, csv) = scenario.to_toml_with_agents_csv(FINAL_AGENTS_CSV);
        crate::output::write_file(dir, FINAL_AGENTS_CSV, csv.as_bytes())?;
        crate::output::write_file(dir, "final.toml", toml.as_bytes())?;
    } else {
        crate::output::write_file(dir, "final.toml", scenario.to_toml().as_bytes())?;
    }
    Ok(())
}
