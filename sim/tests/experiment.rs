//! The experiment runner on plain grid scenes (baseline cameras only; the
//! MTR cameras are exercised by the workspace tests on compiled maps).
use mtr_sim::env::GridEnv;
use mtr_sim::experiment::{
    CameraKind, ExperimentSpec, GridScene, Scenario, Scene, SimParams, run_experiment,
};

fn scene(name: &str) -> GridScene {
    let mut rows = vec!["#".repeat(48)];
    for r in 0..30 {
        let mut row = format!("#{}#", ".".repeat(46));
        if r % 10 == 5 {
            row.replace_range(10..14, "####");
            row.replace_range(30..33, "###");
        }
        rows.push(row);
    }
    rows.push("#".repeat(48));
    let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    GridScene {
        name: name.into(),
        env: GridEnv::from_ascii(&refs),
    }
}

fn spec(threads_seed: u64) -> ExperimentSpec {
    let cams = [CameraKind::Reactive, CameraKind::Io(5), CameraKind::Var];
    let scenarios = cams
        .iter()
        .map(|&camera| Scenario {
            env: 0,
            camera,
            targets: 12,
            speed_ratio: 0.5,
        })
        .collect();
    ExperimentSpec {
        name: "t".into(),
        scenarios,
        runs: 3,
        steps: 300,
        seed: threads_seed,
        sim: SimParams {
            r_far: 14.0,
            ..SimParams::default()
        },
    }
}

#[test]
fn rows_are_sane_and_independent_of_thread_count() {
    let s = scene("room");
    let scenes: [&dyn Scene; 1] = [&s];
    let sp = spec(11);
    let strip = |rows: Vec<mtr_sim::experiment::Row>| {
        rows.into_iter()
            .map(|r| {
                (
                    r.camera,
                    r.visibility_mean.to_bits(),
                    r.visibility_std.to_bits(),
                    r.distance_per_step.to_bits(),
                    r.violations,
                )
            })
            .collect::<Vec<_>>()
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run_experiment(&scenes, &sp, &|_, _| {}).unwrap());
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| run_experiment(&scenes, &sp, &|_, _| {}).unwrap());
    assert_eq!(one.len(), 3);
    for r in &one {
        assert!((0.0..=1.0).contains(&r.visibility_mean), "{r:?}");
        assert!(
            r.visibility_mean > 0.05,
            "camera {} sees almost nothing: {r:?}",
            r.camera
        );
        assert_eq!(r.violations, 0, "{r:?}");
        assert!(r.distance_per_step <= 0.5 + 1e-6);
        assert!(r.plan_us_median.is_finite() && r.plan_us_median > 0.0);
    }
    assert_eq!(strip(one), strip(two));
}

#[test]
fn mtr_cameras_on_a_grid_scene_are_a_clear_error() {
    let s = scene("room");
    let scenes: [&dyn Scene; 1] = [&s];
    let mut sp = spec(1);
    sp.scenarios = vec![Scenario {
        env: 0,
        camera: CameraKind::Mtr,
        targets: 5,
        speed_ratio: 0.5,
    }];
    let e = run_experiment(&scenes, &sp, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("room") && e.contains("mtr"), "{e}");
}

#[test]
fn csv_round_trips_and_combined_rows_sort_in_paper_order() {
    let s = scene("room");
    let scenes: [&dyn Scene; 1] = [&s];
    let sp = spec(3);
    let rows = run_experiment(&scenes, &sp, &|_, _| {}).unwrap();
    let text = mtr_sim::report::csv(&rows);
    let mut back = mtr_sim::report::parse_csv(&text).unwrap();
    assert_eq!(mtr_sim::report::csv(&back), text);
    back.reverse();
    mtr_sim::report::sort_rows(&mut back);
    assert_eq!(mtr_sim::report::csv(&back), text);
    assert!(
        mtr_sim::report::parse_csv("env,camera\nx,y\n")
            .unwrap_err()
            .contains("targets")
    );
}

