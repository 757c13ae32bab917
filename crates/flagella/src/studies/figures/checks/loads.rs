//! Checks of the paper's claims about loads: the modes and resultants of Fig. 4, the maps of
//! Fig. 5a, b, the spacing curves and insets of Fig. 5c, d, the force series of Fig. RSS a.2.

use super::{
    check, quote, relative, Check, Verdict, CANCEL, CLOSE, NONLINEAR_FACTOR, NONLINEAR_MIN, OBLIQUE_DEG,
    ROUGH,
};
use super::{OSCILLATION, OWN_SHARE, TREND_AGREES, TREND_DISAGREES};
use crate::studies::figures::fig4::{Fig4Modes, PAPER_MOTIONS};
use crate::studies::figures::fig5_maps::{Fig5Maps, MapKind, MapSummary};
use crate::studies::figures::fig5_spacing::Fig5Spacing;
use crate::studies::figures::fig_rss::FigRssForces;
use crate::studies::figures::{at, last};

// ---------------------------------------------------------------------------------------
// Fig. 4
// ---------------------------------------------------------------------------------------

/// The four modes: how many of them move as the paper says, of `motions` (ours, by mode).
pub fn modes_check(motions: &[String], paper: &[String]) -> Check {
    let matching = motions.iter().zip(paper).filter(|(a, b)| a == b).count();
    let all = matching == paper.len() && motions.len() == paper.len();
    check(
        "fig4_modes",
        quote(
            "(a.1) Left turn when omega_1>0, omega_2<0, (a.2) Right turn when omega_1<0, omega_2>0, (a.3) \
         upward translation when omega_1<0, omega_2<0, (a.4) downward translation when omega_1>0, omega_2>0",
        ),
        format!("modes 1-{}: {}", motions.len(), motions.join(", ")),
        Verdict::grade(all, matching > 0),
        format!(
            "{matching} of {} modes classified as the paper's (overdamped free motion of the whole \
             robot; a left turn is +y_B rotation, up is +z_B)",
            paper.len()
        ),
    )
    .compare(
        "motion of the four spin-sign modes",
        format!("{matching} of {} as the paper's", paper.len()),
        "left turn, right turn, up, down",
        None,
    )
}

/// The resultants at the initial phases: `senses` says whether each flagellum's resultant
/// points down (`F_z < 0`) for a counter-clockwise (`omega > 0`) and up for a clockwise
/// rotation; in the co-rotating modes, `oblique_deg` the smallest angle of a resultant from
/// `z_B` and `apart_deg` the smallest angle between the two resultants of the pair (both in
/// space), `planar_deg` the largest angle from `z_B` in the panels' `x_B z_B` plane.
pub fn resultants_check(senses: &[bool], oblique_deg: f64, apart_deg: f64, planar_deg: f64) -> Check {
    let sense = !senses.is_empty() && senses.iter().all(|s| *s);
    let oblique = oblique_deg >= OBLIQUE_DEG && apart_deg >= OBLIQUE_DEG;
    check(
        "fig4_modes",
        quote("a counterclockwise rotation yield a resultant force pointing obliquely downward, while the \
         clockwise rotation yield an upward force"),
        format!(
            "{} of {} resultants point down for omega > 0 and up for omega < 0; in the co-rotating modes at \
             least {oblique_deg:.0} deg from z_B, the pair's two {apart_deg:.0} deg apart",
            senses.iter().filter(|s| **s).count(),
            senses.len()
        ),
        Verdict::grade(sense && oblique, sense),
        format!(
            "at the initial phases; oblique and not parallel means at least {OBLIQUE_DEG} deg. The obliquity \
             is along y_B, out of the panels' x_B z_B plane, where the resultants stay within {planar_deg:.1} \
             deg of z_B"
        ),
    )
    .compare(
        "resultant of each flagellum",
        format!(
            "{} of {} down for omega > 0, up for omega < 0; >= {oblique_deg:.0} deg oblique",
            senses.iter().filter(|s| **s).count(),
            senses.len()
        ),
        "down for omega > 0, up for omega < 0, oblique",
        None,
    )
}

