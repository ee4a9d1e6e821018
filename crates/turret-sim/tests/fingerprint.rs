//! Regression fingerprint of the simulator: exact `f64` bit patterns of a
//! fixed, representative set of engagements and max-start-distance searches.
//!
//! `fingerprint.txt` was written by the simulator *before* it was optimised
//! (branch start of the speed work) and is compared line by line here, so any
//! change to the engagement loop that alters a single bit of a trajectory, a
//! kill time or a max distance fails this test. The lines come in four tiers,
//! from the most to the least sensitive:
//!
//! * `trace`: a hash of the whole state (turret, target, every drone's
//!   position and velocity, alive flags) at every step of one engagement;
//! * `engagement`: outcome, end time, kills, aim path, pan travel, drone-steps
//!   and every kill/hit event of one engagement;
//! * `search`: the max start distance of a search and every trial's distance,
//!   outcome and end time;
//! * `frames`: a hash of every recorded frame of one engagement run with
//!   frames (as the recordings are made), including the pose (thrust axis,
//!   thrust, yaw) and phases, which the other tiers do not see.
//!
//! The `frames` lines were rewritten once, when the nose's heading became a
//! unit vector instead of an angle (no `atan2` per step): the yaw then differs
//! from the angle rule by rounding, which `drone::tests` bounds by 1e-9 rad
//! over 20,000 steps; every other line stayed as it was.
//!
//! A change that is meant to alter floating-point order must still leave
//! every `search` line alone and has to say why in its commit; the failure
//! message counts the differing lines per tier to make that visible.
//!
//! To rewrite the file (only when a behaviour change is intended and argued):
//! `TURRET_SIM_FINGERPRINT=write cargo test -p turret-sim --test fingerprint`.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use turret_sim::config::{FormationConfig, SearchConfig};
use turret_sim::engagement::EventKind;
use turret_sim::turret::{KillRule, TargetRule};
use turret_sim::{
    Case, Engagement, Formation, Outcome, Setup, SimConfig, Strategy, max_start_distance, simulate,
};

/// FNV-1a over 64-bit words: a stable hash (std's `DefaultHasher` may change
/// between toolchains, which would break the committed file for no reason).
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.word(x.to_bits());
    }
}

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn outcome(o: &Outcome) -> String {
    match o {
        Outcome::TurretHit { drone } => format!("hit{drone}"),
        Outcome::AllKilled => "all-killed".into(),
        Outcome::Timeout => "timeout".into(),
    }
}

/// The configurations: the default and one change per unstated choice.
fn configs() -> Vec<(&'static str, SimConfig)> {
    let base = SimConfig::default;
    let with = |f: fn(&mut SimConfig)| {
        let mut c = base();
        f(&mut c);
        c
    };
    vec![
        ("default", base()),
        (
            "tilt-limits",
            with(|c| c.turret.tilt_limits = Some((-25f64.to_radians(), 85f64.to_radians()))),
        ),
        (
            "geodesic",
            with(|c| c.turret.target_rule = TargetRule::Geodesic),
        ),
        ("range", with(|c| c.turret.target_rule = TargetRule::Range)),
        ("retarget", with(|c| c.turret.retarget_every_step = true)),
        ("cone-pi4", with(|c| c.repulsion.cone = PI / 4.0)),
        ("force-balance", with(|c| c.repulsion.full_effort = false)),
        (
            "miss-distance",
            with(|c| c.turret.kill_rule = KillRule::MissDistance { radius: 0.5 }),
        ),
        (
            "kill-tol-half-deg",
            with(|c| {
                c.turret.kill_rule = KillRule::Angular {
                    tolerance: 0.5f64.to_radians(),
                }
            }),
        ),
        (
            "jitter",
            with(|c| {
                c.formation.jitter = 0.5;
                c.formation.seed = 3;
            }),
        ),
        (
            "indirect-variant",
            with(|c| {
                c.indirect.horizontal_unit_offset = true;
                c.indirect.entry_fraction = 0.8;
                c.indirect.dive_height = 3.0;
            }),
        ),
        (
            "n12",
            with(|c| {
                c.formation.n = 12;
                c.formation.rows = 3;
            }),
        ),
        (
            "n48",
            with(|c| {
                c.formation.n = 48;
                c.formation.rows = 6;
            }),
        ),
        ("slow-5ms", with(|c| c.drone.top_speed = 5.0)),
        (
            "weak-drone",
            with(|c| {
                c.drone.thrust_to_weight = 2.5;
                c.drone.max_tilt = 45f64.to_radians();
            }),
        ),
        ("low-rows", with(|c| c.formation.height_ratio = 0.5)),
    ]
}

