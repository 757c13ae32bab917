//! The paper's fitted head drag factors against those the full model predicts
//! (`head_wall_drag`): the head's share of the robot's resistance in free fluid, over the
//! paper's bare-cylinder formulas `6 pi mu r_h` and `8 pi mu h^3`.

use super::{check, quote, relative, Check, Verdict, CLOSE, ROUGH};
use crate::studies::figures::head_wall::{HeadWallDrag, Surroundings, NAME};

/// The paper's fitted factor `symbol = fitted` against the predicted head's share in the
/// robot (`in_robot`), with the head alone (`alone`) and the range near a wall (`near`) in the
/// words: agrees within [`CLOSE`], partly within [`ROUGH`].
pub fn fitted_factor_check(symbol: &str, fitted: f64, in_robot: f64, alone: f64, near: [f64; 2]) -> Check {
    let rel = relative(in_robot, fitted);
    check(
        NAME,
        format!(
            "{} ({symbol} = {fitted}, fitted to the whole robot)",
            quote("The value of C_t and C_r are determined by drop and rotation test")
        ),
        format!(
            "the head's predicted {symbol} = {in_robot:.3} in the robot ({alone:.3} alone, {:.3} to {:.3} near a \
             tank wall)",
            near[0], near[1]
        ),
        Verdict::grade(rel < CLOSE, rel < ROUGH),
        format!(
            "agrees within {:.0} % of the fitted value, partly within {:.0} %; the fit is of the whole robot, so \
             it also absorbs the flagella's drag and the tank's walls",
            100.0 * CLOSE,
            100.0 * ROUGH
        ),
    )
    .compare(
        format!("head {symbol} (predicted, in the robot)"),
        format!("{in_robot:.3}"),
        format!("{fitted}"),
        Some(rel),
    )
}

/// The checks of the figure: `C_t` (axial) and `C_r` (tumbling).
pub fn head_checks(f: &HeadWallDrag) -> Vec<Check> {
    let Some(free) = f.free() else {
        return Vec::new();
    };
    let walls: Vec<_> = f
        .factors
        .iter()
        .filter(|r| r.surroundings != Surroundings::Free.name())
        .collect();
    let range = |pick: &dyn Fn(&&crate::studies::figures::head_wall::FactorRow) -> f64| {
        let v: Vec<f64> = walls.iter().map(pick).collect();
        [
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]
    };
    vec![
        fitted_factor_check(
            "C_t",
            f.fitted.0,
            free.head_c_t_axial,
            f.head_alone[0],
            range(&|r| r.head_c_t_axial),
        ),
        fitted_factor_check(
            "C_r",
            f.fitted.1,
            free.head_c_r_tumble,
            f.head_alone[2],
            range(&|r| r.head_c_r_tumble),
        ),
    ]
}
