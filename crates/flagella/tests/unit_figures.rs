//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::studies::figures::checks`
mod checks {

    use flagella::studies::figures::checks::*;
    use flagella::studies::figures::fig5_maps::{MapKind, MapSummary};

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
        let c = |v: &[f64]| {
            spacing_increase_check("f", "x", v, flagella::studies::figures::increasing(v)).verdict
        };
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

/// `flagella::studies::figures::checks::head`
mod head {
    use flagella::studies::figures::checks::Verdict;

    use flagella::studies::figures::checks::*;

    #[test]
    fn the_fitted_factor_verdict_flips_at_the_thresholds() {
        let v = |ours: f64| fitted_factor_check("C_t", 4.0, ours, 1.0, [1.0, 2.0]).verdict;
        assert_eq!(v(4.1), Verdict::Agrees);
        assert_eq!(v(3.5), Verdict::Partly);
        assert_eq!(v(0.58), Verdict::Disagrees);
        let c = fitted_factor_check("C_r", 2.3, 0.27, 0.31, [0.2, 0.25]);
        assert_eq!((c.paper_value.as_str(), c.ours_value.as_str()), ("2.3", "0.270"));
        assert!((c.difference.unwrap() - (1.0 - 0.27 / 2.3)).abs() < 1e-12);
    }
}

/// `flagella::studies::figures::fig_rss`
mod fig_rss {

    use flagella::studies::figures::fig_rss::*;

    /// A tiled series of `periods` periods of `one`, ending on the next period's first sample.
    fn tiled(one: &[f64], periods: usize) -> Vec<f64> {
        (0..=periods * one.len()).map(|k| one[k % one.len()]).collect()
    }

    #[test]
    fn means_are_over_whole_periods() {
        let one = [1.0, 0.0, 0.0, 0.0];
        let series = tiled(&one, 3);
        let f = FigRssForces {
            omega: [1.0, -1.0],
            period: 1.0,
            samples_per_period: 4,
            time: (0..series.len()).map(|k| k as f64 / 4.0).collect(),
            force_bar: std::array::from_fn(|_| std::array::from_fn(|_| series.clone())),
            force: Default::default(),
            isolated_lateral_bar: 0.0,
        };
        assert_eq!(f.whole_period_samples(), 12);
        let s = f.summary();
        // The mean of one period (0.25), not 4/13 with the closing sample counted.
        assert!((s.f1_bar_x_mean - 0.25).abs() < 1e-15, "{}", s.f1_bar_x_mean);
        assert!((s.f1_bar_x_amplitude - 0.5).abs() < 1e-15);
        // A shifted copy (another phase of the same loads) has the same mean.
        let shifted = FigRssForces {
            force_bar: std::array::from_fn(|_| std::array::from_fn(|_| tiled(&[0.0, 1.0, 0.0, 0.0], 3))),
            ..f.clone()
        };
        assert_eq!(shifted.summary().f1_bar_x_mean, s.f1_bar_x_mean);
    }
}

/// `flagella::studies::figures::grid`
mod grid {

    use flagella::studies::sweep::EvaluationOrder;
    use flagella::FlagellaError;

    use flagella::studies::figures::grid::*;
    use flagella::studies::figures::{logspace, pair_of, FigureContext};

    #[test]
    fn grids_keep_their_coordinates_bit_for_bit() {
        let values = logspace(0.025, 0.4, 16);
        let grid = Grid {
            group: "test",
            name: "axes",
            base: FigureContext::default().base_config(),
            phase_samples: 8,
            axes: vec![("R_over_lambda", values.clone()), ("lambda_over_l", vec![0.5])],
            order: EvaluationOrder::Index,
        };
        let plan = grid.plan().unwrap();
        assert_eq!(plan.len(), 16);
        for (i, p) in plan.points().enumerate() {
            assert_eq!(p.coordinates[0].to_bits(), values[i].to_bits());
        }
        let results = grid
            .run(&GridRunner::IN_MEMORY, &|c, samples| {
                let (d, _) = pair_of(c)?;
                Ok(outputs([("pitch", d.pitch), ("samples", samples as f64)]))
            })
            .unwrap();
        let pitch = column(&results, "pitch").unwrap();
        for (p, v) in pitch.iter().zip(&values) {
            assert_eq!(p.to_bits(), (6.36e-3 / v).to_bits());
        }
        assert_eq!(column(&results, "samples").unwrap(), vec![8.0; 16]);
        assert!(column(&results, "missing").is_err());
        let failing = grid.run(&GridRunner::IN_MEMORY, &|_, _| {
            Err(FlagellaError::non_finite("x"))
        });
        assert!(failing
            .unwrap_err()
            .to_string()
            .contains("grid test/axes, point 0"));
    }
}

/// `flagella::studies::figures::head_wall`
mod head_wall {
    use flagella::studies::figures::FigureContext;

