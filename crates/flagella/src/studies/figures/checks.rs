//! The paper's claims checked against our numbers: every [`Check`] holds the paper's words,
//! ours (formatted numbers), a [`Verdict`] computed from the numbers with the thresholds
//! below, and why.
//!
//! Each claim is a pure function of a few numbers (so that crossing a threshold flips the
//! verdict, tested below); the `*_checks` functions take a figure group's data and extract
//! those numbers. The claims about loads (Fig. 4, 5, RSS a.2) are in `checks/loads.rs`, those
//! about the pitch and its control (Fig. 6, 7) in `checks/pitch.rs`. The thresholds are
//! stated once, here:
//!
//! * trends on a map: a fraction of adjacent pairs increasing of at least
//!   [`TREND_AGREES`] agrees, at most [`TREND_DISAGREES`] disagrees (the opposite trend);
//! * relative agreement of a number with the paper's: [`CLOSE`] agrees, [`ROUGH`] partly;
//! * a non-linearity below `d/R = 5`: the straight line fitted on `d/R >= 5` misses by at
//!   least [`NONLINEAR_FACTOR`] times its largest residual there, and by at least
//!   [`NONLINEAR_MIN`];
//! * "proportional": the ratio to `omega` constant within [`PROPORTIONAL`] (partly within
//!   [`ROUGH`]); "linear" loads: within [`LINEAR`];
//! * a plateau: every simulated plateau within [`PLATEAU`] of the analytic steady state, no
//!   overshoot beyond it;
//! * opposite forces cancel within [`CANCEL`] of one of them; an oscillation is
//!   "sinusoidal pattern" when its amplitude is at least [`OSCILLATION`] of the mean thrust,
//!   and "due to the interaction" unless the isolated helix's rotating lateral force is at
//!   least [`OWN_SHARE`] of it;
//! * a direction is "oblique" beyond [`OBLIQUE_DEG`] from the axis, two resultants are not
//!   parallel beyond [`OBLIQUE_DEG`] apart;
//! * the controlled pitch reaches its reference within [`REFERENCE_DEG`].

use serde::Serialize;

mod head;
mod loads;
mod pitch;

pub use head::{fitted_factor_check, head_checks};

pub use loads::{
    approximate_torque_check, fig4_checks, infinite_distance_check, inset_check, map_checks,
    map_maximum_check, map_trend_check, modes_check, nonlinearity_check, opposite_thrust_check,
    resultants_check, rss_checks, spacing_checks, spacing_increase_check, torque_flat_check, wave_check,
};
pub use pitch::{
    fig6_checks, fig7_checks, length_trend_check, linear_torque_check, motor_range_check, plateau_check,
    proportional_check, reference_check, rpm_check, slope_check,
};

/// A trend holding on at least this fraction of adjacent pairs agrees.
pub const TREND_AGREES: f64 = 0.9;
/// A trend holding on at most this fraction (the opposite trend) disagrees.
pub const TREND_DISAGREES: f64 = 0.1;
/// Relative difference for "agrees" with a number of the paper.
pub const CLOSE: f64 = 0.05;
/// Relative difference for "partly".
pub const ROUGH: f64 = 0.2;
/// Near residual over far residual of the far-field straight line for a non-linearity.
pub const NONLINEAR_FACTOR: f64 = 3.0;
/// Smallest near residual (relative) for a non-linearity.
pub const NONLINEAR_MIN: f64 = 0.02;
/// Largest relative spread of `beta / omega` for "proportional".
pub const PROPORTIONAL: f64 = 0.01;
/// Largest relative spread of a load over `omega` for "linear".
pub const LINEAR: f64 = 1e-6;
/// Largest relative gap between a simulated plateau and the analytic steady state.
pub const PLATEAU: f64 = 0.02;
/// Largest `|F1z + F2z| / |F1z|` for "opposite forces cancel".
pub const CANCEL: f64 = 0.01;
/// Smallest lateral oscillation amplitude over the mean thrust for a "wave pattern".
pub const OSCILLATION: f64 = 0.1;
/// The isolated helix's share of the lateral oscillation above which it, not the
/// interaction, makes the pattern.
pub const OWN_SHARE: f64 = 0.5;
/// Smallest angle (deg) for "oblique" and for "not parallel".
pub const OBLIQUE_DEG: f64 = 5.0;
/// Largest distance (deg) of the controlled pitch's end from its reference.
pub const REFERENCE_DEG: f64 = 0.5;

/// How our numbers compare with a claim of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Our numbers agree with the claim.
    Agrees,
    /// Part of the claim holds.
    Partly,
    /// Our numbers contradict the claim.
    Disagrees,
}