/// A CSV that a run cannot have written is refused with the line and the
/// column, whatever is wrong in it (regression: a line cut short read as
/// "0 runs × 0 steps" and NaN, a visibility of −1 was shown, a header
/// alone gave an empty table). Each case changes one field of a real
/// run's CSV; the CSV itself parses.
#[test]
fn a_csv_no_run_could_write_is_refused() {
    let s = scene("room");
    let scenes: [&dyn Scene; 1] = [&s];
    let rows = run_experiment(&scenes, &spec(1), &|_, _| {}).unwrap();
    let text = mtr_sim::report::csv(&rows);
    assert!(mtr_sim::report::parse_csv(&text).is_ok());
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let first = lines.next().unwrap();
    let cols: Vec<&str> = header.split(',').collect();
    let with = |name: &str, v: &str| {
        let c = cols.iter().position(|h| *h == name).unwrap();
        let mut f: Vec<String> = first.split(',').map(str::to_string).collect();
        f[c] = v.to_string();
        format!("{header}\n{}\n", f.join(","))
    };
    let short: Vec<&str> = first.split(',').take(3).collect();
    let cases: Vec<(String, &str)> = vec![
        (format!("{header}\n"), "no data lines"),
        (
            format!("{header}\n{}\n", short.join(",")),
            "line 2: expected",
        ),
        (format!("{header}\n{first},1\n"), "line 2: expected"),
        (with("visibility_mean", "-1"), "visibility_mean"),
        (with("visibility_mean", "1.5"), "visibility_mean"),
        (with("visibility_mean", "NaN"), "visibility_mean"),
        (with("visibility_std", "-0.1"), "visibility_std"),
        (with("speed_ratio", "NaN"), "speed_ratio"),
        (with("speed_ratio", "0"), "speed_ratio"),
        (with("runs", "0"), "runs"),
        (with("steps", "2.5"), "steps"),
        (with("targets", ""), "targets"),
        (with("env", ""), "env"),
        (with("camera", " "), "camera"),
        (with("plan_us_median", "-3"), "plan_us_median"),
        (with("seen_step_fraction", "1.2"), "seen_step_fraction"),
        (with("distance_per_step", "-1"), "distance_per_step"),
        (with("runs_lost", "x"), "runs_lost"),
    ];
    for (csv, says) in &cases {
        let e = mtr_sim::report::parse_csv(csv).expect_err(says);
        assert!(e.contains(says), "{says}: {e}");
    }
    // An optional column left empty (as an older version wrote) is not an error.
    assert!(mtr_sim::report::parse_csv(&with("camera_accel_p95", "")).is_ok());
    // A map's name with a comma, a quote or a line break, as the writer
    // quotes it, reads back (regression: the reader split on every comma).
    let mut named = rows.clone();
    for (r, name) in named
        .iter_mut()
        .zip(["a,b", "say \"x\"", "two\nlines"].iter().cycle())
    {
        r.env = name.to_string();
    }
    let text = mtr_sim::report::csv(&named);
    let back = mtr_sim::report::parse_csv(&text).expect("quoted names");
    assert_eq!(mtr_sim::report::csv(&back), text);
    let open_quote = format!("{header}\n\"a,{}\n", first.split_once(',').unwrap().1);
    let e = mtr_sim::report::parse_csv(&open_quote).unwrap_err();
    assert!(e.contains("not closed"), "{e}");
}

/// `mtrc experiment --combine` builds its tables from CSV files. With four
/// decimals in the CSV, a mean of 0.21753 was written 0.2175 and shown
/// 0.217 in the combined table but 0.218 in the direct one (seen in the
/// Fig. 6 IO rows). Six decimals were not enough either: a p99 planning
/// time written 23.15 showed 23.2 combined and 23.1 direct (a CI run). The
/// CSV now writes every number in full. The test sets values one rounding
/// short of a displayed digit's edge; the other times are the measured
/// ones, whatever they happen to be.
#[test]
fn combined_table_shows_the_same_digits_as_the_direct_one() {
    let s = scene("room");
    let scenes: [&dyn Scene; 1] = [&s];
    let mut rows = run_experiment(&scenes, &spec(3), &|_, _| {}).unwrap();
    for (i, r) in rows.iter_mut().enumerate() {
        r.visibility_mean = [0.21753, 0.05953, 0.9137498][i % 3];
        r.visibility_std = [0.05953, 0.0864, 0.21753][i % 3];
        // Values one rounding short of a displayed digit's edge.
        r.plan_us_p99 = [23.1496, 1.234996, 149.4996][i % 3];
        r.distance_per_step = [0.12349, 0.0304999, 0.5][i % 3];
    }
    let back = mtr_sim::report::parse_csv(&mtr_sim::report::csv(&rows)).unwrap();
    let sweep = mtr_sim::experiment::Sweep::None;
    assert_eq!(
        mtr_sim::report::markdown("t", &back, sweep),
        mtr_sim::report::markdown("t", &rows, sweep)
    );
    assert!(mtr_sim::report::markdown("t", &back, sweep).contains("0.218 ± 0.060"));
}

#[test]
fn select_cameras_narrows_a_preset_and_adds_the_oracle() {
    use mtr_sim::experiment::{CameraKind, preset, select_cameras};
    let (sc, _) = preset("fig8b", 2, true).unwrap();
    // 2 environments × 3 speed ratios, cameras in table order whatever the
    // order asked for.
    let got = select_cameras(sc.clone(), &[CameraKind::Oracle, CameraKind::Mtr]);
    assert_eq!(got.len(), 2 * 3 * 2);
    assert_eq!(got[0].camera, CameraKind::Mtr);
    assert_eq!(got[1].camera, CameraKind::Oracle);
    assert_eq!((got[2].env, got[2].speed_ratio), (0, 1.0));
    assert_eq!(got.last().unwrap().env, 1);
    // Nothing asked: the preset as it is.
    assert_eq!(select_cameras(sc.clone(), &[]), sc);
}
