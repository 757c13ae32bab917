//! Prints the validation tables of docs/bodies.md: the sphere's translation and rotation
//! resistance against Stokes under refinement, two spheres against Stimson & Jeffery (1926),
//! and a sphere near a plane wall against Brenner (1961) and the reflection series of
//! Goldman, Cox & Brenner (1967).
//!
//!     cargo run --release -p flagella --example body_validation

use flagella::geometry::{Body, BodyShape};
use flagella::hydro::scene::{Scene, SceneSystem};
use flagella::hydro::wall::Wall;
use flagella::hydro::RssOptions;
use flagella::{Mat6, Vec3};
use std::f64::consts::PI;
use std::time::Instant;

fn sphere(radius: f64, center: Vec3, resolution: usize, refinement: usize) -> Body {
    let mut b = Body {
        shape: BodyShape::Sphere { radius },
        center,
        axis: Vec3::z(),
        resolution,
        refinement,
        epsilon: 1.0,
    };
    b.epsilon = 0.005 * b.cell_size();
    b
}

fn resistance(bodies: &[Body], wall: Option<Wall>, about: &Vec3) -> flagella::Result<(Mat6, f64)> {
    let options = RssOptions::default();
    let start = Instant::now();
    let scene = Scene::new(&[], bodies, wall, &options)?;
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq)?;
    let k = system.resistance_matrix(about)?.matrix;
    Ok((k, start.elapsed().as_secs_f64()))
}

/// Stimson & Jeffery (1926), drag factor of each of two spheres along the line of centres.
fn stimson_jeffery(alpha: f64) -> f64 {
    series(alpha, |n, a| {
        1.0 - (4.0 * ((n + 0.5) * a).sinh().powi(2) - (2.0 * n + 1.0).powi(2) * a.sinh().powi(2))
            / (2.0 * ((2.0 * n + 1.0) * a).sinh() + (2.0 * n + 1.0) * (2.0 * a).sinh())
    })
}

/// Brenner (1961), drag factor of a sphere moving towards a plane wall.
fn brenner(alpha: f64) -> f64 {
    series(alpha, |n, a| {
        (2.0 * ((2.0 * n + 1.0) * a).sinh() + (2.0 * n + 1.0) * (2.0 * a).sinh())
            / (4.0 * ((n + 0.5) * a).sinh().powi(2) - (2.0 * n + 1.0).powi(2) * a.sinh().powi(2))
            - 1.0
    })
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

/// Goldman, Cox & Brenner (1967) far-field (method of reflections) drag factor of a sphere
/// translating parallel to a wall, `a / h` the radius over the centre height.
fn parallel_reflections(s: f64) -> f64 {
    1.0 / (1.0 - 9.0 / 16.0 * s + s.powi(3) / 8.0 - 45.0 / 256.0 * s.powi(4) - s.powi(5) / 16.0)
}

fn main() -> flagella::Result<()> {
    let a = 1.0;
    println!("Sphere (radius a, quadrature refinement 4): K / exact - 1");
    println!("| resolution | force cells | translation | rotation | seconds |");
    println!("|---|---|---|---|---|");
    for n in [3, 4, 6, 8, 10, 12] {
        let (k, t) = resistance(&[sphere(a, Vec3::zeros(), n, 4)], None, &Vec3::zeros())?;
        println!(
            "| {n} | {} | {:+.2e} | {:+.2e} | {t:.2} |",
            6 * n * n,
            k[(0, 0)] / (6.0 * PI * a) - 1.0,
            k[(3, 3)] / (8.0 * PI * a.powi(3)) - 1.0
        );
    }
    println!("\nTwo spheres along the line of centres (resolution 6), centre distance 2 a cosh(alpha)");
    println!("| alpha | gap / a | lambda (ours) | Stimson & Jeffery | error |");
    println!("|---|---|---|---|---|");
    for alpha in [0.5f64, 1.0, 1.5, 2.0, 3.0] {
        let d = a * alpha.cosh();
        let bodies = [
            sphere(a, Vec3::new(-d, 0.0, 0.0), 6, 4),
            sphere(a, Vec3::new(d, 0.0, 0.0), 6, 4),
        ];
        let (k, _) = resistance(&bodies, None, &Vec3::zeros())?;
        let lambda = k[(0, 0)] / (12.0 * PI * a);
        let want = stimson_jeffery(alpha);
        println!(
            "| {alpha} | {:.3} | {lambda:.4} | {want:.4} | {:+.2e} |",
            2.0 * (d - a),
            lambda / want - 1.0
        );
    }
    println!("\nSphere near a plane wall (resolution 8), centre height h = a cosh(alpha)");
    println!(
        "| h / a | towards (ours) | Brenner 1961 | error | parallel (ours) | GCB 1967 reflections | error |"
    );
    println!("|---|---|---|---|---|---|---|");
    let wall = Wall::new(Vec3::zeros(), Vec3::z(), "wall")?;
    for h in [1.25f64, 1.5431, 2.0, 3.0, 5.0] {
        let c = Vec3::new(0.0, 0.0, h * a);
        let (k, _) = resistance(&[sphere(a, c, 8, 4)], Some(wall), &c)?;
        let towards = k[(2, 2)] / (6.0 * PI * a);
        let along = k[(0, 0)] / (6.0 * PI * a);
        let exact = brenner((h).acosh());
        let reflections = parallel_reflections(1.0 / h);
        println!(
            "| {h} | {towards:.4} | {exact:.4} | {:+.2e} | {along:.4} | {reflections:.4} | {:+.2e} |",
            towards / exact - 1.0,
            along / reflections - 1.0
        );
    }
    Ok(())
}
