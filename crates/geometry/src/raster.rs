//! A piecewise-constant importance density on an axis-aligned grid, integrated exactly.
//!
//! `φ` is `v[j][i]` on the cell `[x₀ + i Δx, x₀ + (i+1) Δx) × [y₀ + j Δy, y₀ + (j+1) Δy)` and `0`
//! outside the grid. Integrals over a polygon follow Green's theorem, `∫∫_P φ = ∮_{∂P} M dy`
//! with `M(x, y) = ∫_{−∞}^x φ(s, y) ds`: along a row `M` is a running sum of the row's cells,
//! linear in `x` within each cell. Every edge is cut where it crosses a grid line; on each piece
//! (one cell) `M` and `y` are affine in the edge's parameter, so the trapezoid rule integrates
//! `M dy` exactly, and the first moments `∫∫ φ x` (`∮ M_x dy`, `M_x` quadratic) and `∫∫ φ y`
//! (`∮ y M dy`) by Simpson's rule, exactly too. The cost is the number of grid lines the rings
//! cross, not the number of cells they enclose.

use geo::{Coord, LineString, Polygon};
use thiserror::Error;

/// Why a raster cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RasterError {
    /// The grid has no cells, or its value count is not `columns × rows`. Remedy: give one value
    /// per cell.
    #[error(
        "the grid must have at least one cell and exactly columns × rows = {expected} values, got {got}"
    )]
    Shape {
        /// `columns × rows`.
        expected: usize,
        /// The values given.
        got: usize,
    },
    /// The cell size or the origin is not finite, or a cell size is not positive. Remedy: give
    /// positive cell sizes in metres and a finite origin.
    #[error(
        "the cell size must be positive and finite and the origin finite, got cell {cell:?}, origin {origin:?}"
    )]
    Georeference {
        /// The cell size.
        cell: [f64; 2],
        /// The south-west corner.
        origin: [f64; 2],
    },
    /// A value is negative, NaN or infinite. Remedy: importance values are finite and `≥ 0`.
    #[error(
        "the value at column {column}, row {row} (row 0 is the southern one) is {value}: values must be finite and at least 0"
    )]
    Value {
        /// Its column, from the west.
        column: usize,
        /// Its row, from the south.
        row: usize,
        /// The value.
        value: f64,
    },
    /// Every value is zero. Remedy: give some cell a positive importance.
    #[error("every value is 0: the importance must be positive somewhere")]
    AllZero,
}

/// The lines of a grid: where a piecewise-constant raster can change value. Small and `Copy`,
/// for code that only needs to cut curves at the grid lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridLines {
    /// The south-west corner.
    pub origin: Coord<f64>,
    /// The cell size `(Δx, Δy)`, metres.
    pub cell: Coord<f64>,
    /// The number of columns (cells along `x`).
    pub columns: usize,
    /// The number of rows (cells along `y`).
    pub rows: usize,
}

impl GridLines {
    /// The north-east corner.
    pub fn max(&self) -> Coord<f64> {
        Coord {
            x: self.origin.x + self.cell.x * self.columns as f64,
            y: self.origin.y + self.cell.y * self.rows as f64,
        }
    }

    /// Appends the fractions `s ∈ (0, 1)` where the segment `a → b` crosses a grid line (within
    /// the grid's extent; unsorted, vertical lines first).
    pub fn crossings(&self, a: Coord<f64>, b: Coord<f64>, out: &mut Vec<f64>) {
        let hi = self.max();
        axis_crossings(a.x, b.x, self.origin.x, self.cell.x, self.columns, out);
        axis_crossings(a.y, b.y, self.origin.y, self.cell.y, self.rows, out);
        // Only crossings within the grid's extent along the other axis are boundaries; keeping
        // the others costs one extra knot and is harmless, but they are dropped for economy.
        out.retain(|&s| {
            let p = Coord {
                x: a.x + s * (b.x - a.x),
                y: a.y + s * (b.y - a.y),
            };
            p.x >= self.origin.x && p.x <= hi.x && p.y >= self.origin.y && p.y <= hi.y
        });
    }

    /// Whether a grid line passes through the closed box `[min, max]`: `false` when the box lies
    /// within one cell or wholly outside the grid.
    pub fn may_meet(&self, min: Coord<f64>, max: Coord<f64>) -> bool {
        let hi = self.max();
        if max.x < self.origin.x || min.x > hi.x || max.y < self.origin.y || min.y > hi.y {
            return false;
        }
        let line_in = |lo: f64, up: f64, o: f64, d: f64| {
            (((lo - o) / d).floor() != ((up - o) / d).floor()) || ((lo - o) / d).fract() == 0.0
        };
        line_in(min.x, max.x, self.origin.x, self.cell.x)
            || line_in(min.y, max.y, self.origin.y, self.cell.y)
    }

