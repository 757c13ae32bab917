//! The report's sections about loads: Fig. 4 (modes), Fig. 5a, b (maps), Fig. 5c, d (spacing)
//! and Fig. RSS a.2 (force series).

use super::verdicts;
use crate::dynamics::modes::ModeResult;
use crate::studies::figures::checks::Check;
use crate::studies::figures::fig4::{Fig4Modes, PAPER_MOTIONS};
use crate::studies::figures::fig5_maps::{Fig5Maps, MapKind, MapSummary, CONVERGENCE_MAX_L_OVER_R};
use crate::studies::figures::fig5_spacing::{contact_d_over_r, Fig5Spacing};
use crate::studies::figures::fig_rss::FigRssForces;
use crate::studies::figures::{at, last};
use std::fmt::Write as _;

pub(super) fn fig4(f: &Fig4Modes, checks: &[Check]) -> String {
    let mut r = String::from("## Fig. 4: locomotion patterns (`fig4_modes`)\n\n");
    r.push_str(
        "Paper: \"(a.1) Left turn when omega_1>0, omega_2<0, (a.2) Right turn when omega_1<0, omega_2>0, (a.3) \
         upward translation when omega_1<0, omega_2<0, (a.4) downward translation when omega_1>0, \
         omega_2>0\"; \"a counterclockwise rotation yield a resultant force pointing obliquely downward, \
         while the clockwise rotation yield an upward force\".\n\n",
    );
    let _ = writeln!(
        r,
        "Ours (paper robot, |omega| = {} rad/s, period-averaged loads about the head centre; motion = \
         overdamped free rigid motion; arrows: force density on the flagella (light) and each flagellum's \
         resultant at its tip (dark), at the initial phases, x_B z_B plane):\n\n\
         | mode | omega (rad/s) | F_z (N) | T_y (N m) | V_z (m/s) | W_y (rad/s) | motion | paper |\n\
         |---|---|---|---|---|---|---|---|",
        f.omega
    );
    // Columns of the table, and their largest magnitude over the modes (the scale below which
    // a value is round-off of an exact zero by symmetry).
    let columns: [fn(&ModeResult) -> f64; 4] = [
        |m: &ModeResult| m.force[2],
        |m: &ModeResult| m.torque[1],
        |m: &ModeResult| m.velocity[2],
        |m: &ModeResult| m.angular_velocity[1],
    ];
    let scales = columns.map(|c| f.modes.iter().fold(0.0f64, |s, m| s.max(c(m).abs())));
    for (i, m) in f.modes.iter().enumerate() {
        let w = |j: usize| at(&m.omega, j);
        let paper = PAPER_MOTIONS.get(i).map_or("-".to_string(), |p| format!("{p:?}"));
        let cells: Vec<String> = columns
            .iter()
            .zip(scales)
            .map(|(c, scale)| zero_below_round_off(c(m), scale))
            .collect();
        let _ = writeln!(
            r,
            "| {} | ({:+.2}, {:+.2}) | {} | {:?} | {} |",
            m.mode,
            w(0),
            w(1),
            cells.join(" | "),
            m.motion,
            paper
        );
    }
    r.push('\n');
    verdicts(&mut r, checks);
    r
}

/// `v` rounded to two decimals (`6.25`, `1600`).
fn two_decimals(v: f64) -> f64 {
    (100.0 * v).round() / 100.0
}

