//! The one-at-a-time settings: the base `attack-sim` params with exactly one
//! unstated modelling choice changed.

use super::params::Params;
use crate::attack_sim::Params as BaseParams;

/// A modelling choice the paper does not state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// Level-flight top speed (sets the safety radius v / omega).
    TopSpeed,
    /// Thrust-to-weight ratio (acceleration, climb).
    ThrustToWeight,
    /// Maximum tilt (level acceleration g tan(tilt)).
    MaxTilt,
    /// Angular kill tolerance of the aim line.
    KillTolerance,
    /// How the turret picks its next target.
    TargetRule,
    /// Top row height of the formations over d.
    HeightRatio,
    /// Indirect end phase: the height below which the drone dives at the turret.
    DiveHeight,
    /// Half-angle of the gun-line repulsion cone.
    RepulsionCone,
}

impl Choice {
    pub const ALL: [Choice; 8] = [
        Choice::TopSpeed,
        Choice::ThrustToWeight,
        Choice::MaxTilt,
        Choice::KillTolerance,
        Choice::TargetRule,
        Choice::HeightRatio,
        Choice::DiveHeight,
        Choice::RepulsionCone,
    ];

    /// The attack-sim param this choice sets (also the `choices.*` key).
    pub fn field(&self) -> &'static str {
        match self {
            Choice::TopSpeed => "top_speed_m_s",
            Choice::ThrustToWeight => "thrust_to_weight",
            Choice::MaxTilt => "max_tilt_deg",
            Choice::KillTolerance => "kill_tolerance_deg",
            Choice::TargetRule => "target_rule",
            Choice::HeightRatio => "height_ratio",
            Choice::DiveHeight => "dive_height_m",
            Choice::RepulsionCone => "repulsion_cone_deg",
        }
    }
}

/// A numeric or named value of a choice.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Name(String),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Name(s) => f.write_str(s),
        }
    }
}

/// One run of the whole attack-sim sweep.
#[derive(Debug, Clone)]
pub struct Setting {
    /// `None` for the base (all defaults).
    pub choice: Option<Choice>,
    pub value: Value,
    pub params: BaseParams,
}

impl Setting {
    /// `default`, or `<field>=<value>`.
    pub fn label(&self) -> String {
        match self.choice {
            None => "default".to_string(),
            Some(c) => format!("{}={}", c.field(), self.value),
        }
    }

    pub fn choice_name(&self) -> &'static str {
        self.choice.map_or("default", |c| c.field())
    }
}

fn with(base: &BaseParams, choice: Choice, value: &Value) -> BaseParams {
    let mut p = base.clone();
    match (choice, value) {
        (Choice::TopSpeed, Value::Number(x)) => p.top_speed_m_s = *x,
        (Choice::ThrustToWeight, Value::Number(x)) => p.thrust_to_weight = *x,
        (Choice::MaxTilt, Value::Number(x)) => p.max_tilt_deg = *x,
        (Choice::KillTolerance, Value::Number(x)) => p.kill_tolerance_deg = *x,
        (Choice::TargetRule, Value::Name(s)) => p.target_rule = s.clone(),
        (Choice::HeightRatio, Value::Number(x)) => p.height_ratio = *x,
        (Choice::DiveHeight, Value::Number(x)) => p.dive_height_m = *x,
        (Choice::RepulsionCone, Value::Number(x)) => p.repulsion_cone_deg = *x,
        _ => unreachable!("value kinds are fixed by values_of"),
    }
    p
}

fn base_value(base: &BaseParams, choice: Choice) -> Value {
    match choice {
        Choice::TopSpeed => Value::Number(base.top_speed_m_s),
        Choice::ThrustToWeight => Value::Number(base.thrust_to_weight),
        Choice::MaxTilt => Value::Number(base.max_tilt_deg),
        Choice::KillTolerance => Value::Number(base.kill_tolerance_deg),
        Choice::TargetRule => Value::Name(base.target_rule.clone()),
        Choice::HeightRatio => Value::Number(base.height_ratio),
        Choice::DiveHeight => Value::Number(base.dive_height_m),
        Choice::RepulsionCone => Value::Number(base.repulsion_cone_deg),
    }
}

fn values_of(p: &Params, choice: Choice) -> Vec<Value> {
    let c = &p.choices;
    let nums = |xs: &[f64]| xs.iter().map(|&x| Value::Number(x)).collect();
    match choice {
        Choice::TopSpeed => nums(&c.top_speed_m_s),
        Choice::ThrustToWeight => nums(&c.thrust_to_weight),
        Choice::MaxTilt => nums(&c.max_tilt_deg),
        Choice::KillTolerance => nums(&c.kill_tolerance_deg),
        Choice::TargetRule => c.target_rule.iter().cloned().map(Value::Name).collect(),
        Choice::HeightRatio => nums(&c.height_ratio),
        Choice::DiveHeight => nums(&c.dive_height_m),
        Choice::RepulsionCone => nums(&c.repulsion_cone_deg),
    }
}

/// The base first, then every non-base value of every choice (the base value
/// of a choice is the base run, so it is not repeated).
pub fn settings(p: &Params) -> Vec<Setting> {
    let mut out = vec![Setting {
        choice: None,
        value: Value::Name("default".into()),
        params: p.base.clone(),
    }];
    for choice in Choice::ALL {
        let base = base_value(&p.base, choice);
        for value in values_of(p, choice).into_iter().filter(|v| *v != base) {
            let params = with(&p.base, choice, &value);
            out.push(Setting {
                choice: Some(choice),
                value,
                params,
            });
        }
    }
    out
}
