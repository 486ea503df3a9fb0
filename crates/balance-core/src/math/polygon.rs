//! Convex polygons in the ground plane: the base of support (BoS) and the
//! regions derived from it, in the half-plane form `B r <= c` of (4.32).
//!
//! Indices in this file run over vertex buffers of fixed capacity
//! [`MAX_VERTICES`] and are bounded by a length that construction checked
//! against that capacity (or reduced modulo it), never by caller data.

use crate::Vec2;
use crate::error::PolygonError;
use crate::math::float::{abs, sqrt};

/// Maximal number of vertices of a [`ConvexPolygon`] (a fixed capacity, so
/// polygons live on the stack and are `Copy`).
pub const MAX_VERTICES: usize = 16;

/// A convex polygon in the ground plane, stored both as its vertices
/// (counter-clockwise, no repeated or collinear vertices) and as the
/// half-plane form `B r <= c` of (4.32), (5.13): row `i` of `B` is the
/// outward unit normal of edge `i` (from vertex `i` to vertex `i + 1`) and
/// `c_i` its offset, so `c_i - B_i r` is the distance of `r` to the line of
/// edge `i` (positive inside).
///
/// ```
/// use balance_core::{math::ConvexPolygon, Vec2};
/// // HOAP-2 foot about the ankle (section 5.10.4): x in [-40, 58] mm, y in [-31.5, 31.5] mm.
/// let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// assert!(bos.contains(&Vec2::new(0.05, 0.0)));
/// assert!((bos.signed_distance(&Vec2::new(0.05, 0.0)) - 0.008).abs() < 1e-12);
/// assert!((bos.signed_distance(&Vec2::new(0.068, 0.0)) + 0.010).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvexPolygon {
    vertices: [Vec2; MAX_VERTICES],
    normals: [Vec2; MAX_VERTICES],
    offsets: [f64; MAX_VERTICES],
    /// Length of edge `i`; its unit direction is `(-n_i.y, n_i.x)`.
    lengths: [f64; MAX_VERTICES],
    len: usize,
}

#[inline]
fn cross(a: &Vec2, b: &Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The scale of `points` for their tolerances: the largest coordinate
/// magnitude (at least `f64::MIN_POSITIVE`); [`PolygonError::NonFinite`] for
/// a non-finite coordinate.
fn scale_of(points: &[Vec2]) -> Result<f64, PolygonError> {
    if points.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return Err(PolygonError::NonFinite);
    }
    Ok(points
        .iter()
        .fold(0.0_f64, |m, p| m.max(abs(p.x)).max(abs(p.y)))
        .max(f64::MIN_POSITIVE))
}