/// The checks of Fig. 4.
pub fn fig4_checks(f: &Fig4Modes) -> Vec<Check> {
    let motions: Vec<String> = f.modes.iter().map(|m| format!("{:?}", m.motion)).collect();
    let paper: Vec<String> = PAPER_MOTIONS.iter().map(|m| format!("{m:?}")).collect();
    let senses: Vec<bool> = f
        .modes
        .iter()
        .zip(&f.resultant)
        .flat_map(|(m, r)| m.omega.iter().zip(r).filter(|(w, _)| **w != 0.0))
        .map(|(w, v)| w.signum() * v[2] < 0.0)
        .collect();
    let co = f.co_rotating();
    let angles: Vec<(f64, f64)> = co
        .iter()
        .flat_map(|&i| [0, 1].map(|j| f.obliquity_deg(i, j)))
        .collect();
    // In space (the smallest) and in the panels' x_B z_B plane (the largest).
    let oblique = angles.iter().map(|a| a.0).fold(f64::INFINITY, f64::min);
    let planar = angles.iter().map(|a| a.1).fold(0.0, f64::max);
    let apart = co
        .iter()
        .map(|&i| f.resultant_angle_deg(i))
        .fold(f64::INFINITY, f64::min);
    vec![
        modes_check(&motions, &paper),
        resultants_check(&senses, oblique, apart, planar),
    ]
}

// ---------------------------------------------------------------------------------------
// Fig. 5a, b
// ---------------------------------------------------------------------------------------

/// Where the largest value of a map lies: `(ix, iy)` with `(0, 0)` the left-bottom corner.
pub fn map_maximum_check(kind: MapKind, s: &MapSummary) -> Check {
    let (ix, iy) = s.max_at;
    let verdict = Verdict::grade(ix == 0 && iy == 0, ix == 0);
    check(
        kind.name(),
        quote(
            "The highest value locate at the left-bottom region, indicating the maximum torque and thrust. \
         However, the region represents an elongated flagellum concerning the radius, i.e., L = 1600 R",
        ),
        format!(
            "largest |{}| = {:.3e} at lambda/l = {:.3}, R/lambda = {:.3} (l/R = {:.0})",
            kind.symbol(),
            s.max_abs,
            s.max_at_lambda_over_l,
            s.max_at_r_over_lambda,
            1.0 / (s.max_at_lambda_over_l * s.max_at_r_over_lambda)
        ),
        verdict,
        match verdict {
            Verdict::Agrees => "in the left-bottom corner of the map (l = 1600 R)".to_string(),
            Verdict::Partly => format!(
                "on the left edge (smallest lambda/l) but not at the bottom: at the optimum R/lambda = {:.3} \
                 (helix angle {:.0} deg), not at l = 1600 R",
                s.optimum_r_over_lambda_left_edge,
                (2.0 * std::f64::consts::PI * s.optimum_r_over_lambda_left_edge)
                    .atan()
                    .to_degrees()
            ),
            Verdict::Disagrees => "not on the left edge of the map".to_string(),
        },
    )
    .compare(
        format!("where |{}| is largest", kind.symbol()),
        format!(
            "lambda/l = {:.3}, R/lambda = {:.3} (l = {:.0} R)",
            s.max_at_lambda_over_l,
            s.max_at_r_over_lambda,
            1.0 / (s.max_at_lambda_over_l * s.max_at_r_over_lambda)
        ),
        "left-bottom corner (l = 1600 R)",
        None,
    )
}

/// A map's trend along one axis: `fraction` of adjacent pairs where `|value|` increases.
pub fn map_trend_check(kind: MapKind, axis: &str, fraction: f64) -> Check {
    let verdict = if fraction >= TREND_AGREES {
        Verdict::Agrees
    } else if fraction <= TREND_DISAGREES {
        Verdict::Disagrees
    } else {
        Verdict::Partly
    };
    check(
        kind.name(),
        quote("We find that the two quantities increases as the normalized pitch and radius increase"),
        format!(
            "|{}| increases with {axis} in {:.0} % of adjacent grid pairs",
            kind.symbol(),
            100.0 * fraction
        ),
        verdict,
        format!(
            "agrees from {:.0} %, disagrees (the opposite trend) up to {:.0} %{}",
            100.0 * TREND_AGREES,
            100.0 * TREND_DISAGREES,
            if axis == "lambda/l" && verdict != Verdict::Agrees {
                "; more turns per unit R L carry more load, so the claim holds read as l/lambda"
            } else if verdict == Verdict::Partly {
                "; an interior optimum (the best helix angle of a propeller)"
            } else {
                ""
            }
        ),
    )
    .compare(
        format!("|{}| increasing with {axis}", kind.symbol()),
        format!("in {:.0} % of adjacent pairs", 100.0 * fraction),
        "increases",
        None,
    )
}

