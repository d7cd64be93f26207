//! Plane geometry the figures need before anything is drawn: a rectangular window, clipping of
//! rings and polylines to it, dashes and hatching.
//!
//! Everything is clipped to the visible window in data coordinates first, so that the drawing
//! library never sees points far outside the picture (plotters clamps such points to the drawing
//! area, which distorts shapes, and its rasteriser walks every scanline of a shape's extent).

/// A point in data (or pixel) coordinates.
pub(crate) type Pt = (f64, f64);

/// An axis-aligned rectangle `[x0, x1] × [y0, y1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Window {
    pub(crate) x0: f64,
    pub(crate) x1: f64,
    pub(crate) y0: f64,
    pub(crate) y1: f64,
}

impl Window {
    /// The window of the finite points among `pts`, `None` if there are none.
    pub(crate) fn around(pts: impl IntoIterator<Item = Pt>) -> Option<Self> {
        let mut w: Option<Self> = None;
        for (x, y) in pts {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            w = Some(match w {
                None => Self {
                    x0: x,
                    x1: x,
                    y0: y,
                    y1: y,
                },
                Some(w) => Self {
                    x0: w.x0.min(x),
                    x1: w.x1.max(x),
                    y0: w.y0.min(y),
                    y1: w.y1.max(y),
                },
            });
        }
        w
    }

    /// The smallest window containing both.
    pub(crate) fn union(self, o: Self) -> Self {
        Self {
            x0: self.x0.min(o.x0),
            x1: self.x1.max(o.x1),
            y0: self.y0.min(o.y0),
            y1: self.y1.max(o.y1),
        }
    }

