//! Prints the max-start-distance grid for the default config (a development
//! aid; the pipeline stage is the real consumer).
//! Args: [n_drones] [xi_step] [rows] [step_min] [cone_deg].

use std::time::Instant;

use turret_sim::search::Job;
use turret_sim::{Formation, SimConfig, grid, sweep};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut cfg = SimConfig::default();
    if let Some(n) = args.get(1).and_then(|a| a.parse().ok()) {
        cfg.formation.n = n;
    }
    if let Some(rows) = args.get(3).and_then(|a| a.parse().ok()) {
        cfg.formation.rows = rows;
    }
    if let Some(s) = args.get(4).and_then(|a| a.parse().ok()) {
        cfg.search.step_min = s;
    }
    if let Some(c) = args.get(5).and_then(|a| a.parse::<f64>().ok()) {
        cfg.repulsion.cone = c.to_radians();
    }
    let step: f64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(0.1);
    let xis: Vec<f64> = (0..=(1.0 / step).round() as usize)
        .map(|k| k as f64 * step)
        .collect();
    let jobs: Vec<Job> = grid(&Formation::ALL, &xis)
        .into_iter()
        .map(|c| (&cfg, c))
        .collect();
    let start = Instant::now();
    let results = sweep(&jobs, true, &|| ());
    let elapsed = start.elapsed().as_secs_f64();
    let trials: usize = results.iter().map(|r| r.trials.len()).sum();
    let drone_steps: u64 = results
        .iter()
        .flat_map(|r| &r.trials)
        .map(|t| t.drone_steps)
        .sum();
    println!(
        "{} cases, {trials} engagements, {drone_steps} drone-steps in {elapsed:.2} s",
        results.len()
    );
    for r in &results {
        let last = r.trials.last().map(|t| t.outcome.name()).unwrap_or("-");
        println!(
            "{:<14} {:<9} xi={:.1}  d_max={:7.2}  trials={:2}  last={last}",
            r.case.formation.name(),
            r.case.strategy.name(),
            r.case.xi,
            r.max_distance,
            r.trials.len()
        );
    }
}
