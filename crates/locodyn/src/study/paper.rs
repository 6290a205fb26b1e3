//! The paper's reference values and the "paper beside ours" comparison of a study.
//!
//! Paper: Guo et al., *Energies* 14 (2021) 5810. The values are the paper's as the README
//! (section "Healthy wheel versus a 30 mm flat") and `docs/studies.md` (figure numbers of the
//! flat-length and speed studies) quote them. The paper's parameter table is not public and ours
//! are estimates, so these are checks of behaviour, not of exact numbers.

use super::plan::{CaseInfo, Manifest};
use super::table::{Pick, Row, Status, spread};

/// A finding of the paper that a study can be compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finding {
    /// RMS wheel–rail force, 30 mm flat vs healthy, 80 km/h.
    WheelForceRmsRise30,
    /// RMS gear mesh force, 30 mm flat vs healthy, 80 km/h.
    MeshForceRmsRise30,
    /// Mean damage ratio of the motor bearing, 30 mm vs healthy, 80 km/h (Lundberg–Palmgren).
    DamageRatioRise30Lp,
    /// The same by ISO 281.
    DamageRatioRise30Iso,
    /// Life mileage at a 50 mm flat relative to the flat-free one.
    LifeRatio50,
    /// Mean damage ratio versus flat length.
    DamageVsLength,
    /// RMS wheel–rail force versus flat length.
    WheelForceVsLength,
    /// The flat-length series as a whole (for a study without one).
    LengthSeries,
    /// RMS wheel–rail force versus speed with a 30 mm flat.
    WheelForceVsSpeed,
    /// RMS mesh force versus speed with a 30 mm flat.
    MeshForceVsSpeed,
    /// Life mileage versus speed with a 30 mm flat.
    LifeVsSpeed,
    /// The speed series as a whole (for a study without one).
    SpeedSeries,
}

impl Finding {
    /// What the finding is, in words (the report's first column).
    pub fn label(self) -> &'static str {
        match self {
            Finding::WheelForceRmsRise30 => "wheel–rail force RMS, 30 mm flat minus healthy",
            Finding::MeshForceRmsRise30 => "gear mesh force RMS, 30 mm flat minus healthy",
            Finding::DamageRatioRise30Lp => {
                "bearing damage ratio (Lundberg–Palmgren), 30 mm minus healthy"
            }
            Finding::DamageRatioRise30Iso => "bearing damage ratio (ISO 281), 30 mm minus healthy",
            Finding::LifeRatio50 => "bearing life at a 50 mm flat / without a flat",
            Finding::DamageVsLength => "bearing damage ratio against flat length",
            Finding::WheelForceVsLength => "wheel–rail force RMS against flat length",
            Finding::LengthSeries => "the flat-length series",
            Finding::WheelForceVsSpeed => "wheel–rail force RMS against speed, 30 mm flat",
            Finding::MeshForceVsSpeed => "gear mesh force RMS against speed, 30 mm flat",
            Finding::LifeVsSpeed => "bearing life against speed, 30 mm flat",
            Finding::SpeedSeries => "the speed series",
        }
    }
}

/// One reference value of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperValue {
    /// Which finding.
    pub finding: Finding,
    /// The paper's value or statement, as shown in the report.
    pub value: &'static str,
    /// Where in the paper (Guo et al., Energies 14 (2021) 5810).
    pub source: &'static str,
}

