//! Filling shapes with holes and several parts: one drawing element for any set of rings, filled
//! by the even-odd rule.
//!
//! plotters fills only simple polygons. Here an SVG gets one `<polygon>` per shape, its rings
//! joined by zero-width bridges (which change no winding number, so holes stay holes under either
//! fill rule), and a bitmap gets exact even-odd scanline spans, so that every pixel whose centre is
//! inside the shape, and no other, takes the fill colour.

use plotters::backend::{BitMapBackend, DrawingBackend, RGBPixel, SVGBackend};
use plotters::element::{Drawable, PointCollection};
use plotters::style::RGBColor;
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// A drawing backend that can fill a set of rings (pixel coordinates) by the even-odd rule.
pub(crate) trait FillBackend: DrawingBackend {
    /// Fills the even-odd union of `rings` with `colour`.
    fn fill_rings(
        &mut self,
        rings: &[&[BackendCoord]],
        colour: RGBColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>>;
}

impl FillBackend for SVGBackend<'_> {
    fn fill_rings(
        &mut self,
        rings: &[&[BackendCoord]],
        colour: RGBColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let rings: Vec<&[BackendCoord]> = rings.iter().copied().filter(|r| r.len() >= 3).collect();
        let Some(first) = rings.first() else {
            return Ok(());
        };
        // One closed walk: the first ring, then each further ring reached from the first ring's
        // start point and left the same way.
        let anchor = first[0];
        let mut walk: Vec<BackendCoord> =
            Vec::with_capacity(rings.iter().map(|r| r.len() + 2).sum());
        walk.extend_from_slice(first);
        walk.push(anchor);
        for ring in &rings[1..] {
            walk.extend_from_slice(ring);
            walk.push(ring[0]);
            walk.push(anchor);
        }
        self.fill_polygon(walk, &colour)
    }
}

impl FillBackend for BitMapBackend<'_, RGBPixel> {
    fn fill_rings(
        &mut self,
        rings: &[&[BackendCoord]],
        colour: RGBColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (w, h) = self.get_size();
        for (y, x0, x1) in spans(rings, (w, h)) {
            self.draw_rect((x0, y), (x1 + 1, y + 1), &colour, true)?;
        }
        Ok(())
    }
}

/// The pixel spans `(row, first column, last column)` whose pixel centres are inside the even-odd
/// union of `rings`, clipped to a `size` picture.
pub(crate) fn spans(rings: &[&[BackendCoord]], size: (u32, u32)) -> Vec<(i32, i32, i32)> {
    let (w, h) = (i64::from(size.0), i64::from(size.1));
    let mut ymin = i64::MAX;
    let mut ymax = i64::MIN;
    for p in rings.iter().filter(|r| r.len() >= 3).flat_map(|r| r.iter()) {
        ymin = ymin.min(i64::from(p.1));
        ymax = ymax.max(i64::from(p.1));
    }
    let (row0, row1) = (ymin.max(0), ymax.min(h));
    if row0 >= row1 {
        return Vec::new();
    }
    // Crossings of each row's centre line `y + 0.5`, bucketed by row.
    let mut rows: Vec<Vec<f64>> = vec![Vec::new(); (row1 - row0) as usize];
    for ring in rings.iter().filter(|r| r.len() >= 3) {
        let n = ring.len();
        for k in 0..n {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            if a.1 == b.1 {
                continue;
            }
            let (lo, hi) = if a.1 < b.1 { (a, b) } else { (b, a) };
            // Rows r with lo.y <= r + 0.5 < hi.y.
            let first = i64::from(lo.1).max(row0);
            let last = (i64::from(hi.1) - 1).min(row1 - 1);
            let slope = f64::from(hi.0 - lo.0) / f64::from(hi.1 - lo.1);
            for r in first..=last {
                let yc = r as f64 + 0.5;
                let x = f64::from(lo.0) + (yc - f64::from(lo.1)) * slope;
                rows[(r - row0) as usize].push(x);
            }
        }
    }
    let mut out = Vec::new();
    for (k, xs) in rows.iter_mut().enumerate() {
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Columns c with pair[0] <= c + 0.5 < pair[1].
            let c0 = ((pair[0] - 0.5).ceil() as i64).max(0);
            let c1 = ((pair[1] - 0.5).ceil() as i64 - 1).min(w - 1);
            if c0 <= c1 {
                out.push(((row0 + k as i64) as i32, c0 as i32, c1 as i32));
            }
        }
    }
    out
}

/// A filled shape: rings of points `P` (data coordinates of any chart), filled by the even-odd
/// rule in one colour.
pub(crate) struct RingFill<P> {
    points: Vec<P>,
    lens: Vec<usize>,
    colour: RGBColor,
}

impl<P> RingFill<P> {
    /// A shape of the given rings; rings with fewer than three points are dropped.
    pub(crate) fn new(rings: impl IntoIterator<Item = Vec<P>>, colour: RGBColor) -> Self {
        let mut points = Vec::new();
        let mut lens = Vec::new();
        for r in rings {
            if r.len() >= 3 {
                lens.push(r.len());
                points.extend(r);
            }
        }
        Self {
            points,
            lens,
            colour,
        }
    }

    /// Whether there is nothing to fill.
    pub(crate) fn is_empty(&self) -> bool {
        self.lens.is_empty()
    }
}

impl<'a, P: 'a> PointCollection<'a, P> for &'a RingFill<P> {
    type Point = &'a P;
    type IntoIter = &'a [P];
    fn point_iter(self) -> &'a [P] {
        &self.points
    }
}

impl<P, DB: FillBackend> Drawable<DB> for RingFill<P> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let px: Vec<BackendCoord> = pos.collect();
        let mut rings: Vec<&[BackendCoord]> = Vec::with_capacity(self.lens.len());
        let mut start = 0;
        for &n in &self.lens {
            if let Some(r) = px.get(start..start + n) {
                rings.push(r);
            }
            start += n;
        }
        backend.fill_rings(&rings, self.colour)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_of_a_square_with_a_hole_leave_the_hole_empty() {
        let outer = [(0, 0), (10, 0), (10, 10), (0, 10)];
        let hole = [(3, 3), (3, 7), (7, 7), (7, 3)];
        let s = spans(&[&outer, &hole], (100, 100));
        let covered: i32 = s.iter().map(|(_, a, b)| b - a + 1).sum();
        assert_eq!(covered, 100 - 16);
        assert!(
            s.iter()
                .all(|&(y, a, b)| (0..10).contains(&y) && a >= 0 && b <= 9)
        );
    }

    #[test]
    fn spans_are_clipped_to_the_picture() {
        let big = [(-1000, -1000), (1000, -1000), (1000, 1000), (-1000, 1000)];
        let s = spans(&[&big], (4, 3));
        assert_eq!(s, vec![(0, 0, 3), (1, 0, 3), (2, 0, 3)]);
    }
}
