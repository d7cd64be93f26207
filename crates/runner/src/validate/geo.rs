//! Geographic input (issue 16): `[region] geojson = "…"` with `origin_lonlat`, and agents'
//! `position_lonlat`. The area is read and converted by `gvcover-mission`; this module reads the
//! file (relative to the scenario's directory) and turns every problem into a [`Problem`] that
//! names the GeoJSON file, the feature and the ring.

use std::ops::Range;
use std::path::Path;

use gvcover_geometry::{Coord, Region, RegionError, RingName};
use gvcover_mission::{LocalArea, LocalFrame, MissionError, RingSource, parse_area};
use toml::Spanned;

use super::{Checker, list_text, num_text};
use crate::format::{NumList, RawAgent, RawRegion};

/// `ring k` of `feature f` (and `polygon p` of a MultiPolygon), as messages name it.
fn ring_name(s: &RingSource) -> String {
    let polygon = if s.polygon > 0 {
        format!(", polygon {}", s.polygon)
    } else {
        String::new()
    };
    let kind = if s.no_fly {
        " (a \"gvcover\": \"no-fly\" zone)"
    } else if s.ring > 0 {
        " (a hole: a no-fly zone)"
    } else {
        ""
    };
    format!("feature {}{polygon}, ring {}{kind}", s.feature, s.ring)
}

