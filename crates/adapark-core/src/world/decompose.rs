//! Convex decomposition of the non-convex polygons a scenario may give as an
//! obstacle's shape (an L- or U-shaped building, say).
//!
//! # Method
//!
//! Ear clipping (ours, below) triangulates the polygon and parry2d's
//! Hertel–Mehlhorn ([`hertel_mehlhorn_idx`], from the collision library the
//! engine already uses) merges the triangles into convex parts. Both are
//! exact: every part is a convex polygon made of the polygon's own
//! vertices, the parts do not overlap and their union is the polygon itself
//! (up to the rounding of a straight corner dropped from a part).
//! Hertel–Mehlhorn gives at most four times the fewest convex parts, in
//! practice usually the fewest (an L gives two, a U three).
//!
//! Not chosen: parry's VHACD and `SharedShape::convex_decomposition`
//! approximate, and a hull that covers more than the polygon would make the
//! sensors and the collision test find material in the notch of an L.
//! parry's own ear clipping (`TriMesh::from_polygon`) is exact only in exact
//! arithmetic: it tests corners by the sign of a cross product, so on a
//! rotated rectilinear building, where three vertices are in line up to
//! rounding, it clipped zero-area ears (7 of 2878 random rotated
//! polyominoes came out with a degenerate part). Ours treats a corner within
//! [`STRAIGHT_M2`] of straight as no ear and counts a vertex on an ear's
//! side as inside it, which also keeps T-junctions out.
//!
//! # Thickness
//!
//! [`MIN_THICKNESS_M`] applies to the polygon as the user drew it, never to
//! the parts, so a sliver part that the cuts leave between two diagonals is
//! no reason to reject a polygon. A convex polygon must be that wide, as
//! before. A non-convex one must pass two tests:
//!
//! 1. Behind every edge there is room for a convex piece of the polygon
//!    that holds the whole edge and reaches at least [`MIN_THICKNESS_M`]
//!    deep straight behind it (a point of the piece that far from the
//!    edge's line with its foot on the edge): the analogue of a convex
//!    polygon's width. A thin arm or a thin spike fails it along one of its
//!    sides.
//! 2. No inward (reflex) corner comes closer than [`MIN_THICKNESS_M`] to an
//!    edge it is not on, straight across the inside (the perpendicular from
//!    the corner, running inside the polygon, lands on the edge). This
//!    catches a thin bridge whose sides carry on as the sides of the
//!    blocks it joins (where test 1 can reach deep along the block) and a
//!    narrow neck between two blocks; rounded or chamfered outer corners,
//!    made of outward corners, are not concerned.
//!
//! So an L or U whose arms are at least [`MIN_THICKNESS_M`] thick passes,
//! whatever its orientation; distances within a nanometre of the minimum
//! pass (rounding of rotated coordinates).

use std::fmt;

use parry2d_f64::math::Vector;
use parry2d_f64::transformation::hertel_mehlhorn_idx;

use super::{ConvexShape, MIN_THICKNESS_M};

/// Vertices closer than this are the same point, and non-adjacent edges
/// closer than this touch, metres.
const SAME_POINT_M: f64 = 1e-9;

/// A corner whose edge cross product (m²) is within this of zero is
/// straight; the same bound as the convexity test of [`ConvexShape`].
const STRAIGHT_M2: f64 = 1e-12;

/// Slack of the thickness rule for rounding, metres.
const THICKNESS_SLACK_M: f64 = 1e-9;

/// Why a polygon cannot be decomposed; indices are those of the polygon's
/// `points` as given.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Flaw {
    /// Two vertices coincide.
    Repeated(usize, usize),
    /// The boundary turns straight back at this vertex.
    DoublesBack(usize),
    /// Two edges that share no vertex cross or touch; each edge is given
    /// by its first vertex.
    Crossing(usize, usize),
    /// No area (all vertices on one line).
    NoArea,
    /// Less than [`MIN_THICKNESS_M`] behind the edge from vertex `edge[0]`
    /// to `edge[1]`: `depth` metres.
    Thin { depth: f64, edge: [usize; 2] },
    /// The inward corner at vertex `corner` is `gap` metres, less than
    /// [`MIN_THICKNESS_M`], from the edge from vertex `edge[0]` to
    /// `edge[1]`, straight across the inside.
    Narrow {
        gap: f64,
        corner: usize,
        edge: [usize; 2],
    },
    /// Rounding defeated the triangulation (a nearly degenerate polygon).
    Failed,
}