fn trace_line(out: &mut String, name: &str, cfg: &SimConfig, setup: Setup) {
    let mut e = Engagement::new(cfg, setup);
    let mut h = Fnv::new();
    let mut steps = 0u64;
    let end = loop {
        steps += 1;
        let done = e.step();
        h.f(e.time);
        h.f(e.turret_state.pan);
        h.f(e.turret_state.tilt);
        h.word(e.target.map_or(u64::MAX, |t| t as u64));
        for (d, &alive) in e.drones.iter().zip(&e.alive) {
            h.word(u64::from(alive));
            for k in 0..3 {
                h.f(d.position[k]);
                h.f(d.velocity[k]);
            }
        }
        if let Some(o) = done {
            break o;
        }
    };
    writeln!(
        out,
        "trace {name} {} {} xi={} d={} steps={steps} end={} hash={:016x}",
        setup.formation.name(),
        setup.strategy.name(),
        setup.xi,
        setup.distance,
        outcome(&end),
        h.0
    )
    .unwrap();
}

fn frames_line(out: &mut String, name: &str, cfg: &SimConfig, setup: Setup) {
    let r = Engagement::new(cfg, setup).run(Some(7));
    let mut h = Fnv::new();
    for f in &r.frames {
        h.f(f.time);
        h.f(f.turret.pan);
        h.f(f.turret.tilt);
        h.word(f.target.map_or(u64::MAX, |t| t as u64));
        for ((d, &alive), phase) in f.drones.iter().zip(&f.alive).zip(&f.phases) {
            h.word(u64::from(alive));
            h.word(*phase as u64);
            for v in [d.position, d.velocity, d.thrust_axis] {
                for k in 0..3 {
                    h.f(v[k]);
                }
            }
            h.f(d.thrust);
            h.f(d.yaw());
        }
    }
    writeln!(
        out,
        "frames {name} {} {} xi={} d={} frames={} hash={:016x}",
        setup.formation.name(),
        setup.strategy.name(),
        setup.xi,
        setup.distance,
        r.frames.len(),
        h.0
    )
    .unwrap();
}

fn engagement_line(out: &mut String, name: &str, cfg: &SimConfig, setup: Setup) {
    let r = simulate(cfg, setup);
    let mut events = String::new();
    for ev in &r.events {
        let kind = match ev.kind {
            EventKind::Kill => 'k',
            EventKind::Hit => 'h',
        };
        write!(
            events,
            " {kind}{}@{}:{},{},{}",
            ev.drone,
            bits(ev.time),
            bits(ev.position.x),
            bits(ev.position.y),
            bits(ev.position.z)
        )
        .unwrap();
    }
    writeln!(
        out,
        "engagement {name} {} {} xi={} d={} {} t={} kills={} aim={} pan={} steps={}{events}",
        setup.formation.name(),
        setup.strategy.name(),
        setup.xi,
        setup.distance,
        outcome(&r.outcome),
        bits(r.time),
        r.kills,
        bits(r.aim_path),
        bits(r.pan_travel),
        r.drone_steps
    )
    .unwrap();
}