/// The checks of one map.
pub fn map_checks(maps: &Fig5Maps, kind: MapKind) -> Vec<Check> {
    let s = maps.summary(kind);
    vec![
        map_maximum_check(kind, &s),
        map_trend_check(kind, "lambda/l", s.increasing_fraction_lambda_over_l),
        map_trend_check(kind, "R/lambda", s.increasing_fraction_r_over_lambda),
    ]
}

// ---------------------------------------------------------------------------------------
// Fig. 5c, d
// ---------------------------------------------------------------------------------------

/// A curve's monotonic increase with `d/R`: `increasing` strictly, `rising` from first to last.
pub fn spacing_increase_check(figure: &str, what: &str, values: &[f64], increasing: bool) -> Check {
    let rising = last(values) > at(values, 0);
    let decreasing = crate::studies::figures::decreasing(values);
    check(
        figure,
        quote("As d/R increases, T_bar and F_bar monotonically increase"),
        format!(
            "{what}: {:.4} at the smallest d/R, {:.4} at the largest; {}",
            at(values, 0),
            last(values),
            if increasing {
                "increases monotonically"
            } else if decreasing {
                "decreases monotonically"
            } else {
                "not monotonic"
            }
        ),
        Verdict::grade(increasing, rising),
        if increasing {
            "strictly increasing over the whole range".to_string()
        } else if decreasing {
            "strictly decreasing: the interaction that raises a counter-rotating flagellum's force fades \
             with distance"
                .to_string()
        } else {
            "not strictly increasing".to_string()
        },
    )
    .compare(
        format!("{what} against d/R"),
        format!(
            "{:.4} -> {:.4}, {}",
            at(values, 0),
            last(values),
            if increasing {
                "monotonic increase"
            } else if decreasing {
                "monotonic decrease"
            } else {
                "not monotonic"
            }
        ),
        "monotonic increase",
        None,
    )
}

/// The non-linearity at small `d/R`: the far-field line's largest residual near and far.
pub fn nonlinearity_check(near: f64, far: f64) -> Check {
    check(
        "fig5c_torque_vs_spacing",
        format!(
            "{} (caption: {})",
            quote("non-linearity of the curve due to hydrodynamics occurs when two flagellum is in proximity"),
            quote("when two flagella are in proximity, i.e., d/R < 5")
        ),
        format!(
            "a straight line fitted to |T_bar| on d/R >= 5 leaves residuals below {:.1} % there, up to {:.1} % \
             for d/R < 5",
            100.0 * far,
            100.0 * near
        ),
        Verdict::grade(near >= NONLINEAR_FACTOR * far && near >= NONLINEAR_MIN, near > far),
        format!(
            "non-linear when the near residual exceeds {NONLINEAR_FACTOR} times the far one and {:.0} %",
            100.0 * NONLINEAR_MIN
        ),
    )
    .compare(
        "non-linearity of |T_bar| for d/R < 5",
        format!(
            "line residual {:.1} % near, {:.1} % far",
            100.0 * near,
            100.0 * far
        ),
        "non-linear for d/R < 5",
        None,
    )
}

/// The insets: counter-rotation raises, co-rotation lowers the force, fading with distance.
pub fn inset_check(on_their_sides: bool, fading: bool, counter_22: f64, co_22: f64) -> Check {
    check(
        "fig5cd_inset_force_ratio",
        quote(
            "Hydrodynamics escalates the force magnitude when they rotate in the opposite direction but \
         decreases the magnitude when they rotate in the same direction",
        ),
        format!("thrust over the isolated flagellum's at d = 22 mm: counter {counter_22:.3}, co {co_22:.3}"),
        Verdict::grade(on_their_sides && fading, on_their_sides),
        format!(
            "counter-rotating ratios {} 1 and co-rotating ratios {} 1 at every d/R; |ratio - 1| {} with d/R",
            if on_their_sides {
                "all above"
            } else {
                "not all above"
            },
            if on_their_sides {
                "all below"
            } else {
                "not all below"
            },
            if fading {
                "decreases monotonically (both tend to 1)"
            } else {
                "does not decrease monotonically"
            }
        ),
    )
    .compare(
        "thrust / isolated flagellum's at d = 22 mm",
        format!("counter {counter_22:.3}, co {co_22:.3}"),
        "counter > 1, co < 1",
        None,
    )
}