impl Verdict {
    /// The label of the report (`agrees`, `partly`, `disagrees`).
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Partly => "partly",
            Verdict::Disagrees => "disagrees",
        }
    }

    /// `Agrees` if `good`, else `Partly` if `fair`, else `Disagrees`.
    pub fn grade(good: bool, fair: bool) -> Self {
        if good {
            Verdict::Agrees
        } else if fair {
            Verdict::Partly
        } else {
            Verdict::Disagrees
        }
    }
}

/// One claim of the paper checked against our numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The figure (`fig5b_torque_map`, ...).
    pub figure: String,
    /// The paper's words (in quotation marks), or the claim in our words when the paper states
    /// it without a sentence to quote.
    pub claim: String,
    /// Our numbers, formatted.
    pub ours: String,
    /// The verdict, computed from our numbers.
    pub verdict: Verdict,
    /// Why (the threshold and what the numbers mean).
    pub why: String,
    /// The quantity compared, in a few words (the summary table of the report).
    pub quantity: String,
    /// Our value of it, short.
    pub ours_value: String,
    /// The paper's value of it, short (a number, or its words when it gives none).
    pub paper_value: String,
    /// `|ours / paper - 1|`, when both are numbers.
    pub difference: Option<f64>,
}

impl Check {
    /// The same check with its summary-table entry: the `quantity`, our value, the paper's
    /// and their relative difference.
    pub(crate) fn compare(
        mut self,
        quantity: impl Into<String>,
        ours: impl Into<String>,
        paper: impl Into<String>,
        difference: Option<f64>,
    ) -> Self {
        self.quantity = quantity.into();
        self.ours_value = ours.into();
        self.paper_value = paper.into();
        self.difference = difference;
        self
    }
}

/// The paper's words in quotation marks (a claim that is not a quotation is given in words of
/// ours, without them).
pub(crate) fn quote(words: &str) -> String {
    format!("\"{words}\"")
}

pub(crate) fn check(figure: &str, claim: String, ours: String, verdict: Verdict, why: String) -> Check {
    Check {
        figure: figure.to_string(),
        claim,
        ours,
        verdict,
        why,
        quantity: String::new(),
        ours_value: String::new(),
        paper_value: String::new(),
        difference: None,
    }
}

