//! The scenario file format, version 1, exactly as written in the file.
//!
//! These types mirror the TOML tables one to one. Every field is optional here, even the required
//! ones, so that a missing field is reported by validation together with every other problem of
//! the file instead of stopping the deserializer at the first one; and every value carries its
//! byte span, so that validation can say where a bad value is. Unknown fields are rejected.
//! Validation into the typed [`Scenario`](crate::Scenario) lives in `validate.rs`.

use serde::Deserialize;
use toml::Spanned;

/// A number with its location in the file.
pub(crate) type Num = Spanned<f64>;

/// A list of numbers (a point, a range) with its location.
pub(crate) type NumList = Spanned<Vec<Num>>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScenario {
    pub(crate) name: Option<Spanned<String>>,
    pub(crate) description: Option<Spanned<String>>,
    pub(crate) region: Option<Spanned<RawRegion>>,
    pub(crate) density: Option<Spanned<RawDensity>>,
    pub(crate) sensor: Option<Spanned<RawSensor>>,
    pub(crate) uncertainty: Option<Spanned<RawUncertainty>>,
    pub(crate) partition: Option<Spanned<RawPartition>>,
    pub(crate) agents: Option<Spanned<Vec<Spanned<RawAgent>>>>,
    /// `agents_csv = "agents.csv"`: the agents as the rows of a CSV file, relative to the
    /// scenario file (`agents_csv.rs`), instead of `[[agents]]`.
    pub(crate) agents_csv: Option<Spanned<String>>,
    pub(crate) control: Option<Spanned<RawControl>>,
    pub(crate) vehicle: Option<Spanned<RawVehicle>>,
    pub(crate) events: Option<Spanned<Vec<Spanned<RawEvent>>>>,
    /// Take-off (issue 16): every agent starts on a grid around this point, `[x, y]` metres.
    pub(crate) launch: Option<NumList>,
    /// Take-off (issue 16): the launch point as `[lon, lat]`, degrees.
    pub(crate) launch_lonlat: Option<NumList>,
    /// Take-off (issue 16): the gap between neighbours' uncertainty disks on the launch grid.
    pub(crate) launch_margin_m: Option<Num>,
    /// `[noise]`: noisy localisation in runs (noise.rs).
    pub(crate) noise: Option<Spanned<crate::noise::RawNoise>>,
    /// `[communication]`: a limited communication range in runs (communication.rs).
    pub(crate) communication: Option<Spanned<crate::communication::RawCommunication>>,
}

/// `[region]`: rings of `[x, y]` vertices in metres.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRegion {
    pub(crate) outer: Option<Spanned<Vec<NumList>>>,
    pub(crate) holes: Option<Spanned<Vec<Spanned<Vec<NumList>>>>>,
    /// A GeoJSON file (relative to the scenario) instead of `outer`/`holes` (issue 16).
    pub(crate) geojson: Option<Spanned<String>>,
    /// The local frame's origin, `[lon, lat]` in degrees (issue 16).
    pub(crate) origin_lonlat: Option<NumList>,
}

/// `density.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum DensityKind {
    Uniform,
    Gaussian,
    /// A weighted sum of Gaussians (issue 16).
    Mixture,
    /// A piecewise-constant grid from a GeoTIFF, a CSV file or inline values (issue 16).
    Raster,
}

/// `[density]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDensity {
    pub(crate) kind: Option<Spanned<DensityKind>>,
    pub(crate) mean: Option<NumList>,
    pub(crate) covariance: Option<Spanned<Vec<NumList>>>,
    /// `kind = "mixture"`: the Gaussians, `{ weight, mean or mean_lonlat, sigma or covariance }`.
    pub(crate) components: Option<Spanned<Vec<Spanned<RawComponent>>>>,
    /// `kind = "raster"`: a single-band GeoTIFF, relative to the scenario.
    pub(crate) geotiff: Option<Spanned<String>>,
    /// `kind = "raster"`: a CSV grid (rows from north to south), relative to the scenario.
    pub(crate) csv: Option<Spanned<String>>,
    /// `kind = "raster"`: the grid's values inline, rows from north to south.
    pub(crate) values: Option<Spanned<Vec<NumList>>>,
    /// `kind = "raster"` with `csv` or `values`: the cell size `[dx, dy]`, metres.
    pub(crate) cell_m: Option<NumList>,
    /// `kind = "raster"` with `csv` or `values`: the grid's south-west corner `[x, y]`, metres.
    pub(crate) origin: Option<NumList>,
    /// `kind = "raster"` with `csv` or `values`: the south-west corner `[lon, lat]`, degrees.
    pub(crate) origin_lonlat: Option<NumList>,
}

/// One `[density] components` entry of a mixture.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawComponent {
    pub(crate) weight: Option<Num>,
    pub(crate) mean: Option<NumList>,
    pub(crate) mean_lonlat: Option<NumList>,
    pub(crate) sigma: Option<NumList>,
    pub(crate) covariance: Option<Spanned<Vec<NumList>>>,
}

/// `sensor.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum SensorKind {
    Ptz,
    Disk,
}

