//! Self-contained HTML reports: the SVG figures are inlined, so the file opens anywhere offline.

use std::path::Path;

use anyhow::Result;
use locodyn::case::Case;
use locodyn::summary::Summary;

use crate::output::StagedDir;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes the report of one run: headline numbers, every figure, and the resolved case.
pub fn write_run_report(
    path: &Path,
    dir: &StagedDir,
    case: &Case,
    summary: &Summary,
    figures: &[(String, Vec<String>)],
) -> Result<()> {
    let mut html = String::new();
    html.push_str("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>locodyn — ");
    html.push_str(&escape(&case.name));
    html.push_str("</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}\
        table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\
        th{background:#eee}svg{max-width:100%;height:auto}pre{background:#f6f6f6;padding:8px;overflow:auto}.figs{display:grid;grid-template-columns:repeat(auto-fit,minmax(340px,1fr));gap:8px}</style></head><body>");
    html.push_str(&format!(
        "<h1>locodyn {} — case <code>{}</code></h1>",
        locodyn::VERSION,
        escape(&case.name)
    ));
    html.push_str(&format!(
        "<p>{} km/h, {} s simulated ({:.1} m), statistics from {} s. Wheel rotation frequency f<sub>w</sub> = {:.3} Hz.</p>",
        case.run.speed_kmh,
        case.run.duration_s,
        summary.distance_m,
        case.run.settle_time_s,
        summary.wheel_rotation_hz
    ));
    html.push_str("<h2>Channels</h2><table><tr><th>channel</th><th>mean</th><th>rms</th><th>max</th><th>min</th></tr>");
    for c in &summary.channels {
        html.push_str(&format!(
            "<tr><td style=\"text-align:left\">{}</td><td>{:.5e}</td><td>{:.5e}</td><td>{:.5e}</td><td>{:.5e}</td></tr>",
            escape(&c.name),
            c.mean,
            c.rms,
            c.max,
            c.min
        ));
    }
    html.push_str("</table>");
    let perf = &summary.performance;
    html.push_str(&format!(
        "<p>Performance: {} steps, {:.2} s wall, {:.1}× faster than real time.</p>",
        perf.vehicle_steps, perf.wall_s, perf.real_time_factor
    ));
    if !figures.is_empty() {
        html.push_str(
            "<h2>Figures</h2><p>Each channel: the whole history from t = 0 s, one wheel \
             revolution around the largest wheel-1 impact, and the Welch-averaged amplitude \
             spectrum (from the settle time on) on a logarithmic frequency axis, with the wheel \
             rotation frequency f<sub>w</sub>, its harmonics and the mesh frequency \
             f<sub>m</sub> and 2f<sub>m</sub> marked. PNG versions (300 dpi, 85 mm wide) are in \
             plots/.</p>",
        );
    }
    for (name, files) in figures {
        html.push_str(&format!("<h3>{}</h3><div class=\"figs\">", escape(name)));
        for f in files {
            let svg = std::fs::read_to_string(dir.path(f)).unwrap_or_default();
            html.push_str("<div>");
            html.push_str(&svg);
            html.push_str("</div>");
        }
        html.push_str("</div>");
    }
    html.push_str("<h2>Resolved case</h2><pre>");
    html.push_str(&escape(&case.to_toml_string()));
    html.push_str("</pre></body></html>");
    std::fs::write(path, html)?;
    Ok(())
}
