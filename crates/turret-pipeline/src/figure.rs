//! Figures with plotters, as PNG and SVG, using the font the repo ships.
//!
//! Text is drawn from `assets/fonts/DejaVuSans.ttf` (compiled in), so figures
//! render the same on a machine with no system fonts and no display.

use std::path::Path;
use std::sync::Once;

use anyhow::anyhow;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// The family every figure uses.
pub const FONT_FAMILY: &str = "sans-serif";

fn register_font() {
    REGISTER.call_once(|| {
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // The bundled bytes are a valid TrueType font; failure here is a build defect.
            let _ = plotters::style::register_font(FONT_FAMILY, style, FONT);
        }
    });
}

/// A figure that can draw itself on any plotters backend.
pub trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// Draws `fig` into `<dir>/<name>.png` and `<dir>/<name>.svg`.
pub fn render<F: Figure>(dir: &Path, name: &str, size: (u32, u32), fig: &F) -> anyhow::Result<()> {
    register_font();
    let png = dir.join(format!("{name}.png"));
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{name}.png: {e}"))?;
        fig.draw(&root)?;
        root.present().map_err(|e| anyhow!("{name}.png: {e}"))?;
    }
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{name}.svg: {e}"))?;
        fig.draw(&root)?;
        root.present().map_err(|e| anyhow!("{name}.svg: {e}"))?;
    }
    Ok(())
}

/// A chart with plain f64 axes, the kind every figure here draws on.
pub type XyChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The house legend: boxed, translucent white, in the bundled font.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT_FAMILY, font_size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)
}

/// Converts a plotters drawing error into anyhow, for `?` inside `Figure::draw`.
pub fn plot_err<E: std::error::Error + Send + Sync + 'static>(
    e: DrawingAreaErrorKind<E>,
) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}
