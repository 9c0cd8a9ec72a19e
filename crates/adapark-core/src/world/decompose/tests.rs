//! Tests of the convex decomposition and the thickness rule.

use std::collections::{BTreeMap, BTreeSet};

use super::*;

/// How thin a polygon that the thickness rule rejects is, metres.
fn thinness(flaw: &Flaw) -> f64 {
    match flaw {
        Flaw::Thin { depth, .. } => *depth,
        Flaw::Narrow { gap, .. } => *gap,
        other => panic!("not a thickness flaw: {other}"),
    }
}

/// The parts of a polygon that passes [`check`].
fn parts(points: &[[f64; 2]]) -> Result<Vec<ConvexShape>, Flaw> {
    check(points)?;
    convex_parts(points)
}

fn vertices(s: &ConvexShape) -> &[[f64; 2]] {
    match s {
        ConvexShape::Polygon { vertices, .. } => vertices,
        ConvexShape::Circle { .. } => panic!("a polygon's part is a polygon"),
    }
}

fn area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    0.5 * (0..n)
        .map(|k| cross([0.0, 0.0], poly[k], poly[(k + 1) % n]))
        .sum::<f64>()
}

/// Even-odd test; points on the boundary are not asked.
fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = poly.len();
    let mut odd = false;
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            odd = !odd;
        }
    }
    odd
}

fn in_part(s: &ConvexShape, p: [f64; 2]) -> bool {
    s.point_distance_lower_bound(p) < 0.0
}

/// The parts tile the polygon: their areas add up to its area, and
/// sampled points are in one part exactly when inside it.
fn assert_tiles(points: &[[f64; 2]], got: &[ConvexShape]) {
    let total: f64 = got.iter().map(|p| area(vertices(p))).sum();
    assert!(
        (total - area(points).abs()).abs() < 1e-9,
        "{total} vs {}",
        area(points)
    );
    let [x0, y0, x1, y1] = points.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |a, v| {
            [
                a[0].min(v[0]),
                a[1].min(v[1]),
                a[2].max(v[0]),
                a[3].max(v[1]),
            ]
        },
    );
    let mut unit = crate::testing::uniform(7);
    for _ in 0..2000 {
        let p = [x0 + unit() * (x1 - x0), y0 + unit() * (y1 - y0)];
        let hits = got.iter().filter(|s| in_part(s, p)).count();
        assert_eq!(hits, usize::from(inside(points, p)), "{p:?}");
    }
}

fn l_shape(arm: f64) -> Vec<[f64; 2]> {
    vec![
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, arm],
        [arm, arm],
        [arm, 2.0],
        [0.0, 2.0],
    ]
}

fn u_shape(arm: f64) -> Vec<[f64; 2]> {
    vec![
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 2.0],
        [3.0 - arm, 2.0],
        [3.0 - arm, arm],
        [arm, arm],
        [arm, 2.0],
        [0.0, 2.0],
    ]
}

#[test]
fn an_l_is_two_convex_parts() {
    let l = l_shape(1.0);
    let got = parts(&l).unwrap();
    assert_eq!(got.len(), 2);
    assert_tiles(&l, &got);
    // The notch is free, each arm is material.
    assert!(!got.iter().any(|s| in_part(s, [2.0, 1.5])));
    assert!(got.iter().any(|s| in_part(s, [2.5, 0.5])));
    assert!(got.iter().any(|s| in_part(s, [0.5, 1.5])));
}

#[test]
fn a_u_is_three_convex_parts() {
    let u = u_shape(0.5);
    let got = parts(&u).unwrap();
    assert_eq!(got.len(), 3);
    assert_tiles(&u, &got);
    assert!(!got.iter().any(|s| in_part(s, [1.5, 1.5])));
}

#[test]
fn a_convex_polygon_stays_one_part() {
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let got = parts(&square).unwrap();
    assert_eq!(got.len(), 1);
    assert_eq!(vertices(&got[0]), &square);
}

#[test]
fn clockwise_input_gives_the_same_parts_counter_clockwise() {
    let mut l = l_shape(1.0);
    l.reverse();
    let got = parts(&l).unwrap();
    assert_eq!(got.len(), 2);
    for p in &got {
        assert!(area(vertices(p)) > 0.0, "counter-clockwise");
    }
    assert_tiles(&l, &got);
}

