//! Rigid bodies as regularized Stokeslet surfaces in the Stokes solve (docs/bodies.md):
//! the sphere against Stokes' `6 pi mu a` and `8 pi mu a^3` (within 1 %, converging under
//! refinement), the prolate spheroid against Oberbeck / Chwang & Wu, two spheres along their
//! line of centres against Stimson & Jeffery (1926), a filament beside a body (reciprocity,
//! and the sum of the separate resistances when far apart), and the refusals of bad input.

use crate::common;

use flagella::config::ResistanceConfig;
use flagella::geometry::{Body, BodyShape, Helix, Shape};
use flagella::hydro::scene::{Scene, SceneSystem};
use flagella::hydro::{resistance_matrix, HydroModel, HydroSystem, RssOptions};
use flagella::{Mat6, Vec3};
use std::f64::consts::PI;

fn body(shape: BodyShape, center: Vec3, axis: Vec3, resolution: usize) -> Body {
    let mut b = Body {
        shape,
        center,
        axis,
        resolution,
        refinement: 4,
        epsilon: 1.0,
    };
    b.epsilon = 0.005 * b.cell_size();
    b
}

fn sphere(radius: f64, center: Vec3, resolution: usize) -> Body {
    body(BodyShape::Sphere { radius }, center, Vec3::z(), resolution)
}

fn resistance(filaments: &[flagella::geometry::Filament], bodies: &[Body], about: &Vec3) -> Mat6 {
    let options = RssOptions::default();
    let scene = Scene::new(filaments, bodies, None, &options).unwrap();
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap();
    system.resistance_matrix(about).unwrap().matrix
}

/// Relative errors of translation and rotation of a sphere of radius 0.7 at `resolution`.
fn sphere_errors(resolution: usize) -> (f64, f64) {
    let a = 0.7;
    let c = Vec3::new(0.1, 0.2, -0.3);
    let k = resistance(&[], &[sphere(a, c, resolution)], &c);
    let translation = (k[(0, 0)] + k[(1, 1)] + k[(2, 2)]) / 3.0 / (6.0 * PI * a) - 1.0;
    let rotation = (k[(3, 3)] + k[(4, 4)] + k[(5, 5)]) / 3.0 / (8.0 * PI * a.powi(3)) - 1.0;
    // Isotropy: the diagonal blocks are multiples of I, the coupling block vanishes.
    for i in 0..3 {
        for j in 0..3 {
            let (t, r) = (k[(i, j)], k[(i + 3, j + 3)]);
            if i != j {
                assert!(
                    t.abs() < 1e-3 * k[(0, 0)] && r.abs() < 1e-3 * k[(3, 3)],
                    "({i},{j})"
                );
            }
            assert!(k[(i, j + 3)].abs() < 1e-3 * k[(0, 0)] * a, "coupling ({i},{j})");
        }
        assert!((k[(i, i)] / k[(0, 0)] - 1.0).abs() < 1e-3);
    }
    (translation, rotation)
}

#[test]
fn a_sphere_has_stokes_drag_and_rotational_drag_within_one_percent_and_converges() {
    let mut previous = (f64::INFINITY, f64::INFINITY);
    for resolution in [4, 6, 8] {
        let (t, r) = sphere_errors(resolution);
        assert!(
            t.abs() < 1e-2 && r.abs() < 1e-2,
            "resolution {resolution}: {t:e} {r:e}"
        );
        // The error is the O(h) quadrature error of the near-singular kernel: it falls.
        assert!(
            t.abs() < previous.0 && r.abs() < previous.1,
            "resolution {resolution}"
        );
        previous = (t.abs(), r.abs());
    }
    // At resolution 8 the error is about 3/4 of that at 6 (first order).
    assert!(previous.0 < 0.004 && previous.1 < 0.006, "{previous:?}");
}

#[test]
fn a_prolate_spheroid_matches_the_exact_resistance() {
    let (a, b) = (1.0, 0.5);
    let axis = Vec3::new(1.0, 1.0, 0.0).normalize();
    let s = body(
        BodyShape::Spheroid {
            semi_major: a,
            semi_minor: b,
        },
        Vec3::zeros(),
        axis,
        8,
    );
    let k = resistance(&[], &[s], &Vec3::zeros());
    let (axial, transverse, rot_transverse, rot_axial) = common::chwang_wu(a, b, 1.0);
    let along = (k.fixed_view::<3, 3>(0, 0) * axis).dot(&axis);
    let across = Vec3::z().dot(&(k.fixed_view::<3, 3>(0, 0) * Vec3::z()));
    let spin = (k.fixed_view::<3, 3>(3, 3) * axis).dot(&axis);
    let tumble = Vec3::z().dot(&(k.fixed_view::<3, 3>(3, 3) * Vec3::z()));
    for (name, got, want) in [
        ("axial translation", along, axial),
        ("transverse translation", across, transverse),
        ("axial rotation", spin, rot_axial),
        ("transverse rotation", tumble, rot_transverse),
    ] {
        assert!((got / want - 1.0).abs() < 1e-2, "{name}: {got} vs {want}");
    }
}