/// "The maximum ... at an infinite distance": whether the torque and the counter-rotating
/// thrust peak at the largest `d/R`.
pub fn infinite_distance_check(torque_peaks_far: bool, thrust_peaks_far: bool) -> Check {
    check(
        "fig5d_thrust_vs_spacing",
        quote("the maximum propulsive force and turnover torque occur when two flagella are spaced an infinite \
         distance"),
        format!(
            "|T_bar| {} at the largest d/R; the counter-rotating |F_bar| {} there",
            if torque_peaks_far {
                "peaks"
            } else {
                "does not peak"
            },
            if thrust_peaks_far {
                "peaks"
            } else {
                "does not peak (it peaks at contact)"
            }
        ),
        Verdict::grade(
            torque_peaks_far && thrust_peaks_far,
            torque_peaks_far || thrust_peaks_far,
        ),
        "the torque's growth is mostly the lever arm d/2; the thrust of a counter-rotating flagellum falls \
         towards the isolated value as the interaction fades"
            .to_string(),
    )
    .compare(
        "d/R of the largest |T_bar| and |F_bar|",
        format!(
            "torque: {}; thrust: {}",
            if torque_peaks_far { "the largest d" } else { "not the largest d" },
            if thrust_peaks_far { "the largest d" } else { "contact" }
        ),
        "infinite distance",
        None,
    )
}

/// The paper's torque `((f1 - f2) x d/2)_y` against the exact one (`ratio` approximate over
/// exact at the robot's spacing, `ratio_far` at the largest spacing when known).
pub fn approximate_torque_check(figure: &str, ratio: f64, ratio_far: Option<f64>) -> Check {
    check(
        figure,
        "the paper's turnover torque: (f_1 - f_2) x d/2 from the two flagella's forces".to_string(),
        format!(
            "(f1 - f2) x d/2 over the exact torque: {ratio:.3} at d = 22 mm{}",
            ratio_far.map_or(String::new(), |r| format!(", {r:.3} at the largest d"))
        ),
        Verdict::grade(
            relative(ratio, 1.0) <= CLOSE,
            ratio_far.is_some_and(|r| relative(r, 1.0) <= CLOSE),
        ),
        format!(
            "agrees within {:.0} % at the robot's spacing, partly if only far apart: the forces act along \
             the helices, not at the attachment points, and the lateral forces contribute",
            100.0 * CLOSE
        ),
    )
    .compare(
        "(f1 - f2) x d/2 over the exact torque at d = 22 mm",
        format!("{ratio:.3}"),
        "1 (the paper's torque)",
        Some(relative(ratio, 1.0)),
    )
}

/// "The magnitude almost remains the same when d/R increases from 2 to 3.5": the relative
/// changes of the exact `|T_bar|` and of the paper's `(f1 - f2) x d/2` from the smallest
/// `d/R` (`d0`, contact) to 3.5.
pub fn torque_flat_check(d0: f64, exact: f64, approx: f64) -> Check {
    let flat = |c: f64| c.abs() <= ROUGH;
    check(
        "fig5c_torque_vs_spacing",
        quote(
            "Given torque is a product of force and arm, the magnitude almost remains the same when the \
         normalized spacing distance d/R increases from 2 to 3.5",
        ),
        format!(
            "from d/R = {d0:.2} (contact) to 3.5 the exact |T_bar| changes by {:+.1} %, the paper's (f1 - f2) x \
             d/2 by {:+.1} %",
            100.0 * exact,
            100.0 * approx
        ),
        Verdict::grade(flat(exact), flat(approx)),
        format!(
            "almost the same = within {:.0} %; {}",
            100.0 * ROUGH,
            match (flat(exact), flat(approx)) {
                (true, _) => "the exact torque stays within it",
                (false, true) => {
                    "it holds for the paper's approximate formula, whose smaller force offsets the longer arm, \
                     not for the exact torque, which the lateral forces and the forces' positions along the \
                     helices raise with the spacing"
                }
                (false, false) => "neither the exact nor the approximate torque stays within it",
            }
        ),
    )
    .compare(
        "change of |T_bar| from contact to d/R = 3.5",
        format!("{:+.0} % exact, {:+.0} % (f1 - f2) x d/2", 100.0 * exact, 100.0 * approx),
        "almost the same",
        None,
    )
}

