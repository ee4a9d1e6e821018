use std::collections::BTreeMap;

use rand::{RngExt, SeedableRng};
use turret_pipeline::claims::{Status, judge};
use turret_pipeline::config::{Profile, StageConfig};
use turret_shp::{Metric, ShpPath};

use super::compute::{Job, hexagonal_constant, instances};
use super::row::Row;
use super::*;

fn quick() -> Params {
    Params {
        point_sets: vec![PointSet::Fibonacci, PointSet::Lloyd],
        metric: MetricName::Geodesic,
        n_min: 2,
        n_dense_max: 20,
        n_max: 200,
        n_log_count: 10,
        lloyd_tolerance: 1e-4,
        lloyd_max_iterations: 1000,
        exact_max_n: 12,
        heuristic_neighbours: 10,
        heuristic_kicks_per_point: 5,
        heuristic_min_kicks: 200,
        fibonacci_or_opt: true,
        fibonacci_kicks_per_point: 3.75,
        fibonacci_min_kicks: 150,
        kick_window: 50,
        heuristic_lk_depth: 12,
        heuristic_quadrant_neighbours: 1,
        bound_neighbours: 10,
        bound_max_iterations: 1000,
        bound_patience: 10,
        branch_cut_max_n: 300,
        lloyd_branch_cut_max_n: 100,
        branch_cut_node_limit: 1000,
        branch_cut_tolerance: 1e-9,
        proven_up_to: 218,
        fit_min_n: 50,
        nn_excess_min_n: 50,
        nn_excess_band: [7.0, 10.0],
        figure_n: 200,
        record_max_n: 200,
        start_sensitivity_n: vec![100],
        start_sensitivity_count: 4,
        bootstrap_resamples: 2000,
        bootstrap_level: 0.95,
        off_sphere_radii: [0.2, 50.0],
        cap_fractions: vec![0.5, 0.25],
        upper_limit_n: vec![50, 100, 200],
        confined_excess_band: [-0.02, 0.05],
    }
}

#[test]
fn bad_params_name_their_field() {
    assert!(quick().validate().is_ok());
    let cases: &[turret_pipeline::testing::BrokenRule<Params>] = &[
        ("point_sets", |p| p.point_sets = vec![PointSet::Lloyd]),
        ("n_min", |p| p.n_min = 1),
        ("n_max", |p| p.n_max = 10),
        ("lloyd_tolerance", |p| p.lloyd_tolerance = f64::NAN),
        ("fibonacci_kicks_per_point", |p| {
            p.fibonacci_kicks_per_point = f64::NAN
        }),
        ("fibonacci_kicks_per_point", |p| {
            p.fibonacci_kicks_per_point = -1.0
        }),
        ("fibonacci_min_kicks", |p| {
            p.fibonacci_min_kicks = usize::MAX
        }),
        ("exact_max_n", |p| p.exact_max_n = 20),
        ("branch_cut_max_n", |p| p.branch_cut_max_n = 10_000),
        ("lloyd_branch_cut_max_n", |p| {
            p.lloyd_branch_cut_max_n = 10_000
        }),
        ("branch_cut_node_limit", |p| p.branch_cut_node_limit = 0),
        ("branch_cut_tolerance", |p| {
            p.branch_cut_tolerance = f64::NAN
        }),
        ("branch_cut_tolerance", |p| p.branch_cut_tolerance = 0.0),
        ("branch_cut_tolerance", |p| p.branch_cut_tolerance = 0.01),
        ("proven_up_to", |p| p.proven_up_to = 301),
        ("fit_min_n", |p| p.fit_min_n = 190),
        ("nn_excess_band", |p| p.nn_excess_band = [10.0, 7.0]),
        ("bootstrap_resamples", |p| p.bootstrap_resamples = 10),
        ("bootstrap_level", |p| p.bootstrap_level = f64::NAN),
        ("bootstrap_level", |p| p.bootstrap_level = 1.0),
        ("off_sphere_radii", |p| p.off_sphere_radii = [0.0, 50.0]),
        ("off_sphere_radii", |p| p.off_sphere_radii = [5.0, 2.0]),
        ("off_sphere_radii", |p| p.off_sphere_radii = [0.2, f64::NAN]),
        ("cap_fractions", |p| p.cap_fractions = vec![]),
        ("cap_fractions", |p| p.cap_fractions = vec![0.5, 1.0]),
        ("cap_fractions", |p| p.cap_fractions = vec![f64::NAN]),
        ("upper_limit_n", |p| p.upper_limit_n = vec![]),
        ("upper_limit_n", |p| p.upper_limit_n = vec![50, 1]),
        ("upper_limit_n", |p| p.upper_limit_n = vec![10; 21]),
        ("confined_excess_band", |p| {
            p.confined_excess_band = [0.05, -0.02]
        }),
        ("confined_excess_band", |p| {
            p.confined_excess_band = [f64::NAN, 0.05]
        }),
    ];
    turret_pipeline::testing::assert_rejects_each(&quick(), cases);
}