/// `sensor.footprint` and `sensor.erosion`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ModelChoice {
    Paper,
    Exact,
}

/// `[sensor]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSensor {
    pub(crate) kind: Option<Spanned<SensorKind>>,
    pub(crate) altitude_range: Option<NumList>,
    pub(crate) tilt_max_deg: Option<Num>,
    pub(crate) half_fov_range_deg: Option<NumList>,
    pub(crate) footprint: Option<Spanned<ModelChoice>>,
    pub(crate) erosion: Option<Spanned<ModelChoice>>,
    /// `[sensor.camera]` instead of `half_fov_range_deg` (issue 16).
    pub(crate) camera: Option<Spanned<RawCamera>>,
}

/// `[sensor.camera]`: the sensor size and the zoom range, millimetres.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCamera {
    pub(crate) sensor_mm: Option<NumList>,
    pub(crate) focal_mm_range: Option<NumList>,
}

/// `[uncertainty]`, and an agent's `uncertainty = { … }` override.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawUncertainty {
    pub(crate) horizontal: Option<Num>,
    pub(crate) vertical: Option<Num>,
}

/// `partition.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum PartitionKind {
    Quality,
    Gv,
    Voronoi,
    /// The additively weighted GV partition (disk sensors).
    Awgv,
}

/// `[partition]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPartition {
    pub(crate) kind: Option<Spanned<PartitionKind>>,
}

/// One `[[agents]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAgent {
    pub(crate) position: Option<NumList>,
    /// With a launch point (issue 16): the agent's altitude there, metres (PTZ sensors).
    pub(crate) altitude_m: Option<Num>,
    pub(crate) pan_deg: Option<Num>,
    pub(crate) tilt_deg: Option<Num>,
    pub(crate) half_fov_deg: Option<Num>,
    pub(crate) radius: Option<Num>,
    pub(crate) uncertainty: Option<Spanned<RawUncertainty>>,
    /// `[lon, lat, alt_m]` instead of `position` (issue 16).
    pub(crate) position_lonlat: Option<NumList>,
}

/// `control.law`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum LawKind {
    Gradient,
    Centroid,
}

/// `[control]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawControl {
    pub(crate) law: Option<Spanned<LawKind>>,
    pub(crate) dt: Option<Num>,
    pub(crate) duration: Option<Num>,
    pub(crate) monotone: Option<Spanned<bool>>,
    pub(crate) gains: Option<Spanned<RawGains>>,
    pub(crate) limits: Option<Spanned<RawLimits>>,
    /// Keep every uncertainty disk in the region and out of its holes (issue 16).
    pub(crate) keep_in_region: Option<Spanned<bool>>,
    /// Keep the agents' uncertainty disks apart at every step (issue 17 part 5).
    pub(crate) avoid_collisions: Option<Spanned<bool>>,
    /// What overlapping uncertainty disks do (issue 17 part 5).
    pub(crate) overlap: Option<Spanned<OverlapKind>>,
}

/// `control.overlap`: what agents whose uncertainty disks overlap do (issue 17 part 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum OverlapKind {
    Paper,
    Separate,
}

/// `control.gains.scale`: how the gains are read (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum GainScaleKind {
    Absolute,
    Region,
}

/// `[control.limits]`: per-step caps on the motion (every field optional).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLimits {
    pub(crate) horizontal_speed: Option<Num>,
    pub(crate) climb_rate: Option<Num>,
    pub(crate) descent_rate: Option<Num>,
    pub(crate) pan_rate_deg_s: Option<Num>,
    pub(crate) tilt_rate_deg_s: Option<Num>,
    pub(crate) zoom_rate_deg_s: Option<Num>,
}

/// `[control.gains]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGains {
    pub(crate) scale: Option<Spanned<GainScaleKind>>,
    pub(crate) xy: Option<Num>,
    pub(crate) z: Option<Num>,
    pub(crate) pan: Option<Num>,
    pub(crate) tilt: Option<Num>,
    pub(crate) zoom: Option<Num>,
}

/// `[vehicle]`: the quadrotor that flies each PTZ agent's planned set-points (every field optional;
/// an empty table flies the default vehicle).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVehicle {
    pub(crate) mass_kg: Option<Num>,
    pub(crate) inertia_kg_m2: Option<NumList>,
    pub(crate) max_thrust_n: Option<Num>,
    pub(crate) inner_dt: Option<Num>,
    pub(crate) max_speed: Option<Num>,
    pub(crate) max_acceleration: Option<Num>,
    pub(crate) gains: Option<Spanned<RawVehicleGains>>,
}

/// `[vehicle.gains]`: the geometric controller's gains (default: scaled to the vehicle).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVehicleGains {
    pub(crate) position: Option<Num>,
    pub(crate) velocity: Option<Num>,
    pub(crate) attitude: Option<Num>,
    pub(crate) angular_rate: Option<Num>,
}

/// One `[[events]]` entry: agents that fail at a time of a run.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEvent {
    pub(crate) at_s: Option<Num>,
    pub(crate) fail: Option<Spanned<Vec<Spanned<i64>>>>,
}