    use flagella::studies::figures::checks::head_checks;
    use flagella::studies::figures::head_wall::*;
    use flagella::studies::figures::{report, GroupData};

    /// A coarse configuration: the head at 3 cells per quarter circumference, one gap, two
    /// phases.
    fn coarse() -> HeadWallDrag {
        let request = HeadWallRequest {
            resolution: 4,
            coarse_resolution: 3,
            gaps: vec![0.025],
            dynamics_gap: 0.025,
            phases: 2,
            free_phases: 2,
            wall_iterations: 1,
        };
        head_wall_drag(&FigureContext::default(), &request).unwrap()
    }

    #[test]
    fn the_head_factors_lie_between_the_inscribed_and_circumscribed_spheres_and_a_wall_adds_drag() {
        let f = coarse();
        // The cylinder (r_h = 25 mm, h = 43 mm) resists between its inscribed sphere (radius
        // h/2) and its circumscribed sphere (Hill & Power 1956): C_t = a / r_h, C_r = (a/h)^3.
        let (r_h, h) = (0.025, 0.043);
        let (inner, outer) = (h / 2.0, (r_h * r_h + h * h / 4.0f64).sqrt());
        for c_t in [f.head_alone[0], f.head_alone[1]] {
            assert!(c_t > inner / r_h && c_t < outer / r_h, "C_t {c_t}");
        }
        for c_r in [f.head_alone[2], f.head_alone[3]] {
            assert!(
                c_r > (inner / h).powi(3) && c_r < (outer / h).powi(3),
                "C_r {c_r}"
            );
        }
        // The flagella shield the head: its share in the robot is below its drag alone.
        let free = f.free().unwrap();
        assert!(free.head_c_t_axial < f.head_alone[0] && free.head_c_r_tumble < f.head_alone[2]);
        // Every wall resists the rigid robot more than free fluid does.
        for place in [Surroundings::Floor, Surroundings::Side] {
            let near = f.row(place, 0.025).unwrap();
            assert!(near.robot_c_t_axial > free.robot_c_t_axial, "{place:?}");
            assert!(near.robot_c_r_tumble > free.robot_c_r_tumble, "{place:?}");
        }
        // The head in the solve costs flagellum 1 thrust (its pumped flow drags on the head).
        assert!(free.thrust_n.abs() < free.thrust_without_head_n.abs());
        // Dynamics: the paper's model, the surface free and above the floor; the floor raises
        // the pitching damping.
        let [paper, surface, floor] = f.dynamics.as_slice() else {
            panic!("three dynamics rows")
        };
        assert_eq!(
            (paper.head, surface.head, floor.surroundings),
            ("drag", "surface", "floor")
        );
        assert!(floor.damping_n_m_s > surface.damping_n_m_s);
        assert!(f
            .dynamics
            .iter()
            .all(|d| d.steady_pitch_deg > 0.0 && d.free_speed_mm_s > 0.0));
        assert!(f.resolution_change() > 0.0 && f.resolution_change() < 0.05);
        // The report's section and checks: the paper's fitted factors beside ours.
        let checks = head_checks(&f);
        assert_eq!(checks.len(), 2);
        assert!(checks
            .iter()
            .all(|c| c.paper_value == "4" || c.paper_value == "2.3"));
        let ctx = FigureContext::default();
        let section = report::section(&GroupData::HeadWall(f.clone()), &[NAME], &ctx, &checks);
        assert!(
            section.contains("| **paper (fitted, whole robot)** | 4 | 4 | 2.3 | 2.3 |"),
            "{section}"
        );
        assert!(section.contains("| drag | paper | free |"), "{section}");
        let json = serde_json::to_value(f.summary()).unwrap();
        assert_eq!(json["fitted"], serde_json::json!([4.0, 2.3]));
    }
}

/// `flagella::studies::figures`
mod figures {