/// The section of one map; `beside_thrust`: the torque map after the thrust map's section,
/// described by what differs from it.
pub(super) fn map(m: &Fig5Maps, kind: MapKind, checks: &[Check], beside_thrust: bool) -> String {
    let s = m.summary(kind);
    let symbol = kind.symbol();
    let n = m.grid.points;
    let torque = kind == MapKind::Torque;
    let mut r = format!(
        "## Fig. 5{}: map of |{symbol}| (`{}`)\n\n",
        kind.panel(),
        kind.name()
    );
    r.push_str(if beside_thrust {
        "Paper: the sentences quoted under Fig. 5a, about both maps.\n\n"
    } else {
        "Paper: \"We find that the two quantities increases as the normalized pitch and radius increase. The \
         highest value locate at the left-bottom region, indicating the maximum torque and thrust. However, \
         the region represents an elongated flagellum concerning the radius, i.e., L = 1600 R\".\n\n"
    });
    let (x0, x1) = m.grid.lambda_over_l;
    let (y0, y1) = m.grid.r_over_lambda;
    let _ = writeln!(
        r,
        "Ours: {}; R = {} mm, {n} x {n} log-spaced grid, lambda/l in [{x0}, {x1}] and R/lambda in [{y0}, {y1}] \
         (l/R from {} to {}, up to {} nodes per flagellum), {} mm segments, no shaft (the \
         design-space flagellum is the helix alone){}. Fast solvers of `studies::design` (one LU of the self \
         block, Krylov for the pair).\n",
        if torque {
            format!(
                "turnover torque of the counter-rotating pair at d = {}R about the attachment midpoint",
                m.grid.spacing_over_radius
            )
        } else {
            "thrust of one isolated flagellum".to_string()
        },
        m.grid.helix_radius * 1e3,
        two_decimals(1.0 / (x1 * y1)),
        two_decimals(1.0 / (x0 * y0)),
        s.max_nodes_per_flagellum,
        m.segment_length * 1e3,
        if torque {
            format!(", {} phase samples per period", m.grid.phase_samples)
        } else {
            String::new()
        }
    );
    let l_over_r = |ix: usize, iy: usize| 1.0 / (at(&m.lambda_over_l, ix) * at(&m.r_over_lambda, iy));
    let _ = writeln!(
        r,
        "- largest |{symbol}| = {:.3e} at lambda/l = {:.3}, R/lambda = {:.3} (l/R = {:.0}); smallest {:.3e} at \
         lambda/l = {:.3}, R/lambda = {:.3} (l/R = {:.1}).",
        s.max_abs,
        s.max_at_lambda_over_l,
        s.max_at_r_over_lambda,
        l_over_r(s.max_at.0, s.max_at.1),
        s.min_abs,
        at(&m.lambda_over_l, s.min_at.0),
        at(&m.r_over_lambda, s.min_at.1),
        l_over_r(s.min_at.0, s.min_at.1),
    );
    let _ = writeln!(
        r,
        "- |{symbol}| increases with lambda/l in {:.0} % of adjacent grid pairs and with R/lambda in {:.0} %.",
        100.0 * s.increasing_fraction_lambda_over_l,
        100.0 * s.increasing_fraction_r_over_lambda
    );
    let _ = writeln!(
        r,
        "- near the robot (lambda/l = {:.3}, R/lambda = {:.3}): {symbol} = {:.3e}.",
        at(&m.lambda_over_l, s.robot_at.0),
        at(&m.r_over_lambda, s.robot_at.1),
        s.robot_value
    );
    let optimum = s.optimum_r_over_lambda_left_edge;
    let interior = optimum > y0.min(y1) && optimum < y0.max(y1);
    let _ = writeln!(
        r,
        "- on the left edge (smallest lambda/l) the largest |{symbol}| lies at R/lambda = {optimum:.3} (helix \
         angle atan(2 pi R/lambda) = {:.0} deg): |{symbol}| is {} in R/lambda there.\n",
        (2.0 * std::f64::consts::PI * optimum).atan().to_degrees(),
        if interior { "not monotonic" } else { "monotonic" }
    );
    verdicts(&mut r, checks);
    if beside_thrust {
        let _ = writeln!(r, "{}\n", torque_against_thrust(m));
        r.push_str(&torque_map_notes(m));
        return r;
    }
    let up_x = s.increasing_fraction_lambda_over_l;
    let mut why = Vec::new();
    if up_x <= 0.5 {
        why.push(format!(
            "Ours decreases with lambda/l in {:.0} % of adjacent pairs (more turns per unit R L carry more \
             load), so the paper's \"increases as the normalized pitch ... increase\" holds only read as l/lambda.",
            100.0 * (1.0 - up_x)
        ));
    }
    if interior {
        why.push(
            "In R/lambda ours has an interior optimum (the classic best helix angle of a propeller), rising \
             below it and falling above it."
                .to_string(),
        );
    }
    why.push(
        "The paper's two sentences cannot both hold for increasing ratios (a quantity increasing with both \
         cannot peak at their smallest values)."
            .to_string(),
    );
    if s.max_at.0 == 0 {
        why.push(format!(
            "Our map agrees with its \"highest value ... left\" and with the trade-off it draws: the bacteria \
             and the robot sit at the right, the robot at |{symbol}| = {:.3e}, {:.0} % of the maximum.",
            s.robot_value.abs(),
            100.0 * s.robot_value.abs() / s.max_abs
        ));
    }
    let _ = writeln!(r, "{}\n", why.join(" "));
    if torque {
        r.push_str(&torque_map_notes(m));
    }
    r
}

