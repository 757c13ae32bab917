//! Propulsion coefficients of the paper's Table I flagellum, printed as Markdown tables.
//!
//! The flagellum is `Helix::paper_table1()`: a right-handed helix, R = 6.36 mm,
//! lambda = 31.8 mm, l = 95.4 mm (3 turns), r0 = 1.58 mm, no shaft, in a fluid of viscosity
//! mu = 1 Pa s. For a rigid motion along and about the helix axis `z` the grand resistance
//! matrix gives the classical coefficients (Purcell 1997)
//!
//! * `A = K[2][2]` (N s/m), the axial drag,
//! * `B = -K[2][5]` (N s), the thrust coefficient (a right-handed helix spun about `+z`
//!   pushes the fluid towards `-z`, so `K[2][5] < 0`),
//! * `D = K[5][5]` (N m s), the axial torque coefficient,
//!
//! all about a point on the helix axis (its midpoint `(0, 0, l/2)`).
//!
//! It prints:
//!
//! 1. convergence in the segment length for RSS with `eps = 1.031 r0` (the paper's) and
//!    `eps = sqrt(e) r0` (slender-body matching), with relative changes, condition
//!    estimates, the asymmetry of `K` and a Richardson extrapolation;
//! 2. a comparison of RSS (both regularizations, with and without the rotlet correction)
//!    and resistive force theory (Gray-Hancock, Lighthill) at the paper's 5 mm segments;
//! 3. the hydrodynamic interaction of two such helices at `x = +-d/2`, `d = 22 mm`.
//!
//! Run: `cargo run --release -p flagella --example table1_coefficients`

use flagella::error::SolveError;
use flagella::geometry::{Filament, Helix, Shape};
use flagella::hydro::{
    resistance_matrix, HydroModel, HydroSystem, Regularization, RftCoefficients, RssOptions,
};
use flagella::{FlagellaError, Mat6, Result, Vec3};

/// Viscosity of the paper's glycerin (Pa s).
const MU: f64 = 1.0;
/// Length scale of `ResistanceMatrix::relative_asymmetry` (m): the axial length `l`.
const ASYMMETRY_LENGTH: f64 = 0.0954;
/// Distance between the two flagellar axes (m).
const AXIS_DISTANCE: f64 = 22e-3;

/// The axial coefficients of one rigid set of filaments.
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    /// Axial drag `A = K[2][2]` (N s/m).
    a: f64,
    /// Thrust coefficient `B = -K[2][5]` (N s).
    b: f64,
    /// Axial torque coefficient `D = K[5][5]` (N m s).
    d: f64,
    /// Estimated 1-norm condition number of the RSS matrix (None for RFT).
    cond: Option<f64>,
    /// Relative asymmetry of `K` (blocks scaled by `ASYMMETRY_LENGTH`).
    asymmetry: f64,
}

fn rss(factor: f64, rotlet_correction: bool) -> HydroModel {
    HydroModel::Rss(RssOptions {
        regularization: Regularization::RadiusFactor(factor),
        rotlet_correction,
        ..RssOptions::default()
    })
}

fn sqrt_e() -> f64 {
    std::f64::consts::E.sqrt()
}

/// The reference point: the midpoint of the helix axis.
fn axis_midpoint() -> Vec3 {
    Vec3::new(0.0, 0.0, 0.5 * Helix::paper_table1().axial_length)
}

/// `A`, `B`, `D` (and the condition estimate) of `filaments` moving as one rigid body about
/// the `z` axis through the axis midpoint.
fn coefficients(model: &HydroModel, filaments: &[Filament]) -> Result<Coefficients> {
    let system = HydroSystem::new(model, filaments, MU, faer::Par::Seq)?;
    let k = resistance_matrix(&system, &axis_midpoint())?;
    Ok(Coefficients {
        a: k.matrix[(2, 2)],
        b: -k.matrix[(2, 5)],
        d: k.matrix[(5, 5)],
        cond: system.condition_estimate(),
        asymmetry: k.relative_asymmetry(ASYMMETRY_LENGTH),
    })
}

/// The full resistance matrix of `filaments` about the axis midpoint.
fn full_matrix(model: &HydroModel, filaments: &[Filament]) -> Result<Mat6> {
    let system = HydroSystem::new(model, filaments, MU, faer::Par::Seq)?;
    Ok(resistance_matrix(&system, &axis_midpoint())?.matrix)
}

