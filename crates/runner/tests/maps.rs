//! Importance maps in scenarios (issue 16): `[density] kind = "mixture"` and `kind = "raster"`
//! from inline values, a CSV grid or a GeoTIFF, their errors, and their round trip through
//! `final.toml`.

use std::path::{Path, PathBuf};

use gvcover_geometry::{Coord, Density};
use gvcover_runner::Scenario;
use tiff::encoder::{TiffEncoder, colortype};
use tiff::tags::Tag;

use crate::common::{gvcover, scratch};

/// The shipped scenarios, as the packaged crate carries them.
fn scenarios() -> PathBuf {
    crate::common::scenarios()
}

/// The Gaussian case-4 scenario with its `[density]` table replaced by `density`.
fn with_density(density: &str) -> String {
    let text = std::fs::read_to_string(scenarios().join("planning-gaussian.toml")).unwrap();
    let start = text.find("[density]").unwrap();
    let end = start + text[start..].find("[sensor]").unwrap();
    format!("{}{density}\n\n{}", &text[..start], &text[end..])
}

fn err(text: &str, file: &Path) -> String {
    Scenario::parse(text, file)
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

#[test]
fn a_mixture_is_read_integrated_and_written_back() {
    let text = with_density(
        "[density]\nkind = \"mixture\"\ncomponents = [\n  { weight = 2.0, mean = [2.6, 2.0], sigma = [1.0, 0.5] },\n  { weight = 0.5, mean = [4.0, 4.5], covariance = [[0.8, 0.1], [0.1, 0.6]] },\n]",
    );
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let Density::Mixture(m) = s.density() else {
        panic!("{:?}", s.density())
    };
    assert_eq!(m.components().len(), 2);
    assert_eq!(m.components()[0].1.covariance, [[1.0, 0.0], [0.0, 0.25]]);
    // Over the 6 m square: 2 × (mass of the first) + 0.5 × (mass of the second), each below 1.
    let mass = s.density().integrate_polygon(s.region().polygon());
    assert!(mass > 2.0 && mass < 2.5, "{mass}");
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    assert_eq!(back.density(), s.density());
}

#[test]
fn mixture_errors_name_the_component_and_field() {
    let file: &Path = "m.toml".as_ref();
    let e = err(
        &with_density(
            "[density]\nkind = \"mixture\"\ncomponents = [{ weight = -1.0, mean = [1.0, 1.0], sigma = [1.0, 1.0] }]",
        ),
        file,
    );
    assert!(
        e.contains("density.components[0].weight") && e.contains("negative"),
        "{e}"
    );
    let e = err(
        &with_density(
            "[density]\nkind = \"mixture\"\ncomponents = [{ weight = 1.0, mean = [1.0, 1.0] }]",
        ),
        file,
    );
    assert!(
        e.contains("density.components[0].sigma") && e.contains("required"),
        "{e}"
    );
    let e = err(
        &with_density(
            "[density]\nkind = \"mixture\"\ncomponents = [{ weight = 1.0, mean_lonlat = [8.5, 47.3], sigma = [1.0, 1.0] }]",
        ),
        file,
    );
    assert!(
        e.contains("mean_lonlat") && e.contains("geographic region"),
        "{e}"
    );
    let e = err(
        &with_density(
            "[density]\nkind = \"mixture\"\nmean = [1.0, 1.0]\ncomponents = [{ weight = 1.0, mean = [1.0, 1.0], sigma = [1.0, 1.0] }]",
        ),
        file,
    );
    assert!(e.contains("density.mean") && e.contains("gaussian"), "{e}");
}

/// A 4 × 3 grid over [−1, 7] × [−1, 8] (2 m × 3 m cells), the northern row first.
const NORTH_FIRST: [[f64; 4]; 3] = [
    [1.0, 2.0, 3.0, 4.0],
    [0.0, 5.0, 0.5, 1.0],
    [2.0, 2.0, 0.0, 7.0],
];

fn south_first() -> Vec<f64> {
    NORTH_FIRST.iter().rev().flatten().copied().collect()
}

#[test]
fn an_inline_raster_is_placed_south_west_first_and_written_back() {
    let rows: Vec<String> = NORTH_FIRST
        .iter()
        .map(|r| format!("[{}]", r.map(|v| format!("{v:?}")).join(", ")))
        .collect();
    let text = with_density(&format!(
        "[density]\nkind = \"raster\"\ncell_m = [2.0, 3.0]\norigin = [-1.0, -1.0]\nvalues = [{}]",
        rows.join(", ")
    ));
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let Density::Raster(r) = s.density() else {
        panic!("{:?}", s.density())
    };
    assert_eq!(r.values(), south_first().as_slice());
    // The south-west cell holds 2, the north-east one 4.
    assert_eq!(s.density().value(Coord { x: 0.0, y: 0.0 }), 2.0);
    assert_eq!(s.density().value(Coord { x: 6.0, y: 7.0 }), 4.0);
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    assert_eq!(back.density(), s.density());
}

fn write_scenario(dir: &Path, density: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("s.toml");
    std::fs::write(&path, with_density(density)).unwrap();
    path
}

#[test]
fn a_csv_raster_and_its_errors_name_the_file() {
    let dir = scratch("maps-csv");
    let csv: Vec<String> = NORTH_FIRST
        .iter()
        .map(|r| r.map(|v| v.to_string()).join(","))
        .collect();
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("map.csv"), csv.join("\n")).unwrap();
    let table = "[density]\nkind = \"raster\"\ncsv = \"map.csv\"\ncell_m = [2.0, 3.0]\norigin = [-1.0, -1.0]";
    let s = Scenario::load(&write_scenario(&dir, table)).unwrap();
    let Density::Raster(r) = s.density() else {
        panic!()
    };
    assert_eq!(r.values(), south_first().as_slice());

    // A negative value: the file, its row (from the north, as in the file) and column.
    std::fs::write(dir.join("map.csv"), "1,2,3,4\n0,5,-0.5,1\n2,2,0,7\n").unwrap();
    let out = gvcover(&["eval", write_scenario(&dir, table).to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("map.csv")
            && e.contains("row 2 from the north")
            && e.contains("column 3")
            && e.contains("-0.5"),
        "{e}"
    );
    // Not a number.
    std::fs::write(dir.join("map.csv"), "1,2,3,4\n0,5,x,1\n2,2,0,7\n").unwrap();
    let e = Scenario::load(&write_scenario(&dir, table))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("map.csv") && e.contains("line 2, column 3"),
        "{e}"
    );
    // NaN is refused like a negative value.
    std::fs::write(dir.join("map.csv"), "1,2,3,4\n0,5,NaN,1\n2,2,0,7\n").unwrap();
    let e = Scenario::load(&write_scenario(&dir, table))
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.csv") && e.contains("NaN"), "{e}");
    // A raster that stops short of the 6 m square.
    std::fs::write(dir.join("map.csv"), csv.join("\n")).unwrap();
    let short = table.replace("cell_m = [2.0, 3.0]", "cell_m = [1.0, 3.0]");
    let out = gvcover(&["eval", write_scenario(&dir, &short).to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("map.csv") && e.contains("does not cover the region"),
        "{e}"
    );
    // A missing file.
    let e = Scenario::load(&write_scenario(&dir, &table.replace("map.csv", "none.csv")))
        .unwrap_err()
        .to_string();
    assert!(e.contains("none.csv") && e.contains("cannot read"), "{e}");
}

/// Writes a single-band 32-bit float GeoTIFF, `north_first` row-major, with the pixel scale
/// and the tie point of pixel (0, 0) (its north-west corner) when `georeference` is given.
fn write_geotiff(
    path: &Path,
    cols: u32,
    rows: u32,
    north_first: &[f32],
    georeference: Option<([f64; 2], [f64; 2])>,
) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = TiffEncoder::new(file).unwrap();
    let mut img = enc.new_image::<colortype::Gray32Float>(cols, rows).unwrap();
    if let Some((scale, north_west)) = georeference {
        img.encoder()
            .write_tag(Tag::ModelPixelScaleTag, &[scale[0], scale[1], 0.0][..])
            .unwrap();
        img.encoder()
            .write_tag(
                Tag::ModelTiepointTag,
                &[0.0, 0.0, 0.0, north_west[0], north_west[1], 0.0][..],
            )
            .unwrap();
    }
    img.write_data(north_first).unwrap();
}