    /// Width.
    pub(crate) fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    pub(crate) fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// The centre.
    pub(crate) fn center(&self) -> Pt {
        (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }

    /// Grown by `margin` on every side.
    pub(crate) fn padded(self, margin: f64) -> Self {
        Self {
            x0: self.x0 - margin,
            x1: self.x1 + margin,
            y0: self.y0 - margin,
            y1: self.y1 + margin,
        }
    }

    /// A window with positive, finite width and height: degenerate sides are widened to
    /// `fallback` (or to a tenth of the other side when that is larger).
    pub(crate) fn non_degenerate(self, fallback: f64) -> Self {
        let ok = [self.x0, self.x1, self.y0, self.y1]
            .iter()
            .all(|v| v.is_finite());
        if !ok {
            return Self {
                x0: -fallback,
                x1: fallback,
                y0: -fallback,
                y1: fallback,
            };
        }
        let (cx, cy) = self.center();
        let mut w = self.width();
        let mut h = self.height();
        let min_side = fallback.max(1e-9 * cx.abs().max(cy.abs()));
        if !(w > 0.0) {
            w = (0.1 * h).max(min_side);
        }
        if !(h > 0.0) {
            h = (0.1 * w).max(min_side);
        }
        Self {
            x0: cx - 0.5 * w,
            x1: cx + 0.5 * w,
            y0: cy - 0.5 * h,
            y1: cy + 0.5 * h,
        }
    }

    /// The window with the same centre whose aspect `width / height` is `aspect`, containing this
    /// one.
    pub(crate) fn with_aspect(self, aspect: f64) -> Self {
        let (cx, cy) = self.center();
        let (mut w, mut h) = (self.width(), self.height());
        if !(aspect > 0.0 && aspect.is_finite() && w > 0.0 && h > 0.0) {
            return self;
        }
        if w / h < aspect {
            w = h * aspect;
        } else {
            h = w / aspect;
        }
        Self {
            x0: cx - 0.5 * w,
            x1: cx + 0.5 * w,
            y0: cy - 0.5 * h,
            y1: cy + 0.5 * h,
        }
    }

    /// Whether `p` is inside (boundary included).
    pub(crate) fn contains(&self, p: Pt) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
}

/// The finite points of a ring, without a repeated closing point; empty when fewer than three
/// remain.
pub(crate) fn clean_ring(ring: impl IntoIterator<Item = Pt>) -> Vec<Pt> {
    let mut out: Vec<Pt> = Vec::new();
    for p in ring {
        if p.0.is_finite() && p.1.is_finite() && out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    if out.len() < 3 {
        out.clear();
    }
    out
}

/// `ring ∩ window` (Sutherland–Hodgman). For a non-convex ring the result may contain zero-width
/// spikes along the window's edges; they change neither the even-odd nor the non-zero fill.
pub(crate) fn clip_ring(ring: &[Pt], w: &Window) -> Vec<Pt> {
    if ring.len() < 3 {
        return Vec::new();
    }
    if ring.iter().all(|&p| w.contains(p)) {
        return ring.to_vec();
    }
    let mut out = ring.to_vec();
    for side in [Side::Left, Side::Right, Side::Bottom, Side::Top] {
        if out.is_empty() {
            break;
        }
        let input = std::mem::take(&mut out);
        let n = input.len();
        for k in 0..n {
            let (a, b) = (input[(k + n - 1) % n], input[k]);
            match (side.keeps(a, w), side.keeps(b, w)) {
                (true, true) => out.push(b),
                (true, false) => out.push(side.cut(a, b, w)),
                (false, true) => {
                    out.push(side.cut(a, b, w));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
    }
    clean_ring(out)
}

/// One side of a window, as a clipping half-plane.
#[derive(Clone, Copy)]
enum Side {
    Left,
    Right,
    Bottom,
    Top,
}

impl Side {
    fn keeps(self, p: Pt, w: &Window) -> bool {
        match self {
            Side::Left => p.0 >= w.x0,
            Side::Right => p.0 <= w.x1,
            Side::Bottom => p.1 >= w.y0,
            Side::Top => p.1 <= w.y1,
        }
    }

    /// Where segment `ab`, which crosses this side's line, meets it.
    fn cut(self, a: Pt, b: Pt, w: &Window) -> Pt {
        match self {
            Side::Left => at_x(a, b, w.x0),
            Side::Right => at_x(a, b, w.x1),
            Side::Bottom => at_y(a, b, w.y0),
            Side::Top => at_y(a, b, w.y1),
        }
    }
}

fn at_x(a: Pt, b: Pt, x: f64) -> Pt {
    let t = (x - a.0) / (b.0 - a.0);
    (x, a.1 + t * (b.1 - a.1))
}

fn at_y(a: Pt, b: Pt, y: f64) -> Pt {
    let t = (y - a.1) / (b.1 - a.1);
    (a.0 + t * (b.0 - a.0), y)
}

/// The visible pieces of a polyline (Liang–Barsky on every segment); non-finite points break the
/// line.
pub(crate) fn clip_polyline(pts: &[Pt], w: &Window) -> Vec<Vec<Pt>> {
    let mut pieces: Vec<Vec<Pt>> = Vec::new();
    let mut current: Vec<Pt> = Vec::new();
    for seg in pts.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let visible = if [a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
            clip_segment(a, b, w)
        } else {
            None
        };
        match visible {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() >= 2 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(p);
                }
                current.push(q);
            }
            None => {
                if current.len() >= 2 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        pieces.push(current);
    }
    pieces
}

/// The part of segment `ab` inside the window.
fn clip_segment(a: Pt, b: Pt, w: &Window) -> Option<(Pt, Pt)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - w.x0),
        (dx, w.x1 - a.0),
        (-dy, a.1 - w.y0),
        (dy, w.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((at(t0), at(t1)))
}

/// A polyline (in pixels) cut into dashes of length `dash` separated by gaps of length `gap`.
pub(crate) fn dashes(pts: &[Pt], dash: f64, gap: f64) -> Vec<Vec<Pt>> {
    let mut out = Vec::new();
    if !(dash > 0.0 && gap >= 0.0) {
        return out;
    }
    let period = dash + gap;
    let mut phase = 0.0_f64; // distance travelled within the current period
    let mut current: Vec<Pt> = Vec::new();
    for seg in pts.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if !(len > 0.0 && len.is_finite()) {
            continue;
        }
        let at = |s: f64| (a.0 + (b.0 - a.0) * s / len, a.1 + (b.1 - a.1) * s / len);
        let mut s = 0.0;
        while s < len {
            if phase < dash {
                if current.is_empty() {
                    current.push(at(s));
                }
                let step = (dash - phase).min(len - s);
                s += step;
                phase += step;
                current.push(at(s));
                if phase >= dash && current.len() >= 2 {
                    out.push(std::mem::take(&mut current));
                }
            } else {
                let step = (period - phase).min(len - s);
                s += step;
                phase += step;
                current.clear();
            }
            if phase >= period {
                phase = 0.0;
            }
        }
    }
    if current.len() >= 2 {
        out.push(current);
    }
    out
}

/// Segments of the lines `(x − y)/√2 = k · spacing` (45°), inside the even-odd union of `rings`,
/// each with its line number `k`.
pub(crate) fn hatch(rings: &[Vec<Pt>], spacing: f64) -> Vec<(i64, Pt, Pt)> {
    let mut out = Vec::new();
    if !(spacing > 0.0 && spacing.is_finite()) {
        return out;
    }
    // Rotated frame: u = (x − y)/√2 across the lines, v = (x + y)/√2 along them.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let to_uv = |p: Pt| (s * (p.0 - p.1), s * (p.0 + p.1));
    let to_xy = |u: f64, v: f64| (s * (u + v), s * (v - u));
    let uv: Vec<Vec<Pt>> = rings
        .iter()
        .map(|r| r.iter().map(|&p| to_uv(p)).collect())
        .collect();
    let Some(bounds) = Window::around(uv.iter().flatten().copied()) else {
        return out;
    };
    let step = spacing;
    let first = (bounds.x0 / step).ceil();
    let last = (bounds.x1 / step).floor();
    if !(last - first < 1e5) {
        return out;
    }
    let mut k = first;
    let mut crossings: Vec<f64> = Vec::new();
    while k <= last {
        let u = k * step;
        crossings.clear();
        for ring in &uv {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                if (a.0 <= u) != (b.0 <= u) {
                    let t = (u - a.0) / (b.0 - a.0);
                    crossings.push(a.1 + t * (b.1 - a.1));
                }
            }
        }
        crossings.sort_by(f64::total_cmp);
        for pair in crossings.chunks_exact(2) {
            out.push((k as i64, to_xy(u, pair[0]), to_xy(u, pair[1])));
        }
        k += 1.0;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Window = Window {
        x0: 0.0,
        x1: 10.0,
        y0: 0.0,
        y1: 10.0,
    };

    fn area(r: &[Pt]) -> f64 {
        let n = r.len();
        0.5 * (0..n)
            .map(|i| r[i].0 * r[(i + 1) % n].1 - r[(i + 1) % n].0 * r[i].1)
            .sum::<f64>()
    }

    #[test]
    fn clipping_a_square_half_outside_keeps_the_inside_half() {
        let sq = [(5.0, 2.0), (15.0, 2.0), (15.0, 6.0), (5.0, 6.0)];
        let c = clip_ring(&sq, &W);
        assert!((area(&c) - 20.0).abs() < 1e-12, "{c:?}");
        assert!(clip_ring(&[(20.0, 20.0), (30.0, 20.0), (30.0, 30.0)], &W).is_empty());
    }

    #[test]
    fn polyline_is_cut_at_the_window_and_at_non_finite_points() {
        let pts = [
            (-5.0, 5.0),
            (5.0, 5.0),
            (f64::NAN, 0.0),
            (5.0, 1.0),
            (6.0, 1.0),
        ];
        let pieces = clip_polyline(&pts, &W);
        assert_eq!(
            pieces,
            vec![vec![(0.0, 5.0), (5.0, 5.0)], vec![(5.0, 1.0), (6.0, 1.0)]]
        );
    }

    #[test]
    fn dashes_cover_the_dash_fraction_of_the_length() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 3.0, 1.0);
        let inked: f64 = d
            .iter()
            .map(|p| {
                p.windows(2)
                    .map(|s| (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1))
                    .sum::<f64>()
            })
            .sum();
        // 20 units: five periods of 4, each inked 3.
        assert!((inked - 15.0).abs() < 1e-9, "{inked}");
    }

    #[test]
    fn hatching_a_square_with_a_hole_skips_the_hole() {
        let outer = vec![(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)];
        let hole = vec![(1.0, 1.0), (1.0, 3.0), (3.0, 3.0), (3.0, 1.0)];
        let lines = hatch(std::slice::from_ref(&outer), 0.5);
        let with_hole = hatch(&[outer, hole], 0.5);
        let len = |ls: &[(i64, Pt, Pt)]| {
            ls.iter()
                .map(|(_, a, b)| (b.0 - a.0).hypot(b.1 - a.1))
                .sum::<f64>()
        };
        // Line density 1/0.5 per unit: inked length ≈ area / spacing.
        assert!((len(&lines) - 32.0).abs() < 2.0, "{}", len(&lines));
        assert!((len(&with_hole) - 24.0).abs() < 2.0, "{}", len(&with_hole));
        assert!(with_hole.len() > lines.len());
    }
}
