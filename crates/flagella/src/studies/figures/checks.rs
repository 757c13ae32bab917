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
pub fn quote(words: &str) -> String {
    format!("\"{words}\"")
}

/// The check of `figure`: the paper's `claim`, our value `ours`, the `verdict` and `why`.
pub fn check(figure: &str, claim: String, ours: String, verdict: Verdict, why: String) -> Check {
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
pub fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}