/// How the torque map differs from the thrust map, from both summaries.
fn torque_against_thrust(m: &Fig5Maps) -> String {
    let (f, t) = (m.summary(MapKind::Thrust), m.summary(MapKind::Torque));
    let pct = |v: f64| 100.0 * v;
    let same_peak = f.max_at == t.max_at;
    // The same trends: along each axis both mostly increase or both mostly decrease.
    let alike = [
        (
            t.increasing_fraction_lambda_over_l,
            f.increasing_fraction_lambda_over_l,
        ),
        (
            t.increasing_fraction_r_over_lambda,
            f.increasing_fraction_r_over_lambda,
        ),
    ]
    .iter()
    .all(|(a, b)| (a - 0.5) * (b - 0.5) > 0.0);
    let share = |s: &MapSummary| pct(s.robot_value.abs() / s.max_abs);
    format!(
        "Against the thrust map (Fig. 5a): |T_bar| increases with lambda/l in {:.0} % of adjacent pairs (|F_bar|: \
         {:.0} %) and with R/lambda in {:.0} % ({:.0} %); its largest value lies {} (lambda/l = {:.3}, R/lambda = \
         {:.3}; thrust: {:.3}, {:.3}); on the left edge its optimum R/lambda is {:.3} (thrust: {:.3}); the robot \
         reaches {:.0} % of the largest torque and {:.0} % of the largest thrust. The torque of the pair is \
         roughly the thrust times the fixed lever arm d/2 = {}R/2 plus the lateral forces' share, {}.",
        pct(t.increasing_fraction_lambda_over_l),
        pct(f.increasing_fraction_lambda_over_l),
        pct(t.increasing_fraction_r_over_lambda),
        pct(f.increasing_fraction_r_over_lambda),
        if same_peak { "in the same cell" } else { "in another cell" },
        t.max_at_lambda_over_l,
        t.max_at_r_over_lambda,
        f.max_at_lambda_over_l,
        f.max_at_r_over_lambda,
        t.optimum_r_over_lambda_left_edge,
        f.optimum_r_over_lambda_left_edge,
        share(&t),
        share(&f),
        m.grid.spacing_over_radius,
        if alike { "so it keeps the thrust's trends" } else { "yet its trends differ from the thrust's" }
    )
}

/// The torque map's smallest-`R/lambda` row: alternation and phase convergence.
fn torque_map_notes(m: &Fig5Maps) -> String {
    let (extrema, interior) = m.bottom_row_alternation();
    let turns = |x: f64| 1.0 / x;
    let (x0, x1) = m.grid.lambda_over_l;
    let mut r = String::new();
    if interior > 0 && 2 * extrema >= interior {
        let _ = write!(
            r,
            "At the smallest R/lambda (nearly straight helices of long pitch, {} to {} turns) T_bar alternates \
             from cell to cell ({extrema} of the {interior} interior cells of the row are local extrema along \
             lambda/l). That is the finite helix, not noise: there the turnover torque is small and set by the \
             unbalanced lateral force of the last partial turn, so it depends on the fractional part of \
             l/lambda, which jumps between neighbouring cells of a log grid. ",
            turns(x1.max(x0)),
            turns(x0.min(x1))
        );
    } else {
        let _ = write!(
            r,
            "At the smallest R/lambda T_bar does not alternate from cell to cell ({extrema} of the {interior} \
             interior cells of the row are local extrema along lambda/l). "
        );
    }
    if let (Some((rel, over_amplitude, ix)), Some(c)) = (m.convergence_change(), m.convergence.as_ref()) {
        let _ = write!(
            r,
            "The phase average is converged: re-evaluated with {} instead of {} samples per period on that \
             row's {} cells with l/R <= {CONVERGENCE_MAX_L_OVER_R:.0}, T_bar changes by at most {rel:.1e} of its \
             value (at lambda/l = {:.3}) and {over_amplitude:.1e} of its oscillation amplitude. ",
            c.samples,
            m.grid.phase_samples,
            c.columns.len(),
            at(&m.lambda_over_l, ix),
        );
    }
    if let Some(solves) = m.pair_solves {
        let _ = write!(
            r,
            "The half turn about the central axis leaves {solves} of the {} phases of a period to solve (the \
             others are exact copies); ",
            m.grid.phase_samples
        );
    }
    let _ = writeln!(
        r,
        "each solve is converged to a relative residual of {:.0e}.\n",
        m.tolerance
    );
    r
}