    use flagella::body::{Motor, Robot};
    use flagella::config::ModelName;

    use flagella::hydro::{HydroModel, RftCoefficients, RssOptions};

    use flagella::studies::figures::*;

    #[test]
    fn interpolation_is_linear_inside_and_nan_outside() {
        let (x, y) = ([1.0, 2.0, 4.0], [10.0, 20.0, 0.0]);
        assert_eq!(interpolate(&x, &y, 1.5), 15.0);
        assert_eq!(interpolate(&x, &y, 3.0), 10.0);
        assert_eq!(interpolate(&x, &y, 4.0), 0.0);
        assert!(interpolate(&x, &y, 0.5).is_nan() && interpolate(&x, &y, 5.0).is_nan());
        assert!(interpolate(&[], &[], 1.0).is_nan());
    }

    #[test]
    fn origin_fit_is_exact_on_a_line() {
        let x = [1.0, 2.0, 3.0];
        let y = [2.0, 4.0, 6.0];
        let (k, r2) = fit_through_origin(&x, &y);
        assert!((k - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normalised_design_matches_ratios() {
        let d = normalised_design(6.4e-3, 0.025, 0.025, 0.0);
        assert!((d.axial_length / d.helix_radius - 1600.0).abs() < 1e-9);
        let d = normalised_design(6.4e-3, 0.4, 0.4, 0.0);
        assert!((d.axial_length / d.helix_radius - 6.25).abs() < 1e-9);
    }

    #[test]
    fn the_base_config_carries_the_context() {
        let ctx = FigureContext::default();
        let problem = ctx.base_config().build().unwrap();
        let HydroModel::Rss(o) = problem.model else {
            panic!("RSS expected")
        };
        let HydroModel::Rss(want) = ctx.model else {
            panic!("RSS expected")
        };
        // The context never checks the condition (the grids do not either); all else equal.
        assert_eq!(
            RssOptions {
                check_condition: false,
                ..o
            },
            want
        );
        assert_eq!(
            (problem.viscosity, problem.segment_length, problem.coupling),
            (ctx.viscosity, ctx.segment_length, ctx.coupling)
        );
        // The paper's robot, up to its motors (the grids set the rates themselves).
        let mut paper = Robot::paper();
        for (f, g) in paper.flagella.iter_mut().zip(&problem.robot.flagella) {
            f.motor = g.motor.clone();
        }
        assert_eq!(problem.robot, paper);
        let rft = FigureContext {
            model: HydroModel::Rft(RftCoefficients::Lighthill),
            ..ctx
        };
        assert_eq!(rft.base_config().model, ModelName::RftLighthill);
    }

    #[test]
    fn a_grid_pair_is_the_robot_of_the_producers() {
        let design = normalised_design(6.4e-3, 1.0 / 3.0, 0.2, 0.0);
        let mut config = FigureContext::default().base_config();
        config.flagella = Some(pair_section(&design, 0.03));
        let (d, s) = pair_of(&config).unwrap();
        assert_eq!((d.clone(), s), (design.clone(), 0.03));
        let mut robot = config.robot().unwrap();
        for f in robot.flagella.iter_mut() {
            f.motor = Motor::Constant(0.0);
        }
        let mut want = robot_with(&design, 0.03);
        for f in want.flagella.iter_mut() {
            f.motor = Motor::Constant(0.0);
        }
        assert_eq!(robot, want);
        assert_eq!(counter_rate_of(&config).unwrap(), 20.94);
        config.spin = Some(flagella::config::SpinConfig {
            omega: Some([1.0, 2.0]),
            ..Default::default()
        });
        assert!(counter_rate_of(&config).is_err());
        config.flagella = None;
        assert!(pair_of(&config).is_err());
    }
}

/// `flagella::studies::figures::report`
mod report {

    use flagella::studies::figures::checks::{rpm_check, slope_check, torque_flat_check};
    use flagella::studies::figures::report::*;

    #[test]
    fn the_summary_table_has_a_row_per_check_with_the_paper_and_the_difference() {
        let checks = [
            slope_check(-5.8e-4, -5.8e-4),
            rpm_check(1088.0, 6.0, 866.0),
            torque_flat_check(2.25, 0.4, 0.02),
        ];
        let table = summary_table(&checks);
        assert!(table.starts_with("## Summary: agreements and disagreements with the paper"));
        assert!(
            table.contains("3 checks: 1 agrees, 1 partly, 1 disagrees."),
            "{table}"
        );
        assert!(table.contains("| figure | quantity | ours | paper | relative difference | verdict |"));
        let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| `")).collect();
        assert_eq!(rows.len(), checks.len());
        // Numbers with the paper's and their difference; a qualitative claim gets "-".
        assert!(
            rows[0].contains("| 5.800e-4 N s/rad | 6e-4 N s/rad | 3.3 % | **agrees** |"),
            "{}",
            rows[0]
        );
        assert!(
            rows[1].contains("| 1088.0 rpm | 201.6 rpm | 439.7 % | **disagrees** |"),
            "{}",
            rows[1]
        );
        assert!(
            rows[2].contains("| almost the same | - | **partly** |"),
            "{}",
            rows[2]
        );
        // Every verdict is one of the three labels.
        let labels = ["agrees", "partly", "disagrees"];
        assert!(rows
            .iter()
            .all(|r| labels.iter().any(|l| r.ends_with(&format!("**{l}** |")))));
    }
}

/// `flagella::studies::figures::set`
mod set {

    use flagella::studies::figures::figure_names;

    use flagella::studies::figures::set::*;

    #[test]
    fn selections_parse_lists_and_refuse_unknown_names() {
        let all = Selection::all();
        assert!(all.is_all() && all.names().len() == 18);
        let s = Selection::parse("fig6b_steady_vs_omega, fig4_modes,fig4_modes").unwrap();
        assert_eq!(s.names(), ["fig4_modes", "fig6b_steady_vs_omega"]);
        assert_eq!(s.label(), "fig4_modes+fig6b_steady_vs_omega");
        let whole = Selection::parse("fig7b_controlled_pitch,fig7a_thrust_vs_omega,fig4_modes").unwrap();
        assert_eq!(whole.label(), "fig4_modes+fig7");
        let long = Selection::parse(&figure_names()[1..].join(",")).unwrap();
        assert_eq!(
            long.label(),
            "fig5ab+fig5cd+fig6+fig_rss_a2_forces+fig7+reachable_directions+elastic+head_wall_drag+attitude_map"
        );
        let parts = "fig5a_thrust_map,fig5c_torque_vs_spacing,fig5d_thrust_vs_spacing,fig6a_pitch_vs_time,\
                     fig6b_steady_vs_omega,fig6c_steady_vs_radius,fig7a_thrust_vs_omega";
        let hashed = Selection::parse(parts).unwrap().label();
        assert!(hashed.starts_with("7-figures-") && hashed.len() == 26, "{hashed}");
        assert_eq!(
            Selection::parse("fig6a_pitch_vs_time").unwrap().label(),
            "fig6a_pitch_vs_time"
        );
        let groups: Vec<&str> = s.groups().iter().map(|(g, _)| g.name).collect();
        assert_eq!(groups, ["fig4", "fig6"]);
        let inset = Selection::parse("fig5cd_inset_force_ratio").unwrap();
        assert_eq!(inset.groups()[0].1, ["fig5cd_inset_force_ratio"]);
        for bad in ["fig8", "", "fig4_modes,"] {
            let e = Selection::parse(bad).unwrap_err().to_string();
            assert!(
                e.contains("unknown figure") && e.contains("fig7b_controlled_pitch"),
                "{e}"
            );
        }
    }
}