#[test]
fn collinear_vertices_are_dropped() {
    // A square with a midpoint on one edge is one part of four corners.
    let square = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let got = parts(&square).unwrap();
    assert_eq!(got.len(), 1);
    assert_eq!(vertices(&got[0]).len(), 4);
    // An L with extra vertices along its edges.
    let l = [
        [0.0, 0.0],
        [1.5, 0.0],
        [3.0, 0.0],
        [3.0, 1.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
        [0.0, 1.0],
    ];
    let got = parts(&l).unwrap();
    assert_eq!(got.len(), 2);
    assert_tiles(&l, &got);
    // A line is no polygon; turning back along it is no polygon either.
    let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
    assert_eq!(parts(&line).err(), Some(Flaw::DoublesBack(0)));
}

#[test]
fn a_bow_tie_is_rejected() {
    let bow = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    assert_eq!(parts(&bow).err(), Some(Flaw::Crossing(0, 2)));
    // Touching at a vertex is not simple either.
    let touch = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    assert!(matches!(parts(&touch), Err(Flaw::Crossing(..))));
    let repeated = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    assert_eq!(parts(&repeated).err(), Some(Flaw::Repeated(1, 3)));
}

#[test]
fn thin_arms_fail_and_slivers_between_cuts_do_not() {
    for arm in [0.1, 0.1 + 1e-12, 0.15, 0.3] {
        for shape in [l_shape(arm), u_shape(arm)] {
            let got = parts(&shape).unwrap();
            assert_tiles(&shape, &got);
        }
    }
    for arm in [0.05, 0.099] {
        for shape in [l_shape(arm), u_shape(arm)] {
            match parts(&shape) {
                Err(Flaw::Thin { depth, .. }) => assert!(depth < 0.1 && depth > 0.04),
                other => panic!("{arm}: {other:?}"),
            }
        }
    }
    // Rotated and moved away from the origin, 10 cm arms still pass.
    let (s, c) = 0.7f64.sin_cos();
    for shape in [l_shape(0.1), u_shape(0.1)] {
        let moved: Vec<[f64; 2]> = shape
            .iter()
            .map(|p| [37.3 + c * p[0] - s * p[1], 12.9 + s * p[0] + c * p[1]])
            .collect();
        assert_tiles(&moved, &parts(&moved).unwrap());
    }
    // A comb whose teeth are cut off by long diagonals at its base: the
    // cuts may leave slivers, the polygon is still thick everywhere.
    let mut comb = vec![[0.0, 0.0], [4.0, 0.0]];
    for k in (0..4).rev() {
        let x = f64::from(k);
        comb.extend([[x + 1.0, 3.0], [x + 0.8, 3.0], [x + 0.8, 0.2], [x, 0.2]]);
    }
    let got = parts(&comb).unwrap();
    assert_tiles(&comb, &got);
}

#[test]
fn random_star_polygons_are_tiled_exactly() {
    let mut unit = crate::testing::uniform(3);
    let mut tiled = 0;
    for _ in 0..200 {
        let n = 5 + (unit() * 20.0) as usize;
        let star: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.8 * unit()) / n as f64;
                let r = 1.0 + 4.0 * unit();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        match parts(&star) {
            Ok(got) => {
                assert_tiles(&star, &got);
                tiled += 1;
            }
            // Spiky stars may hold a sharp thin tip.
            Err(Flaw::Thin { .. }) => {}
            Err(e) => panic!("{e}: {star:?}"),
        }
    }
    assert!(tiled > 100, "{tiled} of 200");
}

#[test]
fn bridges_necks_and_bumps() {
    // Two 1 m blocks joined by a 1 m bridge 5 cm thick, its sides straight
    // on from the blocks' sides (a Z): thin, and found by the corner test.
    let z = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, -1.0],
        [3.0, -1.0],
        [3.0, 0.05],
        [1.0, 0.05],
        [1.0, 1.0],
        [0.0, 1.0],
    ];
    match parts(&z) {
        Err(Flaw::Narrow { gap, corner, .. }) => {
            assert!((gap - 0.05).abs() < 1e-9 && [1, 5].contains(&corner))
        }
        other => panic!("{other:?}"),
    }
    let thick: Vec<[f64; 2]> = z.iter().map(|p| [p[0], p[1] * 3.0]).collect();
    assert_tiles(&thick, &parts(&thick).unwrap());
    // Two squares that overlap along 5 cm: a narrow neck.
    let neck = [
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 0.95],
        [2.0, 0.95],
        [2.0, 1.95],
        [1.0, 1.95],
        [1.0, 1.0],
        [0.0, 1.0],
    ];
    let e = parts(&neck).unwrap_err();
    assert!((thinness(&e) - 0.05).abs() < 1e-9, "{e}");
    // A 5 cm bump along a 1 m block is no thin part: there is a whole
    // block behind it.
    let bump = [
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 1.0],
        [2.0, 1.0],
        [2.0, 1.05],
        [1.0, 1.05],
        [1.0, 1.0],
        [0.0, 1.0],
    ];
    assert_tiles(&bump, &parts(&bump).unwrap());
    // A 5 cm fin standing out of it is.
    let fin = [
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 1.0],
        [1.55, 1.0],
        [1.55, 2.0],
        [1.5, 2.0],
        [1.5, 1.0],
        [0.0, 1.0],
    ];
    let e = parts(&fin).unwrap_err();
    assert!((thinness(&e) - 0.05).abs() < 1e-9, "{e}");
}