/// The paper's reference values (Guo et al., Energies 14 (2021) 5810), one row per finding.
pub const PAPER_VALUES: &[PaperValue] = &[
    PaperValue {
        finding: Finding::WheelForceRmsRise30,
        value: "+6.45 kN",
        source: "healthy vs 30 mm flat at 80 km/h, wheel–rail force RMS (README table)",
    },
    PaperValue {
        finding: Finding::MeshForceRmsRise30,
        value: "+0.26 kN",
        source: "healthy vs 30 mm flat at 80 km/h, mesh force RMS (README table)",
    },
    PaperValue {
        finding: Finding::DamageRatioRise30Lp,
        value: "+0.08 × 10⁻¹³",
        source: "healthy vs 30 mm flat at 80 km/h, mean damage ratio L–P (README table)",
    },
    PaperValue {
        finding: Finding::DamageRatioRise30Iso,
        value: "+0.15 × 10⁻¹³",
        source: "healthy vs 30 mm flat at 80 km/h, mean damage ratio ISO 281 (README table)",
    },
    PaperValue {
        finding: Finding::LifeRatio50,
        value: "≈ 1/8 = 0.125 at 50 mm",
        source: "flat length 0–50 mm at 80 km/h (Figures 11, 12)",
    },
    PaperValue {
        finding: Finding::DamageVsLength,
        value: "rises with length, markedly beyond 25–30 mm",
        source: "flat length 0–50 mm at 80 km/h (Figures 11, 12)",
    },
    PaperValue {
        finding: Finding::WheelForceVsLength,
        value: "rises, more obviously beyond 25 mm",
        source: "flat length 0–50 mm at 80 km/h (Figures 11, 12)",
    },
    PaperValue {
        finding: Finding::LengthSeries,
        value: "damage rises markedly beyond 25–30 mm; life at 50 mm ≈ 1/8",
        source: "flat length 0–50 mm at 80 km/h (Figures 11, 12)",
    },
    PaperValue {
        finding: Finding::WheelForceVsSpeed,
        value: "roughly stable",
        source: "speed 40–80 km/h with a 30 mm flat (Figures 13, 14)",
    },
    PaperValue {
        finding: Finding::MeshForceVsSpeed,
        value: "rises with speed",
        source: "speed 40–80 km/h with a 30 mm flat (Figures 13, 14)",
    },
    PaperValue {
        finding: Finding::LifeVsSpeed,
        value: "falls with speed",
        source: "speed 40–80 km/h with a 30 mm flat (Figures 13, 14)",
    },
    PaperValue {
        finding: Finding::SpeedSeries,
        value: "wheel–rail RMS stable, mesh force rises, life falls",
        source: "speed 40–80 km/h with a 30 mm flat (Figures 13, 14)",
    },
];

/// The paper's value of `finding`.
pub fn paper(finding: Finding) -> &'static str {
    PAPER_VALUES
        .iter()
        .find(|p| p.finding == finding)
        .map_or("", |p| p.value)
}

/// Mean over finished cases of a metric at (flat length, speed).
fn mean_at(rows: &[Row], flat_mm: f64, speed: f64, pick: Pick) -> Option<f64> {
    let vals: Vec<f64> = rows
        .iter()
        .filter(|r| {
            r.status == Status::Ok
                && (r.info.flat_length_mm - flat_mm).abs() < 1e-9
                && (r.info.speed_kmh - speed).abs() < 1e-9
        })
        .filter_map(|r| pick(&r.metrics))
        .collect();
    spread(&vals).map(|s| s.mean)
}

fn distinct(rows: &[Row], f: impl Fn(&CaseInfo) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(|r| f(&r.info)).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    v
}

fn signed(v: f64) -> String {
    if v > 0.0 {
        format!("+{}", sig(v))
    } else {
        sig(v)
    }
}

/// Five significant digits for the report (positional from 1e-3 to 1e6).
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-3..1e6).contains(&v.abs()) {
        let decimals = (4 - v.abs().log10().floor() as i32).max(0) as usize;
        let t = format!("{v:.decimals$}");
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    } else {
        format!("{v:.4e}")
    }
}