#[test]
fn a_capped_cylinder_converges_under_refinement() {
    let c = |n| {
        resistance(
            &[],
            &[body(
                BodyShape::Cylinder {
                    radius: 0.5,
                    height: 2.0,
                },
                Vec3::zeros(),
                Vec3::x(),
                n,
            )],
            &Vec3::zeros(),
        )
    };
    let (k4, k6, k8) = (c(4), c(6), c(8));
    for i in [0, 1, 3, 4] {
        let (d1, d2) = ((k6[(i, i)] - k4[(i, i)]).abs(), (k8[(i, i)] - k6[(i, i)]).abs());
        assert!(d2 < d1 && d2 < 5e-3 * k8[(i, i)], "entry {i}: {d1:e} {d2:e}");
    }
    // Bounds: between the inscribed and the circumscribed sphere (drag is monotone in the
    // body, Hill & Power 1956).
    let (inner, outer) = (6.0 * PI * 0.5, 6.0 * PI * 0.5f64.hypot(1.0));
    for i in 0..3 {
        assert!(k8[(i, i)] > inner && k8[(i, i)] < outer, "{}", k8[(i, i)]);
    }
}

/// Stimson & Jeffery (1926): two equal spheres, centres `2 a cosh(alpha)` apart, moving
/// along their line of centres with the same velocity: the drag on each is `lambda 6 pi mu
/// a U`.
fn stimson_jeffery(alpha: f64) -> f64 {
    let mut sum = 0.0;
    for n in 1..4000 {
        let nf = n as f64;
        if (2.0 * nf + 1.0) * alpha > 600.0 {
            break;
        }
        let k = nf * (nf + 1.0) / ((2.0 * nf - 1.0) * (2.0 * nf + 3.0));
        let numerator =
            4.0 * ((nf + 0.5) * alpha).sinh().powi(2) - (2.0 * nf + 1.0).powi(2) * alpha.sinh().powi(2);
        let denominator = 2.0 * ((2.0 * nf + 1.0) * alpha).sinh() + (2.0 * nf + 1.0) * (2.0 * alpha).sinh();
        sum += k * (1.0 - numerator / denominator);
    }
    4.0 / 3.0 * alpha.sinh() * sum
}

#[test]
fn the_stimson_jeffery_series_has_its_known_limits() {
    // Touching spheres 0.645; far apart 1 - 3a/(2 d) + ...
    assert!(
        (stimson_jeffery(0.02) - 0.645).abs() < 2e-3,
        "{}",
        stimson_jeffery(0.02)
    );
    let alpha: f64 = 6.0;
    let far = 1.0 - 3.0 / (4.0 * alpha.cosh());
    assert!(
        (stimson_jeffery(alpha) - far).abs() < 1e-4,
        "{}",
        stimson_jeffery(alpha)
    );
}

#[test]
fn two_spheres_along_their_line_of_centres_match_stimson_and_jeffery() {
    let a = 1.0;
    let line = Vec3::new(1.0, -2.0, 2.0) / 3.0;
    for alpha in [0.5f64, 1.0, 2.0] {
        let d = a * alpha.cosh();
        let k = resistance(
            &[],
            &[sphere(a, -d * line, 6), sphere(a, d * line, 6)],
            &Vec3::zeros(),
        );
        let lambda = (k.fixed_view::<3, 3>(0, 0) * line).dot(&line) / (2.0 * 6.0 * PI * a);
        let want = stimson_jeffery(alpha);
        assert!(
            (lambda / want - 1.0).abs() < 0.02,
            "alpha {alpha}: {lambda} vs {want}"
        );
    }
}

fn helix() -> flagella::geometry::Filament {
    Shape::Helix(Helix::paper_table1())
        .discretize(0.005, "filament[0]")
        .unwrap()
}