/// The counter-clockwise outline of a polyomino (cells of side 1), unless
/// it has a hole or two cells touch at a corner only.
fn outline(cells: &BTreeSet<(i32, i32)>) -> Option<Vec<[f64; 2]>> {
    let mut next: BTreeMap<(i32, i32), Vec<(i32, i32)>> = BTreeMap::new();
    let mut count = 0;
    for &(x, y) in cells {
        for (nb, a, b) in [
            ((x, y - 1), (x, y), (x + 1, y)),
            ((x + 1, y), (x + 1, y), (x + 1, y + 1)),
            ((x, y + 1), (x + 1, y + 1), (x, y + 1)),
            ((x - 1, y), (x, y + 1), (x, y)),
        ] {
            if !cells.contains(&nb) {
                next.entry(a).or_default().push(b);
                count += 1;
            }
        }
    }
    if next.values().any(|v| v.len() != 1) {
        return None;
    }
    let start = *next.keys().next()?;
    let mut ring = vec![start];
    let mut p = next[&start][0];
    while p != start {
        ring.push(p);
        p = next[&p][0];
    }
    (ring.len() == count).then(|| {
        ring.iter()
            .map(|&(x, y)| [f64::from(x), f64::from(y)])
            .collect()
    })
}

/// Random polyominoes of up to 27 cells, grown from one cell.
fn polyominoes(seed: u64, count: usize) -> Vec<BTreeSet<(i32, i32)>> {
    let mut unit = crate::testing::uniform(seed);
    (0..count)
        .map(|_| {
            let mut cells = BTreeSet::from([(0, 0)]);
            let size = 3 + (unit() * 25.0) as usize;
            while cells.len() < size {
                let grown: Vec<_> = cells.iter().copied().collect();
                let (x, y) = grown[(unit() * grown.len() as f64) as usize];
                let d = [(1, 0), (-1, 0), (0, 1), (0, -1)][(unit() * 4.0) as usize];
                cells.insert((x + d.0, y + d.1));
            }
            cells
        })
        .collect()
}

/// `points` scaled by `sx`, `sy`, turned by `angle` (radians) and moved
/// away from the origin.
fn placed(points: &[[f64; 2]], sx: f64, sy: f64, angle: f64) -> Vec<[f64; 2]> {
    let (s, c) = angle.sin_cos();
    points
        .iter()
        .map(|p| {
            let (x, y) = (p[0] * sx, p[1] * sy);
            [13.7 + c * x - s * y, 4.1 + s * x + c * y]
        })
        .collect()
}

#[test]
fn rotated_rectilinear_buildings_with_thick_enough_cells_pass_and_are_tiled() {
    let mut unit = crate::testing::uniform(12);
    let mut tried = 0;
    for cells in polyominoes(11, 600) {
        let Some(ring) = outline(&cells) else {
            continue;
        };
        let side = 0.1 + 0.2 * unit();
        let shape = placed(&ring, side, side, unit() * 6.0);
        let got = parts(&shape).unwrap_or_else(|e| panic!("{e}: {ring:?}"));
        assert_tiles(&shape, &got);
        let area: f64 = got.iter().map(|p| area(vertices(p))).sum();
        assert!((area - cells.len() as f64 * side * side).abs() < 1e-9);
        tried += 1;
    }
    assert!(tried > 500, "{tried}");
}

#[test]
fn rows_too_thin_or_necks_too_narrow_are_rejected_and_nothing_else() {
    // Cells 50 cm wide and 8 cm tall: a polyomino is thin where a cell has
    // no cell above or below it, or where two columns share one cell's
    // height only.
    let mut unit = crate::testing::uniform(13);
    let (mut thin, mut thick) = (0, 0);
    for cells in polyominoes(14, 600) {
        let Some(ring) = outline(&cells) else {
            continue;
        };
        let has = |x, y| cells.contains(&(x, y));
        let shared = |x, y| has(x, y) && has(x + 1, y);
        let expected_thin = cells.iter().any(|&(x, y)| {
            (!has(x, y + 1) && !has(x, y - 1))
                || (shared(x, y) && !shared(x, y - 1) && !shared(x, y + 1))
        });
        let shape = placed(&ring, 0.5, 0.08, unit() * 6.0);
        match parts(&shape) {
            Ok(got) => {
                assert!(!expected_thin, "accepted: {ring:?}");
                assert_tiles(&shape, &got);
                thick += 1;
            }
            Err(e) => {
                assert!(expected_thin, "{e}: {ring:?}");
                assert!((thinness(&e) - 0.08).abs() < 1e-6, "{e}");
                thin += 1;
            }
        }
    }
    assert!(thin > 100 && thick > 50, "{thin} thin, {thick} thick");
}
