//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::studies::sweep::driver`
mod driver {
    use flagella::studies::sweep::evaluate::PointResult;
    use flagella::studies::sweep::plan::{Point, SweepPlan};
    use flagella::studies::sweep::shard::Shard;
    use flagella::studies::sweep::store::{prepare_directory, read_point, write_point};

    use flagella::FlagellaError;

    use flagella::studies::sweep::driver::*;

    #[test]
    fn a_panicking_evaluation_becomes_the_points_error() {
        let plan =
            SweepPlan::from_toml("name = \"x\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.5]\n").unwrap();
        let point = plan.point(0);
        let error = |evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync)| {
            let r = guarded(&plan, &point, evaluate);
            assert_eq!(
                (r.index, r.coordinates.as_slice(), r.outputs.len()),
                (0, &[0.5][..], 0)
            );
            r.error
        };
        assert_eq!(
            error(&|_, _| panic!("static text")).as_deref(),
            Some("evaluation panicked: static text")
        );
        assert_eq!(
            error(&|_, p| panic!("point {}", p.index)).as_deref(),
            Some("evaluation panicked: point 0")
        );
        assert_eq!(
            error(&|_, _| std::panic::panic_any(42_u8)).as_deref(),
            Some("evaluation panicked: unknown panic")
        );
        let fine = |_: &SweepPlan, p: &Point| PointResult {
            index: p.index,
            coordinates: p.coordinates.clone(),
            outputs: vec![("x".into(), 1.0)],
            error: None,
        };
        assert_eq!(guarded(&plan, &point, &fine), fine(&plan, &point));
    }

    #[test]
    fn the_order_sorts_by_cost_keeping_ties_in_index_order() {
        let mut all: Vec<usize> = vec![4, 0, 3, 1, 2];
        EvaluationOrder::Index.arrange(5, &mut all).unwrap();
        assert_eq!(all, [0, 1, 2, 3, 4]);
        let costs = EvaluationOrder::CostliestFirst(vec![1.0, 5.0, 2.0, 5.0, 0.5]);
        costs.arrange(5, &mut all).unwrap();
        assert_eq!(all, [1, 3, 2, 0, 4]);
        // A subset (a shard, the unfinished points) keeps the same relative order.
        let mut some = vec![4, 2, 0];
        costs.arrange(5, &mut some).unwrap();
        assert_eq!(some, [2, 0, 4]);
        assert_eq!(
            costs.arrange(4, &mut some).unwrap_err(),
            FlagellaError::invalid("order", "5 costs", "needs one cost per point of the sweep (4)")
        );
    }

    #[test]
    fn ordered_evaluation_starts_the_costliest_first_and_returns_index_order() {
        let plan = four_masses();
        let started = std::sync::Mutex::new(Vec::new());
        let record = |_: &SweepPlan, p: &Point| {
            started.lock().unwrap().push(p.index);
            PointResult {
                index: p.index,
                coordinates: p.coordinates.clone(),
                outputs: vec![("i".into(), p.index as f64)],
                error: None,
            }
        };
        let order = EvaluationOrder::CostliestFirst(vec![1.0, 3.0, 2.0, 4.0]);
        let results = evaluate_all_ordered(&plan, Some(1), &order, &record, &|_| {}).unwrap();
        assert_eq!(*started.lock().unwrap(), [3, 1, 2, 0]);
        let indices: Vec<usize> = results.iter().map(|r| r.index).collect();
        assert_eq!(indices, [0, 1, 2, 3]);
        assert_eq!(
            results,
            evaluate_all(&plan, Some(2), &record, &|_| {}).unwrap(),
            "the order changes nothing but the schedule"
        );
    }

    /// Two workers take the points from one queue in the given order: the `k`-th point to
    /// start is at most one place behind in the order (the other worker may have taken its
    /// point a moment earlier without having started it yet). A split of the list in halves
    /// (a plain `par_iter`) starts the second worker in the middle of the order. Each
    /// evaluation sleeps 2 ms so that both workers are busy from the start (nothing is
    /// timed).
    #[test]
    fn two_workers_start_the_points_in_the_given_order() {
        let masses: Vec<String> = (1..=12).map(|i| format!("{}", 0.1 * i as f64)).collect();
        let plan = SweepPlan::from_toml(&format!(
            "name = \"x\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [{}]\n",
            masses.join(", ")
        ))
        .unwrap();
        // Costliest first: 5, 11, 0, 6, ... (a scrambled order, not the index order).
        let costs: Vec<f64> = (0..12).map(|i| ((i * 7 + 1) % 12) as f64).collect();
        let order = EvaluationOrder::CostliestFirst(costs);
        let mut expected: Vec<usize> = (0..12).collect();
        order.arrange(12, &mut expected).unwrap();
        let started = std::sync::Mutex::new(Vec::new());
        let record = |_: &SweepPlan, p: &Point| {
            started.lock().unwrap().push(p.index);
            std::thread::sleep(std::time::Duration::from_millis(2));
            evaluate_plain(p)
        };
        let results = evaluate_all_ordered(&plan, Some(2), &order, &record, &|_| {}).unwrap();
        assert_eq!(results.len(), 12);
        let started = started.into_inner().unwrap();
        for (k, i) in started.iter().enumerate() {
            let place = expected.iter().position(|e| e == i).unwrap();
            assert!(
                place <= k + 1,
                "start {k} was point {i}, place {place} of {expected:?}: {started:?}"
            );
        }
    }

    #[test]
    fn the_local_pool_has_the_requested_threads() {
        assert_eq!(local_pool(Some(3)).unwrap().current_num_threads(), 3);
        assert_eq!(
            local_pool(Some(0)).unwrap_err(),
            FlagellaError::invalid("threads", 0, "must be at least 1")
        );
    }

    #[test]
    fn stale_temporaries_of_the_shard_are_removed_and_nothing_else() {
        let dir = crate::common::fresh_temp_dir("sweep-driver");
        let plan = four_masses();
        let me = std::process::id();
        let files = [
            ".point_000000.json.tmp.1".to_string(),  // shard 0/2: removed
            ".point_000002.json.tmp.77".to_string(), // shard 0/2: removed
            ".point_000001.json.tmp.1".to_string(),  // shard 1/2: kept
            format!(".point_000002.json.tmp.{me}"),  // this process: kept
            "point_000002.json.tmp.1".to_string(),   // the naming before `atomic::write`: kept
            ".point_000000.json.tmp.x".to_string(),  // no pid: kept
            ".results.csv.tmp.1".to_string(),        // not a point: kept
            "notes.txt".to_string(),
        ];
        // Point 2 is finished (skipped: its temporary of this process stays).
        prepare_directory(&dir, &plan).unwrap();
        let done = PointResult {
            index: 2,
            coordinates: vec![0.3],
            outputs: vec![("y".into(), 2.0)],
            error: None,
        };
        write_point(&dir, &plan, &done).unwrap();
        for f in &files {
            std::fs::write(dir.join("points").join(f), b"x").unwrap();
        }
        let options = SweepOptions {
            shard: Shard::new(0, 2).unwrap(),
            threads: Some(1),
            ..SweepOptions::default()
        };
        let skip = |plan: &SweepPlan, p: &Point| PointResult {
            index: p.index,
            coordinates: p.coordinates.clone(),
            outputs: Vec::new(),
            error: Some(format!("not evaluated ({} points)", plan.len())),
        };
        let report = run_sweep_with(&plan, &dir, &options, &skip, &|_| {}).unwrap();
        assert_eq!(
            report,
            SweepReport {
                total: 4,
                in_shard: 2,
                skipped: 1,
                computed: 1,
                errors: 1
            }
        );
        let mut left: Vec<String> = std::fs::read_dir(dir.join("points"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mut expected: Vec<String> = files[2..].to_vec();
        expected.extend(["point_000000.json".to_string(), "point_000002.json".to_string()]);
        expected.sort();
        assert_eq!(left, expected);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_interrupted_sweep_keeps_its_finished_points_and_writes_no_stopped_one() {
        let dir = crate::common::fresh_temp_dir("sweep-interrupt");
        let plan = four_masses();
        // Point 1 is stopped by the interruption it requests; point 0 finished before it.
        let evaluate = |_: &SweepPlan, p: &Point| {
            if p.index == 1 {
                flagella::interrupt::current().unwrap().request();
            }
            PointResult {
                index: p.index,
                coordinates: p.coordinates.clone(),
                outputs: vec![("y".into(), 1.0)],
                error: (p.index == 1).then(|| "interrupted".to_string()),
            }
        };
        let options = SweepOptions {
            shard: Shard::ALL,
            threads: Some(1),
            ..SweepOptions::default()
        };
        let token = flagella::interrupt::Interrupt::new();
        let result = flagella::interrupt::within(&token, || {
            run_sweep_with(&plan, &dir, &options, &evaluate, &|_| {})
        });
        assert_eq!(result, Err(FlagellaError::Interrupted));
        assert!(read_point(&dir, plan.hash(), 0).is_some());
        for i in 1..4 {
            assert!(read_point(&dir, plan.hash(), i).is_none(), "point {i}");
        }
        // Resuming without the interruption computes the others.
        let report = run_sweep_with(
            &plan,
            &dir,
            &options,
            &|_, p| PointResult {
                error: None,
                ..evaluate_plain(p)
            },
            &|_| {},
        )
        .unwrap();
        assert_eq!((report.skipped, report.computed), (1, 3));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A sweep of the head mass over four values (point `i` has mass `0.1 (i + 1)` kg).
    fn four_masses() -> SweepPlan {
        SweepPlan::from_toml("name = \"x\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.1, 0.2, 0.3, 0.4]\n")
            .unwrap()
    }

    fn evaluate_plain(p: &Point) -> PointResult {
        PointResult {
            index: p.index,
            coordinates: p.coordinates.clone(),
            outputs: vec![("y".into(), 1.0)],
            error: None,
        }
    }
}

/// `flagella::studies::sweep::evaluate`
mod evaluate {
    use flagella::config::RunConfig;
    use flagella::studies::sweep::config::Quantity;
    use flagella::studies::sweep::plan::SweepPlan;

    use flagella::studies::sweep::evaluate::*;
    use flagella::FlagellaError;

    #[test]
    fn outputs_are_found_by_name() {
        let r = PointResult {
            index: 3,
            coordinates: vec![1.0],
            outputs: vec![("a".into(), 1.0), ("b".into(), f64::NAN), ("a".into(), 2.0)],
            error: None,
        };
        assert_eq!(r.output("a"), Some(1.0));
        assert!(r.output("b").unwrap().is_nan());
        assert_eq!(r.output("c"), None);
        assert_eq!(r.output("A"), None);
    }

    #[test]
    fn only_the_pivot_set_up_is_evaluated() {
        let free: RunConfig = flagella::config::from_toml_str("setup = \"free\"\n").unwrap();
        assert_eq!(
            evaluate_config(&free, Quantity::Loads, 4).unwrap_err(),
            FlagellaError::invalid("setup", "free", "sweeps evaluate the pivot set-up")
        );
    }

    #[test]
    fn an_invalid_point_records_its_error_and_no_outputs() {
        let plan = SweepPlan::from_toml(
            "name = \"x\"\nquantity = \"steady\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.1, -1.0]\n",
        )
        .unwrap();
        let point = plan.point(1);
        let expected = plan
            .config_at(&point)
            .and_then(|c| c.build().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(expected.contains("head.mass"), "{expected}");
        assert_eq!(
            evaluate_point(&plan, &point),
            PointResult {
                index: 1,
                coordinates: vec![-1.0],
                outputs: Vec::new(),
                error: Some(expected),
            }
        );
    }
}
