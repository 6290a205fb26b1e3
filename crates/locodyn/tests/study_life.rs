//! Bearing life for maintenance decisions, on cheap cases (the locomotive with linear motor
//! bearings and 0.2–0.3 s runs): the spread over track seeds, duty profiles by Miner's rule and
//! the flat-limit search.

use std::path::Path;

use locodyn::study::{self, DutyProfile, FlatLimitSpec, Row, Status, duty_life, life_stats};

/// Linear motor bearings, short runs.
const CHEAP: [&str; 4] = [
    "vehicle.locomotive.motor_bearings.model=linear",
    "run.duration_s=0.25",
    "run.settle_time_s=0.05",
    "run.speed_kmh=80",
];

fn spec(text: &str) -> study::StudySpec {
    study::parse_study(text, "(test)", Path::new("."), &|p| {
        std::fs::read_to_string(p)
    })
    .unwrap()
}

fn set_line() -> String {
    CHEAP
        .iter()
        .map(|s| format!("\"{s}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

fn run(text: &str) -> (study::Plan, Vec<Row>) {
    let plan = study::expand(&spec(text), &[], None).unwrap();
    let rows = study::run(&plan, 2, &|_| Ok(Default::default()));
    assert!(rows.iter().all(|r| r.status == Status::Ok));
    (plan, rows)
}

fn life(r: &Row, id: &str) -> f64 {
    r.metrics
        .bearings
        .iter()
        .find(|b| b.id == id)
        .and_then(|b| b.lp_life_km)
        .unwrap()
}

/// Deterministic standard normal samples (xorshift64* and the Box–Muller transform).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        // Top 53 bits, in (0, 1].
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The estimator on samples of known scatter: for independent lives of standard deviation σ,
/// sem² = s²/N has expectation σ²/N exactly (s² is unbiased), so the mean of sem² over R
/// replicate sets falls by 4 from N = 5 to 4N = 20 seeds. For normal samples Var(s²) =
/// 2σ⁴/(N − 1) (any statistics text, the χ² distribution), so the mean over R sets has a
/// relative standard deviation √(2/((N − 1)R)); the bounds are 4.5 of those (two-sided
/// probability below 1e-5). An estimator with s/N, or with n instead of n − 1 in s, fails.
#[test]
fn standard_error_estimator_falls_as_one_over_root_n() {
    let (sigma, mean, reps) = (1.0e5, 1.0e6, 4000usize);
    let mut rng = Normal(0x9E37_79B9_7F4A_7C15);
    let mut mean_sem2 = |n: usize| {
        let mut acc = 0.0;
        for _ in 0..reps {
            let lives: Vec<Option<f64>> =
                (0..n).map(|_| Some(mean + sigma * rng.sample())).collect();
            acc += life_stats(&lives).unwrap().sem_km.unwrap().powi(2);
        }
        acc / reps as f64
    };
    let rel_sd = |n: usize| (2.0 / ((n - 1) as f64 * reps as f64)).sqrt();
    let (n, m) = (5usize, 20usize);
    let (se2_n, se2_m) = (mean_sem2(n), mean_sem2(m));
    for (k, se2) in [(n, se2_n), (m, se2_m)] {
        let dev = se2 / (sigma * sigma / k as f64) - 1.0;
        println!(
            "N = {k}: mean sem² / (σ²/N) − 1 = {dev:.4} (bound {:.4})",
            4.5 * rel_sd(k)
        );
        assert!(dev.abs() < 4.5 * rel_sd(k), "N = {k}: {dev}");
    }
    let ratio = se2_n / se2_m;
    let tol = 4.5 * (rel_sd(n).powi(2) + rel_sd(m).powi(2)).sqrt();
    println!("sem²(5)/sem²(20) = {ratio:.4} (1/√N: 4 ± {:.3})", 4.0 * tol);
    assert!((ratio / 4.0 - 1.0).abs() < tol, "{ratio}");
}

/// On the model: the standard error of an N-seed mean is s/√N only if the seeds are
/// independent track samples. 32 seeds in G = 4 groups of N = 8: the one-way analysis of
/// variance ratio F = N·var(group means)/(pooled within-group variance) follows F(3, 28)
/// when the group means scatter as s/√N; its 0.5 % and 99.5 % quantiles are 0.0235 and 5.32
/// (scipy.stats.f.ppf(0.005, 3, 28) = 0.02352 and f.ppf(0.995, 3, 28) = 5.317, SciPy 1.x).
/// Means that did not average (seeds repeating one track) give F ≈ N = 8 and fail.
#[test]
fn seed_means_scatter_as_one_over_root_n() {
    let text = format!(
        "name = \"seeds\"\nseeds = 32\nseed = 11\nset = [{}, \"irregularity.kind=spectrum\"]\n[grid]\n\"defects.0.length_mm\" = [30]\n",
        set_line()
    );
    let (_, rows) = run(&text);
    let lives: Vec<f64> = rows.iter().map(|r| life(r, "1-de")).collect();
    let stats = |v: &[f64]| life_stats(&v.iter().map(|x| Some(*x)).collect::<Vec<_>>()).unwrap();
    let all = stats(&lives);
    assert!(all.cv.unwrap() > 1e-4, "the seeds change the life: {all:?}");
    let n = 8usize;
    let groups: Vec<_> = lives.chunks(n).map(stats).collect();
    let within = groups
        .iter()
        .map(|g| (g.sem_km.unwrap() * (n as f64).sqrt()).powi(2))
        .sum::<f64>()
        / groups.len() as f64;
    let means: Vec<f64> = groups.iter().map(|g| g.mean_km).collect();
    let between = n as f64 * (stats(&means).sem_km.unwrap() * (groups.len() as f64).sqrt()).powi(2);
    let f = between / within;
    println!(
        "cv {:.3e}, SE(32) {:.4e} km, F(3, 28) = {f:.3} (99 % band 0.0235–5.32)",
        all.cv.unwrap(),
        all.sem_km.unwrap()
    );
    assert!((0.0235..=5.32).contains(&f), "F = {f}");
}

/// A one-bin duty profile is the single run; a two-bin time-share profile is the Miner
/// combination by hand: distance shares sᵢ = tᵢvᵢ/Σtⱼvⱼ and L = 1/Σ sᵢ/Lᵢ.
#[test]
fn duty_profiles_combine_by_miner() {
    let text = format!(
        "name = \"duty\"\nset = [{}, \"irregularity.kind=none\"]\n[grid]\n\"run.speed_kmh\" = [40, 80]\n",
        set_line()
    );
    let (plan, rows) = run(&text);
    let keys = &plan.manifest.keys;
    let profile = |t: &str| -> DutyProfile {
        study::parse_duty(&toml::from_str::<toml::Value>(t).unwrap()).unwrap()
    };
    let one = duty_life(
        &profile("annual_km = 200000\nbin = [{ share = 1, where = { \"run.speed_kmh\" = 80 } }]"),
        keys,
        &rows,
    )
    .unwrap();
    let l80 = life(&rows[1], "1-de");
    let l40 = life(&rows[0], "1-de");
    let b = one.bearings.iter().find(|b| b.bearing == "1-de").unwrap();
    assert!((b.life_km[0].unwrap() / l80 - 1.0).abs() < 1e-12);
    assert!((b.life_years[0].unwrap() - l80 / 2e5).abs() < 1e-9 * l80);
    let two = duty_life(
        &profile(
            "basis = \"time\"\nbin = [{ share = 0.25, where = { \"run.speed_kmh\" = 40 } }, { share = 0.75, where = { \"run.speed_kmh\" = 80 } }]",
        ),
        keys,
        &rows,
    )
    .unwrap();
    let (s40, s80) = (10.0 / 70.0, 60.0 / 70.0);
    let hand = 1.0 / (s40 / l40 + s80 / l80);
    let b = two.bearings.iter().find(|b| b.bearing == "1-de").unwrap();
    println!(
        "L40 {l40} km, L80 {l80} km, mix {} km, hand {hand} km",
        b.life_km[0].unwrap()
    );
    assert!((b.life_km[0].unwrap() / hand - 1.0).abs() < 1e-12);
    assert!((two.bins[0].distance_share - s40).abs() < 1e-15);
    // The critical bearing of the mix has the shortest service life.
    let crit = two.critical[0].clone().unwrap();
    let min = two
        .bearings
        .iter()
        .filter_map(|b| b.life_km[0])
        .fold(f64::INFINITY, f64::min);
    let c = two.bearings.iter().find(|b| b.bearing == crit).unwrap();
    assert_eq!(c.life_km[0], Some(min));
    // A bin that selects no grid point is named.
    let e = duty_life(
        &profile("bin = [{ share = 1, where = { \"run.speed_kmh\" = 70 } }]"),
        keys,
        &rows,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("duty.bin[0].where"), "{e}");
}

/// The flat-limit bracket contains the crossing of the life ratio found on a fine grid of flat
/// lengths, and the limit rises as the allowed life fraction falls.
#[test]
fn flat_limit_bracket_holds_the_grid_crossing() {
    let base = "[[defects]]\nkind = \"rounded-flat\"\nwheel = 1\nlength_mm = 30\n";
    let mut set: Vec<String> = CHEAP.iter().map(|s| s.to_string()).collect();
    set.push("irregularity.kind=none".into());
    let spec = FlatLimitSpec {
        speeds_kmh: vec![80.0],
        fractions: vec![0.9, 0.5],
        tolerance_mm: 1.0,
        max_mm: 120.0,
        ..FlatLimitSpec::default()
    };
    let res = study::find_flat_limits(&spec, base, &set, 1, &|_| Ok(Default::default()), &|_| {})
        .unwrap();
    // The fine grid: every 5 mm up to 120 mm, critical-bearing life over the healthy one.
    let grid: Vec<f64> = (0..=24).map(|i| 5.0 * i as f64).collect();
    let cases: Vec<locodyn::case::Case> = grid
        .iter()
        .map(|l| {
            let mut o = set.clone();
            o.push(format!("defects.0.length_mm={l}"));
            study::build_case(base, &o).unwrap()
        })
        .collect();
    let min_life = |c: &locodyn::case::Case| {
        let s = study::run_case(c, &|_| Ok(Default::default())).unwrap();
        s.bearings
            .iter()
            .map(|b| b.lundberg_palmgren.life_km)
            .fold(f64::INFINITY, f64::min)
    };
    let lives: Vec<f64> = cases.iter().map(min_life).collect();
    let r: Vec<f64> = lives.iter().map(|l| l / lives[0]).collect();
    println!("grid ratios: {r:?}");
    let mut limits = Vec::new();
    for l in &res.limits {
        let b = l.bracket;
        let hi = b.hi_mm.expect("the fraction is reached");
        println!(
            "fraction {}: bracket [{}, {hi}] mm, limit {:?} mm, {} evaluations, bearing {:?}",
            l.fraction, b.lo_mm, l.limit_mm, b.evaluations, l.bearing
        );
        assert!(hi - b.lo_mm <= spec.tolerance_mm);
        // A grid crossing (r > f at g_k, r ≤ f at g_k+1) whose interval meets the bracket.
        let hit = (0..grid.len() - 1).any(|k| {
            r[k] > l.fraction && r[k + 1] <= l.fraction && grid[k] <= hi && b.lo_mm <= grid[k + 1]
        });
        assert!(
            hit,
            "no grid crossing of {} meets [{}, {hi}]",
            l.fraction, b.lo_mm
        );
        limits.push(l.limit_mm.unwrap());
    }
    assert!(limits[1] > limits[0], "{limits:?}");
    // The healthy run is the grid's 0 mm case.
    assert!((res.limits[0].healthy_life_km / lives[0] - 1.0).abs() < 1e-12);
}

/// A study case keeps only its summary (no time history, spectra or figure data), and that
/// summary is the one a full run gives: same statistics and lives, apart from the wall time.
#[test]
fn summary_only_study_case_equals_a_full_run() {
    let case = locodyn::case::Case::from_toml_str(
        "[vehicle.locomotive.motor_bearings]\nmodel = \"linear\"\n",
        &["run.duration_s=0.3".into(), "run.settle_time_s=0.1".into()],
    )
    .unwrap();
    let lean = study::run_case(&case, &|_| Ok(Default::default())).unwrap();
    let mut sim = locodyn::simulation::Simulation::from_case(&case, &Default::default()).unwrap();
    let full = locodyn::summary::Summary::new(&case, &sim.run(&mut |_| {}).unwrap());
    let strip = |s: &locodyn::summary::Summary| {
        let mut v = serde_json::to_value(s).unwrap();
        v.as_object_mut().unwrap().remove("performance");
        v
    };
    assert_eq!(strip(&lean), strip(&full));
}

/// A study stopped from another thread ends with `Interrupted` instead of a table, whether the
/// flag was raised before the start (no case runs) or while a case runs (the case stops at its
/// next check, every 256 steps, and no further case starts).
#[test]
fn a_raised_stop_flag_ends_the_study_as_interrupted() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let text = format!(
        "name = \"stop\"\nset = [{}]\n[grid]\n\"run.speed_kmh\" = [60, 70, 80]\n",
        set_line()
    );
    let plan = study::expand(&spec(&text), &["run.duration_s=5".into()], None).unwrap();
    let stop = Arc::new(AtomicBool::new(true));
    let result = study::run_until(&plan, 1, &|_| Ok(Default::default()), &stop);
    assert!(matches!(result, Err(locodyn::Error::Interrupted { .. })));
    stop.store(false, Ordering::Relaxed);
    let raiser = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_millis(300));
            stop.store(true, Ordering::Relaxed);
        })
    };
    let result = study::run_until(&plan, 1, &|_| Ok(Default::default()), &stop);
    raiser.join().unwrap();
    assert!(matches!(result, Err(locodyn::Error::Interrupted { .. })));
}