impl Checker<'_> {
    /// `[lon, lat]` in degrees, in range.
    pub(super) fn lonlat(
        &mut self,
        path: &str,
        list: &NumList,
        with_alt: bool,
    ) -> Option<Vec<f64>> {
        let (lengths, shape): (&[usize], &str) = if with_alt {
            (
                &[3],
                "3 values [lon, lat, alt_m] (degrees, degrees, metres above take-off)",
            )
        } else {
            (&[2], "2 values [lon, lat] in degrees")
        };
        let v = self.list(path, list, lengths, shape, |c, p, n| c.finite(p, n))?;
        if let Err(e) = gvcover_mission::frame::check_lonlat(v[0], v[1]) {
            self.report(
                path,
                Some(list.span()),
                Some(list_text(list.get_ref())),
                e.to_string(),
            );
            return None;
        }
        Some(v)
    }

    /// The frame of `origin_lonlat` for a region given in metres (`outer`/`holes`).
    pub(super) fn local_origin(&mut self, raw: &RawRegion) -> Option<Option<LocalFrame>> {
        let Some(o) = &raw.origin_lonlat else {
            return Some(None);
        };
        let v = self.lonlat("region.origin_lonlat", o, false)?;
        match LocalFrame::new(v[0], v[1]) {
            Ok(f) => Some(Some(f)),
            Err(e) => {
                self.report(
                    "region.origin_lonlat",
                    Some(o.span()),
                    Some(list_text(o.get_ref())),
                    e.to_string(),
                );
                None
            }
        }
    }

    /// `[region] geojson = "…"`: the region and its frame.
    pub(super) fn geo_region(
        &mut self,
        table: &Spanned<RawRegion>,
        file: &Spanned<String>,
        scenario_dir: &Path,
    ) -> Option<(Region, LocalFrame)> {
        let raw = table.get_ref();
        for (name, given) in [
            ("region.outer", raw.outer.is_some()),
            ("region.holes", raw.holes.is_some()),
        ] {
            if given {
                self.report(
                    name,
                    Some(table.span()),
                    None,
                    "give the region either as region.geojson or as outer/holes in metres, not both",
                );
            }
        }
        if raw.outer.is_some() || raw.holes.is_some() {
            return None;
        }
        let path = scenario_dir.join(file.get_ref());
        let at = Some(file.span());
        let value = Some(format!("{:?}", file.get_ref()));
        let shown = path.display().to_string();
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                self.report(
                    "region.geojson",
                    at,
                    value,
                    format!("cannot read {shown}: {e}"),
                );
                return None;
            }
        };
        let origin = match &raw.origin_lonlat {
            None => None,
            Some(o) => Some(self.lonlat("region.origin_lonlat", o, false)?),
        };
        let mission = |c: &mut Self, e: MissionError| {
            let (field, at) = match (&e, &raw.origin_lonlat) {
                (MissionError::OriginTooFar { .. } | MissionError::PolarOrigin { .. }, Some(o)) => {
                    ("region.origin_lonlat", Some(o.span()))
                }
                _ => ("region.geojson", Some(file.span())),
            };
            c.report(
                field,
                at,
                Some(format!("{:?}", file.get_ref())),
                format!("{shown}: {e}"),
            );
        };
        let area = match parse_area(&text) {
            Ok(a) => a,
            Err(e) => {
                mission(self, e);
                return None;
            }
        };
        let local: LocalArea = match area.to_local(origin.map(|o| [o[0], o[1]])) {
            Ok(l) => l,
            Err(e) => {
                mission(self, e);
                return None;
            }
        };
        let source = |name: RingName| -> RingSource {
            match name {
                RingName::Outer => area.exterior.source,
                RingName::Hole(k) => local
                    .hole_sources
                    .get(k)
                    .copied()
                    .unwrap_or(area.exterior.source),
            }
        };
        let problems = Region::problems(&local.exterior, &local.holes);
        for e in &problems {
            let (ring, message) = match e {
                RegionError::NonFinite { ring, vertex } => {
                    (*ring, format!("position {vertex} is not a finite point"))
                }
                RegionError::TooFewVertices { ring, distinct } => (
                    *ring,
                    format!("has {distinct} distinct positions, a ring needs at least 3"),
                ),
                RegionError::ZeroArea { ring } => (*ring, "encloses zero area".to_string()),
                RegionError::SelfIntersecting { ring, first, second } => (
                    *ring,
                    format!("is self-intersecting: edges {first} and {second} cross or touch (edge k runs from position k to the next)"),
                ),
                RegionError::HoleOutside { ring } => (
                    *ring,
                    "lies outside the area or touches its boundary: a hole or no-fly zone must lie strictly inside the area (clip it in the GIS)".to_string(),
                ),
                RegionError::HolesOverlap { first, second } => (
                    *first,
                    format!("overlaps or touches {}; merge them into one zone", ring_name(&source(*second))),
                ),
            };
            let s = source(ring);
            self.report(
                "region.geojson",
                at.clone(),
                value.clone(),
                format!("{shown}: {}: {message}", ring_name(&s)),
            );
        }
        if !problems.is_empty() {
            return None;
        }
        match Region::new(local.exterior, local.holes) {
            Ok(r) => Some((r, local.frame)),
            Err(e) => {
                self.report("region.geojson", at, value, format!("{shown}: {e}"));
                None
            }
        }
    }

    /// Agents' `position_lonlat = [lon, lat, alt_m]`, turned into `position` in the region's frame.
    pub(super) fn lonlat_agents(
        &mut self,
        agents: &mut [Spanned<RawAgent>],
        frame: Option<&LocalFrame>,
    ) {
        for (i, agent) in agents.iter_mut().enumerate() {
            let span: Range<usize> = agent.span();
            let raw = agent.get_mut();
            let Some(ll) = raw.position_lonlat.take() else {
                continue;
            };
            let path = format!("agents[{i}].position_lonlat");
            if raw.position.is_some() {
                self.report(
                    &path,
                    Some(ll.span()),
                    Some(list_text(ll.get_ref())),
                    "give either position (metres) or position_lonlat, not both",
                );
                continue;
            }
            let Some(frame) = frame else {
                self.report(
                    &path,
                    Some(ll.span()),
                    Some(list_text(ll.get_ref())),
                    "needs a geographic region: region.geojson, or region.origin_lonlat for a region in metres",
                );
                continue;
            };
            let Some(v) = self.lonlat(&path, &ll, true) else {
                continue;
            };
            let p: Coord<f64> = frame.to_local(v[0], v[1]);
            let d = p.x.hypot(p.y);
            if d > gvcover_mission::MAX_ORIGIN_DISTANCE_M {
                self.report(
                    &path,
                    Some(ll.span()),
                    Some(list_text(ll.get_ref())),
                    format!(
                        "lies {} m from the frame's origin; at most {} m",
                        num_text(d.round()),
                        num_text(gvcover_mission::MAX_ORIGIN_DISTANCE_M)
                    ),
                );
                continue;
            }
            let s = ll.span();
            let _ = span;
            raw.position = Some(Spanned::new(
                s.clone(),
                vec![
                    Spanned::new(s.clone(), p.x),
                    Spanned::new(s.clone(), p.y),
                    Spanned::new(s, v[2]),
                ],
            ));
        }
    }
}
