//! Closed surfaces of the robot head as polygon sets (named `"head"`), for ParaView to draw
//! as solids: a cylinder (side quadrilaterals and two cap polygons) and a spheroid (a
//! latitude-longitude mesh, triangles at the poles). Every polygon is wound
//! counter-clockwise seen from outside, so its normal points out of the body.
//!
//! A surface is placed by its `center` and `axis` (normalised here; a zero or non-finite
//! axis is replaced by `z`); points are `center + lateral (cos phi u + sin phi v) + along a`
//! with `(u, v, a)` a right-handed orthonormal frame, `u` built from the coordinate axis
//! least aligned with `a`.

use super::PolyLineSet;
use crate::Vec3;

/// `(a, u, v)`: the unit axis and two unit vectors across it, `v = a x u`.
fn frame(axis: [f64; 3]) -> (Vec3, Vec3, Vec3) {
    let a = Vec3::from(axis)
        .try_normalize(0.0)
        .filter(|a| a.iter().all(|x| x.is_finite()))
        .unwrap_or_else(Vec3::z);
    // The coordinate axis least aligned with `a` (the first of equals).
    let e = Vec3::ith(a.iamin(), 1.0);
    let u = (e - e.dot(&a) * a).normalize();
    (a, u, a.cross(&u))
}

