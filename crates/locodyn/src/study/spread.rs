//! Bearing lives over track realisations and across bearings: the spread of every bearing's life
//! over the irregularity seeds of a grid point ([`life_stats`], [`bearing_spread`]), and per grid
//! point every bearing's life beside the healthy wheel's, with the critical bearing (shortest
//! life) and the bearing of largest relative loss named ([`point_bearings`]).
//!
//! Damage adds (Miner's rule), so the life of a grid point from all its seeds together is the
//! total distance over the total damage. Every seed of a point runs the same distance (same speed
//! and duration), so that pooled life is n / Σ 1/Lᵢ, the harmonic mean of the seed lives; a seed
//! without damage (infinite life, no number in the table) adds distance and no damage.

use std::collections::BTreeMap;

use serde_json::Value as Json;

use super::table::{Row, Status};

/// A life method of the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeMethod {
    /// Lundberg–Palmgren (roller loads, docs/bearing.md).
    LundbergPalmgren,
    /// ISO 281 (radial resultant, docs/bearing.md).
    Iso281,
}

impl LifeMethod {
    /// `lp` or `iso`, as in the table columns.
    pub fn as_str(self) -> &'static str {
        match self {
            LifeMethod::LundbergPalmgren => "lp",
            LifeMethod::Iso281 => "iso",
        }
    }

    /// Both methods, Lundberg–Palmgren first.
    pub const ALL: [LifeMethod; 2] = [LifeMethod::LundbergPalmgren, LifeMethod::Iso281];
}

/// Statistics of one bearing's life over the seeds of a grid point, km.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LifeStats {
    /// Seeds with a finite life (the statistics below are over these).
    pub n: usize,
    /// Seeds in all (a seed without damage has an infinite life).
    pub n_all: usize,
    /// Mean life, km.
    pub mean_km: f64,
    /// Standard error of the mean, s/√n with the sample standard deviation s (n − 1), km;
    /// `None` for one seed.
    pub sem_km: Option<f64>,
    /// 10th, 50th and 90th percentiles, km (linear interpolation between order statistics,
    /// Hyndman & Fan 1996 definition 7, the default of R and NumPy).
    pub p10_km: f64,
    /// Median, km.
    pub p50_km: f64,
    /// 90th percentile, km.
    pub p90_km: f64,
    /// Seed-to-seed coefficient of variation s/mean, 1; `None` for one seed.
    pub cv: Option<f64>,
    /// Life from the pooled damage of all seeds, n_all / Σ 1/Lᵢ, km (the longest-run estimate).
    pub pooled_km: f64,
}

/// Quantile `q` ∈ [0, 1] of sorted values, linear between order statistics (Hyndman & Fan 1996,
/// definition 7): h = (n − 1)q, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Statistics of lives (km; `None` = infinite, no damage), in the given order so that sums are
/// deterministic. `None` when no life is finite.
pub fn life_stats(lives: &[Option<f64>]) -> Option<LifeStats> {
    let finite: Vec<f64> = lives
        .iter()
        .flatten()
        .copied()
        .filter(|l| l.is_finite() && *l > 0.0)
        .collect();
    if finite.is_empty() {
        return None;
    }
    let n = finite.len();
    let mean = finite.iter().sum::<f64>() / n as f64;
    let (sem, cv) = if n > 1 {
        let var = finite.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let s = var.sqrt();
        (Some(s / (n as f64).sqrt()), Some(s / mean))
    } else {
        (None, None)
    };
    let mut sorted = finite.clone();
    sorted.sort_by(f64::total_cmp);
    let damage: f64 = finite.iter().map(|l| 1.0 / l).sum();
    Some(LifeStats {
        n,
        n_all: lives.len(),
        mean_km: mean,
        sem_km: sem,
        p10_km: quantile(&sorted, 0.1),
        p50_km: quantile(&sorted, 0.5),
        p90_km: quantile(&sorted, 0.9),
        cv,
        pooled_km: lives.len() as f64 / damage,
    })
}

/// The spread of one bearing's lives over the seeds of one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingSpread {
    /// Grid point.
    pub point: usize,
    /// Bearing id.
    pub bearing: String,
    /// Lundberg–Palmgren lives.
    pub lp: Option<LifeStats>,
    /// ISO 281 lives.
    pub iso: Option<LifeStats>,
}

impl BearingSpread {
    /// The statistics of one method.
    pub fn of(&self, m: LifeMethod) -> Option<&LifeStats> {
        match m {
            LifeMethod::LundbergPalmgren => self.lp.as_ref(),
            LifeMethod::Iso281 => self.iso.as_ref(),
        }
    }
}

fn points(rows: &[Row]) -> BTreeMap<usize, Vec<&Row>> {
    let mut by_point: BTreeMap<usize, Vec<&Row>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.status == Status::Ok) {
        by_point.entry(r.info.point).or_default().push(r);
    }
    by_point
}

/// Per grid point (in point order) and bearing (in summary order): the spread of its lives over
/// the point's finished seeds.
pub fn bearing_spread(rows: &[Row]) -> Vec<BearingSpread> {
    let mut out = Vec::new();
    for (p, rs) in points(rows) {
        let ids: Vec<String> = rs[0]
            .metrics
            .bearings
            .iter()
            .map(|b| b.id.clone())
            .collect();
        for id in ids {
            let lives = |pick: fn(&super::table::BearingLife) -> Option<f64>| -> Vec<Option<f64>> {
                rs.iter()
                    .map(|r| {
                        r.metrics
                            .bearings
                            .iter()
                            .find(|b| b.id == id)
                            .and_then(pick)
                    })
                    .collect()
            };
            out.push(BearingSpread {
                point: p,
                lp: life_stats(&lives(|b| b.lp_life_km)),
                iso: life_stats(&lives(|b| b.iso_life_km)),
                bearing: id,
            });
        }
    }
    out
}