#[test]
fn a_filament_and_a_body_are_reciprocal_and_separate_when_far_apart() {
    let h = helix();
    let top = h.nodes.iter().map(|x| x.z).fold(f64::MIN, f64::max);
    let about = Vec3::new(0.0, 0.0, top);
    let system = HydroSystem::new(
        &HydroModel::Rss(RssOptions::default()),
        std::slice::from_ref(&h),
        1.0,
        faer::Par::Seq,
    )
    .unwrap();
    let alone = resistance_matrix(&system, &about).unwrap();
    // The head just above the helix: strong interaction, still reciprocal.
    let near = sphere(0.025, Vec3::new(0.0, 0.0, top + 0.03), 6);
    let k = resistance(std::slice::from_ref(&h), &[near], &about);
    let ratio = flagella::hydro::ResistanceMatrix {
        matrix: k,
        reference_point: about,
    }
    .relative_asymmetry(0.1);
    assert!(ratio < 1e-2, "asymmetry {ratio:e}");
    assert!(
        (k[(2, 5)] / alone.matrix[(2, 5)] - 1.0).abs() > 1e-2,
        "the head changes the thrust"
    );
    // Far away (60 head radii): the sum of the separate resistances to O(a / distance).
    let center = Vec3::new(0.0, 0.0, top + 1.5);
    let far = sphere(0.025, center, 6);
    let k = resistance(&[h], std::slice::from_ref(&far), &about);
    let sphere_alone = resistance(&[], &[far], &about);
    let sum = alone.matrix + sphere_alone;
    for (i, j) in [(0, 0), (2, 2), (2, 5), (5, 5)] {
        let err = (k[(i, j)] - sum[(i, j)]).abs() / sum[(i, j)].abs();
        assert!(err < 0.04, "({i},{j}): {} vs {}", k[(i, j)], sum[(i, j)]);
    }
}

#[test]
fn a_scene_of_filaments_alone_is_the_rss_system() {
    let h = helix();
    let about = Vec3::new(0.01, 0.0, 0.02);
    let options = RssOptions::default();
    let system = HydroSystem::new(
        &HydroModel::Rss(options),
        std::slice::from_ref(&h),
        1.0,
        faer::Par::Seq,
    )
    .unwrap();
    let want = resistance_matrix(&system, &about).unwrap().matrix;
    let got = resistance(&[h], &[], &about);
    assert!((got - want).norm() < 1e-12 * want.norm(), "{got} vs {want}");
}

fn config_error(source: &str) -> flagella::FlagellaError {
    let config = match ResistanceConfig::from_toml(source) {
        Ok(c) => c,
        Err(e) => return e,
    };
    match config.build().and_then(|p| p.report()) {
        Ok(_) => panic!("accepted:\n{source}"),
        Err(e) => e,
    }
}

fn expect_field(source: &str, field: &str) {
    let e = config_error(source);
    assert_eq!(e.field(), Some(field), "{e}\n{source}");
    assert!(!e.to_string().is_empty());
}