/// `n` points evenly spaced in `phi` (from 0) at distance `across` from the axis and `along`
/// it.
fn ring(
    center: [f64; 3],
    (a, u, v): (Vec3, Vec3, Vec3),
    across: f64,
    along: f64,
    n: usize,
) -> impl Iterator<Item = [f64; 3]> {
    let center = Vec3::from(center);
    (0..n).map(move |k| {
        let (s, c) = (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin_cos();
        (center + across * (c * u + s * v) + along * a).into()
    })
}

/// A closed cylinder (the robot head): `segments` side quadrilaterals and the two end caps
/// as `segments`-gons, named `"head"`.
///
/// `height` is the length along the axis; `segments` (raised to at least 3) is the number of
/// points per end circle. Points `0..segments` are the circle at `center - height/2 * axis`,
/// points `segments..2 * segments` the other; no lines.
pub fn cylinder_surface(
    center: [f64; 3],
    axis: [f64; 3],
    radius: f64,
    height: f64,
    segments: usize,
) -> PolyLineSet {
    let n = segments.max(3);
    let basis = frame(axis);
    let mut points = Vec::with_capacity(2 * n);
    for side in [-0.5, 0.5] {
        points.extend(ring(center, basis, radius, side * height, n));
    }
    let mut polys: Vec<Vec<usize>> = (0..n)
        .map(|k| vec![k, (k + 1) % n, n + (k + 1) % n, n + k])
        .collect();
    polys.push((0..n).rev().collect());
    polys.push((n..2 * n).collect());
    let mut set = PolyLineSet::new("head", points, Vec::new());
    set.polys = polys;
    set
}

/// A closed spheroid (semi-axis `axial` along the axis, `lateral` across it): `rings`
/// parallels (raised to at least 2) of `segments` points (at least 3) between the two poles,
/// quadrilaterals between the parallels and triangles at the poles, named `"head"`.
/// Point 0 is the pole at `center + axial * axis`, the last point the opposite pole.
pub fn spheroid_surface(
    center: [f64; 3],
    axis: [f64; 3],
    axial: f64,
    lateral: f64,
    rings: usize,
    segments: usize,
) -> PolyLineSet {
    let (m, n) = (rings.max(2), segments.max(3));
    let basis = frame(axis);
    let pi = std::f64::consts::PI;
    let mut points: Vec<[f64; 3]> = ring(center, basis, 0.0, axial, 1).collect();
    for i in 1..=m {
        let polar = pi * i as f64 / (m + 1) as f64;
        points.extend(ring(center, basis, lateral * polar.sin(), axial * polar.cos(), n));
    }
    let bottom = points.len();
    points.extend(ring(center, basis, 0.0, -axial, 1));
    // Point k of parallel i (1-based).
    let at = |i: usize, k: usize| 1 + (i - 1) * n + k % n;
    let mut polys = Vec::with_capacity((m + 1) * n);
    for k in 0..n {
        polys.push(vec![0, at(1, k), at(1, k + 1)]);
    }
    for i in 1..m {
        for k in 0..n {
            polys.push(vec![at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1)]);
        }
    }
    for k in 0..n {
        polys.push(vec![at(m, k), bottom, at(m, k + 1)]);
    }
    let mut set = PolyLineSet::new("head", points, Vec::new());
    set.polys = polys;
    set
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sub(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
        [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
    }

    fn cross(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    }

    fn dot(p: [f64; 3], q: [f64; 3]) -> f64 {
        p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
    }

    /// The enclosed volume by the divergence theorem (exact for the polyhedron), and
    /// whether every polygon's normal points away from `center`.
    fn volume_and_outward(set: &PolyLineSet, center: [f64; 3]) -> (f64, bool) {
        let mut volume = 0.0;
        let mut outward = true;
        for poly in &set.polys {
            let p0 = set.points[poly[0]];
            let mut normal = [0.0; 3];
            for w in 1..poly.len() - 1 {
                let (p1, p2) = (set.points[poly[w]], set.points[poly[w + 1]]);
                volume += dot(sub(p0, center), cross(sub(p1, center), sub(p2, center))) / 6.0;
                let c = cross(sub(p1, p0), sub(p2, p0));
                normal = [normal[0] + c[0], normal[1] + c[1], normal[2] + c[2]];
            }
            let centroid = poly.iter().fold([0.0; 3], |acc, &i| {
                let p = set.points[i];
                [acc[0] + p[0], acc[1] + p[1], acc[2] + p[2]]
            });
            let centroid = centroid.map(|c| c / poly.len() as f64);
            outward &= dot(normal, sub(centroid, center)) > 0.0;
        }
        (volume, outward)
    }

    /// Every edge of a closed surface is shared by exactly two polygons, in opposite
    /// directions.
    fn is_closed(set: &PolyLineSet) -> bool {
        let mut edges = std::collections::HashMap::new();
        for poly in &set.polys {
            for w in 0..poly.len() {
                let (i, j) = (poly[w], poly[(w + 1) % poly.len()]);
                *edges.entry((i, j)).or_insert(0) += 1;
            }
        }
        edges
            .iter()
            .all(|(&(i, j), &c)| c == 1 && edges.get(&(j, i)) == Some(&1))
    }

    #[test]
    fn the_cylinder_is_closed_outward_and_of_the_right_volume() {
        let (c, r, h, n) = ([1.0, -2.0, 0.5], 0.3, 2.0, 64);
        let cyl = cylinder_surface(c, [1.0, 1.0, 0.0], r, h, n);
        assert_eq!(cyl.name, "head");
        assert!(cyl.lines.is_empty());
        assert_eq!((cyl.points.len(), cyl.polys.len()), (2 * n, n + 2));
        assert!(is_closed(&cyl));
        let (volume, outward) = volume_and_outward(&cyl, c);
        assert!(outward);
        // The inscribed 64-gon prism: (n/2) r^2 sin(2 pi/n) h.
        let exact = 0.5 * n as f64 * r * r * (2.0 * std::f64::consts::PI / n as f64).sin() * h;
        assert!((volume / exact - 1.0).abs() < 1e-12, "{volume} {exact}");
        let a = std::f64::consts::FRAC_1_SQRT_2;
        for (i, p) in cyl.points.iter().enumerate() {
            let d = sub(*p, c);
            let along = d[0] * a + d[1] * a;
            assert!((along - if i < n { -h / 2.0 } else { h / 2.0 }).abs() < 1e-12);
            let across = (dot(d, d) - along * along).sqrt();
            assert!((across - r).abs() < 1e-12);
        }
        let degenerate = cylinder_surface([0.0; 3], [0.0; 3], 1.0, 1.0, 0);
        assert_eq!(degenerate.points.len(), 6);
        assert!(degenerate.validate().is_ok() && is_closed(&degenerate));
    }

    #[test]
    fn the_spheroid_is_closed_outward_and_converges_to_its_volume() {
        let (c, axial, lateral) = ([0.1, 0.2, -0.3], 0.04, 0.025);
        let coarse = spheroid_surface(c, [0.0, 0.0, 2.0], axial, lateral, 6, 12);
        assert_eq!(coarse.points.len(), 2 + 6 * 12);
        assert_eq!(coarse.polys.len(), 7 * 12);
        assert!(is_closed(&coarse) && coarse.validate().is_ok());
        assert_eq!(coarse.points[0], [c[0], c[1], c[2] + axial]);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * axial * lateral * lateral;
        let error = |rings, segments| {
            let s = spheroid_surface(c, [0.0, 1.0, 1.0], axial, lateral, rings, segments);
            let (volume, outward) = volume_and_outward(&s, c);
            assert!(outward);
            (volume / exact - 1.0).abs()
        };
        // An inscribed mesh: below the volume, the error falling as h^2 when refined.
        let (e1, e2) = (error(15, 32), error(31, 64));
        assert!(e1 < 0.02 && e2 < e1 / 3.0, "{e1} {e2}");
    }
}
