//! A no-slip plane wall by the regularized image system (Ainley et al. 2008; docs/bodies.md):
//! a sphere moving towards the wall against Brenner (1961) and parallel to it against the
//! reflection series of Goldman, Cox & Brenner (1967); a filament near the wall leaves the
//! wall at rest (no slip to the quadrature's accuracy); the Gauss rule of the segment images
//! converges; reciprocity; and the refusals of bodies and filaments crossing the wall.

use flagella::config::ResistanceConfig;
use flagella::geometry::{Body, BodyShape, Helix, Shape};
use flagella::hydro::scene::assemble::segment_image;
use flagella::hydro::scene::{Scene, SceneSystem};
use flagella::hydro::wall::Wall;
use flagella::hydro::{ResistanceMatrix, RssOptions};
use flagella::{Mat3, Vec3};
use std::f64::consts::PI;

fn sphere(radius: f64, center: Vec3, resolution: usize) -> Body {
    let mut b = Body {
        shape: BodyShape::Sphere { radius },
        center,
        axis: Vec3::z(),
        resolution,
        refinement: 4,
        epsilon: 1.0,
    };
    b.epsilon = 0.005 * b.cell_size();
    b
}

fn system(filaments: &[flagella::geometry::Filament], bodies: &[Body], wall: Wall) -> SceneSystem {
    let options = RssOptions::default();
    let scene = Scene::new(filaments, bodies, Some(wall), &options).unwrap();
    SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap()
}

fn series(alpha: f64, term: impl Fn(f64, f64) -> f64) -> f64 {
    let mut sum = 0.0;
    for n in 1..4000 {
        let n = n as f64;
        if (2.0 * n + 1.0) * alpha > 600.0 {
            break;
        }
        sum += n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) * term(n, alpha);
    }
    4.0 / 3.0 * alpha.sinh() * sum
}

/// Brenner (1961): drag factor of a sphere moving towards a wall, centre height `a cosh
/// alpha`.
fn brenner(alpha: f64) -> f64 {
    series(alpha, |n, a| {
        (2.0 * ((2.0 * n + 1.0) * a).sinh() + (2.0 * n + 1.0) * (2.0 * a).sinh())
            / (4.0 * ((n + 0.5) * a).sinh().powi(2) - (2.0 * n + 1.0).powi(2) * a.sinh().powi(2))
            - 1.0
    })
}

#[test]
fn the_brenner_series_has_its_known_values() {
    // Brenner's table: alpha = 1 gives 3.036, alpha = 0.5 gives 9.2518.
    assert!((brenner(1.0) - 3.036).abs() < 1e-3);
    assert!((brenner(0.5) - 9.2518).abs() < 1e-3);
}

#[test]
fn a_sphere_near_a_wall_matches_brenner_and_goldman_cox_brenner() {
    // A tilted wall: the frame rotation is part of what is tested.
    let normal = Vec3::new(0.0, 0.6, 0.8);
    let wall = Wall::new(Vec3::new(0.1, 0.0, -0.2), normal, "wall").unwrap();
    let tangent = Vec3::x();
    let a = 1.0;
    for h in [1.5431f64, 2.0, 3.0] {
        let c = wall.point + h * a * wall.normal;
        let k = system(&[], &[sphere(a, c, 8)], wall)
            .resistance_matrix(&c)
            .unwrap()
            .matrix;
        let translation = k.fixed_view::<3, 3>(0, 0).into_owned();
        let towards = wall.normal.dot(&(translation * wall.normal)) / (6.0 * PI * a);
        let want = brenner(h.acosh());
        assert!(
            (towards / want - 1.0).abs() < 1e-2,
            "h/a {h}: towards {towards} vs {want}"
        );
        // Far-field reflection series, accurate to better than 0.1 % for h/a >= 2.
        if h >= 2.0 {
            let s = 1.0 / h;
            let parallel =
                1.0 / (1.0 - 9.0 / 16.0 * s + s.powi(3) / 8.0 - 45.0 / 256.0 * s.powi(4) - s.powi(5) / 16.0);
            let along = tangent.dot(&(translation * tangent)) / (6.0 * PI * a);
            assert!(
                (along / parallel - 1.0).abs() < 1e-2,
                "h/a {h}: parallel {along} vs {parallel}"
            );
        }
        let asymmetry = ResistanceMatrix {
            matrix: k,
            reference_point: c,
        }
        .relative_asymmetry(a);
        assert!(asymmetry < 1e-2, "h/a {h}: asymmetry {asymmetry:e}");
    }
}

fn helix_along_the_wall(height: f64) -> flagella::geometry::Filament {
    let helix = Helix {
        origin: Vec3::new(0.0, 0.0, height),
        axis: Vec3::x(),
        ..Helix::paper_table1()
    };
    Shape::Helix(helix).discretize(0.005, "filament[0]").unwrap()
}

