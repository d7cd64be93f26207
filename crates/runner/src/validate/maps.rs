//! Importance maps (issue 16): `[density] kind = "mixture"` (a weighted sum of Gaussians) and
//! `kind = "raster"` (a single-band GeoTIFF, a CSV grid, or inline values). Files are read
//! relative to the scenario's directory; every problem names the file and what is wrong.
//!
//! A raster in WGS84 (a GeoTIFF whose georeference is in degrees, or `origin_lonlat`, when the
//! region is geographic) is taken as an axis-aligned grid in the local frame: its west, east,
//! south and north edges are converted at the grid's middle latitude and longitude. Over a
//! field of a few hundred metres the lines of the local east-north frame and of constant
//! longitude and latitude differ by about `d² tan(lat) / R` (2.5 cm over 400 m at 45°;
//! docs/model.md).

use std::ops::Range;
use std::path::Path;

use gvcover_geometry::{Coord, Density, Gaussian, Mixture, Raster, Region};
use gvcover_mission::LocalFrame;
use toml::Spanned;

use super::{Checker, list_text};
use crate::format::{DensityKind, RawDensity};

/// The raster fields of `[density]`.
const RASTER_FIELDS: &str = "applies only to kind = \"raster\"";

/// A grid read from a file or from the table, before it is placed: values row-major with the
/// **northern** row first, as images and CSV files store them.
struct Grid {
    columns: usize,
    rows: usize,
    north_first: Vec<f64>,
}