impl fmt::Display for Flaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Flaw::Repeated(i, j) => write!(
                f,
                "must not repeat a vertex: points[{i}] and points[{j}] coincide"
            ),
            Flaw::DoublesBack(i) => write!(
                f,
                "must be a simple polygon: the boundary turns straight back at points[{i}]"
            ),
            Flaw::Crossing(i, j) => write!(
                f,
                "must be a simple polygon: the edges from points[{i}] and from points[{j}] cross or touch"
            ),
            Flaw::NoArea => write!(f, "must enclose an area (its vertices lie on one line)"),
            Flaw::Thin { depth, edge } => write!(
                f,
                "polygon is {depth:.3} m thin behind its edge points[{}]–points[{}]; the minimum is {MIN_THICKNESS_M} m",
                edge[0], edge[1]
            ),
            Flaw::Narrow { gap, corner, edge } => write!(
                f,
                "polygon is {gap:.3} m thin between its corner points[{corner}] and its edge points[{}]–points[{}]; the minimum is {MIN_THICKNESS_M} m",
                edge[0], edge[1]
            ),
            Flaw::Failed => write!(
                f,
                "could not be split into convex parts (nearly degenerate); move its vertices apart"
            ),
        }
    }
}

/// The convex parts of the simple polygon `points` (metres, either
/// orientation), counter-clockwise, in a deterministic order; one part when
/// it is convex (straight corners dropped). The thickness rule is not
/// checked (see [`check`]). Errors say why it is not a simple polygon.
pub(crate) fn convex_parts(points: &[[f64; 2]]) -> Result<Vec<ConvexShape>, Flaw> {
    let (poly, _, parts) = split(points)?;
    shapes(&poly, parts)
}

/// Checks that `points` is a simple polygon that [`convex_parts`] can
/// split, and the thickness rule (module documentation).
pub(crate) fn check(points: &[[f64; 2]]) -> Result<(), Flaw> {
    let (poly, idx, parts) = split(points)?;
    thick_enough(&poly, &idx, &parts)?;
    shapes(&poly, parts).map(drop)
}

/// The polygon without its straight corners, counter-clockwise; the index
/// in `points` of each of its vertices; its convex parts as lists of
/// indices into it.
#[allow(clippy::type_complexity)]
fn split(points: &[[f64; 2]]) -> Result<(Vec<[f64; 2]>, Vec<usize>, Vec<Vec<usize>>), Flaw> {
    let n = points.len();
    if n < 3 {
        return Err(Flaw::NoArea);
    }
    // Validation bounds coordinates far tighter; this keeps the arithmetic
    // finite (parry's merge panics on NaN) for a shape never validated.
    if points
        .iter()
        .flatten()
        .any(|v| !v.is_finite() || v.abs() > 1e9)
    {
        return Err(Flaw::Failed);
    }
    for i in 0..n {
        for j in i + 1..n {
            if distance(points[i], points[j]) <= SAME_POINT_M {
                return Err(Flaw::Repeated(i, j));
            }
        }
    }
    // Simple: edges that share no vertex keep apart (adjacent edges can
    // only overlap by turning straight back, tested below).
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (a, b) = (points[i], points[(i + 1) % n]);
            let (c, d) = (points[j], points[(j + 1) % n]);
            if segment_distance(a, b, c, d) <= SAME_POINT_M {
                return Err(Flaw::Crossing(i, j));
            }
        }
    }
    // The corners that are not straight, as indices into `points`.
    let mut idx: Vec<usize> = (0..n).collect();
    'clean: loop {
        let m = idx.len();
        if m < 3 {
            return Err(Flaw::NoArea);
        }
        for k in 0..m {
            let (a, b, c) = (
                points[idx[(k + m - 1) % m]],
                points[idx[k]],
                points[idx[(k + 1) % m]],
            );
            if cross(a, b, c).abs() <= STRAIGHT_M2 {
                if (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]) < 0.0 {
                    return Err(Flaw::DoublesBack(idx[k]));
                }
                idx.remove(k);
                continue 'clean;
            }
        }
        break;
    }
    let m = idx.len();
    let area2: f64 = (0..m)
        .map(|k| cross([0.0, 0.0], points[idx[k]], points[idx[(k + 1) % m]]))
        .sum();
    if area2.abs() < STRAIGHT_M2 {
        return Err(Flaw::NoArea);
    }
    if area2 < 0.0 {
        idx.reverse();
    }
    let poly: Vec<[f64; 2]> = idx.iter().map(|&i| points[i]).collect();
    let parts = if ConvexShape::polygon(poly.clone()).is_some() {
        vec![(0..m).collect()]
    } else {
        decomposition(&poly).ok_or(Flaw::Failed)?
    };
    Ok((poly, idx, parts))
}