/// The Table I helix with its axis through `(x, 0, 0)`, discretised.
fn table1_filament(x: f64, segment_length: f64, field: &str) -> Filament {
    let helix = Helix {
        origin: Vec3::new(x, 0.0, 0.0),
        ..Helix::paper_table1()
    };
    Shape::Helix(helix)
        .discretize(segment_length, field)
        .expect("the Table I helix is valid")
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

fn fmt_cond(cond: Option<f64>) -> String {
    cond.map_or("-".into(), |c| format!("{c:.2e}"))
}

/// One row of the convergence study.
struct Row {
    nominal: f64,
    actual: f64,
    ratio: f64,
    nodes: usize,
    result: std::result::Result<Coefficients, String>,
}

/// Observed order `p` and extrapolated value from three values `q` at steps `h`
/// (`h[0] > h[1] > h[2]`, not necessarily in a constant ratio), assuming `q = q* + C h^p`.
/// None unless the differences have one sign and shrink (monotone convergence).
fn richardson(h: [f64; 3], q: [f64; 3]) -> Option<(f64, f64)> {
    let d1 = q[0] - q[1];
    let d2 = q[1] - q[2];
    if d1 == 0.0 || d2 == 0.0 || d1.signum() != d2.signum() {
        return None;
    }
    let target = d1 / d2;
    // g(p) = (h0^p - h1^p) / (h1^p - h2^p) grows monotonically with p.
    let g = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p));
    let (mut lo, mut hi) = (0.05, 12.0);
    if target <= g(lo) || target >= g(hi) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p = 0.5 * (lo + hi);
    let c = d2 / (h[1].powf(p) - h[2].powf(p));
    Some((p, q[2] - c * h[2].powf(p)))
}

