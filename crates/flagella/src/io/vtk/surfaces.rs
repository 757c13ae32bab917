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