/// The thickness rule for the polygon `poly` (counter-clockwise; vertex `k`
/// is `points[idx[k]]`) split into `parts` (module documentation): a
/// convex polygon's width; else [`reach`] behind every edge, then
/// [`corner_gap`]. The part that holds an edge is a convex piece of the
/// polygon, so when it reaches deep enough the edge passes without the
/// search. The error names the thinnest edge.
fn thick_enough(poly: &[[f64; 2]], idx: &[usize], parts: &[Vec<usize>]) -> Result<(), Flaw> {
    let m = poly.len();
    let need = MIN_THICKNESS_M - THICKNESS_SLACK_M;
    let mut thinnest: Option<(f64, usize)> = None;
    let mut note = |d: f64, i: usize| {
        if d < need && thinnest.is_none_or(|(t, _)| d < t) {
            thinnest = Some((d, i));
        }
    };
    if let [whole] = parts {
        for i in 0..m {
            note(
                whole
                    .iter()
                    .map(|&v| depth(poly, i, poly[v]))
                    .fold(0.0, f64::max),
                i,
            );
        }
    } else {
        let mut held = vec![0.0; m];
        for part in parts {
            for (k, &i) in part.iter().enumerate() {
                // Only the polygon's own edges; a diagonal joins vertices
                // that are not neighbours along it.
                if part[(k + 1) % part.len()] == (i + 1) % m {
                    held[i] = part_reach(poly, i, part);
                }
            }
        }
        for (i, &h) in held.iter().enumerate() {
            if h < need {
                note(reach(poly, i, h), i);
            }
        }
    }
    if let Some((depth, i)) = thinnest {
        return Err(Flaw::Thin {
            depth,
            edge: [idx[i], idx[(i + 1) % m]],
        });
    }
    match corner_gap(poly, need) {
        None => Ok(()),
        Some((gap, k, i)) => Err(Flaw::Narrow {
            gap,
            corner: idx[k],
            edge: [idx[i], idx[(i + 1) % m]],
        }),
    }
}

/// The closest an inward (reflex) corner of the counter-clockwise polygon
/// `poly` comes to an edge it is not on, straight across the inside (its
/// foot on the edge, the way there inside the polygon), if that is less
/// than `need` metres: the distance, the corner and the edge's first
/// vertex.
fn corner_gap(poly: &[[f64; 2]], need: f64) -> Option<(f64, usize, usize)> {
    let m = poly.len();
    let mut least: Option<(f64, usize, usize)> = None;
    for k in 0..m {
        let r = poly[k];
        if cross(poly[(k + m - 1) % m], r, poly[(k + 1) % m]) >= 0.0 {
            continue;
        }
        for i in 0..m {
            let j = (i + 1) % m;
            if i == k || j == k {
                continue;
            }
            let d = depth(poly, i, r);
            if !(d > 0.0 && d < need && least.is_none_or(|(l, _, _)| d < l)) {
                continue;
            }
            let (a, b, a_in, _) = strip(poly, i);
            if !over_edge(a, b, r) {
                continue;
            }
            let n = [a_in[0] - a[0], a_in[1] - a[1]];
            let foot = [r[0] - d * n[0], r[1] - d * n[1]];
            if open_segment_inside(poly, r, foot) {
                least = Some((d, k, i));
            }
        }
    }
    least
}

