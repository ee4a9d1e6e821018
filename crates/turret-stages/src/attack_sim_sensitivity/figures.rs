//! `fig-claim-robustness`: a heat map of claim (rows) x setting (columns),
//! green where the attack-sim claim holds, red where it fails; the default
//! setting is the first column, outlined.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::compute::Results;
use super::params::Params;
use super::settings::SettingRun;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::outputs::Outputs;

/// `fig-claim-robustness`.
pub fn draw(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.figure(
        "fig-claim-robustness",
        (1400, 600),
        &RobustnessMap::new(&r.runs),
    )
}

pub struct RobustnessMap {
    pub claims: Vec<String>,
    pub settings: Vec<String>,
    /// holds[claim][setting].
    pub holds: Vec<Vec<bool>>,
}

impl RobustnessMap {
    pub fn new(runs: &[SettingRun]) -> Self {
        let claims: Vec<String> = runs[0].verdicts.iter().map(|v| v.0.to_string()).collect();
        let settings = runs.iter().map(|r| r.setting.label()).collect();
        let holds = claims
            .iter()
            .map(|c| {
                runs.iter()
                    .map(|r| r.verdicts.iter().any(|v| v.0 == c && v.1))
                    .collect()
            })
            .collect();
        Self {
            claims,
            settings,
            holds,
        }
    }
}

const HOLDS: RGBColor = RGBColor(46, 160, 67);
const FAILS: RGBColor = RGBColor(214, 39, 40);

impl Figure for RobustnessMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = root.dim_in_pixel();
        let (left, top, bottom, right) = (260i32, 50i32, 190i32, 20i32);
        let cols = self.settings.len().max(1) as i32;
        let rows = self.claims.len().max(1) as i32;
        let cw = (w as i32 - left - right) / cols;
        let ch = (h as i32 - top - bottom) / rows;
        let title = (
            "attack-sim claims under each one-at-a-time setting (green holds, red fails)",
            20,
        );
        root.draw(&Text::new(
            title.0,
            (left, 15),
            (FONT_FAMILY, title.1).into_font(),
        ))
        .map_err(plot_err)?;
        for (i, claim) in self.claims.iter().enumerate() {
            let y = top + i as i32 * ch;
            let style = TextStyle::from((FONT_FAMILY, 14).into_font())
                .pos(Pos::new(HPos::Right, VPos::Center));
            root.draw(&Text::new(claim.clone(), (left - 8, y + ch / 2), style))
                .map_err(plot_err)?;
            for (j, &ok) in self.holds[i].iter().enumerate() {
                let x = left + j as i32 * cw;
                let color = if ok { HOLDS } else { FAILS };
                root.draw(&Rectangle::new(
                    [(x, y), (x + cw - 2, y + ch - 2)],
                    color.filled(),
                ))
                .map_err(plot_err)?;
            }
        }
        // Outline the default column.
        root.draw(&Rectangle::new(
            [(left - 1, top - 1), (left + cw - 1, top + rows * ch - 1)],
            BLACK.stroke_width(3),
        ))
        .map_err(plot_err)?;
        for (j, s) in self.settings.iter().enumerate() {
            let x = left + j as i32 * cw + cw / 2;
            let style = TextStyle::from(
                (FONT_FAMILY, 12)
                    .into_font()
                    .transform(FontTransform::Rotate270),
            )
            .pos(Pos::new(HPos::Right, VPos::Center));
            root.draw(&Text::new(s.clone(), (x, top + rows * ch + 6), style))
                .map_err(plot_err)?;
        }
        Ok(())
    }
}
