use super::compute::hexagonal_constant;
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
        kick_window: 50,
        bound_neighbours: 10,
        bound_max_iterations: 1000,
        bound_patience: 10,
        fit_min_n: 50,
        nn_excess_min_n: 50,
        nn_excess_band: [7.0, 10.0],
        figure_n: 200,
        record_max_n: 200,
        start_sensitivity_n: vec![100],
        start_sensitivity_count: 4,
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
        ("exact_max_n", |p| p.exact_max_n = 20),
        ("fit_min_n", |p| p.fit_min_n = 190),
        ("nn_excess_band", |p| p.nn_excess_band = [10.0, 7.0]),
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