/// True when the segment `p`–`q` runs inside the polygon `poly` but for its
/// ends: no edge comes within a picometre of it a micrometre (or a quarter
/// of its length) away from its ends, and its middle is inside.
fn open_segment_inside(poly: &[[f64; 2]], p: [f64; 2], q: [f64; 2]) -> bool {
    let len = distance(p, q);
    let e = (1e-6f64).min(0.25 * len) / len;
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let p0 = [p[0] + e * dx, p[1] + e * dy];
    let p1 = [q[0] - e * dx, q[1] - e * dy];
    let m = poly.len();
    let clear = (0..m).all(|k| segment_distance(p0, p1, poly[k], poly[(k + 1) % m]) > 1e-12);
    let mid = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    // Even-odd count of the edges crossed by the ray from `mid` along +x.
    let odd = (0..m).fold(false, |odd, k| {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        let crosses = (a[1] > mid[1]) != (b[1] > mid[1])
            && mid[0] < a[0] + (mid[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
        odd != crosses
    });
    clear && odd
}

/// Signed distance (metres) of `q` behind the line of the edge from
/// `poly[i]` to the next vertex of the counter-clockwise polygon `poly`
/// (positive inside).
#[inline]
fn depth(poly: &[[f64; 2]], i: usize, q: [f64; 2]) -> f64 {
    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
    cross(a, b, q) / distance(a, b)
}

/// The edge from `poly[i]` (metres), the next vertex, and the two points a
/// unit inward from them: the ends of the lines that bound the strip
/// straight behind the edge.
fn strip(poly: &[[f64; 2]], i: usize) -> ([f64; 2], [f64; 2], [f64; 2], [f64; 2]) {
    let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
    let len = distance(a, b);
    let n = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
    (a, b, [a[0] + n[0], a[1] + n[1]], [b[0] + n[0], b[1] + n[1]])
}

/// True when the foot of `q` on the line of the edge `a`–`b` lies on the
/// edge (within [`SAME_POINT_M`]).
fn over_edge(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    let along = ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len;
    (-SAME_POINT_M..=len + SAME_POINT_M).contains(&along)
}

/// [`reach`] within the convex `part` (indices into `poly`) that holds the
/// edge from vertex `i`: the deepest point of the part straight behind the
/// edge, a vertex of the part or where a side of the strip cuts it.
fn part_reach(poly: &[[f64; 2]], i: usize, part: &[usize]) -> f64 {
    let (a, b, a_in, b_in) = strip(poly, i);
    let mut best = 0.0f64;
    for (k, &v) in part.iter().enumerate() {
        let (c, d) = (poly[v], poly[part[(k + 1) % part.len()]]);
        if over_edge(a, b, c) {
            best = best.max(depth(poly, i, c));
        }
        for (o, r) in [(a, a_in), (b, b_in)] {
            if let Some(q) = line_cuts_segment(o, r, c, d) {
                best = best.max(depth(poly, i, q));
            }
        }
    }
    best
}

/// How deep (metres) the polygon reaches straight behind its edge from
/// vertex `i`: the largest depth of a point `q` whose foot on the edge's
/// line lies on the edge and whose triangle with the edge lies in the
/// polygon (a convex piece of the polygon that holds the whole edge). The
/// deepest such `q` is a corner of the region of such points, so it is
/// among the polygon's vertices and the points where the lines that bound
/// that region (the polygon's edges, the two sides of the strip behind the
/// edge, the lines from an end of the edge through a vertex) cut each
/// other; these are tried from the deepest down, none below `floor` (a
/// depth already known to be reached, returned when none is deeper). O(n³)
/// for n vertices: only asked for an edge that the part holding it does
/// not settle.
fn reach(poly: &[[f64; 2]], i: usize, floor: f64) -> f64 {
    let m = poly.len();
    let (a, b, a_in, b_in) = strip(poly, i);
    let ahead = |q: [f64; 2]| depth(poly, i, q) > SAME_POINT_M;
    let through: Vec<[f64; 2]> = poly.iter().copied().filter(|&q| ahead(q)).collect();
    let mut lines = vec![(a, a_in), (b, b_in)];
    for &r in &through {
        lines.push((a, r));
        lines.push((b, r));
    }
    let mut candidates = through.clone();
    for (j, &(o, r)) in lines.iter().enumerate() {
        for k in 0..m {
            if let Some(q) = line_cuts_segment(o, r, poly[k], poly[(k + 1) % m]) {
                candidates.push(q);
            }
        }
        for &(p, s) in &lines[j + 1..] {
            if let Some(q) = line_crossing(o, r, p, s) {
                candidates.push(q);
            }
        }
    }
    let mut scored: Vec<(f64, [f64; 2])> = candidates
        .into_iter()
        .filter(|&q| ahead(q) && over_edge(a, b, q))
        .map(|q| (depth(poly, i, q), q))
        .filter(|&(d, _)| d > floor)
        .collect();
    scored.sort_by(|x, y| y.0.total_cmp(&x.0));
    scored
        .into_iter()
        .find(|&(_, q)| triangle_inside(poly, [a, b, q]))
        .map_or(floor, |(d, _)| d)
}

/// Where the line through `o` and `r` cuts the segment `c`–`d`, if it does.
fn line_cuts_segment(o: [f64; 2], r: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<[f64; 2]> {
    let (fc, fd) = (cross(o, r, c), cross(o, r, d));
    if fc == fd || (fc > 0.0 && fd > 0.0) || (fc < 0.0 && fd < 0.0) {
        return None;
    }
    let t = fc / (fc - fd);
    Some([c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1])])
}

/// Where the line through `a` and `r` meets the line through `b` and `s`,
/// unless they are parallel (or meet at `a`).
fn line_crossing(a: [f64; 2], r: [f64; 2], b: [f64; 2], s: [f64; 2]) -> Option<[f64; 2]> {
    let (u, v) = ([r[0] - a[0], r[1] - a[1]], [s[0] - b[0], s[1] - b[1]]);
    let den = u[0] * v[1] - u[1] * v[0];
    if den.abs() <= STRAIGHT_M2 {
        return None;
    }
    let t = ((b[0] - a[0]) * v[1] - (b[1] - a[1]) * v[0]) / den;
    Some([a[0] + t * u[0], a[1] + t * u[1]])
}

/// True when no edge of the polygon `poly` enters the counter-clockwise
/// triangle `tri` further than [`SAME_POINT_M`] from its sides: then the
/// triangle, which touches the polygon's inside along its first side, lies
/// in the polygon (up to that margin).
fn triangle_inside(poly: &[[f64; 2]], tri: [[f64; 2]; 3]) -> bool {
    let sides: [([f64; 2], [f64; 2], f64); 3] = [0, 1, 2].map(|k| {
        let (p, q) = (tri[k], tri[(k + 1) % 3]);
        (p, q, distance(p, q))
    });
    if sides.iter().any(|s| s.2 <= SAME_POINT_M) {
        return false;
    }
    let m = poly.len();
    (0..m).all(|k| {
        let (c, d) = (poly[k], poly[(k + 1) % m]);
        // The part of the edge c + t (d − c), t in [lo, hi], inside every
        // side by more than the margin.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for &(p, q, len) in &sides {
            let fc = cross(p, q, c) / len - SAME_POINT_M;
            let fd = cross(p, q, d) / len - SAME_POINT_M;
            if fc <= 0.0 && fd <= 0.0 {
                return true;
            }
            if fc < 0.0 {
                lo = lo.max(fc / (fc - fd));
            } else if fd < 0.0 {
                hi = hi.min(fc / (fc - fd));
            }
        }
        lo >= hi
    })
}