/// Where the co-rotating lateral forces lift `|F|` above the isolated flagellum's.
fn co_force_note(f: &Fig5Spacing, closer_than_thrust: bool) -> String {
    let above: Vec<f64> = f
        .d_over_r
        .iter()
        .zip(f.force_ratio_co())
        .filter(|(_, r)| *r > 1.0)
        .map(|(x, _)| *x)
        .collect();
    match (closer_than_thrust, above.last()) {
        (true, Some(x)) => format!(
            " (the co-rotating lateral forces grow at small d: |F| is closer to the isolated value than the \
             thrust, and exceeds it up to d/R = {x:.2})"
        ),
        (true, None) => {
            " (the co-rotating lateral forces keep |F| closer to the isolated value than the thrust)".into()
        }
        _ => String::new(),
    }
}

pub(super) fn spacing(f: &Fig5Spacing, checks: &[Check]) -> String {
    let s = f.summary();
    let x = &f.d_over_r;
    let i22 = s.robot_index;
    let mut r = String::from(
        "## Fig. 5c, d: torque and thrust against d/R (`fig5c_torque_vs_spacing`, `fig5d_thrust_vs_spacing`, \
         `fig5cd_inset_force_ratio`)\n\n",
    );
    r.push_str(
        "Paper: \"As d/R increases, T_bar and F_bar monotonically increase, but non-linearity of the curve due \
         to hydrodynamics occurs when two flagellum is in proximity\" (caption: \"when two flagella are in \
         proximity, i.e., d/R < 5\"); \"Hydrodynamics escalates the force magnitude when they rotate in the \
         opposite direction but decreases the magnitude when they rotate in the same direction\"; \"the \
         maximum propulsive force and turnover torque occur when two flagella are spaced an infinite \
         distance\".\n\n",
    );
    let d = &f.design;
    let _ = writeln!(
        r,
        "Ours: robot flagellum (R = {} mm, lambda/l = {:.4}, R/lambda = {:.4}, no shaft), d/R from {:.2} to \
         {:.0} ({} points, d must exceed 2R + r0 = {:.2} R), {} phase samples, torque about the attachment \
         midpoint.\n",
        d.helix_radius * 1e3,
        d.pitch / d.axial_length,
        d.helix_radius / d.pitch,
        at(x, 0),
        last(x),
        x.len(),
        contact_d_over_r(d),
        f.phase_samples
    );
    let t = |i: usize| at(&f.torque_bar, i).abs();
    let n = x.len().saturating_sub(1);
    let _ = writeln!(
        r,
        "- |T_bar|: {:.3e} at d/R = {:.2}, {:.3e} at d/R = {:.2} (d = 22 mm), {:.3e} at d/R = {:.0}; monotonic \
         increase: {}. A straight line fitted on d/R >= 5 leaves residuals below {:.1} % there but up to {:.1} % \
         for d/R < 5.",
        t(0),
        at(x, 0),
        t(i22),
        at(x, i22),
        t(n),
        last(x),
        s.torque_bar_monotonic_increase,
        100.0 * s.linear_fit_residual_far_max,
        100.0 * s.linear_fit_residual_near_max
    );
    let ratio = |i: usize| at(&f.torque_approx_bar, i) / at(&f.torque_bar, i);
    let _ = writeln!(
        r,
        "- the paper's (f1 - f2) x d/2 over the exact torque: {:.3} at d/R = {:.2}, {:.3} at d = 22 mm, {:.3} at \
         d/R = {:.0} (the forces act on the helices, not at the attachment points, and the lateral forces \
         contribute).",
        ratio(0),
        at(x, 0),
        ratio(i22),
        ratio(n),
        last(x)
    );
    let (rc, ro) = (f.thrust_ratio_counter(), f.thrust_ratio_co());
    let _ = writeln!(
        r,
        "- |F_bar| of one flagellum of the counter-rotating pair: {:.4} at d/R = {:.2}, {:.4} at d/R = {:.0}; \
         isolated {:.4}. Thrust ratio pair/isolated: counter {:.3} -> {:.3}, co {:.3} -> {:.3} (d/R = {:.2} -> \
         {:.0}). At d = 22 mm the thrust ratios (the insets' interacting / non-interacting comparison) are \
         counter {:.3}, co {:.3}; the whole resultant-force magnitude |F| gives counter {:.3}, co {:.3}{}.\n",
        at(&f.counter_thrust_bar, 0).abs(),
        at(x, 0),
        last(&f.counter_thrust_bar).abs(),
        last(x),
        f.isolated_thrust_bar.abs(),
        at(&rc, 0),
        last(&rc),
        at(&ro, 0),
        last(&ro),
        at(x, 0),
        last(x),
        s.thrust_ratio_counter_d22mm,
        s.thrust_ratio_co_d22mm,
        s.force_ratio_counter_d22mm,
        s.force_ratio_co_d22mm,
        co_force_note(f, s.force_ratio_co_d22mm > s.thrust_ratio_co_d22mm)
    );
    verdicts(&mut r, checks);
    let mut why = Vec::new();
    if s.counter_thrust_monotonic_decrease && s.co_thrust_monotonic_increase {
        why.push(
            "The thrust of a counter-rotating flagellum falls towards the isolated value because the \
             interaction that the paper itself says escalates the counter-rotating force fades with distance; \
             the paper's F_bar(d/R) curve can only increase if it is the co-rotating (bundled) thrust, which \
             rises towards the isolated value from below."
                .to_string(),
        );
    }
    let growth = t(n) / t(0);
    let lever = last(x) / at(x, 0);
    if growth > 1.0 && lever.ln() >= 0.5 * growth.ln() {
        why.push(format!(
            "The torque's growth is mostly the lever arm d/2: |T_bar| grows {growth:.1}-fold while d/R grows \
             {lever:.1}-fold."
        ));
    }
    if !why.is_empty() {
        let _ = writeln!(r, "{}\n", why.join(" "));
    }
    r
}