fn convergence(label: &str, factor: f64) {
    let r0 = Helix::paper_table1().filament_radius;
    let eps = factor * r0;
    let model = rss(factor, false);
    let rows: Vec<Row> = [10e-3, 5e-3, 2.5e-3, 1.6e-3, 1.25e-3]
        .iter()
        .map(|&nominal| {
            let f = table1_filament(0.0, nominal, "filament[0]");
            let actual = f.segment_length_range().1;
            let result = match coefficients(&model, std::slice::from_ref(&f)) {
                Ok(c) => Ok(c),
                Err(FlagellaError::Solve(SolveError::IllConditioned { condition, .. })) => {
                    Err(format!("refused (ill-conditioned, cond {condition:.1e})"))
                }
                Err(e) => Err(format!("error: {e}")),
            };
            Row {
                nominal,
                actual,
                ratio: actual / eps,
                nodes: f.node_count(),
                result,
            }
        })
        .collect();

    println!("### RSS, {label} (eps = {:.4} mm)\n", eps * 1e3);
    println!(
        "| Δl nominal (mm) | Δl actual (mm) | Δl/eps | nodes | A (N s/m) | B (N s) | D (N m s) \
         | ΔA vs next | ΔB vs next | ΔD vs next | cond_1 est. | asymmetry |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, row) in rows.iter().enumerate() {
        let head = format!(
            "| {:.2} | {:.4} | {:.3} | {} ",
            row.nominal * 1e3,
            row.actual * 1e3,
            row.ratio,
            row.nodes
        );
        match &row.result {
            Ok(c) => {
                let next = rows.get(i + 1).and_then(|r| r.result.as_ref().ok());
                let change = |x: f64, y: Option<f64>| y.map_or("-".into(), |y| format!("{:+.3e}", rel(x, y)));
                println!(
                    "{head}| {:.6e} | {:.6e} | {:.6e} | {} | {} | {} | {} | {:.2e} |",
                    c.a,
                    c.b,
                    c.d,
                    change(c.a, next.map(|n| n.a)),
                    change(c.b, next.map(|n| n.b)),
                    change(c.d, next.map(|n| n.d)),
                    fmt_cond(c.cond),
                    c.asymmetry
                );
            }
            Err(message) => println!("{head}| {message} | | | | | | | |"),
        }
    }
    println!(
        "\nΔX vs next = X(this row) / X(next finer row) - 1. The 1.031 and sqrt(e) tables share \
         their discretisations; only eps differs.\n"
    );

    // Richardson extrapolation from consecutive triples of successful rows.
    let ok: Vec<(f64, Coefficients)> = rows
        .iter()
        .filter_map(|r| r.result.as_ref().ok().map(|c| (r.actual, *c)))
        .collect();
    if ok.len() < 3 {
        println!("Too few well-conditioned rows for a Richardson estimate.\n");
        return;
    }
    println!("Richardson extrapolation `X = X* + C Δl^p` from three consecutive rows:\n");
    println!("| rows (Δl, mm) | p (A) | A* | p (B) | B* | p (D) | D* |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for w in ok.windows(3) {
        let h = [w[0].0, w[1].0, w[2].0];
        let cell = |q: [f64; 3]| match richardson(h, q) {
            Some((p, x)) => format!("{p:.2} | {x:.6e}"),
            None => "n/a | (non-monotone)".to_string(),
        };
        println!(
            "| {:.2}, {:.2}, {:.2} | {} | {} | {} |",
            h[0] * 1e3,
            h[1] * 1e3,
            h[2] * 1e3,
            cell([w[0].1.a, w[1].1.a, w[2].1.a]),
            cell([w[0].1.b, w[1].1.b, w[2].1.b]),
            cell([w[0].1.d, w[1].1.d, w[2].1.d])
        );
    }
    // With an order the data cannot pin down, bracket the limit by the two finest rows
    // under an assumed order: p = 1 (end effects) and p = 2 (chords, linear densities).
    let (h1, c1) = ok[ok.len() - 2];
    let (h2, c2) = ok[ok.len() - 1];
    let assumed = |p: f64, x1: f64, x2: f64| x2 + (x2 - x1) * h2.powf(p) / (h1.powf(p) - h2.powf(p));
    println!(
        "\nTwo finest rows extrapolated with an assumed order: p = 1: A* {:.6e}, B* {:.6e}, \
         D* {:.6e}; p = 2: A* {:.6e}, B* {:.6e}, D* {:.6e}.",
        assumed(1.0, c1.a, c2.a),
        assumed(1.0, c1.b, c2.b),
        assumed(1.0, c1.d, c2.d),
        assumed(2.0, c1.a, c2.a),
        assumed(2.0, c1.b, c2.b),
        assumed(2.0, c1.d, c2.d)
    );
    let finest = ok.last().unwrap().1;
    let last = &ok[ok.len() - 3..];
    let h = [last[0].0, last[1].0, last[2].0];
    let gap = |q: [f64; 3], x: f64| {
        richardson(h, q).map_or("n/a".into(), |(_, star)| format!("{:+.2e}", rel(x, star)))
    };
    println!(
        "\nFinest row against the extrapolation from the finest triple: A {}, B {}, D {}.\n",
        gap([last[0].1.a, last[1].1.a, last[2].1.a], finest.a),
        gap([last[0].1.b, last[1].1.b, last[2].1.b], finest.b),
        gap([last[0].1.d, last[1].1.d, last[2].1.d], finest.d)
    );
}

/// Axial drag of a prolate spheroid with semi-axes `a > b` (Chwang & Wu 1975), N s/m.
fn spheroid_axial_drag(a: f64, b: f64) -> f64 {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let le = ((1.0 + e) / (1.0 - e)).ln();
    16.0 * std::f64::consts::PI * MU * a * e.powi(3) / ((1.0 + e * e) * le - 2.0 * e)
}

/// The smallest axial drag of a coaxial prolate spheroid that encloses the cylinder holding
/// the helical tube (radius `R + r0`, half-length `l/2 + r0`), with its semi-axes: an upper
/// bound on the helix's true `A` by the Hill-Power extremum principle.
fn enclosing_spheroid_axial_drag(helix: &Helix) -> (f64, f64, f64) {
    let half = 0.5 * helix.axial_length + helix.filament_radius;
    let rho = helix.helix_radius + helix.filament_radius;
    // The cylinder's rim (half, rho) lies on the spheroid: half = a cos t, rho = b sin t.
    (1..4000)
        .map(|i| {
            let t = 1.5 * i as f64 / 4000.0;
            (half / t.cos(), rho / t.sin())
        })
        .filter(|(a, b)| b < a)
        .map(|(a, b)| (spheroid_axial_drag(a, b), a, b))
        .fold(
            (f64::INFINITY, 0.0, 0.0),
            |best, x| if x.0 < best.0 { x } else { best },
        )
}