impl ConvexPolygon {
    /// Builds a polygon from its vertices, in either orientation.
    ///
    /// Repeated vertices and vertices in the middle of a straight edge are
    /// dropped. Errors: a non-finite coordinate, fewer than three distinct
    /// vertices, all vertices on one line, a non-convex or self-intersecting
    /// sequence, more than [`MAX_VERTICES`] vertices.
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    pub fn from_vertices(points: &[Vec2]) -> Result<Self, PolygonError> {
        let scale = scale_of(points)?;
        let (len_tol, area_tol) = (1e-12 * scale, 1e-12 * scale * scale);

        // Distinct consecutive vertices (cyclically).
        let mut buf = [Vec2::zeros(); MAX_VERTICES];
        let mut n = 0usize;
        for p in points {
            let dup = n > 0 && buf.get(n - 1).is_some_and(|q| (p - q).norm() <= len_tol);
            if dup {
                continue;
            }
            let slot = buf.get_mut(n).ok_or(PolygonError::TooManyVertices)?;
            *slot = *p;
            n += 1;
        }
        while n > 1 && (buf[n - 1] - buf[0]).norm() <= len_tol {
            n -= 1;
        }
        if n < 3 {
            return Err(PolygonError::TooFewVertices);
        }
        let verts = &mut buf[..n];
        let twice_area: f64 = (0..n).map(|i| cross(&verts[i], &verts[(i + 1) % n])).sum();
        if abs(twice_area) <= area_tol {
            return Err(PolygonError::Collinear);
        }
        if twice_area < 0.0 {
            verts.reverse();
        }

        // Drop vertices in the middle of straight edges; reject right turns.
        let mut out = [Vec2::zeros(); MAX_VERTICES];
        let mut m = 0usize;
        for i in 0..n {
            let prev = verts[(i + n - 1) % n];
            let cur = verts[i];
            let next = verts[(i + 1) % n];
            let turn = cross(&(cur - prev), &(next - cur));
            if turn < -area_tol {
                return Err(PolygonError::NotConvex);
            }
            if turn > area_tol {
                out[m] = cur;
                m += 1;
            } else if (cur - prev).dot(&(next - cur)) < 0.0 {
                // A spike folding back onto itself.
                return Err(PolygonError::NotConvex);
            }
        }
        if m < 3 {
            return Err(PolygonError::Collinear);
        }
        let poly = Self::from_ccw_unchecked(&out[..m]);
        // Left turns everywhere is not enough (a pentagram has them): every
        // vertex must satisfy every half-plane.
        let inside_tol = 1e-9 * scale;
        for v in poly.vertices() {
            for (nrm, c) in poly.half_planes() {
                if nrm.dot(v) > c + inside_tol {
                    return Err(PolygonError::NotConvex);
                }
            }
        }
        Ok(poly)
    }

    /// The axis-aligned rectangle `x_min <= x <= x_max`, `y_min <= y <= y_max`,
    /// e.g. the HOAP-2 foot BoS about the ankle `(58, -40, 31.5, -31.5) mm`
    /// of section 5.10.4 is `rectangle(-0.040, 0.058, -0.0315, 0.0315)`.
    pub fn rectangle(x_min: f64, x_max: f64, y_min: f64, y_max: f64) -> Result<Self, PolygonError> {
        Self::from_vertices(&[
            Vec2::new(x_min, y_min),
            Vec2::new(x_max, y_min),
            Vec2::new(x_max, y_max),
            Vec2::new(x_min, y_max),
        ])
    }

    /// Builds the half-plane form from vertices already known to be a valid
    /// counter-clockwise convex polygon with at most `MAX_VERTICES` entries.
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    fn from_ccw_unchecked(v: &[Vec2]) -> Self {
        let n = v.len().min(MAX_VERTICES);
        let mut p = Self {
            vertices: [Vec2::zeros(); MAX_VERTICES],
            normals: [Vec2::zeros(); MAX_VERTICES],
            offsets: [0.0; MAX_VERTICES],
            lengths: [0.0; MAX_VERTICES],
            len: n,
        };
        for i in 0..n {
            let a = v[i];
            let b = v[(i + 1) % n];
            let e = b - a;
            let length = sqrt(e.x * e.x + e.y * e.y);
            let nrm = Vec2::new(e.y, -e.x) / length;
            p.lengths[i] = length;
            p.vertices[i] = a;
            p.normals[i] = nrm;
            p.offsets[i] = nrm.dot(&a);
        }
        p
    }

