//! Shared helpers of the integration tests: an independent adaptive quadrature, the exact
//! resistance of a prolate spheroid and (in [`control`]) the steering example's settings.
#![allow(dead_code)]

pub mod control;
pub mod elastic;
pub mod hydro;

/// A scratch directory `flagella-TAG-PID` under the system's temporary directory, removed if
/// an earlier run left it (not created: the code under test creates it).
pub fn fresh_temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("flagella-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Gauss-Kronrod G7-K15 nodes (positive half) and weights on [-1, 1].
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_728_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

fn gk15<F: Fn(f64) -> [f64; 18]>(f: &F, a: f64, b: f64) -> ([f64; 18], f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut kronrod = [0.0; 18];
    let mut gauss = [0.0; 18];
    for i in 0..8 {
        let pts: Vec<f64> = if i == 7 {
            vec![c]
        } else {
            vec![c - h * XGK[i], c + h * XGK[i]]
        };
        for x in pts {
            let v = f(x);
            for j in 0..18 {
                kronrod[j] += WGK[i] * v[j];
                if i % 2 == 1 {
                    gauss[j] += WG[i / 2] * v[j];
                }
            }
        }
    }
    let mut err: f64 = 0.0;
    for j in 0..18 {
        kronrod[j] *= h;
        gauss[j] *= h;
        err = err.max((kronrod[j] - gauss[j]).abs());
    }
    (kronrod, err)
}

/// Adaptive G7-K15 quadrature of a vector-valued integrand over [a, b], bisecting until the
/// Kronrod-Gauss difference on every piece is below `tol * scale * (b - a)`, `scale` being
/// the size of the whole integral (an absolute tolerance fixed by the caller's estimate).
pub fn adaptive_integral<F: Fn(f64) -> [f64; 18]>(
    f: &F,
    a: f64,
    b: f64,
    tol: f64,
    depth: usize,
) -> [f64; 18] {
    let (whole, _) = gk15(f, a, b);
    let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs())) / (b - a);
    adaptive_piece(f, a, b, tol * scale.max(f64::MIN_POSITIVE), depth)
}

fn adaptive_piece<F: Fn(f64) -> [f64; 18]>(
    f: &F,
    a: f64,
    b: f64,
    abs_density_tol: f64,
    depth: usize,
) -> [f64; 18] {
    let (val, err) = gk15(f, a, b);
    if err <= abs_density_tol * (b - a) || depth == 0 {
        return val;
    }
    let m = 0.5 * (a + b);
    let left = adaptive_piece(f, a, m, abs_density_tol, depth - 1);
    let right = adaptive_piece(f, m, b, abs_density_tol, depth - 1);
    let mut out = [0.0; 18];
    for j in 0..18 {
        out[j] = left[j] + right[j];
    }
    out
}

/// Exact hydrodynamic resistance of a prolate spheroid (Chwang & Wu 1975), semi-axes
/// `a > b`, viscosity `mu`: (axial force per speed, transverse force per speed, transverse
/// torque per angular speed, axial torque per angular speed).
pub fn chwang_wu(a: f64, b: f64, mu: f64) -> (f64, f64, f64, f64) {
    use std::f64::consts::PI;
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let le = ((1.0 + e) / (1.0 - e)).ln();
    let axial = 16.0 * PI * mu * a * e.powi(3) / ((1.0 + e * e) * le - 2.0 * e);
    let transverse = 32.0 * PI * mu * a * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * le);
    let rot_transverse =
        32.0 / 3.0 * PI * mu * a.powi(3) * e.powi(3) * (2.0 - e * e) / ((1.0 + e * e) * le - 2.0 * e);
    let rot_axial = 32.0 / 3.0 * PI * mu * a * b * b * e.powi(3) / (2.0 * e - (1.0 - e * e) * le);
    (axial, transverse, rot_transverse, rot_axial)
}