impl Checker<'_> {
    /// Reports the `[density]` fields the kind does not use; `false` if there are any.
    pub(super) fn map_fields_fit(&mut self, kind: DensityKind, raw: &RawDensity) -> bool {
        let before = self.problems.len();
        let gaussian = "applies only to kind = \"gaussian\"";
        let mixture = "applies only to kind = \"mixture\"";
        // The uniform kind reports the Gaussian's fields itself.
        if matches!(kind, DensityKind::Mixture | DensityKind::Raster) {
            self.forbid("density.mean", raw.mean.as_ref(), gaussian);
            self.forbid("density.covariance", raw.covariance.as_ref(), gaussian);
        }
        if kind != DensityKind::Mixture {
            self.forbid("density.components", raw.components.as_ref(), mixture);
        }
        if kind != DensityKind::Raster {
            self.forbid("density.geotiff", raw.geotiff.as_ref(), RASTER_FIELDS);
            self.forbid("density.csv", raw.csv.as_ref(), RASTER_FIELDS);
            self.forbid("density.values", raw.values.as_ref(), RASTER_FIELDS);
            self.forbid("density.cell_m", raw.cell_m.as_ref(), RASTER_FIELDS);
            self.forbid("density.origin", raw.origin.as_ref(), RASTER_FIELDS);
            self.forbid(
                "density.origin_lonlat",
                raw.origin_lonlat.as_ref(),
                RASTER_FIELDS,
            );
        }
        self.problems.len() == before
    }

    /// `kind = "mixture"`.
    pub(super) fn mixture(
        &mut self,
        table: &Spanned<RawDensity>,
        frame: Option<&LocalFrame>,
    ) -> Option<Density> {
        let list = self.require(
            "density.components",
            table.get_ref().components.as_ref(),
            Some(table.span()),
            "a list of { weight, mean = [x, y] (or mean_lonlat), sigma = [sx, sy] (or covariance) } for kind = \"mixture\"",
        )?;
        if list.get_ref().is_empty() {
            self.report(
                "density.components",
                Some(list.span()),
                Some("[]".into()),
                "must hold at least one component",
            );
            return None;
        }
        let parts: Vec<Option<(f64, Gaussian)>> = list
            .get_ref()
            .iter()
            .enumerate()
            .map(|(k, comp)| {
                let path = format!("density.components[{k}]");
                let raw = comp.get_ref();
                let at = Some(comp.span());
                let weight = self
                    .require(&format!("{path}.weight"), raw.weight.as_ref(), at.clone(), "a number ≥ 0")
                    .and_then(|w| {
                        let v = self.finite(&format!("{path}.weight"), w)?;
                        if v < 0.0 {
                            self.report(
                                format!("{path}.weight"),
                                Some(w.span()),
                                Some(format!("{v}")),
                                "must not be negative",
                            );
                            return None;
                        }
                        Some(v)
                    });
                let mean = match (&raw.mean, &raw.mean_lonlat) {
                    (Some(m), None) => self
                        .list(&format!("{path}.mean"), m, &[2], "2 values [x, y]", |c, p, n| {
                            c.length(p, n)
                        })
                        .map(|v| Coord { x: v[0], y: v[1] }),
                    (None, Some(m)) => {
                        let p = format!("{path}.mean_lonlat");
                        let v = self.lonlat(&p, m, false)?;
                        match frame {
                            Some(f) => Some(f.to_local(v[0], v[1])),
                            None => {
                                self.report(
                                    p,
                                    Some(m.span()),
                                    Some(list_text(m.get_ref())),
                                    "needs a geographic region (region.geojson or region.origin_lonlat)",
                                );
                                None
                            }
                        }
                    }
                    (Some(_), Some(m)) => {
                        self.report(
                            format!("{path}.mean_lonlat"),
                            Some(m.span()),
                            None,
                            "give either mean or mean_lonlat, not both",
                        );
                        None
                    }
                    (None, None) => {
                        self.report(
                            format!("{path}.mean"),
                            at.clone(),
                            None,
                            "is required: [x, y] in metres (or mean_lonlat = [lon, lat])",
                        );
                        None
                    }
                };
                let cov = match (&raw.sigma, &raw.covariance) {
                    (Some(s), None) => self
                        .list(&format!("{path}.sigma"), s, &[2], "2 values [sx, sy] in metres", |c, p, n| {
                            c.length(p, n)
                        })
                        .map(|v| [[v[0] * v[0], 0.0], [0.0, v[1] * v[1]]]),
                    (None, Some(cov)) => self.covariance_at(&format!("{path}.covariance"), cov),
                    (Some(_), Some(cov)) => {
                        self.report(
                            format!("{path}.covariance"),
                            Some(cov.span()),
                            None,
                            "give either sigma or covariance, not both",
                        );
                        None
                    }
                    (None, None) => {
                        self.report(
                            format!("{path}.sigma"),
                            at.clone(),
                            None,
                            "is required: [sx, sy] in metres (or covariance = [[a, b], [b, c]])",
                        );
                        None
                    }
                };
                let (weight, mean, cov) = (weight?, mean?, cov?);
                match Gaussian::new(mean, cov) {
                    Ok(g) => Some((weight, g)),
                    Err(e) => {
                        self.report(path, at, None, e.to_string());
                        None
                    }
                }
            })
            .collect();
        let parts: Vec<(f64, Gaussian)> = parts.into_iter().collect::<Option<_>>()?;
        match Mixture::new(parts) {
            Ok(m) => Some(Density::mixture(m)),
            Err(e) => {
                self.report("density.components", Some(list.span()), None, e.to_string());
                None
            }
        }
    }

    /// `kind = "raster"`.
    pub(super) fn raster(
        &mut self,
        table: &Spanned<RawDensity>,
        region: Option<&Region>,
        frame: Option<&LocalFrame>,
    ) -> Option<Density> {
        let raw = table.get_ref();
        let sources = [
            raw.geotiff.is_some(),
            raw.csv.is_some(),
            raw.values.is_some(),
        ];
        if sources.iter().filter(|&&s| s).count() != 1 {
            self.report(
                "density",
                Some(table.span()),
                None,
                "kind = \"raster\" needs exactly one of geotiff = \"map.tif\", csv = \"map.csv\" or values = [[…], …]",
            );
            return None;
        }
        let (raster, named) = if let Some(file) = &raw.geotiff {
            for (name, field) in [
                ("density.cell_m", raw.cell_m.as_ref()),
                ("density.origin", raw.origin.as_ref()),
                ("density.origin_lonlat", raw.origin_lonlat.as_ref()),
            ] {
                self.forbid(name, field, "comes from the GeoTIFF's georeference (ModelPixelScale and ModelTiepoint tags)");
            }
            if raw.cell_m.is_some() || raw.origin.is_some() || raw.origin_lonlat.is_some() {
                return None;
            }
            let path = self.dir.join(file.get_ref());
            let shown = path.display().to_string();
            let r = self.geotiff(&path, &shown, file.span(), frame)?;
            (r, format!("{shown}: "))
        } else {
            let (grid, named, at) = if let Some(file) = &raw.csv {
                let path = self.dir.join(file.get_ref());
                let shown = path.display().to_string();
                (
                    self.csv_grid(&path, &shown, file.span())?,
                    format!("{shown}: "),
                    file.span(),
                )
            } else {
                let values = raw.values.as_ref()?;
                (self.inline_grid(values)?, String::new(), values.span())
            };
            let cell = self.require(
                "density.cell_m",
                raw.cell_m.as_ref(),
                Some(table.span()),
                "[dx, dy], the cell size in metres",
            );
            let cell = cell.and_then(|c| {
                self.list(
                    "density.cell_m",
                    c,
                    &[2],
                    "2 values [dx, dy] in metres",
                    |k, p, n| k.length(p, n),
                )
            });
            let origin = match (&raw.origin, &raw.origin_lonlat) {
                (Some(o), None) => self
                    .list(
                        "density.origin",
                        o,
                        &[2],
                        "2 values [x, y] in metres",
                        |k, p, n| k.length(p, n),
                    )
                    .map(|v| Coord { x: v[0], y: v[1] }),
                (None, Some(o)) => {
                    let v = self.lonlat("density.origin_lonlat", o, false)?;
                    match frame {
                        Some(f) => Some(f.to_local(v[0], v[1])),
                        None => {
                            self.report(
                                "density.origin_lonlat",
                                Some(o.span()),
                                Some(list_text(o.get_ref())),
                                "needs a geographic region (region.geojson or region.origin_lonlat)",
                            );
                            None
                        }
                    }
                }
                _ => {
                    self.report(
                        "density.origin",
                        Some(table.span()),
                        None,
                        "give exactly one of origin = [x, y] (metres) or origin_lonlat = [lon, lat]: the grid's south-west corner",
                    );
                    None
                }
            };
            let (cell, origin) = (cell?, origin?);
            match place(grid, origin, [cell[0], cell[1]]) {
                Ok(r) => (r, named),
                Err(e) => {
                    self.report("density", Some(at), None, format!("{named}{e}"));
                    return None;
                }
            }
        };
        if let Some(region) = region {
            self.covers(&raster, region, table.span(), &named)?;
        }
        Some(Density::raster(raster))
    }

    /// Whether the raster covers the region's bounding box, and holds some importance in it.
    fn covers(&mut self, r: &Raster, region: &Region, at: Range<usize>, named: &str) -> Option<()> {
        use gvcover_geometry::geo::BoundingRect;
        let b = region.polygon().bounding_rect()?;
        let (lo, hi) = (r.lines().origin, r.lines().max());
        let slack = 1e-9 * region.extent();
        if b.min().x < lo.x - slack
            || b.min().y < lo.y - slack
            || b.max().x > hi.x + slack
            || b.max().y > hi.y + slack
        {
            self.report(
                "density",
                Some(at),
                None,
                format!(
                    "{named}the raster does not cover the region: it spans x {:.3} to {:.3} m and y {:.3} to {:.3} m, the region x {:.3} to {:.3} m and y {:.3} to {:.3} m (local frame)",
                    lo.x, hi.x, lo.y, hi.y, b.min().x, b.max().x, b.min().y, b.max().y
                ),
            );
            return None;
        }
        if !(Density::Raster(std::sync::Arc::new(r.clone())).integrate_polygon(region.polygon())
            > 0.0)
        {
            self.report(
                "density",
                Some(at),
                None,
                format!("{named}the raster is 0 everywhere in the region: nothing would be worth covering"),
            );
            return None;
        }
        Some(())
    }

    /// A CSV grid: one row of comma-separated numbers per line, the northern row first.
    fn csv_grid(&mut self, path: &Path, shown: &str, at: Range<usize>) -> Option<Grid> {
        let value = Some(format!("{:?}", path.file_name().unwrap_or_default()));
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                self.report(
                    "density.csv",
                    Some(at),
                    value,
                    format!("cannot read {shown}: {e}"),
                );
                return None;
            }
        };
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut row = Vec::new();
            for (k, field) in line.split(',').enumerate() {
                match field.trim().parse::<f64>() {
                    Ok(v) => row.push(v),
                    Err(_) => {
                        self.report(
                            "density.csv",
                            Some(at),
                            value,
                            format!(
                                "{shown}: line {}, column {}: {:?} is not a number",
                                n + 1,
                                k + 1,
                                field.trim()
                            ),
                        );
                        return None;
                    }
                }
            }
            if let Some(first) = rows.first()
                && first.len() != row.len()
            {
                self.report(
                    "density.csv",
                    Some(at),
                    value,
                    format!("{shown}: line {} has {} values, the first row {}: every row needs one value per column", n + 1, row.len(), first.len()),
                );
                return None;
            }
            rows.push(row);
        }
        let columns = rows.first().map_or(0, Vec::len);
        if columns == 0 {
            self.report(
                "density.csv",
                Some(at),
                value,
                format!("{shown}: no values"),
            );
            return None;
        }
        Some(Grid {
            columns,
            rows: rows.len(),
            north_first: rows.concat(),
        })
    }

    /// `values = [[…], …]`, the northern row first.
    fn inline_grid(&mut self, values: &Spanned<Vec<crate::format::NumList>>) -> Option<Grid> {
        let rows = values.get_ref();
        let columns = rows.first().map_or(0, |r| r.get_ref().len());
        if columns == 0 {
            self.report(
                "density.values",
                Some(values.span()),
                None,
                "must hold at least one row of values",
            );
            return None;
        }
        let mut all = Vec::with_capacity(columns * rows.len());
        for (j, row) in rows.iter().enumerate() {
            let v = self.list(
                &format!("density.values[{j}]"),
                row,
                &[columns],
                &format!("{columns} values, as the first row"),
                |c, p, n| c.finite(p, n),
            )?;
            all.extend(v);
        }
        Some(Grid {
            columns,
            rows: rows.len(),
            north_first: all,
        })
    }

    /// A single-band GeoTIFF, georeferenced by its ModelPixelScale and ModelTiepoint tags: in
    /// metres of the local frame, or in degrees of WGS84 when the region is geographic.
    fn geotiff(
        &mut self,
        path: &Path,
        shown: &str,
        at: Range<usize>,
        frame: Option<&LocalFrame>,
    ) -> Option<Raster> {
        let value = Some(format!("{:?}", path.file_name().unwrap_or_default()));
        match read_geotiff(path, frame) {
            Ok(r) => Some(r),
            Err(e) => {
                self.report("density.geotiff", Some(at), value, format!("{shown}: {e}"));
                None
            }
        }
    }
}