#[test]
fn a_geotiff_in_metres_is_read_from_its_georeference() {
    let dir = scratch("maps-tiff");
    std::fs::create_dir_all(&dir).unwrap();
    let values: Vec<f32> = NORTH_FIRST.iter().flatten().map(|&v| v as f32).collect();
    // North-west corner (−1, 8): the grid spans [−1, 7] × [−1, 8].
    write_geotiff(
        &dir.join("map.tif"),
        4,
        3,
        &values,
        Some(([2.0, 3.0], [-1.0, 8.0])),
    );
    let table = "[density]\nkind = \"raster\"\ngeotiff = \"map.tif\"";
    let s = Scenario::load(&write_scenario(&dir, table)).unwrap();
    let Density::Raster(r) = s.density() else {
        panic!()
    };
    assert_eq!(r.values(), south_first().as_slice());
    assert_eq!(r.lines().origin, Coord { x: -1.0, y: -1.0 });
    assert_eq!((r.lines().cell.x, r.lines().cell.y), (2.0, 3.0));

    // Without its georeference.
    write_geotiff(&dir.join("map.tif"), 4, 3, &values, None);
    let out = gvcover(&["eval", write_scenario(&dir, table).to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("map.tif") && e.contains("no georeference"),
        "{e}"
    );
    // Three bands.
    let file = std::fs::File::create(dir.join("map.tif")).unwrap();
    TiffEncoder::new(file)
        .unwrap()
        .write_image::<colortype::RGB8>(2, 2, &[0u8; 12])
        .unwrap();
    let e = Scenario::load(&write_scenario(&dir, table))
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.tif") && e.contains("single band"), "{e}");
    // A negative value.
    let mut bad = values.clone();
    bad[5] = -2.0;
    write_geotiff(
        &dir.join("map.tif"),
        4,
        3,
        &bad,
        Some(([2.0, 3.0], [-1.0, 8.0])),
    );
    let e = Scenario::load(&write_scenario(&dir, table))
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.tif") && e.contains("-2"), "{e}");
    // Not a TIFF at all.
    std::fs::write(dir.join("map.tif"), "hello").unwrap();
    let e = Scenario::load(&write_scenario(&dir, table))
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.tif") && e.contains("TIFF"), "{e}");
}

#[test]
fn a_geotiff_in_degrees_covers_the_geographic_field() {
    let dir = scratch("maps-field");
    std::fs::create_dir_all(&dir).unwrap();
    let field = scenarios().join("missions");
    std::fs::copy(field.join("field.geojson"), dir.join("field.geojson")).unwrap();
    let text = std::fs::read_to_string(field.join("field.toml")).unwrap();
    let s0 = Scenario::load(&field.join("field.toml")).unwrap();
    let frame = *s0.geo_frame().unwrap();
    let [lon, lat] = frame.origin_lonlat();
    // 0.008° × 0.004° around the origin (about 600 m × 445 m), 40 × 20 cells, the east half
    // twice as important.
    let (cols, rows) = (40u32, 20u32);
    let values: Vec<f32> = (0..rows * cols)
        .map(|k| if k % cols >= cols / 2 { 2.0 } else { 1.0 })
        .collect();
    let scale = [0.008 / f64::from(cols), 0.004 / f64::from(rows)];
    write_geotiff(
        &dir.join("map.tif"),
        cols,
        rows,
        &values,
        Some((scale, [lon - 0.004, lat + 0.002])),
    );
    let text = text.replace(
        "[density]\nkind = \"uniform\"",
        "[density]\nkind = \"raster\"\ngeotiff = \"map.tif\"",
    );
    std::fs::write(dir.join("field.toml"), &text).unwrap();
    let s = Scenario::load(&dir.join("field.toml")).unwrap();
    let Density::Raster(r) = s.density() else {
        panic!()
    };
    // The grid's middle meridian is the origin's: x = 0 in the local frame, to a millimetre.
    let mid = r.lines().origin.x + 0.5 * (r.lines().max().x - r.lines().origin.x);
    assert!(mid.abs() < 1e-3, "{mid}");
    let width = r.lines().max().x - r.lines().origin.x;
    let expect = frame.to_local(lon + 0.004, lat).x - frame.to_local(lon - 0.004, lat).x;
    assert!((width - expect).abs() < 1e-6, "{width} vs {expect}");
    assert_eq!(s.density().value(Coord { x: 10.0, y: 0.0 }), 2.0);
    assert_eq!(s.density().value(Coord { x: -10.0, y: 0.0 }), 1.0);
    // Shifted 0.006° east, it no longer covers the field's west end.
    write_geotiff(
        &dir.join("map.tif"),
        cols,
        rows,
        &values,
        Some((scale, [lon + 0.002, lat + 0.002])),
    );
    let out = gvcover(&["eval", dir.join("field.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("map.tif") && e.contains("does not cover the region"),
        "{e}"
    );
}
