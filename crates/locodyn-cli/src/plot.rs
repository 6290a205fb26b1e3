//! Line plots (SVG and PNG) with an embedded font, so no system font is needed.
//!
//! One function, [`line_plot`], draws one or more x–y series on linear or logarithmic axes and
//! writes both `<stem>.svg` and `<stem>.png`.

use std::path::Path;
use std::sync::Once;

use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The font is compiled in; failing to parse it would be a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One named series of a plot.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
}

/// Axis scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear axis.
    Linear,
    /// Base-10 logarithmic axis (non-positive values are dropped).
    Log,
}

/// What a plot shows.
pub struct PlotSpec<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// Label of the x axis, with its unit.
    pub x_label: &'a str,
    /// Label of the y axis, with its unit.
    pub y_label: &'a str,
    /// Scale of the x axis.
    pub x_scale: Scale,
    /// Scale of the y axis.
    pub y_scale: Scale,
    /// Vertical marker lines (value, label), e.g. the wheel rotation frequency in a spectrum.
    pub markers: &'a [(f64, &'a str)],
}

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 560;
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Writes `<stem>.svg` and `<stem>.png` with the given series.
pub fn line_plot(stem: &Path, spec: &PlotSpec, series: &[Series]) -> Result<()> {
    register_font();
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    {
        let root = SVGBackend::new(&svg, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, spec, series).with_context(|| format!("drawing {}", svg.display()))?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    {
        let root = BitMapBackend::new(&png, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, spec, series).with_context(|| format!("drawing {}", png.display()))?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(())
}

fn keep(v: f64, scale: Scale) -> bool {
    v.is_finite() && (scale == Scale::Linear || v > 0.0)
}

fn range(values: impl Iterator<Item = f64>, scale: Scale) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| keep(*v, scale)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if scale == Scale::Log {
            (1.0, 10.0)
        } else {
            (0.0, 1.0)
        };
    }
    match scale {
        Scale::Linear => {
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1.0)
            };
            (lo - pad, hi + pad)
        }
        Scale::Log => {
            if hi > lo {
                (lo, hi)
            } else {
                (lo / 10.0, hi * 10.0)
            }
        }
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &PlotSpec,
    series: &[Series],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    let xs = range(
        series.iter().flat_map(|s| s.x.iter().copied()),
        spec.x_scale,
    );
    let ys = range(
        series.iter().flat_map(|s| {
            s.x.iter()
                .zip(s.y.iter())
                .filter(|(x, _)| keep(**x, spec.x_scale))
                .map(|(_, y)| *y)
        }),
        spec.y_scale,
    );
    let mut builder = ChartBuilder::on(root);
    builder
        .caption(spec.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(80);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(spec.x_label)
                .y_desc(spec.y_label)
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 16))
                .draw()
                .map_err(err)?;
            for (i, s) in series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                let points =
                    s.x.iter()
                        .zip(s.y.iter())
                        .filter(|(x, y)| keep(**x, spec.x_scale) && keep(**y, spec.y_scale))
                        .map(|(x, y)| (*x, *y));
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(1)))
                    .map_err(err)?
                    .label(s.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                    });
            }
            for (value, label) in spec.markers {
                if keep(*value, spec.x_scale) && *value >= xs.0 && *value <= xs.1 {
                    let line = vec![(*value, ys.0), (*value, ys.1)];
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            line,
                            BLACK.mix(0.4).stroke_width(1),
                        )))
                        .map_err(err)?;
                    chart
                        .draw_series(std::iter::once(Text::new(
                            label.to_string(),
                            (*value, ys.1),
                            ("sans-serif", 13),
                        )))
                        .map_err(err)?;
                }
            }
            if series.len() > 1 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 14))
                    .draw()
                    .map_err(err)?;
            }
        }};
    }
    match (spec.x_scale, spec.y_scale) {
        (Scale::Linear, Scale::Linear) => {
            body!(
                builder
                    .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
                    .map_err(err)?
            )
        }
        (Scale::Linear, Scale::Log) => {
            body!(
                builder
                    .build_cartesian_2d(xs.0..xs.1, (ys.0..ys.1).log_scale())
                    .map_err(err)?
            )
        }
        (Scale::Log, Scale::Linear) => {
            body!(
                builder
                    .build_cartesian_2d((xs.0..xs.1).log_scale(), ys.0..ys.1)
                    .map_err(err)?
            )
        }
        (Scale::Log, Scale::Log) => body!(
            builder
                .build_cartesian_2d((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())
                .map_err(err)?
        ),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_and_png() {
        let dir = tempfile::tempdir().unwrap();
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = x.iter().map(|t| (6.0 * t).sin()).collect();
        let spec = PlotSpec {
            title: "test",
            x_label: "time, s",
            y_label: "value",
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            markers: &[(1.0, "marker")],
        };
        let stem = dir.path().join("p");
        line_plot(
            &stem,
            &spec,
            &[Series {
                label: "sin",
                x: &x,
                y: &y,
            }],
        )
        .unwrap();
        assert!(std::fs::metadata(stem.with_extension("svg")).unwrap().len() > 1000);
        assert!(std::fs::metadata(stem.with_extension("png")).unwrap().len() > 1000);
    }
}