/// Places a grid whose northern row comes first at `origin` (south-west corner).
fn place(grid: Grid, origin: Coord<f64>, cell: [f64; 2]) -> Result<Raster, String> {
    let Grid {
        columns,
        rows,
        north_first,
    } = grid;
    let mut south_first = Vec::with_capacity(north_first.len());
    for j in (0..rows).rev() {
        south_first.extend_from_slice(&north_first[j * columns..(j + 1) * columns]);
    }
    Raster::new(origin, cell, columns, rows, south_first).map_err(|e| {
        // Rows are counted from the south inside the raster, from the north (line order) here.
        match e {
            gvcover_geometry::RasterError::Value { column, row, value } => format!(
                "the value in row {} from the north (the file's order), column {} is {value}: values must be finite and at least 0",
                rows - row,
                column + 1
            ),
            other => other.to_string(),
        }
    })
}

/// Reads and places a GeoTIFF (see [`Checker::geotiff`]).
fn read_geotiff(path: &Path, frame: Option<&LocalFrame>) -> Result<Raster, String> {
    use tiff::decoder::{Decoder, DecodingResult};
    use tiff::tags::Tag;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read it: {e}"))?;
    let mut dec = Decoder::new(std::io::BufReader::new(file))
        .map_err(|e| format!("not a readable TIFF: {e}"))?;
    let color = dec
        .colortype()
        .map_err(|e| format!("not a readable TIFF: {e}"))?;
    if !matches!(color, tiff::ColorType::Gray(_)) {
        return Err(format!(
            "the image has colour type {color:?}: an importance map must be a single band (grey, one sample per pixel)"
        ));
    }
    let (w, h) = dec
        .dimensions()
        .map_err(|e| format!("not a readable TIFF: {e}"))?;
    let scale = dec
        .find_tag(Tag::ModelPixelScaleTag)
        .map_err(|e| e.to_string())?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(|e| format!("a bad ModelPixelScale tag: {e}"))?;
    let tie = dec
        .find_tag(Tag::ModelTiepointTag)
        .map_err(|e| e.to_string())?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(|e| format!("a bad ModelTiepoint tag: {e}"))?;
    let (Some(scale), Some(tie)) = (scale, tie) else {
        return Err("no georeference: a GeoTIFF importance map needs the ModelPixelScale (33550) and ModelTiepoint (33922) tags".into());
    };
    if scale.len() < 2 || tie.len() < 6 {
        return Err(format!(
            "a ModelPixelScale of {} values or a ModelTiepoint of {} values: they need at least 2 and 6",
            scale.len(),
            tie.len()
        ));
    }
    let data = dec
        .read_image()
        .map_err(|e| format!("cannot decode the image: {e}"))?;
    let values: Vec<f64> =
        match data {
            DecodingResult::U8(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::U16(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::U32(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::I8(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::I16(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::I32(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::F32(v) => v.into_iter().map(f64::from).collect(),
            DecodingResult::F64(v) => v,
            _ => return Err(
                "unsupported sample format: use 8-, 16- or 32-bit integers or 32- or 64-bit floats"
                    .into(),
            ),
        };
    let (columns, rows) = (w as usize, h as usize);
    // Pixel (I, J) of the tie point is at model (X, Y); J grows southwards.
    let (sx, sy) = (scale[0], scale[1]);
    let (west, north) = (tie[3] - tie[0] * sx, tie[4] + tie[1] * sy);
    let (east, south) = (west + sx * columns as f64, north - sy * rows as f64);
    if !(sx > 0.0 && sy > 0.0 && [west, north, east, south].iter().all(|v| v.is_finite())) {
        return Err(format!(
            "a georeference with pixel scale [{sx}, {sy}]: the scale must be positive"
        ));
    }
    let (origin, cell) = match frame {
        None => (Coord { x: west, y: south }, [sx, sy]),
        Some(f) => {
            for (lon, lat) in [(west, south), (east, north)] {
                gvcover_mission::frame::check_lonlat(lon, lat).map_err(|e| {
                    format!(
                        "the region is geographic, so the georeference must be WGS84 degrees: {e}"
                    )
                })?;
            }
            let (mid_lon, mid_lat) = (0.5 * (west + east), 0.5 * (south + north));
            let (w_m, e_m) = (f.to_local(west, mid_lat).x, f.to_local(east, mid_lat).x);
            let (s_m, n_m) = (f.to_local(mid_lon, south).y, f.to_local(mid_lon, north).y);
            (
                Coord { x: w_m, y: s_m },
                [(e_m - w_m) / columns as f64, (n_m - s_m) / rows as f64],
            )
        }
    };
    place(
        Grid {
            columns,
            rows,
            north_first: values,
        },
        origin,
        cell,
    )
}