/// Rows of the "paper beside ours" table: quantity, the paper's value ([`PAPER_VALUES`]), ours.
pub fn paper_comparison(manifest: &Manifest, rows: &[Row]) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let comparable = manifest.keys.iter().all(|k| {
        k == "run.speed_kmh"
            || k == "irregularity.seed"
            || super::plan::zero_flat(&format!("{k}=1")).is_some()
    });
    let na = "— (not in this study)".to_string();
    if !comparable {
        out.push((
            "comparison".into(),
            "flat length × speed, the rest as the paper".into(),
            "— (this study sweeps other keys too)".into(),
        ));
        return out;
    }
    let wf: Pick = |m| m.wheel_force_rms_n;
    let mf: Pick = |m| m.mesh_force_rms_n;
    let lp_d: Pick = |m| m.lp.mean_damage_ratio;
    let iso_d: Pick = |m| m.iso.mean_damage_ratio;
    let lp_l: Pick = |m| m.lp.life_km;
    let iso_l: Pick = |m| m.iso.life_km;
    let present = |flat: f64, speed: f64| {
        rows.iter().any(|r| {
            r.status == Status::Ok
                && (r.info.flat_length_mm - flat).abs() < 1e-9
                && (r.info.speed_kmh - speed).abs() < 1e-9
        })
    };
    let no_data = "— (no such results in summary.json)".to_string();
    let diff = |pick: Pick, scale: f64, unit: &str| -> String {
        if !(present(30.0, 80.0) && present(0.0, 80.0)) {
            return na.clone();
        }
        match (
            mean_at(rows, 30.0, 80.0, pick),
            mean_at(rows, 0.0, 80.0, pick),
        ) {
            (Some(a), Some(b)) => format!(
                "{} {unit} ({} → {})",
                signed((a - b) * scale),
                sig(b * scale),
                sig(a * scale)
            )
            .replace("  ", " "),
            _ => no_data.clone(),
        }
    };
    out.push((
        "RMS wheel–rail force, 30 mm flat vs healthy, 80 km/h".into(),
        paper(Finding::WheelForceRmsRise30).into(),
        diff(wf, 1e-3, "kN"),
    ));
    out.push((
        "RMS mesh force, 30 mm flat vs healthy, 80 km/h".into(),
        paper(Finding::MeshForceRmsRise30).into(),
        diff(mf, 1e-3, "kN"),
    ));
    out.push((
        "mean damage ratio, 30 mm vs healthy, 80 km/h (L–P)".into(),
        paper(Finding::DamageRatioRise30Lp).into(),
        diff(lp_d, 1.0, ""),
    ));
    out.push((
        "mean damage ratio, 30 mm vs healthy, 80 km/h (ISO 281)".into(),
        paper(Finding::DamageRatioRise30Iso).into(),
        diff(iso_d, 1.0, ""),
    ));
    // Flat length series at 80 km/h (or the only speed with several lengths).
    let speeds = distinct(rows, |i| i.speed_kmh);
    let lengths_at = |s: f64| -> Vec<f64> {
        distinct(
            &rows
                .iter()
                .filter(|r| (r.info.speed_kmh - s).abs() < 1e-9)
                .cloned()
                .collect::<Vec<_>>(),
            |i| i.flat_length_mm,
        )
    };
    let flat_speed = if lengths_at(80.0).len() > 2 {
        Some(80.0)
    } else {
        speeds.iter().copied().find(|s| lengths_at(*s).len() > 2)
    };
    let ratio = |pick: Pick, s: f64, hi: f64| -> Option<f64> {
        Some(mean_at(rows, hi, s, pick)? / mean_at(rows, 0.0, s, pick)?)
    };
    match flat_speed {
        Some(s) => {
            let lengths = lengths_at(s);
            let lmax = lengths.last().copied().unwrap_or(0.0);
            for (name, pick) in [("L–P", lp_l), ("ISO 281", iso_l)] {
                out.push((
                    format!(
                        "life mileage at {} mm / flat-free, {} km/h ({name})",
                        sig(lmax),
                        sig(s)
                    ),
                    paper(Finding::LifeRatio50).into(),
                    ratio(pick, s, lmax)
                        .map(sig)
                        .unwrap_or_else(|| "— (no bearing life in summary.json)".into()),
                ));
            }
            let series = |pick: Pick, scale: f64, rel: bool| -> String {
                let base = mean_at(rows, 0.0, s, pick);
                let parts: Vec<String> = lengths
                    .iter()
                    .filter_map(|l| {
                        let v = mean_at(rows, *l, s, pick)?;
                        let shown = if rel { v / base? } else { (v - base?) * scale };
                        Some(format!(
                            "{}: {}",
                            sig(*l),
                            if rel { sig(shown) } else { signed(shown) }
                        ))
                    })
                    .collect();
                if parts.is_empty() {
                    "— (no bearing results in summary.json)".into()
                } else {
                    parts.join(", ")
                }
            };
            out.push((
                format!(
                    "mean damage ratio / flat-free vs flat length mm, {} km/h (L–P)",
                    sig(s)
                ),
                paper(Finding::DamageVsLength).into(),
                series(lp_d, 1.0, true),
            ));
            out.push((
                format!(
                    "mean damage ratio / flat-free vs flat length mm, {} km/h (ISO 281)",
                    sig(s)
                ),
                paper(Finding::DamageVsLength).into(),
                series(iso_d, 1.0, true),
            ));
            out.push((
                format!(
                    "RMS wheel–rail force rise (kN) vs flat length mm, {} km/h",
                    sig(s)
                ),
                paper(Finding::WheelForceVsLength).into(),
                series(wf, 1e-3, false),
            ));
        }
        None => out.push((
            "flat length 0…50 mm".into(),
            paper(Finding::LengthSeries).into(),
            na.clone(),
        )),
    }
    // Speed series with a 30 mm flat.
    let at30: Vec<Row> = rows
        .iter()
        .filter(|r| (r.info.flat_length_mm - 30.0).abs() < 1e-9)
        .cloned()
        .collect();
    let sp = distinct(&at30, |i| i.speed_kmh);
    if sp.len() > 2 {
        let vals = |pick: Pick, scale: f64| -> Vec<(f64, f64)> {
            sp.iter()
                .filter_map(|s| Some((*s, mean_at(rows, 30.0, *s, pick)? * scale)))
                .collect()
        };
        let show = |v: &[(f64, f64)], unit: &str| -> String {
            if v.is_empty() {
                return no_data.clone();
            }
            let mono_up = v.windows(2).all(|w| w[1].1 >= w[0].1);
            let mono_down = v.windows(2).all(|w| w[1].1 <= w[0].1);
            let list = v
                .iter()
                .map(|(s, y)| format!("{} km/h: {} {unit}", sig(*s), sig(*y)))
                .collect::<Vec<_>>()
                .join(", ");
            let trend = if mono_up {
                "rises"
            } else if mono_down {
                "falls"
            } else {
                "not monotonic"
            };
            format!("{trend}: {list}")
        };
        let w = vals(wf, 1e-3);
        let spread_text = spread(&w.iter().map(|p| p.1).collect::<Vec<_>>())
            .map(|s| {
                format!(
                    " (range {:.1} % of the mean)",
                    100.0 * (s.max - s.min) / s.mean
                )
            })
            .unwrap_or_default();
        out.push((
            "RMS wheel–rail force vs speed, 30 mm flat".into(),
            paper(Finding::WheelForceVsSpeed).into(),
            format!("{}{spread_text}", show(&w, "kN")),
        ));
        out.push((
            "RMS mesh force vs speed, 30 mm flat".into(),
            paper(Finding::MeshForceVsSpeed).into(),
            show(&vals(mf, 1e-3), "kN"),
        ));
        out.push((
            "life mileage vs speed, 30 mm flat (L–P)".into(),
            paper(Finding::LifeVsSpeed).into(),
            show(&vals(lp_l, 1.0), "km"),
        ));
        out.push((
            "life mileage vs speed, 30 mm flat (ISO 281)".into(),
            paper(Finding::LifeVsSpeed).into(),
            show(&vals(iso_l, 1.0), "km"),
        ));
    } else {
        out.push((
            "speed 40…80 km/h, 30 mm flat".into(),
            paper(Finding::SpeedSeries).into(),
            na,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_finding_has_one_value() {
        for p in PAPER_VALUES {
            assert_eq!(
                PAPER_VALUES
                    .iter()
                    .filter(|q| q.finding == p.finding)
                    .count(),
                1
            );
            assert!(!paper(p.finding).is_empty());
        }
    }
}
