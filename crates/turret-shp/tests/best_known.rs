//! The best known paths of `fixtures/best_known.csv` (how they were obtained
//! is in its header): each is a valid path of the length it records, no
//! Held-Karp bound of ours lies above it, and the stage's geodesic search on
//! the Fibonacci lattice comes within 0.05 % of it where issue 25 asked; the
//! pan-tilt search is held at its present distance from it (issue 27).

use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric, ShpPath};

struct BestKnown {
    metric: Metric,
    n: usize,
    path: ShpPath,
}

fn fixture() -> Vec<BestKnown> {
    let text = include_str!("fixtures/best_known.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().expect("a header line");
    assert_eq!(header, "metric,n,length,source,both_within_1e9,order");
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 6, "{l}");
            let metric = match f[0] {
                "geodesic" => Metric::Geodesic,
                "pan-tilt" => Metric::PanTilt,
                other => panic!("unknown metric {other}"),
            };
            assert!(matches!(f[3], "lkh3" | "multistart"), "source {}", f[3]);
            BestKnown {
                metric,
                n: f[1].parse().expect("n"),
                path: ShpPath {
                    order: f[5]
                        .split(' ')
                        .map(|v| v.parse().expect("vertex"))
                        .collect(),
                    length: f[2].parse().expect("length"),
                },
            }
        })
        .collect()
}

#[test]
fn every_best_known_path_is_a_path_of_its_recorded_length() {
    let rows = fixture();
    assert_eq!(rows.len(), 32);
    for r in rows {
        let inst = Instance::new(fibonacci_sphere(r.n), r.metric);
        assert!(
            r.path.is_hamiltonian_from(0, r.n),
            "{:?} n={}",
            r.metric,
            r.n
        );
        let length = inst.path_length(&r.path.order);
        assert!(
            (length - r.path.length).abs() <= 1e-9 * length,
            "{:?} n={}: {length} recorded as {}",
            r.metric,
            r.n,
            r.path.length
        );
    }
}

#[test]
fn no_held_karp_bound_exceeds_a_best_known_path() {
    // The bound's own check (it is certified on the complete graph) against
    // paths from an independent solver; sizes up to 600 keep the test short.
    for r in fixture().into_iter().filter(|r| r.n <= 600) {
        let inst = Instance::new(fibonacci_sphere(r.n), r.metric);
        let b = held_karp_bound(&inst, 0, r.path.length, &BoundOptions::default());
        assert!(
            b.value <= r.path.length * (1.0 + 1e-12),
            "{:?} n={}: bound {} above path {}",
            r.metric,
            r.n,
            b.value,
            r.path.length
        );
    }
}

#[test]
fn the_geodesic_fibonacci_search_is_within_five_hundredths_of_a_percent_at_n_543() {
    // The stage's quick budget for geodesic Fibonacci searches (Or-opt, 0.75
    // kicks per point); before Or-opt the stage's path was 0.077 % above.
    let best = fixture()
        .into_iter()
        .find(|r| r.metric == Metric::Geodesic && r.n == 543)
        .expect("n = 543 in the fixture");
    let inst = Instance::new(fibonacci_sphere(543), Metric::Geodesic);
    for seed in 1..=3 {
        let opts = HeuristicOptions {
            kicks: 407,
            or_opt: true,
            seed,
            ..Default::default()
        };
        let h = heuristic_shp(&inst, 0, &opts);
        let excess = 100.0 * (h.length / best.path.length - 1.0);
        assert!(excess <= 0.05, "seed {seed}: {excess:.4} % above");
    }
}

#[test]
fn the_pan_tilt_search_stays_at_todays_distance_from_the_best_known_paths() {
    // A regression guard on issue 27's open goal (0.1 % of the best known at
    // every size), test-sized: the full profile's pan-tilt budget (4 kicks
    // per point, at least 500) at the fixture's sizes n <= 250, seeds 1-3.
    // Today 5 of the 39 runs are above 0.1 % (n = 129, 147, 248; worst
    // 0.46 %); the goal is none. A change to the search that lands more runs
    // above 0.1 %, or any above 0.5 %, fails here; one that lands a run
    // below a best known path shows the fixture is no longer the best known.
    let (mut above, mut runs) = (0, 0);
    for r in fixture()
        .into_iter()
        .filter(|r| r.metric == Metric::PanTilt && r.n <= 250)
    {
        let inst = Instance::new(fibonacci_sphere(r.n), Metric::PanTilt);
        for seed in 1..=3 {
            let opts = HeuristicOptions {
                kicks: (4 * r.n).max(500),
                seed,
                ..Default::default()
            };
            let h = heuristic_shp(&inst, 0, &opts);
            assert!(h.is_hamiltonian_from(0, r.n));
            let excess = 100.0 * (h.length / r.path.length - 1.0);
            assert!(excess > -1e-7, "n={} seed {seed}: {excess} % below", r.n);
            assert!(excess <= 0.5, "n={} seed {seed}: {excess:.4} % above", r.n);
            above += usize::from(excess > 0.1);
            runs += 1;
        }
    }
    assert_eq!(runs, 39);
    assert!(above <= 5, "{above} of {runs} runs above 0.1 %");
}