/// Relative difference `|a / b - 1|`.
pub(crate) fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::figures::fig5_maps::{MapKind, MapSummary};

    fn verdicts(checks: &[Check]) -> Vec<Verdict> {
        checks.iter().map(|c| c.verdict).collect()
    }

    #[test]
    fn labels_are_consistent() {
        assert_eq!(
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees].map(Verdict::label),
            ["agrees", "partly", "disagrees"]
        );
        assert_eq!(serde_json::to_string(&Verdict::Partly).unwrap(), "\"partly\"");
    }

    #[test]
    fn modes_flip_with_the_classification() {
        let paper: Vec<String> = ["LeftTurn", "RightTurn", "Up", "Down"].map(String::from).to_vec();
        assert_eq!(modes_check(&paper, &paper).verdict, Verdict::Agrees);
        let mut ours = paper.clone();
        ours[2] = "Down".into();
        assert_eq!(modes_check(&ours, &paper).verdict, Verdict::Partly);
        let none: Vec<String> = vec!["AtRest".into(); 4];
        assert_eq!(modes_check(&none, &paper).verdict, Verdict::Disagrees);
        let senses = [true; 8];
        assert_eq!(resultants_check(&senses, 5.5, 90.0, 1.0).verdict, Verdict::Agrees);
        assert_eq!(resultants_check(&senses, 4.5, 90.0, 1.0).verdict, Verdict::Partly);
        assert_eq!(resultants_check(&senses, 40.0, 4.9, 1.0).verdict, Verdict::Partly);
        let mut wrong = senses;
        wrong[3] = false;
        assert_eq!(
            resultants_check(&wrong, 40.0, 90.0, 1.0).verdict,
            Verdict::Disagrees
        );
    }

    fn summary(max_at: (usize, usize)) -> MapSummary {
        MapSummary {
            grid_points: [4, 4],
            max_abs: 1.0,
            max_at_lambda_over_l: 0.025,
            max_at_r_over_lambda: 0.1,
            min_abs: 0.1,
            increasing_fraction_lambda_over_l: 0.0,
            increasing_fraction_r_over_lambda: 0.5,
            robot_value: -1.0,
            max_nodes_per_flagellum: 10,
            optimum_r_over_lambda_left_edge: 0.1,
            max_at,
            min_at: (3, 0),
            robot_at: (3, 3),
        }
    }

    #[test]
    fn map_checks_flip_at_their_thresholds() {
        let k = MapKind::Torque;
        assert_eq!(map_maximum_check(k, &summary((0, 0))).verdict, Verdict::Agrees);
        assert_eq!(map_maximum_check(k, &summary((0, 2))).verdict, Verdict::Partly);
        assert_eq!(map_maximum_check(k, &summary((1, 0))).verdict, Verdict::Disagrees);
        let trend = |f: f64| map_trend_check(k, "R/lambda", f).verdict;
        assert_eq!(
            [0.0, TREND_DISAGREES, 0.11, 0.89, TREND_AGREES, 1.0].map(trend),
            [
                Verdict::Disagrees,
                Verdict::Disagrees,
                Verdict::Partly,
                Verdict::Partly,
                Verdict::Agrees,
                Verdict::Agrees
            ]
        );
    }

    #[test]
    fn spacing_checks_flip_at_their_thresholds() {
        let up = [1.0, 2.0, 3.0];
        let down = [3.0, 2.0, 1.0];
        let bumpy = [1.0, 3.0, 2.0];
        let c =
            |v: &[f64]| spacing_increase_check("f", "x", v, crate::studies::figures::increasing(v)).verdict;
        assert_eq!(
            [c(&up), c(&bumpy), c(&down)],
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(nonlinearity_check(0.1, 0.01).verdict, Verdict::Agrees);
        assert_eq!(nonlinearity_check(0.029, 0.01).verdict, Verdict::Partly);
        assert_eq!(nonlinearity_check(0.019, 0.001).verdict, Verdict::Partly);
        assert_eq!(nonlinearity_check(0.01, 0.02).verdict, Verdict::Disagrees);
        assert_eq!(inset_check(true, true, 1.7, 0.7).verdict, Verdict::Agrees);
        assert_eq!(inset_check(true, false, 1.7, 0.7).verdict, Verdict::Partly);
        assert_eq!(inset_check(false, true, 0.9, 0.7).verdict, Verdict::Disagrees);
        assert_eq!(
            [(true, true), (true, false), (false, false)].map(|(a, b)| infinite_distance_check(a, b).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(
            approximate_torque_check("f", 1.04, Some(1.0)).verdict,
            Verdict::Agrees
        );
        assert_eq!(
            approximate_torque_check("f", 1.33, Some(1.01)).verdict,
            Verdict::Partly
        );
        assert_eq!(
            approximate_torque_check("f", 1.33, Some(1.06)).verdict,
            Verdict::Disagrees
        );
        assert_eq!(
            approximate_torque_check("f", 1.33, None).verdict,
            Verdict::Disagrees
        );
        assert_eq!(approximate_torque_check("f", 0.96, None).verdict, Verdict::Agrees);
        assert_eq!(
            [(0.1, 0.3), (0.3, 0.1), (0.3, 0.3)].map(|(e, a)| torque_flat_check(2.25, e, a).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
    }

    #[test]
    fn pitch_checks_flip_at_their_thresholds() {
        assert_eq!(plateau_check(0.001, 0.0, 0.2).verdict, Verdict::Agrees);
        assert_eq!(plateau_check(0.001, 0.03, 0.2).verdict, Verdict::Partly);
        assert_eq!(plateau_check(0.021, 0.0, 0.2).verdict, Verdict::Disagrees);
        assert_eq!(
            [0.0099, 0.011, 0.3].map(|s| proportional_check(s, 0.0).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(
            [1e-7, 1e-3, 0.1].map(|s| linear_torque_check(s).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(length_trend_check(-5.0, true, 7.0, 4.0).verdict, Verdict::Agrees);
        assert_eq!(length_trend_check(-5.0, false, 7.0, 4.0).verdict, Verdict::Partly);
        assert_eq!(
            length_trend_check(0.5, false, 4.0, 7.0).verdict,
            Verdict::Disagrees
        );
    }

    #[test]
    fn force_and_control_checks_flip_at_their_thresholds() {
        assert_eq!(opposite_thrust_check(-1.8, 1.79).verdict, Verdict::Agrees);
        assert_eq!(opposite_thrust_check(-1.8, 1.7).verdict, Verdict::Partly);
        assert_eq!(opposite_thrust_check(-1.8, -1.8).verdict, Verdict::Disagrees);
        assert_eq!(wave_check(0.2, 0.3).verdict, Verdict::Agrees);
        assert_eq!(wave_check(0.2, 0.9).verdict, Verdict::Partly);
        assert_eq!(wave_check(0.05, 0.3).verdict, Verdict::Disagrees);
        let slopes = |k: f64| slope_check(-k, -k).verdict;
        assert_eq!(
            [5.8e-4, 5.6e-4, 4.0e-4].map(slopes),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(slope_check(-6e-4, -5e-4).verdict, Verdict::Partly);
        assert_eq!(
            [205.0, 230.0, 1088.0].map(|r| rpm_check(r, 6.0, 866.0).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(
            [34.6, 33.0, 30.0].map(|p| reference_check(p, 35.0, 20.0).verdict),
            [Verdict::Agrees, Verdict::Partly, Verdict::Disagrees]
        );
        assert_eq!(
            verdicts(&[motor_range_check(29.0, 8.0), motor_range_check(114.0, 8.7)]),
            [Verdict::Agrees, Verdict::Disagrees]
        );
    }
}