#[test]
fn a_sphere_in_a_resistance_config_gives_stokes_drag() {
    let source = r#"
        [[body]]
        shape = "sphere"
        radius = 0.025
        center = [0.0, 0.0, 0.1]
        "#;
    let report = ResistanceConfig::from_toml(source)
        .unwrap()
        .build()
        .unwrap()
        .report()
        .unwrap();
    let k = report.matrix();
    assert!((k[(2, 2)] / (6.0 * PI * 0.025) - 1.0).abs() < 1e-2);
    assert_eq!((report.bodies, report.body_cells, report.nodes), (1, 216, 0));
    assert_eq!(report.unknowns, 3 * 216);
    let json = report.json();
    for key in [
        "resistance",
        "axial",
        "nodes",
        "bodies",
        "body_cells",
        "wall",
        "unknowns",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
}

#[test]
fn bad_bodies_are_refused_by_name() {
    let sphere = |center: &str, extra: &str| {
        format!("[[body]]\nshape = \"sphere\"\nradius = 0.025\ncenter = {center}\n{extra}\n")
    };
    // Overlapping bodies.
    expect_field(
        &(sphere("[0, 0, 0]", "") + &sphere("[0.04, 0, 0]", "")),
        "body[1].center",
    );
    // A gap below half a force cell.
    expect_field(
        &(sphere("[0, 0, 0]", "") + &sphere("[0.0505, 0, 0]", "")),
        "body[0].resolution",
    );
    // Too coarse, too fine.
    expect_field(&sphere("[0, 0, 0]", "resolution = 2"), "body[0].resolution");
    expect_field(&sphere("[0, 0, 0]", "resolution = 1000"), "body[0].resolution");
    expect_field(
        &sphere("[0, 0, 0]", "quadrature_refinement = 0"),
        "body[0].quadrature_refinement",
    );
    expect_field(&sphere("[0, 0, 0]", "epsilon = 0.02"), "body[0].epsilon");
    // A filament through the body.
    let helix = "[[filament]]\nshape = \"helix\"\nhelix_radius = 0.0064\npitch = 0.0254\naxial_length = 0.07\nfilament_radius = 0.0008\n";
    expect_field(&(sphere("[0, 0, 0.03]", "") + helix), "body[0].center");
    // Keys of another shape, missing keys, bad axis, unknown keys.
    expect_field(
        "[[body]]\nshape = \"sphere\"\nradius = 1.0\nheight = 2.0\n",
        "body[0].height",
    );
    expect_field(
        "[[body]]\nshape = \"spheroid\"\nsemi_major = 1.0\n",
        "body[0].semi_minor",
    );
    expect_field("[[body]]\nshape = \"cylinder\"\nradius = 1.0\n", "body[0].height");
    expect_field("[[body]]\nshape = \"sphere\"\nradius = -1.0\n", "body[0].radius");
    expect_field(
        "[[body]]\nshape = \"sphere\"\nradius = 1.0\naxis = [0, 0, 0]\n",
        "body[0].axis",
    );
    assert!(
        config_error("[[body]]\nshape = \"sphere\"\nradius = 1.0\nradias = 2\n")
            .to_string()
            .contains("radias")
    );
    // Bodies need RSS and the dense solver.
    expect_field(
        &(String::from("model = \"rft-lighthill\"\n") + &sphere("[0, 0, 0]", "")),
        "model",
    );
    expect_field(
        &(sphere("[0, 0, 0]", "") + "[discretization]\nsolver = \"fast\"\n"),
        "discretization.solver",
    );
}

#[test]
fn the_flow_field_meets_the_prescribed_velocities_on_filament_and_body() {
    // The velocity evaluation (flow fields) uses the kernels of the solve: at the
    // collocation points it returns the prescribed velocities, to rounding.
    let h = helix();
    let top = h.nodes.iter().map(|x| x.z).fold(f64::MIN, f64::max);
    let head = sphere(0.025, Vec3::new(0.0, 0.0, top + 0.03), 4);
    let options = RssOptions::default();
    let wall = flagella::hydro::wall::Wall::new(Vec3::new(0.0, 0.0, -0.01), Vec3::z(), "wall").unwrap();
    let scene = Scene::new(std::slice::from_ref(&h), &[head], Some(wall), &options).unwrap();
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap();
    let mut prescribed = system.rigid_velocities(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros());
    prescribed.filaments[0] = h
        .nodes
        .iter()
        .map(|x| Vec3::new(-20.0 * x.y, 20.0 * x.x, 0.0))
        .collect();
    let forces = system
        .solve(std::slice::from_ref(&prescribed))
        .unwrap()
        .pop()
        .unwrap();
    let targets: Vec<Vec3> = flagella::hydro::scene::assemble::targets(system.scene());
    let got = system.velocity(&forces, &targets);
    let want: Vec<Vec3> = prescribed
        .filaments
        .iter()
        .flatten()
        .chain(prescribed.bodies.iter().flatten())
        .copied()
        .collect();
    let scale = want.iter().map(|u| u.norm()).fold(0.0, f64::max);
    for (m, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!((g - w).norm() < 1e-9 * scale, "target {m}: {g:?} vs {w:?}");
    }
}

#[test]
fn the_flow_around_the_paper_robot_is_finite_and_bad_grids_are_refused() {
    use flagella::studies::flow::robot_flow;
    let robot = flagella::body::Robot::paper();
    let options = RssOptions::default();
    let field = robot_flow(&robot, &options, 1.0, 0.005, 0.1, 8, None).unwrap();
    let [nx, ny, nz] = field.grid.dims;
    assert_eq!(field.velocity.len(), nx * ny * nz);
    assert!(field.velocity.iter().all(|u| u.iter().all(|c| c.is_finite())));
    assert!(field.velocity.iter().any(|u| u.norm() > 1e-3));
    let document = flagella::io::image_data::flow_document(&field);
    assert!(document.contains(&format!("WholeExtent=\"0 {} 0 {} 0 {}\"", nx - 1, ny - 1, nz - 1)));
    let e = robot_flow(&robot, &options, 1.0, 0.005, 0.0, 2, None).unwrap_err();
    assert_eq!(e.field(), Some("flow.points"));
    let e = robot_flow(&robot, &options, 1.0, 0.005, -1.0, 8, None).unwrap_err();
    assert_eq!(e.field(), Some("flow.time"));
}
