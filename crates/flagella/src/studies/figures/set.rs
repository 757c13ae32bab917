//! The figure set: which figures to produce ([`Selection`], the names of `--only`), the data
//! of one group ([`GroupData`], computed by [`produce`] with the requests of the paper's
//! figures), and its key numbers, checks and report section.

use super::checks::{self, Check};
use super::{fig4, fig5_maps, fig5_spacing, fig7, fig_rss, report};
use super::{fig4_modes, fig6_pitch, fig7_control, fig_rss_forces, figure_names, paper_figure_names};
use super::{Fig4Modes, Fig5Maps, Fig5Spacing, Fig6Pitch, Fig6Request, Fig7Control, FigRssForces};
use super::{FigureContext, GridRunner, Group, MapGrid, GROUPS};
use crate::body::Robot;
use crate::{FlagellaError, Result};

/// The longest [`Selection::label`] spelt out (file names stay well below the usual 255 bytes).
pub const MAX_LABEL: usize = 100;

/// A set of figures to produce, in output order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Selection {
    names: Vec<&'static str>,
}

impl Selection {
    /// Every figure: the paper's and the studies beyond it (`flagella figures --all`).
    pub fn all() -> Self {
        Selection {
            names: figure_names(),
        }
    }

    /// The paper's figures (the default of `flagella figures`; [`Group::paper`]).
    pub fn paper() -> Self {
        Selection {
            names: paper_figure_names(),
        }
    }

    /// A comma-separated list of figure names (spaces around names are ignored; repeats are
    /// kept once); an unknown or empty name is an error listing the valid ones.
    pub fn parse(list: &str) -> Result<Self> {
        let all = figure_names();
        let mut chosen = Vec::new();
        for item in list.split(',').map(str::trim) {
            match all.iter().find(|n| **n == item) {
                Some(n) => chosen.push(*n),
                None => {
                    return Err(FlagellaError::invalid(
                        "only",
                        format!("`{item}`"),
                        format!(
                            "unknown figure; expected a comma-separated list of: {}",
                            all.join(", ")
                        ),
                    ))
                }
            }
        }
        Ok(Selection {
            names: all.into_iter().filter(|n| chosen.contains(n)).collect(),
        })
    }

    /// The figures, in output order.
    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// Whether `name` is selected.
    pub fn contains(&self, name: &str) -> bool {
        self.names.contains(&name)
    }

    /// Whether every figure is selected.
    pub fn is_all(&self) -> bool {
        self.names.len() == figure_names().len()
    }

    /// The groups with at least one selected figure, with their selected figures.
    pub fn groups(&self) -> Vec<(Group, Vec<&'static str>)> {
        GROUPS
            .iter()
            .filter_map(|g| {
                let names: Vec<&'static str> =
                    g.figures.iter().copied().filter(|n| self.contains(n)).collect();
                (!names.is_empty()).then_some((*g, names))
            })
            .collect()
    }

    /// A file-name label of the selection (the suffix of a partial run's `report_<label>.md`):
    /// the names in output order joined by `+`, a group of several figures selected whole
    /// written as its group name (`fig6`); longer than [`MAX_LABEL`] bytes, `<n>-figures-<hash>`
    /// (64-bit FNV-1a of the names). A single figure is its name.
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        for (group, names) in self.groups() {
            if names.len() == group.figures.len() && names.len() > 1 {
                parts.push(group.name.to_string());
            } else {
                parts.extend(names.iter().map(|n| n.to_string()));
            }
        }
        let label = parts.join("+");
        if label.len() <= MAX_LABEL {
            return label;
        }
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self.names.join(",").bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{}-figures-{h:016x}", self.names.len())
    }
}

/// The data of one figure group.
#[derive(Debug, Clone)]
pub enum GroupData {
    /// `fig4`.
    Fig4(Fig4Modes),
    /// `fig5ab`.
    Fig5Maps(Fig5Maps),
    /// `fig5cd`.
    Fig5Spacing(Fig5Spacing),
    /// `fig6`.
    Fig6(Fig6Pitch),
    /// `rss`.
    Rss(FigRssForces),
    /// `fig7`.
    Fig7(Fig7Control),
    /// `reachable`.
    Reachable(super::ReachableDirections),
    /// `elastic`.
    Elastic(super::ElasticModulus),
    /// `head`.
    HeadWall(super::HeadWallDrag),
    /// `attitude`.
    Attitude(super::AttitudeMap),
}