/// The checks of Fig. 5c, d.
pub fn spacing_checks(f: &Fig5Spacing) -> Vec<Check> {
    let s = f.summary();
    let t: Vec<f64> = f.torque_bar.iter().map(|v| v.abs()).collect();
    let counter: Vec<f64> = f.counter_thrust_bar.iter().map(|v| v.abs()).collect();
    let peaks_last = |v: &[f64]| !v.is_empty() && v.iter().all(|x| *x <= last(v));
    let ratio = |i: usize| at(&f.torque_approx_bar, i) / at(&f.torque_bar, i);
    vec![
        spacing_increase_check(
            "fig5c_torque_vs_spacing",
            "|T_bar|",
            &t,
            s.torque_bar_monotonic_increase,
        ),
        nonlinearity_check(s.linear_fit_residual_near_max, s.linear_fit_residual_far_max),
        spacing_increase_check(
            "fig5d_thrust_vs_spacing",
            "|F_bar| of a counter-rotating flagellum",
            &counter,
            s.counter_thrust_monotonic_increase,
        ),
        inset_check(
            s.ratios_on_their_sides,
            s.ratios_fade_monotonically,
            s.thrust_ratio_counter_d22mm,
            s.thrust_ratio_co_d22mm,
        ),
        infinite_distance_check(peaks_last(&t), peaks_last(&counter)),
        approximate_torque_check(
            "fig5c_torque_vs_spacing",
            ratio(s.robot_index),
            Some(ratio(f.d_over_r.len().saturating_sub(1))),
        ),
        {
            let (exact, approx) = f.torque_change_to(3.5);
            torque_flat_check(at(&f.d_over_r, 0), exact, approx)
        },
    ]
}

// ---------------------------------------------------------------------------------------
// Fig. RSS a.2
// ---------------------------------------------------------------------------------------

/// The opposite `z` forces: the two means.
pub fn opposite_thrust_check(f1z: f64, f2z: f64) -> Check {
    let cancel = (f1z + f2z).abs() / f1z.abs();
    check(
        "fig_rss_a2_forces",
        quote("The opposite sign of forces along the z-axis can cancel the propulsive effect but instead generate \
         a turn-over torque"),
        format!("mean F_bar_z: flagellum 1 {f1z:.4}, flagellum 2 {f2z:.4}"),
        Verdict::grade(f1z * f2z < 0.0 && cancel <= CANCEL, f1z * f2z < 0.0),
        format!(
            "opposite signs, cancelling to {:.1e} of one of them (agrees within {CANCEL:.0e}); the couple is the \
             turnover torque",
            cancel
        ),
    )
    .compare(
        "mean F_bar_z of flagella 1, 2",
        format!("{f1z:.4}, {f2z:.4}"),
        "opposite, cancelling",
        Some(cancel),
    )
}

/// The wave pattern: the lateral amplitude over the mean thrust, and the isolated helix's
/// rotating lateral force over that amplitude.
pub fn wave_check(amplitude_over_thrust: f64, own_share: f64) -> Check {
    let waves = amplitude_over_thrust >= OSCILLATION;
    check(
        "fig_rss_a2_forces",
        quote("The sinusoidal wave pattern arises due to the long-ranged hydrodynamics interactions"),
        format!(
            "lateral amplitude {:.0} % of the mean thrust; an isolated helix's rotating lateral force makes \
             {:.0} % of it",
            100.0 * amplitude_over_thrust,
            100.0 * own_share
        ),
        Verdict::grade(waves && own_share < OWN_SHARE, waves),
        format!(
            "the lateral components oscillate sinusoidally with the spin{}",
            if own_share >= OWN_SHARE {
                ", mostly because each helix's own lateral force rotates with its phase; the interaction \
                 modulates it"
            } else {
                ", more than an isolated helix's rotating lateral force accounts for"
            }
        ),
    )
    .compare(
        "lateral oscillation / mean thrust",
        format!(
            "{:.0} % ({:.0} % from the isolated helix)",
            100.0 * amplitude_over_thrust,
            100.0 * own_share
        ),
        "sinusoidal, from the interaction",
        None,
    )
}

/// The checks of Fig. RSS a.2.
pub fn rss_checks(f: &FigRssForces) -> Vec<Check> {
    let s = f.summary();
    let amplitude = s.stats[0][0].1.max(s.stats[0][1].1);
    vec![
        opposite_thrust_check(s.f1_bar_z_mean, s.f2_bar_z_mean),
        wave_check(
            amplitude / s.f1_bar_z_mean.abs(),
            f.isolated_lateral_bar / amplitude,
        ),
    ]
}