    /// The cell holding `p`, `(column, row)`, as signed indices (outside the grid they are out of
    /// `0..columns`, `0..rows`).
    fn cell_of(&self, p: Coord<f64>) -> (i64, i64) {
        // Saturating casts of finite or infinite floors; NaN gives 0, only on NaN input.
        #[allow(clippy::cast_possible_truncation)]
        let i = ((p.x - self.origin.x) / self.cell.x).floor() as i64;
        #[allow(clippy::cast_possible_truncation)]
        let j = ((p.y - self.origin.y) / self.cell.y).floor() as i64;
        (i, j)
    }
}

/// The fractions `s ∈ (0, 1)` where `u₀ + s (u₁ − u₀)` equals a line `o + k d`, `k ∈ 0..=n`.
fn axis_crossings(u0: f64, u1: f64, o: f64, d: f64, n: usize, out: &mut Vec<f64>) {
    let (lo, hi) = (u0.min(u1), u0.max(u1));
    let du = u1 - u0;
    if du == 0.0 || !du.is_finite() {
        return;
    }
    let n = n as f64;
    let k_lo = ((lo - o) / d).ceil().max(0.0);
    let k_hi = ((hi - o) / d).floor().min(n);
    let mut k = k_lo;
    while k <= k_hi {
        let s = (o + k * d - u0) / du;
        if s > 0.0 && s < 1.0 {
            out.push(s);
        }
        k += 1.0;
    }
}

/// A piecewise-constant density on an axis-aligned grid (module docs), `0` outside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    lines: GridLines,
    /// Row-major values, row 0 the southern one.
    values: Vec<f64>,
    /// Per row, `columns + 1` running sums `Σ_{k<i} v[j][k] Δx`.
    cumulative: Vec<f64>,
    /// Per row, `columns + 1` running sums `Σ_{k<i} v[j][k] (x_{k+1}² − x_k²) / 2`.
    cumulative_x: Vec<f64>,
    max: f64,
}