#[test]
fn n_grid_is_dense_then_log_spaced() {
    let g = quick().n_grid();
    assert_eq!(&g[..19], &(2..=20).collect::<Vec<_>>()[..]);
    assert_eq!(*g.last().unwrap(), 200);
    assert!(g.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn hexagonal_constant_matches_its_definition() {
    // n hexagons of side-to-side width s tile 4 pi: s = sqrt(8 pi / (sqrt 3 n)).
    let n = 1234.0;
    let s = (4.0 * std::f64::consts::PI / (n * 3f64.sqrt() / 2.0)).sqrt();
    assert!((n * s - hexagonal_constant() * n.sqrt()).abs() < 1e-9);
}

/// The shipped TOML's params for `profile`, and its claim `id`.
fn shipped(profile: Profile, id: &str) -> (Params, turret_pipeline::claims::ClaimSpec) {
    let cfg = StageConfig::load(&turret_pipeline::testing::stage_file::<SphereShp>()).unwrap();
    let p: Params = toml::Value::Table(cfg.params_for(profile))
        .try_into()
        .unwrap();
    p.validate().unwrap();
    let spec = cfg.claims.iter().find(|c| c.id == id).unwrap().clone();
    (p, spec)
}

/// Rows whose SHP length follows `L = a n^k + b` with +-1 % seeded scatter
/// at the full sweep's fit sizes (only n and the lengths are filled in).
fn synthetic_rows(p: &Params, k: f64) -> Vec<Row> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let path = |length| ShpPath {
        order: vec![],
        length,
    };
    p.fit_sizes()
        .into_iter()
        .map(|n| {
            let l = (3.44 * (n as f64).powf(k) - 0.57) * rng.random_range(0.99..1.01);
            Row {
                point_set: PointSet::Fibonacci,
                n,
                points: vec![],
                nn: path(1.1 * l),
                shp: path(l),
                heuristic_length: l,
                lower_bound: l,
                proven_bound: l,
                proof: proof::Proof::Untried,
                lloyd: None,
                seconds: [0.0; 4],
            }
        })
        .collect()
}

/// The sqrt-fit verdict, through the stage's fit and claim and the ledger's
/// judge with the shipped criterion, for a synthetic law n^k.
fn sqrt_fit_status(k: f64) -> Status {
    let (p, spec) = shipped(Profile::Full, "sqrt-fit");
    let rows = synthetic_rows(&p, k);
    let fit = growth::fit(&p, &rows, PointSet::Fibonacci, "shp", Metric::Geodesic, 1).unwrap();
    assert_eq!(fit.count, p.fit_sizes().len());
    let got = claims::growth_law(&fit);
    judge("sphere-shp", &spec, Profile::Full, &got)
        .unwrap()
        .status
}

#[test]
fn an_n_to_the_0_55_law_fails_sqrt_fit_on_the_full_design() {
    assert!(shipped(Profile::Full, "sqrt-fit").0.fit_sizes().len() >= 20);
    // Both readings fail: the interval lies above 0.525.
    assert_eq!(sqrt_fit_status(0.55), Status::Deviates);
    assert_eq!(sqrt_fit_status(0.45), Status::Deviates);
    // The same design with the square-root law and the same scatter passes,
    // so the failure above is the exponent's.
    assert_eq!(sqrt_fit_status(0.5), Status::Reproduced);
}

#[test]
fn slope_interval_holds_the_least_squares_slope() {
    let (p, _) = shipped(Profile::Full, "sqrt-fit");
    let rows = synthetic_rows(&p, 0.5);
    let fit = growth::fit(&p, &rows, PointSet::Fibonacci, "shp", Metric::Geodesic, 1).unwrap();
    let iv = fit.slope_interval;
    assert_eq!(iv.estimate, fit.loglog_slope);
    assert!(
        iv.lo < fit.loglog_slope && fit.loglog_slope < iv.hi,
        "{iv:?}"
    );
    assert_eq!(iv.used + iv.skipped, p.bootstrap_resamples);
}

#[test]
fn jobs_are_the_sweep_then_pan_tilt_then_caps() {
    let p = quick();
    let jobs = instances(&p);
    let sweep = jobs.iter().filter(|j| matches!(j, Job::Sweep(..))).count();
    assert!(jobs[..sweep].iter().all(|j| matches!(j, Job::Sweep(..))));
    let pan_tilt: Vec<usize> = jobs
        .iter()
        .filter_map(|j| match j {
            Job::PanTilt(n) => Some(*n),
            _ => None,
        })
        .collect();
    assert_eq!(pan_tilt, p.fit_sizes());
    let caps = &jobs[sweep + pan_tilt.len()..];
    assert_eq!(
        caps.len(),
        p.upper_limit_n.len() * (1 + p.cap_fractions.len())
    );
    assert_eq!(
        caps[0],
        Job::Cap {
            fraction: 1.0,
            n: 50
        }
    );
}

#[test]
fn growth_law_figure_shows_the_slopes_the_ledger_judges() {
    // The legend's slope and interval are the judged claim's own, so a figure
    // wired to the wrong fit (say Lloyd's, or the pan-tilt NN) fails here.
    let p = turret_pipeline::testing::quick_params::<SphereShp>();
    p.validate().unwrap();
    let r = SphereShp
        .compute(&p, &turret_pipeline::testing::quick_context::<SphereShp>())
        .unwrap();
    let claims = SphereShp::claims(&p, &r);
    let fig = figures::growth_law::GrowthLawFigure::of(&r);
    let claimed: Vec<&str> = fig.families.iter().map(|f| f.claim).collect();
    assert_eq!(claimed, ["sqrt-fit", "nn-sqrt-fit", "sqrt-3d-pan-tilt"]);
    for f in &fig.families {
        let Some(Reproduced::Read(readings)) = claims.get(f.claim) else {
            panic!("{} is not a claim read under a reading", f.claim)
        };
        let Reproduced::Interval {
            estimate, lo, hi, ..
        } = readings.result
        else {
            panic!("{} is not judged by an interval", f.claim)
        };
        let iv = f.fit.slope_interval;
        assert_eq!(
            (f.fit.loglog_slope, iv.lo, iv.hi),
            (estimate, lo, hi),
            "{}",
            f.claim
        );
        // Every plotted size is a solved one, and the fitted ones are the fit's.
        let fitted = f
            .lengths
            .iter()
            .filter(|q| q.0 >= p.fit_min_n as f64)
            .count();
        assert_eq!(fitted, f.fit.count, "{}", f.claim);
    }
}

/// For each entity of the recording, the `n` values it was logged at.
fn logged_at(content: &turret_pipeline::recording_content::Content) -> BTreeMap<String, Vec<i64>> {
    let mut out: BTreeMap<String, Vec<i64>> = BTreeMap::new();
    for line in content.keys() {
        let mut words = line.split(' ');
        let entity = words.next().unwrap().trim_start_matches('/').to_string();
        let n = words
            .find_map(|w| w.strip_prefix("n="))
            .map(|n| n.parse::<i64>().unwrap());
        let at = out.entry(entity).or_default();
        at.extend(n);
        at.sort();
        at.dedup();
    }
    out
}

#[test]
fn recording_holds_the_pan_tilt_and_cap_tours_at_their_sizes() {
    let run = turret_pipeline::testing::run_quick::<SphereShp>();
    run.assert_wrote(&[
        "fig-point-sets.png",
        "fig-nn-vs-shp.png",
        "fig-growth-law.png",
        "fig-growth-law.svg",
        "fig-confined-shorter.png",
        "fig-confined-shorter.svg",
    ]);
    let rrd = run.dir.path().join("sphere-shp.rrd");
    let at = logged_at(&turret_pipeline::recording_content::read(&rrd).unwrap());
    let p = turret_pipeline::testing::quick_params::<SphereShp>();
    let ns = |v: Vec<usize>| v.into_iter().map(|n| n as i64).collect::<Vec<_>>();
    let recorded = |v: &[usize]| ns(v.iter().copied().filter(|&n| n <= p.record_max_n).collect());
    let fit = p.fit_sizes();
    assert_eq!(at["sqrt3d_pan_tilt/shp"], recorded(&fit));
    assert_eq!(at["sqrt3d_pan_tilt/points"], recorded(&fit));
    assert_eq!(at["sqrt3d_lengths/shp"], ns(fit));
    assert!(at.contains_key("sqrt3d_pan_tilt/sphere"));
    for cap in ["sphere", "cap_0_5", "cap_0_25"] {
        assert_eq!(
            at[&format!("confined_caps/{cap}/shp")],
            recorded(&p.upper_limit_n),
            "{cap}"
        );
        assert_eq!(
            at[&format!("confined_lengths/{cap}")],
            ns(p.upper_limit_n.clone()),
            "{cap}"
        );
    }
    // The older entities are still there.
    for e in [
        "fig7_point_sets/fibonacci/cells",
        "fig8_paths/lloyd/shp",
        "fig8_lengths/fibonacci/nn",
    ] {
        assert!(at.contains_key(e), "{e} missing");
    }
}

/// Every Fibonacci sweep size of the full profile up to `proven_up_to` is
/// proven optimal within a quarter of the node limit. The limit counts LP
/// relaxations, not seconds, so this holds on any machine; the margin says
/// the shipped limit is not a knife edge.
#[test]
fn full_profile_fibonacci_sizes_are_proven_well_within_the_node_limit() {
    let (p, _) = shipped(Profile::Full, "shp-proven-optimal");
    let cfg = StageConfig::load(&turret_pipeline::testing::stage_file::<SphereShp>()).unwrap();
    let ctx = turret_pipeline::compute::ComputeContext::new(
        "sphere-shp",
        Profile::Full,
        cfg.seed,
        Default::default(),
    );
    let jobs = instances(&p);
    let mut checked = 0;
    for (index, job) in jobs.iter().enumerate() {
        let Job::Sweep(PointSet::Fibonacci, n) = *job else {
            continue;
        };
        if n <= p.exact_max_n || n > p.proven_up_to {
            continue;
        }
        let row = compute::solve_instance(&p, index, &ctx).unwrap();
        assert!(row.exact(), "n = {n}: {:?}", row.proof);
        assert!(
            4 * row.proof.nodes() <= p.branch_cut_node_limit,
            "n = {n}: {} nodes of {}",
            row.proof.nodes(),
            p.branch_cut_node_limit
        );
        assert!(row.shp.length <= row.heuristic_length && row.lower_bound <= row.shp.length);
        checked += 1;
    }
    assert!(checked >= 30, "{checked} sizes");
}

/// Rows proven optimal by branch and cut, the NN path `nn_factor` times the SHP.
fn proven_rows(p: &Params, nn_factor: impl Fn(usize) -> f64) -> Vec<Row> {
    synthetic_rows(p, 0.5)
        .into_iter()
        .map(|mut r| {
            r.proof = proof::Proof::BranchCut {
                nodes: 1,
                cuts: 0,
                columns: 0,
            };
            r.nn.length = nn_factor(r.n) * r.shp.length;
            r
        })
        .collect()
}

#[test]
fn nn_not_optimal_fails_when_nn_finds_the_optimum_at_one_large_size() {
    let (p, spec) = shipped(Profile::Full, "nn-not-optimal");
    let status = |rows: &[Row]| {
        judge(
            "sphere-shp",
            &spec,
            Profile::Full,
            &claims::nn_not_optimal(&p, rows),
        )
        .unwrap()
        .status
    };
    assert_eq!(status(&proven_rows(&p, |_| 1.08)), Status::Holds);
    let one_tie = proven_rows(&p, |n| if n == p.fit_sizes()[3] { 1.0 } else { 1.08 });
    assert_eq!(status(&one_tie), Status::Fails);
    // Heuristic rows prove nothing: with no proven size the claim fails.
    let mut unproven = proven_rows(&p, |_| 1.08);
    unproven
        .iter_mut()
        .for_each(|r| r.proof = proof::Proof::Untried);
    assert_eq!(status(&unproven), Status::Fails);
}

#[test]
fn shp_proven_optimal_names_the_sizes_it_misses() {
    let (p, spec) = shipped(Profile::Full, "shp-proven-optimal");
    let mut rows = proven_rows(&p, |_| 1.08);
    let all = proof::proven_up_to(&rows);
    let verdict = |rows: &[Row], up_to| {
        judge(
            "sphere-shp",
            &spec,
            Profile::Full,
            &claims::proven_optimal(&p, rows, up_to),
        )
        .unwrap()
    };
    assert_eq!(verdict(&rows, all).status, Status::Holds);
    let missed = rows.iter().position(|r| r.n > 100).unwrap();
    rows[missed].proof = proof::Proof::NodeLimit {
        nodes: 1000,
        cuts: 5,
        columns: 50,
    };
    let n = rows[missed].n;
    let up_to = proof::proven_up_to(&rows);
    assert!(up_to < n);
    let v = verdict(&rows, up_to);
    assert_eq!(v.status, Status::Fails);
    assert!(
        v.reproduced.contains(&format!("MISSING at n = [{n}]")),
        "{}",
        v.reproduced
    );
}