pub(super) fn rss(f: &FigRssForces, checks: &[Check]) -> String {
    let s = f.summary();
    let mut r = String::from("## Fig. RSS a.2: force time series (`fig_rss_a2_forces`)\n\n");
    let _ = writeln!(
        r,
        "Paper: \"Time series of normalized hydrodynamics forces F_bar along x, y, and z direction with flagella \
         spacing distance d = 0.022 m and rotation speed omega_1 = 1 rad/s and omega_2 = -1 rad/s. The \
         sinusoidal wave pattern arises due to the long-ranged hydrodynamics interactions\"; \"The opposite \
         sign of forces along the z-axis can cancel the propulsive effect but instead generate a turn-over \
         torque\".\n\nOurs (paper robot, force on the body, period {:.4} s, {} samples per period; an isolated \
         flagellum's rotating lateral force |F_perp| = {:.4} in the same units; means over the {} samples of \
         the whole periods, the series' closing sample left out):\n\n| component | flagellum 1 mean | \
         amplitude | flagellum 2 mean | amplitude |\n|---|---|---|---|---|",
        f.period,
        f.samples_per_period,
        f.isolated_lateral_bar,
        f.whole_period_samples()
    );
    for (c, name) in ["x", "y", "z"].iter().enumerate() {
        let (a, b) = (s.stats[0][c], s.stats[1][c]);
        let _ = writeln!(
            r,
            "| F_bar {name} | {:.4} | {:.4} | {:.4} | {:.4} |",
            a.0, a.1, b.0, b.1
        );
    }
    r.push('\n');
    verdicts(&mut r, checks);
    let _ = writeln!(
        r,
        "The series is periodic with 2 pi/omega = {:.4} s: the loads depend only on the phases, so one period \
         is computed and tiled. The paper's axes cannot be compared number by number (figure absent).\n",
        f.period
    );
    r
}

/// `value` in `{:.3e}`, or `0` when it is below `1e-9` of the column's largest magnitude
/// `scale` (the round-off left of a load that vanishes by symmetry, e.g. the thrust of the
/// turning modes).
fn zero_below_round_off(value: f64, scale: f64) -> String {
    if value.abs() <= 1e-9 * scale {
        "0".to_string()
    } else {
        format!("{value:.3e}")
    }
}