fn model_comparison() {
    let segment = 5e-3;
    let f = table1_filament(0.0, segment, "filament[0]");
    let models: [(&str, HydroModel); 5] = [
        ("RSS eps = 1.031 r0", rss(1.031, false)),
        ("RSS eps = sqrt(e) r0", rss(sqrt_e(), false)),
        ("RSS eps = sqrt(e) r0 + rotlet", rss(sqrt_e(), true)),
        ("RFT Gray-Hancock", HydroModel::Rft(RftCoefficients::GrayHancock)),
        ("RFT Lighthill", HydroModel::Rft(RftCoefficients::Lighthill)),
    ];
    let results: Vec<(&str, HydroModel, Coefficients)> = models
        .iter()
        .map(|(name, m)| {
            let c = coefficients(m, std::slice::from_ref(&f)).expect("5 mm segments are well conditioned");
            (*name, *m, c)
        })
        .collect();
    let reference = results[1].2;
    println!(
        "## Model comparison at Δl = {:.4} mm ({} nodes; nominal 5 mm)\n",
        f.segment_length_range().1 * 1e3,
        f.node_count()
    );
    println!(
        "| model | rotlet | A (N s/m) | B (N s) | D (N m s) | A / A_sqrt(e) | B / B_sqrt(e) \
         | D / D_sqrt(e) | B²/(A D) | cond_1 est. |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (name, m, c) in &results {
        println!(
            "| {name} | {} | {:.5e} | {:.5e} | {:.5e} | {:.4} | {:.4} | {:.4} | {:.5} | {} |",
            if m.rotlet_correction() { "yes" } else { "no" },
            c.a,
            c.b,
            c.d,
            c.a / reference.a,
            c.b / reference.b,
            c.d / reference.d,
            c.b * c.b / (c.a * c.d),
            fmt_cond(c.cond)
        );
    }
    let helix = Helix::paper_table1();
    let (bound, a_s, b_s) = enclosing_spheroid_axial_drag(&helix);
    println!(
        "\nUpper bound on A (Hill & Power 1956: a body enclosing the helix has the larger drag): \
         the least axial drag of a coaxial prolate spheroid enclosing the cylinder of radius \
         R + r0 and length l + 2 r0 is {bound:.4} N s/m (Chwang & Wu 1975; semi-axes \
         {:.2} mm, {:.2} mm). A model above it is wrong for this filament.",
        a_s * 1e3,
        b_s * 1e3
    );
    for coefficients in [RftCoefficients::GrayHancock, RftCoefficients::Lighthill] {
        let (c_t, c_n) = coefficients
            .coefficients(
                MU,
                helix.filament_radius,
                helix.pitch,
                helix.contour_length_per_turn(),
            )
            .unwrap();
        println!(
            "\n{coefficients:?}: C_t = {c_t:.5} N s/m², C_n = {c_n:.5} N s/m², C_n/C_t = {:.4}",
            c_n / c_t
        );
    }
    println!(
        "\nB²/(A D) bounds the propulsive efficiency: the maximum efficiency of a rigid helix \
         pushing a load is about B²/(4 A D) (Purcell 1997).\n"
    );
}