/// Ear clipping then Hertel–Mehlhorn of the counter-clockwise polygon
/// `poly` (no straight corner); parts as counter-clockwise lists of indices
/// into `poly`. `None` when rounding leaves no ear.
fn decomposition(poly: &[[f64; 2]]) -> Option<Vec<Vec<usize>>> {
    let triangles = ear_clipping(poly)?;
    let vertices: Vec<Vector> = poly.iter().map(|p| Vector::new(p[0], p[1])).collect();
    Some(
        hertel_mehlhorn_idx(&vertices, &triangles)
            .into_iter()
            .map(|part| part.into_iter().map(|k| k as usize).collect())
            .collect(),
    )
}

/// Triangles (counter-clockwise, indices into `poly`) of the simple
/// counter-clockwise polygon `poly`, by ear clipping. An ear is a corner
/// that turns left by more than [`STRAIGHT_M2`] whose triangle holds no
/// other remaining vertex, not even on its sides (within [`STRAIGHT_M2`]);
/// the fattest ear (largest area over longest side squared) is clipped
/// first, ties going to the lowest index. A corner made straight by
/// earlier clips is never an ear, so no triangle is degenerate, but for a
/// last one of no area, which is left out (the vertex then lies on a side
/// of a neighbouring triangle). `None` when no ear is left (only in nearly
/// degenerate polygons, by rounding).
fn ear_clipping(poly: &[[f64; 2]]) -> Option<Vec<[u32; 3]>> {
    let m = poly.len();
    let mut prev: Vec<usize> = (0..m).map(|k| (k + m - 1) % m).collect();
    let mut next: Vec<usize> = (0..m).map(|k| (k + 1) % m).collect();
    let mut active = vec![true; m];
    let mut triangles = Vec::with_capacity(m - 2);
    for left in (4..=m).rev() {
        let mut best: Option<(f64, usize)> = None;
        for b in (0..m).filter(|&b| active[b]) {
            let (a, c) = (prev[b], next[b]);
            let (pa, pb, pc) = (poly[a], poly[b], poly[c]);
            let area2 = cross(pa, pb, pc);
            if area2 <= STRAIGHT_M2 {
                continue;
            }
            let holds = |p: [f64; 2]| {
                cross(pa, pb, p) >= -STRAIGHT_M2
                    && cross(pb, pc, p) >= -STRAIGHT_M2
                    && cross(pc, pa, p) >= -STRAIGHT_M2
            };
            let mut v = next[c];
            let mut empty = true;
            for _ in 3..left {
                if holds(poly[v]) {
                    empty = false;
                    break;
                }
                v = next[v];
            }
            if !empty {
                continue;
            }
            let longest = distance(pa, pb).max(distance(pb, pc)).max(distance(pc, pa));
            let fat = area2 / (longest * longest);
            if best.is_none_or(|(f, _)| fat > f) {
                best = Some((fat, b));
            }
        }
        let (_, b) = best?;
        let (a, c) = (prev[b], next[b]);
        triangles.push([a as u32, b as u32, c as u32]);
        active[b] = false;
        next[a] = c;
        prev[c] = a;
    }
    let b = (0..m).find(|&k| active[k])?;
    let (a, c) = (prev[b], next[b]);
    if cross(poly[a], poly[b], poly[c]) > STRAIGHT_M2 {
        triangles.push([a as u32, b as u32, c as u32]);
    }
    Some(triangles)
}