/// Computes the data of `group` for its selected `figures` with the requests of the paper's
/// figures (the Fig. 5b map only when selected: the thrust map alone is cheaper).
pub fn produce(
    group: &Group,
    figures: &[&str],
    ctx: &FigureContext,
    runner: &GridRunner,
) -> Result<GroupData> {
    Ok(match group.name {
        "fig4" => GroupData::Fig4(fig4_modes(ctx, &Robot::paper(), fig4::FIG4_OMEGA)?),
        "fig5ab" => GroupData::Fig5Maps(fig5_maps(
            ctx,
            &MapGrid::default(),
            figures.contains(&"fig5b_torque_map"),
            runner,
        )?),
        "fig5cd" => {
            let design = fig5_spacing::spacing_design();
            let d_over_r = fig5_spacing::spacing_values(&design);
            GroupData::Fig5Spacing(fig5_spacing(ctx, &design, &d_over_r, runner)?)
        }
        "fig6" => GroupData::Fig6(fig6_pitch(ctx, &Fig6Request::default(), runner)?),
        "rss" => GroupData::Rss(fig_rss_forces(
            ctx,
            fig_rss::RSS_PERIODS,
            fig_rss::RSS_SAMPLES_PER_PERIOD,
        )?),
        "fig7" => GroupData::Fig7(fig7_control(
            ctx,
            &fig7::fig7_omegas(),
            35f64.to_radians(),
            20.0,
            0.01,
            runner,
        )?),
        "reachable" => GroupData::Reachable(super::reachable_directions(
            ctx,
            &super::reachable::polar_grid(),
            &super::reachable::azimuth_grid(),
        )?),
        "elastic" => GroupData::Elastic(super::elastic_modulus(&super::ElasticModulusRequest {
            viscosity: ctx.viscosity,
            segment_length: ctx.segment_length,
            ..super::ElasticModulusRequest::default()
        })?),
        "head" => GroupData::HeadWall(super::head_wall_drag(ctx, &super::HeadWallRequest::default())?),
        "attitude" => GroupData::Attitude(super::attitude_map(
            &super::AttitudeMapRequest {
                viscosity: ctx.viscosity,
                segment_length: ctx.segment_length,
                phase_samples: ctx.phase_samples,
                ..super::AttitudeMapRequest::default()
            },
            runner,
        )?),
        other => return Err(FlagellaError::invalid("group", other, "not a figure group")),
    })
}

impl GroupData {
    /// The key numbers of `figures.json` (for the Fig. 5 maps, of the selected `figures`).
    pub fn key(&self, figures: &[&str]) -> serde_json::Value {
        let json = |v: serde_json::Result<serde_json::Value>| v.unwrap_or(serde_json::Value::Null);
        match self {
            GroupData::Fig4(f) => json(serde_json::to_value(f.key())),
            GroupData::Fig5Maps(m) => {
                let mut key = serde_json::Map::new();
                for kind in [fig5_maps::MapKind::Thrust, fig5_maps::MapKind::Torque] {
                    if figures.contains(&kind.name()) {
                        key.insert(
                            kind.name().to_string(),
                            json(serde_json::to_value(m.summary(kind))),
                        );
                    }
                }
                serde_json::Value::Object(key)
            }
            GroupData::Fig5Spacing(f) => json(serde_json::to_value(f.summary())),
            GroupData::Fig6(f) => json(serde_json::to_value(f.summary())),
            GroupData::Rss(f) => json(serde_json::to_value(f.summary())),
            GroupData::Fig7(f) => json(serde_json::to_value(f.summary())),
            GroupData::Reachable(f) => json(serde_json::to_value(f.summary())),
            GroupData::Elastic(f) => json(serde_json::to_value(f.summary())),
            GroupData::HeadWall(f) => json(serde_json::to_value(f.summary())),
            GroupData::Attitude(f) => json(serde_json::to_value(f.summary())),
        }
    }

    /// The checks of the paper's claims (for the Fig. 5 maps, of the selected `figures`).
    pub fn checks(&self, figures: &[&str]) -> Vec<Check> {
        match self {
            GroupData::Fig4(f) => checks::fig4_checks(f),
            GroupData::Fig5Maps(m) => [fig5_maps::MapKind::Thrust, fig5_maps::MapKind::Torque]
                .into_iter()
                .filter(|k| figures.contains(&k.name()))
                .flat_map(|k| checks::map_checks(m, k))
                .collect(),
            GroupData::Fig5Spacing(f) => checks::spacing_checks(f),
            GroupData::Fig6(f) => checks::fig6_checks(f),
            GroupData::Rss(f) => checks::rss_checks(f),
            GroupData::Fig7(f) => checks::fig7_checks(f),
            GroupData::Reachable(f) => f.checks(),
            GroupData::Elastic(f) => f.checks(),
            GroupData::HeadWall(f) => checks::head_checks(f),
            GroupData::Attitude(f) => f.checks(),
        }
    }

    /// The report section (see [`report::section`]).
    pub fn section(&self, figures: &[&str], ctx: &FigureContext, checks: &[Check]) -> String {
        report::section(self, figures, ctx, checks)
    }
}
