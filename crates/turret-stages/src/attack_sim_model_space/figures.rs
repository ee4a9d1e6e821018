//! `fig-<finding>` (one per finding, and `fig-all` for the joint verdict):
//! every counted setting placed by the finding's two most decisive factors,
//! green where the finding holds, red where it fails. A level factor's axis
//! shows its levels (points spread a little inside each level so they do
//! not hide each other); a range factor's axis is its value.

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::prelude::*;

use super::analysis::{JOINT, decisive, outcomes};
use super::compute::Results;
use super::design::{Factor, Value};
use super::params::Params;

const HOLDS: RGBColor = RGBColor(46, 160, 67);
const FAILS: RGBColor = RGBColor(214, 39, 40);

/// One axis: the factor's name, its level labels (for a level factor) and
/// the span drawn.
pub struct Axis {
    pub name: String,
    pub labels: Option<Vec<String>>,
    pub span: (f64, f64),
}

pub struct HoldsMap {
    pub title: String,
    /// x, y.
    pub axes: [Axis; 2],
    /// (x, y, holds).
    pub points: Vec<(f64, f64, bool)>,
}

/// A setting's coordinate on a factor's axis; `spread` in [0, 1) places it
/// inside its level.
fn coordinate(v: Value, spread: f64) -> f64 {
    match v {
        Value::Number(x) => x,
        Value::Level(k) => k as f64 + 0.6 * (spread - 0.5),
    }
}

fn axis(f: &Factor) -> Axis {
    match f {
        Factor::Range { name, lo, hi, .. } => Axis {
            name: name.clone(),
            labels: None,
            span: (*lo, *hi),
        },
        Factor::Levels { name, labels, .. } => Axis {
            name: name.clone(),
            labels: Some(labels.clone()),
            span: (-0.5, labels.len() as f64 - 0.5),
        },
    }
}

/// A fixed spread in [0, 1) from the setting index and the axis (a 64-bit
/// mix, so the two axes' spreads are unrelated and a level shows as a
/// cloud, not a line).
fn spread(index: usize, axis: u64) -> f64 {
    let mut z = (index as u64 ^ axis << 32).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

impl HoldsMap {
    pub fn new(r: &Results, finding: &str, holds: &[bool]) -> Option<Self> {
        let names = decisive(&r.effects, finding);
        let pick = |name: &str| r.factors.iter().position(|f| f.name() == name);
        let (j, k) = match names.as_slice() {
            [a, b] => (pick(a)?, pick(b)?),
            _ => return None,
        };
        let counted = r.runs.iter().filter(|x| x.counted());
        let points = counted
            .zip(holds)
            .filter_map(|(run, &h)| {
                let (vx, vy) = (run.setting.values[j]?, run.setting.values[k]?);
                let i = run.setting.index;
                Some((
                    coordinate(vx, spread(i, 0)),
                    coordinate(vy, spread(i, 1)),
                    h,
                ))
            })
            .collect();
        Some(Self {
            title: format!(
                "{finding}: holds (green) / fails (red) by its two most decisive factors"
            ),
            axes: [axis(&r.factors[j]), axis(&r.factors[k])],
            points,
        })
    }
}

/// The level label at an integer coordinate, or the number.
fn tick(labels: &Option<Vec<String>>, x: f64) -> String {
    match labels {
        Some(l) => {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < l.len() {
                l[k as usize].clone()
            } else {
                String::new()
            }
        }
        None => format!("{x:.3}"),
    }
}

impl Figure for HoldsMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let [x, y] = &self.axes;
        let (xn, xl, xr) = (&x.name, &x.labels, x.span);
        let (yn, yl, yr) = (&y.name, &y.labels, y.span);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT_FAMILY, 18))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(150)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(plot_err)?;
        let level_ticks = |l: &Option<Vec<String>>| l.as_ref().map_or(8, |l| l.len() * 2 + 1);
        chart
            .configure_mesh()
            .x_desc(xn.as_str())
            .y_desc(yn.as_str())
            .x_labels(level_ticks(xl))
            .y_labels(level_ticks(yl))
            .x_label_formatter(&|x| tick(xl, *x))
            .y_label_formatter(&|y| tick(yl, *y))
            .label_style((FONT_FAMILY, 13))
            .draw()
            .map_err(plot_err)?;
        // Failures first, so the (rarer) holds stay visible on top.
        for want in [false, true] {
            let color = if want { HOLDS } else { FAILS };
            chart
                .draw_series(
                    self.points
                        .iter()
                        .filter(|p| p.2 == want)
                        .map(|&(x, y, _)| Circle::new((x, y), 4, color.filled())),
                )
                .map_err(plot_err)?;
        }
        Ok(())
    }
}

/// One figure per finding and one for the joint verdict.
pub fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    for (finding, holds) in outcomes(&r.runs, &p.findings) {
        if let Some(fig) = HoldsMap::new(r, &finding, &holds) {
            let name = if finding == JOINT {
                "fig-all".to_string()
            } else {
                format!("fig-{finding}")
            };
            out.figure(&name, (900, 700), &fig)?;
        }
    }
    Ok(())
}