/// One bearing at one grid point beside the healthy wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingAtPoint {
    /// Bearing id.
    pub bearing: String,
    /// Life from the pooled damage of the point's seeds, km, by method (L–P, ISO 281).
    pub life_km: [Option<f64>; 2],
    /// The same at the healthy point, km.
    pub healthy_life_km: [Option<f64>; 2],
    /// life / healthy life, 1, by method.
    pub ratio: [Option<f64>; 2],
}

/// Every bearing of one grid point, with the critical one and the one of largest relative loss.
#[derive(Debug, Clone, PartialEq)]
pub struct PointBearings {
    /// Grid point.
    pub point: usize,
    /// The healthy grid point it is compared with: the same swept values with every flat length
    /// 0 (`None`: the study has no such point).
    pub healthy_point: Option<usize>,
    /// Every bearing, in summary order.
    pub bearings: Vec<BearingAtPoint>,
    /// Bearing of the shortest life, by method.
    pub critical: [Option<String>; 2],
    /// Bearing of the smallest life / healthy life, by method.
    pub largest_loss: [Option<String>; 2],
}

/// Whether a swept key is a defect length (`defects.N.length_mm`).
fn is_flat_length(key: &str) -> bool {
    super::plan::zero_flat(&format!("{key}=1")).is_some()
}

/// The values of a point that are not defect lengths, as text (for matching).
fn non_flat_values(values: &BTreeMap<String, Json>) -> String {
    values
        .iter()
        .filter(|(k, _)| !is_flat_length(k) && k.as_str() != "irregularity.seed")
        .map(|(k, v)| format!("{k}={}", super::table::json_cell(v)))
        .collect::<Vec<_>>()
        .join(";")
}

fn index_of_min<'a>(items: impl Iterator<Item = (&'a String, Option<f64>)>) -> Option<String> {
    items
        .filter_map(|(id, v)| v.map(|v| (id, v)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id.clone())
}

/// Per grid point: every bearing's life (pooled over the seeds) beside its life at the healthy
/// point of the same other swept values, the critical bearing (shortest life) and the bearing of
/// largest relative loss (smallest life / healthy life), by both methods.
pub fn point_bearings(rows: &[Row]) -> Vec<PointBearings> {
    let spreads = bearing_spread(rows);
    let by_point = points(rows);
    // Healthy points by their other values.
    let mut healthy: BTreeMap<String, usize> = BTreeMap::new();
    for (p, rs) in &by_point {
        let info = &rs[0].info;
        let all_zero = info
            .values
            .iter()
            .filter(|(k, _)| is_flat_length(k))
            .all(|(_, v)| v.as_f64() == Some(0.0));
        if info.flat_length_mm == 0.0 && all_zero {
            healthy.entry(non_flat_values(&info.values)).or_insert(*p);
        }
    }
    let life = |p: usize, id: &str, m: LifeMethod| -> Option<f64> {
        spreads
            .iter()
            .find(|s| s.point == p && s.bearing == id)
            .and_then(|s| s.of(m))
            .map(|s| s.pooled_km)
    };
    let mut out = Vec::new();
    for (p, rs) in &by_point {
        let info = &rs[0].info;
        let h = healthy.get(&non_flat_values(&info.values)).copied();
        let bearings: Vec<BearingAtPoint> = rs[0]
            .metrics
            .bearings
            .iter()
            .map(|b| {
                let l = LifeMethod::ALL.map(|m| life(*p, &b.id, m));
                let hl = LifeMethod::ALL.map(|m| h.and_then(|h| life(h, &b.id, m)));
                BearingAtPoint {
                    bearing: b.id.clone(),
                    life_km: l,
                    healthy_life_km: hl,
                    ratio: [0, 1].map(|i| match (l[i], hl[i]) {
                        (Some(a), Some(b)) => Some(a / b),
                        _ => None,
                    }),
                }
            })
            .collect();
        let critical =
            [0, 1].map(|i| index_of_min(bearings.iter().map(|b| (&b.bearing, b.life_km[i]))));
        let largest_loss =
            [0, 1].map(|i| index_of_min(bearings.iter().map(|b| (&b.bearing, b.ratio[i]))));
        out.push(PointBearings {
            point: *p,
            healthy_point: h,
            bearings,
            critical,
            largest_loss,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_numpy_linear() {
        // numpy.percentile([1, 2, 3, 4, 10], [10, 50, 90]) (method "linear", Hyndman & Fan
        // definition 7) = [1.4, 3.0, 7.6].
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-12);
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert!((quantile(&v, 0.9) - 7.6).abs() < 1e-12);
    }

    #[test]
    fn pooled_life_is_total_distance_over_total_damage() {
        // Two seeds of the same distance D with lives 100 and 300 km: damage D/100 + D/300, so
        // the pooled life is 2D / (D/100 + D/300) = 150 km; a seed without damage adds distance.
        let s = life_stats(&[Some(100.0), Some(300.0)]).unwrap();
        assert!((s.pooled_km - 150.0).abs() < 1e-12);
        assert_eq!(s.mean_km, 200.0);
        // Sample std of (100, 300) = 141.42…; SEM = s/√2 = 100.
        assert!((s.sem_km.unwrap() - 100.0).abs() < 1e-9);
        let t = life_stats(&[Some(100.0), Some(300.0), None]).unwrap();
        assert!((t.pooled_km - 225.0).abs() < 1e-12);
        assert_eq!((t.n, t.n_all), (2, 3));
        assert!(life_stats(&[None]).is_none());
    }
}