impl Raster {
    /// A raster of `columns × rows` cells of size `cell` (`[Δx, Δy]`, metres) whose south-west
    /// corner is `origin`; `values` row by row, the southern row first, each from west to east.
    ///
    /// ```
    /// use gvcover_geometry::{Coord, Density, LineString, Polygon, Raster};
    /// // Two cells of 1 m: 1 to the west, 3 to the east.
    /// let r = Raster::new(Coord { x: 0.0, y: 0.0 }, [1.0, 1.0], 2, 1, vec![1.0, 3.0]).unwrap();
    /// let d = Density::raster(r);
    /// // The square [0.5, 1.5] × [0, 1] holds half of each cell.
    /// let p = Polygon::new(LineString::from(vec![(0.5, 0.0), (1.5, 0.0), (1.5, 1.0), (0.5, 1.0)]), vec![]);
    /// assert!((d.integrate_polygon(&p) - 2.0).abs() < 1e-15);
    /// ```
    pub fn new(
        origin: Coord<f64>,
        cell: [f64; 2],
        columns: usize,
        rows: usize,
        values: Vec<f64>,
    ) -> Result<Self, RasterError> {
        let expected = columns.saturating_mul(rows);
        if expected == 0 || values.len() != expected {
            return Err(RasterError::Shape {
                expected,
                got: values.len(),
            });
        }
        let finite = [cell[0], cell[1], origin.x, origin.y]
            .iter()
            .all(|v| v.is_finite());
        if !(finite && cell[0] > 0.0 && cell[1] > 0.0) {
            return Err(RasterError::Georeference {
                cell,
                origin: [origin.x, origin.y],
            });
        }
        if let Some((k, &value)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
        {
            return Err(RasterError::Value {
                column: k % columns,
                row: k / columns,
                value,
            });
        }
        let max = values.iter().copied().fold(0.0, f64::max);
        if max <= 0.0 {
            return Err(RasterError::AllZero);
        }
        let lines = GridLines {
            origin,
            cell: Coord {
                x: cell[0],
                y: cell[1],
            },
            columns,
            rows,
        };
        let mut cumulative = Vec::with_capacity(rows * (columns + 1));
        let mut cumulative_x = Vec::with_capacity(rows * (columns + 1));
        for row in values.chunks(columns) {
            let (mut m, mut mx) = (0.0, 0.0);
            cumulative.push(0.0);
            cumulative_x.push(0.0);
            for (i, &v) in row.iter().enumerate() {
                let (x0, x1) = (lines.x_line(i), lines.x_line(i + 1));
                m += v * (x1 - x0);
                mx += v * 0.5 * (x1 * x1 - x0 * x0);
                cumulative.push(m);
                cumulative_x.push(mx);
            }
        }
        Ok(Self {
            lines,
            values,
            cumulative,
            cumulative_x,
            max,
        })
    }

    /// The grid's lines.
    pub fn lines(&self) -> &GridLines {
        &self.lines
    }

    /// The values, row-major, the southern row first.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The largest value.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// `φ(p)`: the value of the cell holding `p` (cells are closed to the west and south), `0`
    /// outside the grid.
    pub fn value(&self, p: Coord<f64>) -> f64 {
        let (i, j) = self.lines.cell_of(p);
        self.at(i, j).unwrap_or(0.0)
    }

    fn at(&self, i: i64, j: i64) -> Option<f64> {
        let (i, j) = (usize::try_from(i).ok()?, usize::try_from(j).ok()?);
        (i < self.lines.columns && j < self.lines.rows)
            .then(|| self.values[j * self.lines.columns + i])
    }

    /// `(M, M_x)` at `p`, `p` taken in the cell `(i, j)` (module docs).
    fn antiderivatives(&self, i: i64, j: i64, p: Coord<f64>) -> (f64, f64) {
        let n = self.lines.columns;
        let Some(j) = usize::try_from(j).ok().filter(|&j| j < self.lines.rows) else {
            return (0.0, 0.0);
        };
        let row = j * (n + 1);
        if i < 0 {
            return (0.0, 0.0);
        }
        let i = usize::try_from(i).unwrap_or(usize::MAX);
        if i >= n {
            return (self.cumulative[row + n], self.cumulative_x[row + n]);
        }
        let v = self.values[j * n + i];
        let x0 = self.lines.x_line(i);
        (
            self.cumulative[row + i] + v * (p.x - x0),
            self.cumulative_x[row + i] + v * 0.5 * (p.x * p.x - x0 * x0),
        )
    }

    /// Signed `(∫ φ, ∫ φ x, ∫ φ y)` over the region a closed ring bounds (positive when it runs
    /// counter-clockwise; the closing vertex may repeat the first). Exact up to rounding.
    pub fn ring_moments(&self, ring: &[Coord<f64>]) -> [f64; 3] {
        let n = ring.len();
        if n < 3 {
            return [0.0; 3];
        }
        let mut total = [0.0; 3];
        let mut cuts = Vec::new();
        for k in 0..n {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            let dy = b.y - a.y;
            if dy == 0.0
                || !(a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite())
            {
                continue;
            }
            cuts.clear();
            cuts.push(0.0);
            axis_crossings(
                a.x,
                b.x,
                self.lines.origin.x,
                self.lines.cell.x,
                self.lines.columns,
                &mut cuts,
            );
            axis_crossings(
                a.y,
                b.y,
                self.lines.origin.y,
                self.lines.cell.y,
                self.lines.rows,
                &mut cuts,
            );
            cuts.push(1.0);
            cuts.sort_by(f64::total_cmp);
            let at = |s: f64| Coord {
                x: a.x + s * (b.x - a.x),
                y: a.y + s * (b.y - a.y),
            };
            for w in cuts.windows(2) {
                let (s0, s1) = (w[0], w[1]);
                if s1 <= s0 {
                    continue;
                }
                let (p0, p1, pm) = (at(s0), at(s1), at(0.5 * (s0 + s1)));
                let (i, j) = self.lines.cell_of(pm);
                let (m0, mx0) = self.antiderivatives(i, j, p0);
                let (m1, mx1) = self.antiderivatives(i, j, p1);
                let (mm, mxm) = self.antiderivatives(i, j, pm);
                let dyp = p1.y - p0.y;
                // `M` affine: trapezoid; `M_x` and `y M` quadratic: Simpson.
                total[0] += 0.5 * (m0 + m1) * dyp;
                total[1] += (mx0 + 4.0 * mxm + mx1) / 6.0 * dyp;
                total[2] += (p0.y * m0 + 4.0 * pm.y * mm + p1.y * m1) / 6.0 * dyp;
            }
        }
        total
    }

    /// `∫_P φ` over a polygon with holes: outer rings add and holes subtract, whatever their
    /// orientation.
    pub fn integrate_polygon(&self, poly: &Polygon<f64>) -> f64 {
        let ring = |r: &LineString<f64>| self.ring_moments(&r.0)[0].abs();
        let outer = ring(poly.exterior());
        let holes: f64 = poly.interiors().iter().map(ring).fold(0.0, |a, b| a + b);
        (outer - holes).max(0.0)
    }
}

impl GridLines {
    /// `x₀ + i Δx`.
    fn x_line(&self, i: usize) -> f64 {
        self.origin.x + self.cell.x * i as f64
    }
}