fn interaction() {
    let segment = 5e-3;
    let half = 0.5 * AXIS_DISTANCE;
    let model = rss(1.031, false);
    let single = table1_filament(0.0, segment, "filament[0]");
    let right = table1_filament(half, segment, "filament[0]");
    let left = table1_filament(-half, segment, "filament[1]");
    let pair = [right.clone(), left.clone()];
    println!(
        "## Interaction of two Table I helices at x = ±{:.0} mm (RSS eps = 1.031 r0, Δl = 5 mm)\n",
        half * 1e3
    );
    println!(
        "Same phase, same handedness: the second helix is the first translated by d = {:.0} mm.\n",
        AXIS_DISTANCE * 1e3
    );

    // (a) Co-moving pair: both translate along z together, and each spins about its own axis
    // at the same rate (co-rotating), as on the robot. Compare per-helix values with one
    // helix alone.
    let one = coefficients(&model, std::slice::from_ref(&single)).unwrap();
    let system = HydroSystem::new(&model, &pair, MU, faer::Par::Seq).unwrap();
    let axes = [Vec3::new(half, 0.0, 0.0), Vec3::new(-half, 0.0, 0.0)];
    let translate: Vec<Vec<Vec3>> = pair.iter().map(|f| vec![Vec3::z(); f.node_count()]).collect();
    let spin: Vec<Vec<Vec3>> = pair
        .iter()
        .zip(&axes)
        .map(|(f, c)| f.nodes.iter().map(|x| Vec3::z().cross(&(x - c))).collect())
        .collect();
    let densities = system
        .force_densities_multi(&[translate, spin])
        .expect("the Table I pair solves (dense LU)");
    let mut per_helix = [[0.0; 3]; 2];
    for i in 0..2 {
        let (ft, _) = system.filament_totals(i, &densities[0][i], &axes[i], &Vec3::zeros());
        let (fs, ts) = system.filament_totals(i, &densities[1][i], &axes[i], &Vec3::z());
        per_helix[i] = [ft.z, -fs.z, ts.z];
    }
    let names = ["A", "B", "D"];
    let single_values = [one.a, one.b, one.d];
    println!("### (a) Co-moving pair: translating together along z, each spinning about its own axis\n");
    println!(
        "| coefficient | one helix alone | pair total | 2 × alone | pair / (2 × alone) - 1 \
         | helix at +d/2 | helix at -d/2 |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for j in 0..3 {
        let total = per_helix[0][j] + per_helix[1][j];
        println!(
            "| {} | {:.5e} | {:.5e} | {:.5e} | {:+.4} | {:.5e} | {:.5e} |",
            names[j],
            single_values[j],
            total,
            2.0 * single_values[j],
            rel(total, 2.0 * single_values[j]),
            per_helix[0][j],
            per_helix[1][j]
        );
    }
    println!(
        "\n(D per helix is the torque about its own axis. The two helices need not carry \
         equal loads: with equal phases the pair has no symmetry exchanging them, since a half \
         turn about the central axis also shifts the phase by π and a mirror flips the \
         handedness.)\n"
    );

    // (b) The pair as one rigid body rotating about the central z axis, against the two
    // helices computed separately (no interaction) about the same point.
    let rigid = coefficients(&model, &pair).unwrap();
    let k_apart = full_matrix(&model, std::slice::from_ref(&right)).unwrap()
        + full_matrix(&model, std::slice::from_ref(&left)).unwrap();
    let apart = [k_apart[(2, 2)], -k_apart[(2, 5)], k_apart[(5, 5)]];
    let together = [rigid.a, rigid.b, rigid.d];
    println!("### (b) Rigid pair rotating about the central z axis (reference point (0, 0, l/2))\n");
    println!(
        "| coefficient | rigid pair | two helices computed apart (same placement) \
         | interaction: pair / apart - 1 | 2 × one helix about its own axis |"
    );
    println!("|---|---:|---:|---:|---:|");
    for j in 0..3 {
        println!(
            "| {} | {:.5e} | {:.5e} | {:+.4} | {:.5e} |",
            names[j],
            together[j],
            apart[j],
            rel(together[j], apart[j]),
            2.0 * single_values[j]
        );
    }
    println!(
        "\nRotation about the central axis also carries each helix sideways at Ω d/2, so the \
         rigid pair's D contains the orbital (parallel-axis) drag and is not comparable with \
         twice the single helix's D; the fair no-interaction reference is the sum of the two \
         helices computed apart. Pair cond_1 est. {}; asymmetry {:.2e}.\n",
        fmt_cond(rigid.cond),
        rigid.asymmetry
    );
}

fn main() {
    let helix = Helix::paper_table1();
    println!("# Propulsion coefficients of the Table I flagellum\n");
    println!(
        "Right-handed helix R = {:.2} mm, λ = {:.1} mm, l = {:.1} mm ({} turns), r0 = {:.2} mm, \
         no shaft; contour length per turn Λ = {:.3} mm, total {:.3} mm; pitch angle {:.2}°; \
         μ = {MU} Pa s. A = K[2][2], B = -K[2][5], D = K[5][5] about (0, 0, l/2). \
         Rotlet correction: off unless stated.\n",
        helix.helix_radius * 1e3,
        helix.pitch * 1e3,
        helix.axial_length * 1e3,
        helix.turns(),
        helix.filament_radius * 1e3,
        helix.contour_length_per_turn() * 1e3,
        helix.helical_contour_length() * 1e3,
        helix.pitch_angle().to_degrees()
    );
    println!("## Convergence in the segment length\n");
    convergence("eps = 1.031 r0 (paper)", 1.031);
    convergence("eps = sqrt(e) r0 (slender-body)", sqrt_e());
    model_comparison();
    interaction();
}