/// The world shapes of the `parts` (lists of indices into `poly`),
/// straight corners that a merge left dropped.
fn shapes(poly: &[[f64; 2]], parts: Vec<Vec<usize>>) -> Result<Vec<ConvexShape>, Flaw> {
    parts
        .into_iter()
        .map(|part| {
            let mut pts: Vec<[f64; 2]> = part.iter().map(|&k| poly[k]).collect();
            'clean: while pts.len() > 3 {
                let q = pts.len();
                for k in 0..q {
                    if cross(pts[(k + q - 1) % q], pts[k], pts[(k + 1) % q]).abs() <= STRAIGHT_M2 {
                        pts.remove(k);
                        continue 'clean;
                    }
                }
                break;
            }
            ConvexShape::polygon(pts).ok_or(Flaw::Failed)
        })
        .collect()
}

/// `(a − o) × (b − o)`, m².
#[inline]
fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

#[inline]
fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// Distance from `p` to the segment `a`–`b`, metres.
fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(p, [a[0] + t * dx, a[1] + t * dy])
}

/// Distance between the segments `a`–`b` and `c`–`d`, metres (zero when
/// they cross).
fn segment_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let (o1, o2) = (cross(a, b, c), cross(a, b, d));
    let (o3, o4) = (cross(c, d, a), cross(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

#[cfg(test)]
mod tests;
