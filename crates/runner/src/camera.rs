//! `[sensor.camera]` (issue 16): a real camera's sensor size and zoom range instead of raw
//! half-field-of-view limits.
//!
//! The paper's footprint is a circular cone of half angle `δ`. A rectangular image of sensor
//! `w × h` mm behind a lens of focal length `f` sees the pyramid of half angles `atan(w / 2f)` and
//! `atan(h / 2f)`; the largest circular cone inside it has `δ = atan(min(w, h) / 2f)`. Every
//! ground point of that cone's footprint is in the image, so the guaranteed footprint computed
//! with it stays guaranteed (conservative: the image's corners see more). The zoom range
//! `[f_min, f_max]` gives `δ ∈ [atan(s / 2 f_max), atan(s / 2 f_min)]`, `s = min(w, h)`.

/// A camera's optics: its sensor and its zoom range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraOptics {
    /// Sensor width and height, millimetres.
    pub sensor_mm: [f64; 2],
    /// Shortest and longest focal length, millimetres.
    pub focal_mm_range: [f64; 2],
}

impl CameraOptics {
    /// Half the shorter side of the sensor, millimetres.
    fn half_short_side_mm(&self) -> f64 {
        0.5 * self.sensor_mm[0].min(self.sensor_mm[1])
    }

    /// The half field of view of the inscribed cone at focal length `f_mm`, radians.
    pub fn half_fov_rad(&self, f_mm: f64) -> f64 {
        (self.half_short_side_mm() / f_mm).atan()
    }

    /// The focal length whose inscribed cone has half field of view `delta_rad`, millimetres.
    pub fn focal_mm(&self, delta_rad: f64) -> f64 {
        self.half_short_side_mm() / delta_rad.tan()
    }

    /// `[δ_min, δ_max]` in degrees: the longest focal length gives the narrowest cone.
    pub fn half_fov_range_deg(&self) -> (f64, f64) {
        (
            self.half_fov_rad(self.focal_mm_range[1]).to_degrees(),
            self.half_fov_rad(self.focal_mm_range[0]).to_degrees(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn survey_camera_gives_1_2_to_26_8_degrees() {
        let c = CameraOptics {
            sensor_mm: [6.17, 4.55],
            focal_mm_range: [4.5, 108.0],
        };
        let (lo, hi) = c.half_fov_range_deg();
        assert!((lo - (2.275f64 / 108.0).atan().to_degrees()).abs() < 1e-12);
        assert!((hi - 26.8191).abs() < 1e-3, "{hi}");
        assert!((c.focal_mm(c.half_fov_rad(35.0)) - 35.0).abs() < 1e-9);
    }
}