fn search_line(out: &mut String, name: &str, cfg: &SimConfig, case: Case) {
    let r = max_start_distance(cfg, case);
    let mut trials = String::new();
    for t in &r.trials {
        write!(
            trials,
            " {}:{}:{}",
            bits(t.setup.distance),
            outcome(&t.outcome),
            bits(t.time)
        )
        .unwrap();
    }
    writeln!(
        out,
        "search {name} {} {} xi={} max={} ({:.3} m) trials={}{trials}",
        case.formation.name(),
        case.strategy.name(),
        case.xi,
        bits(r.max_distance),
        r.max_distance,
        r.trials.len()
    )
    .unwrap();
}

/// The quick profile's search resolution for the non-default configurations
/// (keeps the test short).
fn coarse(cfg: &SimConfig) -> SimConfig {
    SimConfig {
        search: SearchConfig {
            step_min: 2.0,
            ..cfg.search.clone()
        },
        ..cfg.clone()
    }
}

/// The attack-sim stage's xi grid, 0, 0.1, ..., 1.
fn full_xi_grid() -> Vec<f64> {
    (0..=10).map(|k| k as f64 * 0.1).collect()
}

fn fingerprint() -> String {
    let mut out = String::new();
    for (name, cfg) in configs() {
        let is_default = name == "default";
        for formation in Formation::ALL {
            for strategy in Strategy::ALL {
                let setup = |xi, distance| Setup {
                    formation,
                    strategy,
                    xi,
                    distance,
                };
                trace_line(&mut out, name, &cfg, setup(0.5, 35.0));
                frames_line(&mut out, name, &cfg, setup(0.4, 30.0));
                engagement_line(&mut out, name, &cfg, setup(0.2, 25.0));
                let (search_cfg, xis) = if is_default {
                    (cfg.clone(), full_xi_grid())
                } else {
                    (coarse(&cfg), vec![0.1, 0.5, 0.8])
                };
                for xi in xis {
                    let case = Case {
                        formation,
                        strategy,
                        xi,
                    };
                    search_line(&mut out, name, &search_cfg, case);
                }
            }
        }
    }
    // A small formation stepped to a long horizon exercises timeouts too.
    let tiny = SimConfig {
        formation: FormationConfig {
            n: 3,
            rows: 1,
            ..FormationConfig::default()
        },
        ..SimConfig::default()
    };
    for strategy in Strategy::ALL {
        let setup = Setup {
            formation: Formation::Cylinder,
            strategy,
            xi: 0.9,
            distance: 60.0,
        };
        trace_line(&mut out, "tiny", &tiny, setup);
    }
    out
}

#[test]
fn simulator_output_is_bit_identical_to_the_recorded_fingerprint() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fingerprint.txt");
    let now = fingerprint();
    if std::env::var("TURRET_SIM_FINGERPRINT").as_deref() == Ok("write") {
        std::fs::write(&path, &now).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (write it with TURRET_SIM_FINGERPRINT=write)",
            path.display()
        )
    });
    let (old, new): (Vec<&str>, Vec<&str>) = (recorded.lines().collect(), now.lines().collect());
    assert_eq!(old.len(), new.len(), "number of fingerprint lines");
    let differing: Vec<(&str, &str)> = old
        .iter()
        .zip(&new)
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (*a, *b))
        .collect();
    if differing.is_empty() {
        return;
    }
    let tier_count = |tier: &str| {
        differing
            .iter()
            .filter(|(a, _)| a.starts_with(tier))
            .count()
    };
    let mut msg = format!(
        "{} of {} lines differ (trace {}, frames {}, engagement {}, search {}); first ones:\n",
        differing.len(),
        old.len(),
        tier_count("trace "),
        tier_count("frames "),
        tier_count("engagement "),
        tier_count("search ")
    );
    for (a, b) in differing.iter().take(6) {
        writeln!(msg, "- {a}\n+ {b}").unwrap();
    }
    panic!("{msg}");
}