#[test]
fn a_filament_near_the_wall_leaves_the_wall_at_rest() {
    let wall = Wall::new(Vec3::zeros(), Vec3::z(), "wall").unwrap();
    let filament = helix_along_the_wall(0.012);
    let sys = system(std::slice::from_ref(&filament), &[], wall);
    let velocities = sys.rigid_velocities(&Vec3::zeros(), &Vec3::new(20.0, 0.0, 0.0), &filament.nodes[0]);
    let forces = sys.solve(&[velocities]).unwrap().pop().unwrap();
    let wall_points: Vec<Vec3> = (0..40)
        .map(|i| Vec3::new(-0.02 + 0.003 * i as f64, 0.01 * (i as f64).sin(), 0.0))
        .collect();
    let on_wall = sys.velocity(&forces, &wall_points);
    let above: Vec<Vec3> = wall_points
        .iter()
        .map(|p| p + Vec3::new(0.0, 0.0, 0.006))
        .collect();
    let in_fluid = sys.velocity(&forces, &above);
    let scale = in_fluid.iter().map(|u| u.norm()).fold(0.0, f64::max);
    let slip = on_wall.iter().map(|u| u.norm()).fold(0.0, f64::max);
    assert!(scale > 1e-3, "the filament drives a flow: {scale}");
    assert!(slip < 1e-9 * scale, "slip {slip:e} vs flow {scale:e}");
    // The wall changes the thrust of the spinning helix (towards the wall it resists more).
    let k = sys.resistance_matrix(&filament.nodes[0]).unwrap().matrix;
    assert!(
        k[(0, 0)].is_finite() && k[(2, 2)] > k[(1, 1)],
        "normal drag above the tangential: {k}"
    );
}

#[test]
fn the_gauss_rule_of_the_segment_images_converges() {
    let wall = Wall::new(Vec3::zeros(), Vec3::z(), "wall").unwrap();
    let (start, end) = (Vec3::new(0.0, 0.0, 0.002), Vec3::new(0.005, 0.001, 0.003));
    let epsilon = 8e-4;
    for target in [
        Vec3::new(0.001, 0.0, 0.001),
        Vec3::new(0.003, 0.002, 0.004),
        Vec3::new(0.05, 0.0, 0.01),
    ] {
        let (a1, a2) = segment_image(&wall, &target, &start, &end, epsilon);
        // A composite rule 64 times finer than the adaptive one.
        let (mut b1, mut b2) = (Mat3::zeros(), Mat3::zeros());
        let length = (end - start).norm();
        let pieces = 512;
        let g = [
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        ];
        for p in 0..pieces {
            for &(x, w) in g.iter().chain(&[(-g[0].0, g[0].1), (-g[1].0, g[1].1)]) {
                let s = (p as f64 + 0.5 + 0.5 * x) / pieces as f64;
                let k = wall.image_kernel(&target, &(start + s * (end - start)), epsilon)
                    * (0.5 * w * length / pieces as f64);
                b1 += k * (1.0 - s);
                b2 += k * s;
            }
        }
        let scale = b1.norm() + b2.norm();
        assert!((a1 - b1).norm() + (a2 - b2).norm() < 1e-10 * scale, "{target:?}");
    }
}

fn config_error(source: &str) -> flagella::FlagellaError {
    match ResistanceConfig::from_toml(source)
        .and_then(|c| c.build())
        .and_then(|p| p.report())
    {
        Ok(_) => panic!("accepted:\n{source}"),
        Err(e) => e,
    }
}

#[test]
fn bodies_and_filaments_crossing_the_wall_are_refused() {
    let helix = "[[filament]]\nshape = \"helix\"\nhelix_radius = 0.0064\npitch = 0.0254\naxial_length = 0.07\nfilament_radius = 0.0008\n";
    let wall = |z: f64| format!("[wall]\npoint = [0, 0, {z}]\nnormal = [0, 0, 1]\n");
    let body = |z: f64| format!("[[body]]\nshape = \"sphere\"\nradius = 0.025\ncenter = [0, 0, {z}]\n");
    let field = |s: &str| config_error(s).field().map(str::to_string);
    assert_eq!(
        field(&(String::from(helix) + &wall(0.01))).as_deref(),
        Some("wall.point")
    );
    assert_eq!(
        field(&(body(0.02) + &wall(0.0))).as_deref(),
        Some("body[0].center")
    );
    assert_eq!(
        field(&(body(0.027) + &wall(0.0))).as_deref(),
        Some("body[0].resolution")
    );
    assert_eq!(
        field("[wall]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n[[body]]\nshape = \"sphere\"\nradius = 1.0\ncenter = [0, 0, 2]\n")
            .as_deref(),
        Some("wall.normal")
    );
    assert!(config_error("[wall]\npoint = [0, 0]\nnormal = [0, 0, 1]\n")
        .to_string()
        .contains("3 numbers"));
    // Accepted: the sphere two radii above the wall.
    let ok = body(0.05) + &wall(0.0);
    let report = ResistanceConfig::from_toml(&ok)
        .unwrap()
        .build()
        .unwrap()
        .report()
        .unwrap();
    assert!(report.wall && report.bodies == 1);
}