    /// Number of vertices (= number of edges = number of rows of `B`).
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a polygon has at least three vertices.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        false
    }

    /// Vertices, counter-clockwise.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> &[Vec2] {
        self.vertices.get(..self.len).unwrap_or(&[])
    }

    /// Rows of `B` in (4.32): the outward unit normals of the edges.
    #[inline]
    #[must_use]
    pub fn normals(&self) -> &[Vec2] {
        self.normals.get(..self.len).unwrap_or(&[])
    }

    /// The vector `c` of (4.32): `B_i r <= c_i` for every point `r` inside.
    #[inline]
    #[must_use]
    pub fn offsets(&self) -> &[f64] {
        self.offsets.get(..self.len).unwrap_or(&[])
    }

    /// The rows `(B_i, c_i)` of (4.32).
    pub fn half_planes(&self) -> impl Iterator<Item = (&Vec2, f64)> + '_ {
        self.normals().iter().zip(self.offsets().iter().copied())
    }

    /// The edges as `(start, end)` vertex pairs, counter-clockwise.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let v = self.vertices();
        let n = v.len();
        (0..n).filter_map(move |i| Some((*v.get(i)?, *v.get((i + 1) % n)?)))
    }

    /// Whether `r` satisfies `B r <= c` (boundary included). NaN is outside.
    #[must_use]
    pub fn contains(&self, r: &Vec2) -> bool {
        self.half_planes().all(|(n, c)| n.dot(r) <= c)
    }

    /// Signed Euclidean distance from `r` to the boundary: positive inside,
    /// negative outside, zero on the boundary (the 2D dynamic stability
    /// margin of Fig. 5.4 when `r` is the xCoM). NaN in, NaN out.
    #[must_use]
    pub fn signed_distance(&self, r: &Vec2) -> f64 {
        let inner = self
            .half_planes()
            .map(|(n, c)| c - n.dot(r))
            .fold(f64::INFINITY, f64::min);
        if inner.is_nan() || r.x.is_nan() || r.y.is_nan() {
            return f64::NAN;
        }
        if inner >= 0.0 {
            inner
        } else {
            -(r - self.closest_on_violated_edges(r)).norm()
        }
    }

    /// The point of the boundary closest to `r` (for `r` inside or outside).
    ///
    /// Inside, it is the foot of the perpendicular on the nearest edge line
    /// (for a convex polygon that foot lies on the edge). Outside, it lies on
    /// an edge whose half-plane `r` violates (at a vertex, on one of the two
    /// edges meeting there), so only those edges are searched.
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    pub fn closest_boundary_point(&self, r: &Vec2) -> Vec2 {
        let n = self.len.min(MAX_VERTICES);
        let (mut k, mut slack) = (0usize, f64::INFINITY);
        for i in 0..n {
            let s = self.offsets[i] - self.normals[i].dot(r);
            if s < slack {
                slack = s;
                k = i;
            }
        }
        if slack >= 0.0 {
            return r + self.normals[k] * slack;
        }
        self.closest_on_violated_edges(r)
    }

    /// Closest point to an outside `r` on the edges whose half-planes it
    /// violates (see [`Self::closest_boundary_point`]).
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    fn closest_on_violated_edges(&self, r: &Vec2) -> Vec2 {
        let mut best = self.vertices[0];
        let mut best_d2 = f64::INFINITY;
        for i in 0..self.len.min(MAX_VERTICES) {
            let nrm = self.normals[i];
            if nrm.dot(r) <= self.offsets[i] {
                continue;
            }
            let a = self.vertices[i];
            let u = Vec2::new(-nrm.y, nrm.x);
            let t = (r - a).dot(&u).clamp(0.0, self.lengths[i]);
            let q = a + u * t;
            let d2 = (r - q).norm_squared();
            if d2 < best_d2 {
                best_d2 = d2;
                best = q;
            }
        }
        best
    }

    /// Euclidean projection onto the polygon: `r` itself when inside, the
    /// closest boundary point otherwise (the BoS limiter of Fig. 5.12).
    /// Non-finite components map to the first vertex, so the result is always
    /// a point of the polygon.
    #[must_use]
    pub fn project(&self, r: &Vec2) -> Vec2 {
        if !(r.x.is_finite() && r.y.is_finite()) {
            return self.vertices.first().copied().unwrap_or_else(Vec2::zeros);
        }
        if self.contains(r) {
            *r
        } else {
            self.closest_on_violated_edges(r)
        }
    }

    /// Distance from `r` along the direction `dir` (any nonzero length) to the
    /// boundary: the largest `t` with `r + t dir/|dir|` in the polygon, for
    /// `r` inside. For `r` outside, the parameter where the ray leaves the
    /// last half-plane it faces (negative when the polygon lies behind).
    /// `None` if `dir` is zero or not finite.
    #[must_use]
    pub fn distance_along(&self, r: &Vec2, dir: &Vec2) -> Option<f64> {
        let len = dir.norm();
        if !(len.is_finite() && len > 0.0) {
            return None;
        }
        let d = dir / len;
        let t = self
            .half_planes()
            .filter_map(|(n, c)| {
                let nd = n.dot(&d);
                (nd > 0.0).then(|| (c - n.dot(r)) / nd)
            })
            .fold(f64::INFINITY, f64::min);
        t.is_finite().then_some(t)
    }

    /// Support function `max_{r in P} d . r`.
    #[must_use]
    pub fn support(&self, d: &Vec2) -> f64 {
        self.vertices()
            .iter()
            .map(|v| v.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Area in m^2.
    #[must_use]
    pub fn area(&self) -> f64 {
        0.5 * self.edges().map(|(a, b)| cross(&a, &b)).sum::<f64>()
    }

    /// Area centroid.
    #[must_use]
    pub fn centroid(&self) -> Vec2 {
        let mut c = Vec2::zeros();
        let mut a2 = 0.0;
        for (p, q) in self.edges() {
            let w = cross(&p, &q);
            a2 += w;
            c += (p + q) * w;
        }
        c / (3.0 * a2)
    }

    /// The polygon moved by `d`.
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    pub fn translated(&self, d: &Vec2) -> Result<Self, PolygonError> {
        if !(d.x.is_finite() && d.y.is_finite()) {
            return Err(PolygonError::NonFinite);
        }
        let mut p = *self;
        for i in 0..self.len.min(MAX_VERTICES) {
            p.vertices[i] += d;
            p.offsets[i] += p.normals[i].dot(d);
        }
        Ok(p)
    }

    /// Every edge moved outward by `margin` (inward when negative), corners
    /// mitered: `B r <= c + margin`. For an axis-aligned rectangle this is the
    /// LRWP enlargement (5.62) by `x_RW^max` in each horizontal direction.
    /// Errors if the result degenerates (too large a negative margin).
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    pub fn enlarged(&self, margin: f64) -> Result<Self, PolygonError> {
        if !margin.is_finite() {
            return Err(PolygonError::NonFinite);
        }
        let n = self.len;
        let mut v = [Vec2::zeros(); MAX_VERTICES];
        for (i, slot) in v.iter_mut().enumerate().take(n) {
            // Vertex i is the intersection of edges i-1 and i.
            let j = (i + n - 1) % n;
            let (n1, c1) = (self.normals[j], self.offsets[j] + margin);
            let (n2, c2) = (self.normals[i], self.offsets[i] + margin);
            let det = cross(&n1, &n2);
            *slot = Vec2::new(c1 * n2.y - c2 * n1.y, n1.x * c2 - n2.x * c1) / det;
        }
        let moved = Self::from_vertices(&v[..n])?;
        // Too strong a shrink turns the polygon inside out or drops edges:
        // the result must keep every edge with its own outward normal.
        let tol = 1e-9 * (1.0 + abs(margin));
        let same_edges = moved.len == n
            && self
                .half_planes()
                .all(|(nrm, c)| abs(moved.support(nrm) - (c + margin)) <= tol);
        if !same_edges {
            return Err(PolygonError::Collinear);
        }
        Ok(moved)
    }

    /// Minkowski sum `self + other` (exact), e.g. the LRWP capture region: the
    /// BoS plus the set of CMP offsets `r_RW` the centroidal moment can make
    /// (5.59), (5.62). Errors if the sum has more than [`MAX_VERTICES`]
    /// vertices.
    #[allow(clippy::indexing_slicing)] // indices below the vertex count `n <= MAX_VERTICES`
    pub fn minkowski_sum(&self, other: &Self) -> Result<Self, PolygonError> {
        let a = self.vertices();
        let b = other.vertices();
        let (na, nb) = (a.len(), b.len());
        let lowest = |v: &[Vec2]| {
            let mut k = 0;
            for (i, p) in v.iter().enumerate() {
                let q = v[k];
                if p.y < q.y || (p.y == q.y && p.x < q.x) {
                    k = i;
                }
            }
            k
        };
        let (ia, ib) = (lowest(a), lowest(b));
        let mut out = [Vec2::zeros(); 2 * MAX_VERTICES];
        let (mut i, mut j, mut m) = (0usize, 0usize, 0usize);
        while i < na || j < nb {
            let pa = a[(ia + i) % na];
            let pb = b[(ib + j) % nb];
            out[m] = pa + pb;
            m += 1;
            let ea = a[(ia + i + 1) % na] - pa;
            let eb = b[(ib + j + 1) % nb] - pb;
            let c = cross(&ea, &eb);
            if j >= nb || (i < na && c > 0.0) {
                i += 1;
            } else if i >= na || c < 0.0 {
                j += 1;
            } else {
                i += 1;
                j += 1;
            }
        }
        Self::from_vertices(&out[..m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn foot() -> ConvexPolygon {
        ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
    }

    #[test]
    fn rectangle_rows_are_unit_outward_normals() {
        let p = foot();
        assert_eq!(p.len(), 4);
        for (n, c) in p.half_planes() {
            assert!((n.norm() - 1.0).abs() < 1e-15);
            // The origin (ankle) is inside: c > 0.
            assert!(c > 0.0);
        }
        assert!((p.area() - 0.098 * 0.063).abs() < 1e-15);
        assert!((p.centroid() - Vec2::new(0.009, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn clockwise_input_is_reoriented_and_collinear_points_dropped() {
        let cw = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.5),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 0.0),
        ];
        let p = ConvexPolygon::from_vertices(&cw).unwrap();
        assert_eq!(p.len(), 4);
        assert!(p.area() > 0.0);
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        use PolygonError::*;
        let v = |x: f64, y: f64| Vec2::new(x, y);
        assert_eq!(
            ConvexPolygon::from_vertices(&[v(0., 0.), v(1., 0.)]),
            Err(TooFewVertices)
        );
        assert_eq!(
            ConvexPolygon::from_vertices(&[v(0., 0.), v(1., 0.), v(0., 0.)]),
            Err(TooFewVertices)
        );
        assert_eq!(
            ConvexPolygon::from_vertices(&[v(0., 0.), v(1., 1.), v(2., 2.)]),
            Err(Collinear)
        );
        assert_eq!(
            ConvexPolygon::from_vertices(&[v(0., 0.), v(2., 0.), v(1., 0.5), v(2., 2.), v(0., 2.)]),
            Err(NotConvex)
        );
        assert_eq!(
            ConvexPolygon::from_vertices(&[v(0., 0.), v(f64::NAN, 0.), v(0., 1.)]),
            Err(NonFinite)
        );
        // A pentagram turns left at every vertex but is not convex.
        let star: [Vec2; 5] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * (2 * k) as f64 / 5.0;
            v(a.cos(), a.sin())
        });
        assert_eq!(ConvexPolygon::from_vertices(&star), Err(NotConvex));
        let many = [v(0., 0.); MAX_VERTICES + 1];
        let many: [Vec2; MAX_VERTICES + 1] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * k as f64 / (MAX_VERTICES + 1) as f64;
            let _ = many;
            v(a.cos(), a.sin())
        });
        assert_eq!(ConvexPolygon::from_vertices(&many), Err(TooManyVertices));
    }

    #[test]
    fn signed_distance_inside_outside_and_corner() {
        let p = foot();
        assert!((p.signed_distance(&Vec2::new(0.0, 0.0)) - 0.0315).abs() < 1e-15);
        assert!((p.signed_distance(&Vec2::new(0.058, 0.0))).abs() < 1e-15);
        // Beyond the front-left corner by (3, 4) mm: distance 5 mm.
        let r = Vec2::new(0.061, 0.0355);
        assert!((p.signed_distance(&r) + 0.005).abs() < 1e-12);
        assert!((p.closest_boundary_point(&r) - Vec2::new(0.058, 0.0315)).norm() < 1e-12);
        assert!(p.signed_distance(&Vec2::new(f64::NAN, 0.0)).is_nan());
    }

    #[test]
    fn projection_and_distance_along() {
        let p = foot();
        let r = Vec2::new(0.1, 0.0);
        assert!((p.project(&r) - Vec2::new(0.058, 0.0)).norm() < 1e-15);
        let inside = Vec2::new(0.01, 0.01);
        assert_eq!(p.project(&inside), inside);
        assert!(p.contains(&p.project(&Vec2::new(f64::INFINITY, 0.0))));
        let d = p
            .distance_along(&Vec2::zeros(), &Vec2::new(1.0, 0.0))
            .unwrap();
        assert!((d - 0.058).abs() < 1e-15);
        let d = p
            .distance_along(&Vec2::zeros(), &Vec2::new(-1.0, -1.0))
            .unwrap();
        assert!((d - 0.0315 * 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(p.distance_along(&Vec2::zeros(), &Vec2::zeros()), None);
    }

    #[test]
    fn enlargement_and_minkowski_sum_agree_on_rectangles() {
        let p = foot();
        let m = 2.0 / (7.0 * 9.81);
        let e = p.enlarged(m).unwrap();
        let square = ConvexPolygon::rectangle(-m, m, -m, m).unwrap();
        let s = p.minkowski_sum(&square).unwrap();
        assert_eq!(e.len(), 4);
        assert_eq!(s.len(), 4);
        for (a, b) in e.vertices().iter().zip(s.vertices()) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
        assert!((e.support(&Vec2::x()) - (0.058 + m)).abs() < 1e-12);
        assert!(p.enlarged(-0.04).is_err());
    }

    /// Brute force over all edges, the definition.
    fn closest_brute(p: &ConvexPolygon, r: &Vec2) -> Vec2 {
        let mut best = Vec2::zeros();
        let mut best_d2 = f64::INFINITY;
        for (a, b) in p.edges() {
            let e = b - a;
            let t = ((r - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
            let q = a + e * t;
            if (r - q).norm_squared() < best_d2 {
                best_d2 = (r - q).norm_squared();
                best = q;
            }
        }
        best
    }

    #[test]
    fn closest_boundary_point_matches_brute_force_inside_and_outside() {
        let v: [Vec2; 8] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * k as f64 / 8.0 + 0.1;
            Vec2::new(0.05 * a.cos() + 0.009, 0.03 * a.sin())
        });
        for p in [foot(), ConvexPolygon::from_vertices(&v).unwrap()] {
            for i in 0..41 {
                for j in 0..41 {
                    let r = Vec2::new(-0.1 + 0.005 * i as f64, -0.08 + 0.004 * j as f64);
                    let fast = p.closest_boundary_point(&r);
                    let slow = closest_brute(&p, &r);
                    assert!(
                        ((r - fast).norm() - (r - slow).norm()).abs() < 1e-12,
                        "{r}: {fast} vs {slow}"
                    );
                    let sd = p.signed_distance(&r);
                    assert!((sd.abs() - (r - slow).norm()).abs() < 1e-12);
                    assert_eq!(sd >= 0.0, p.contains(&r));
                }
            }
        }
    }

    #[test]
    fn minkowski_sum_of_triangle_and_square_has_five_vertices() {
        let t = ConvexPolygon::from_vertices(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ])
        .unwrap();
        let sq = ConvexPolygon::rectangle(-0.1, 0.1, -0.1, 0.1).unwrap();
        let s = t.minkowski_sum(&sq).unwrap();
        assert_eq!(s.len(), 5);
        // Area of a Minkowski sum with a square of side h: A + perimeter-ish
        // terms; check via support functions instead, which add exactly.
        for k in 0..32 {
            let a = core::f64::consts::TAU * k as f64 / 32.0;
            let d = Vec2::new(a.cos(), a.sin());
            assert!((s.support(&d) - t.support(&d) - sq.support(&d)).abs() < 1e-12);
        }
    }
}

impl ConvexPolygon {
    /// The convex hull of `points` (any order, duplicates and interior or
    /// collinear points allowed) as a counter-clockwise polygon, e.g. the
    /// support polygon of several contact polygons (Fig. 5.3, (4.32)).
    ///
    /// Gift wrapping over the caller's slice: no allocation and no sorting,
    /// `O(n h)` for `h` hull vertices. Points on a hull edge are not hull
    /// vertices.
    ///
    /// ```
    /// use balance_core::{math::ConvexPolygon, Vec2};
    /// // Two HOAP-2 soles side by side (x in [-40, 58] mm, 88 mm apart).
    /// let mut pts = [Vec2::zeros(); 8];
    /// for (k, y) in [0.044, -0.044].into_iter().enumerate() {
    ///     for (i, (x, dy)) in [(-0.040, -0.0315), (0.058, -0.0315), (0.058, 0.0315), (-0.040, 0.0315)]
    ///         .into_iter()
    ///         .enumerate()
    ///     {
    ///         pts[4 * k + i] = Vec2::new(x, y + dy);
    ///     }
    /// }
    /// let support = ConvexPolygon::convex_hull(&pts).unwrap();
    /// assert_eq!(support.len(), 4);
    /// assert!((support.area() - 0.098 * 0.151).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// [`crate::Error::Polygon`] with `PolygonError::NonFinite` for a NaN or
    /// infinite coordinate, `TooFewVertices` for fewer than three distinct
    /// points, `Collinear` when all points lie on one line, `TooManyVertices`
    /// when the hull has more than [`MAX_VERTICES`] vertices.
    pub fn convex_hull(points: &[Vec2]) -> crate::Result<Self> {
        let scale = scale_of(points)?;
        let (len_tol, area_tol) = (1e-12 * scale, 1e-12 * scale * scale);
        // Lowest x (then lowest y): a hull vertex.
        let Some(start) = points
            .iter()
            .copied()
            .reduce(|a, b| if (b.x, b.y) < (a.x, a.y) { b } else { a })
        else {
            return Err(PolygonError::TooFewVertices.into());
        };
        let Some(far) = points
            .iter()
            .copied()
            .max_by(|a, b| (a - start).norm().total_cmp(&(b - start).norm()))
            .filter(|f| (f - start).norm() > len_tol)
        else {
            return Err(PolygonError::TooFewVertices.into());
        };
        if points
            .iter()
            .all(|p| abs(cross(&(far - start), &(p - start))) <= area_tol)
        {
            let distinct_third = points
                .iter()
                .any(|p| (p - start).norm() > len_tol && (p - far).norm() > len_tol);
            return Err(if distinct_third {
                PolygonError::Collinear
            } else {
                PolygonError::TooFewVertices
            }
            .into());
        }
        let mut hull = [Vec2::zeros(); MAX_VERTICES];
        let mut n = 0usize;
        let mut current = start;
        // Each pass adds one vertex; a hull closes within MAX_VERTICES
        // passes or it is too large.
        loop {
            let slot = hull.get_mut(n).ok_or(PolygonError::TooManyVertices)?;
            *slot = current;
            n += 1;
            // The next vertex: every point is left of (or on) current -> next;
            // among points on that line, the farthest.
            let mut next = current;
            for p in points {
                let d = p - current;
                if d.norm() <= len_tol {
                    continue;
                }
                let e = next - current;
                if e.norm() <= len_tol {
                    next = *p;
                    continue;
                }
                let turn = cross(&e, &d);
                if turn < -area_tol || (turn <= area_tol && d.norm() > e.norm()) {
                    next = *p;
                }
            }
            if (next - start).norm() <= len_tol {
                break;
            }
            if n >= MAX_VERTICES {
                return Err(PolygonError::TooManyVertices.into());
            }
            current = next;
        }
        let hull = hull.get(..n).ok_or(PolygonError::TooManyVertices)?;
        Ok(Self::from_vertices(hull)?)
    }
}

#[cfg(test)]
mod convex_hull_tests {
    use super::*;
    use crate::Error;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn hull_of_a_square_with_interior_duplicate_and_edge_points() {
        let pts = [
            v(0.5, 0.5),
            v(1.0, 0.0),
            v(0.0, 0.0),
            v(1.0, 1.0),
            v(0.0, 1.0),
            v(1.0, 0.0),
            v(0.5, 0.0),
            v(1.0, 0.25),
            v(0.0, 1.0),
        ];
        let h = ConvexPolygon::convex_hull(&pts).unwrap();
        assert_eq!(
            h.vertices(),
            &[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)]
        );
        assert_eq!(h.area(), 1.0);
        // Every input point is inside or on the hull.
        for p in &pts {
            assert!(h.signed_distance(p) >= -1e-15, "{p}");
        }
    }

    #[test]
    fn hull_of_points_on_a_circle_keeps_every_point() {
        let pts: [Vec2; MAX_VERTICES] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * k as f64 / MAX_VERTICES as f64;
            v(a.cos(), a.sin())
        });
        let h = ConvexPolygon::convex_hull(&pts).unwrap();
        assert_eq!(h.len(), MAX_VERTICES);
        assert!(pts.iter().all(|p| h.vertices().contains(p)));
    }

    #[test]
    fn too_many_hull_vertices_is_a_typed_error() {
        let pts: [Vec2; MAX_VERTICES + 1] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * k as f64 / (MAX_VERTICES + 1) as f64;
            v(a.cos(), a.sin())
        });
        assert_eq!(
            ConvexPolygon::convex_hull(&pts),
            Err(Error::Polygon(PolygonError::TooManyVertices))
        );
        // The same points plus many interior ones fit when the hull does.
        let mut with_inside = [v(0.0, 0.0); 40];
        for (k, p) in with_inside.iter_mut().enumerate().take(MAX_VERTICES) {
            *p = pts[k];
        }
        for (k, p) in with_inside.iter_mut().enumerate().skip(MAX_VERTICES) {
            *p = v(0.01 * k as f64, -0.005 * k as f64);
        }
        assert_eq!(
            ConvexPolygon::convex_hull(&with_inside).unwrap().len(),
            MAX_VERTICES
        );
    }

    #[test]
    fn degenerate_inputs_are_typed_errors() {
        let few = Err(Error::Polygon(PolygonError::TooFewVertices));
        assert_eq!(ConvexPolygon::convex_hull(&[]), few);
        assert_eq!(ConvexPolygon::convex_hull(&[v(1.0, 2.0); 5]), few);
        assert_eq!(
            ConvexPolygon::convex_hull(&[v(0.0, 0.0), v(1.0, 1.0), v(0.0, 0.0)]),
            few
        );
        assert_eq!(
            ConvexPolygon::convex_hull(&[v(0.0, 0.0), v(2.0, 2.0), v(1.0, 1.0), v(2.0, 2.0)]),
            Err(Error::Polygon(PolygonError::Collinear))
        );
        assert_eq!(
            ConvexPolygon::convex_hull(&[v(0.0, 0.0), v(1.0, f64::NAN), v(0.0, 1.0)]),
            Err(Error::Polygon(PolygonError::NonFinite))
        );
    }
}
