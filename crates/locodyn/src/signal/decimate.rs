//! Min/max decimation of long time histories for plotting.
//!
//! A run at 5·10⁻⁵ s for 10 s has 2·10⁵ samples per channel; a plot needs a few thousand. Plain
//! subsampling would drop the impact peaks of a wheel flat; min/max decimation keeps, for every
//! bucket of `factor` consecutive samples, the smallest and the largest one (with their own
//! times, in time order), so the envelope and every extreme survive. The output is for looking
//! at, not for spectra: it is not uniformly sampled.

use crate::{Error, Result};

/// Streaming min/max decimator (an observer of the time loop).
#[derive(Debug, Clone)]
pub struct MinMaxDecimator {
    factor: usize,
    filled: usize,
    low: (f64, f64),
    high: (f64, f64),
    time: Vec<f64>,
    value: Vec<f64>,
}

impl MinMaxDecimator {
    /// Buckets of `factor` samples (≥ 1; 1 keeps every sample).
    pub fn new(factor: usize) -> Result<Self> {
        Self::with_capacity(factor, 0)
    }

    /// As [`new`](Self::new), reserving room for `expected_samples` inputs so that
    /// [`push`](Self::push) never reallocates within that many samples.
    pub fn with_capacity(factor: usize, expected_samples: usize) -> Result<Self> {
        if factor == 0 {
            return Err(Error::invalid(
                "decimation_factor",
                factor,
                "must be at least 1 sample per bucket",
            ));
        }
        let cap = 2 * expected_samples.div_ceil(factor);
        Ok(MinMaxDecimator {
            factor,
            filled: 0,
            low: (0.0, 0.0),
            high: (0.0, 0.0),
            time: Vec::with_capacity(cap),
            value: Vec::with_capacity(cap),
        })
    }

    /// Adds the sample `value` at `time` (any unit). NaN values are kept, never hidden.
    #[inline]
    pub fn push(&mut self, time: f64, value: f64) {
        if self.filled == 0 {
            self.low = (time, value);
            self.high = (time, value);
        } else if value.is_nan() {
            // A NaN takes the "low" slot and keeps it, so it shows in the output.
            self.low = (time, value);
        } else {
            if !self.low.1.is_nan() && value < self.low.1 {
                self.low = (time, value);
            }
            if self.high.1.is_nan() || value > self.high.1 {
                self.high = (time, value);
            }
        }
        self.filled += 1;
        if self.filled == self.factor {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if self.filled == 0 {
            return;
        }
        let (first, second) = if self.low.0 <= self.high.0 {
            (self.low, self.high)
        } else {
            (self.high, self.low)
        };
        self.time.push(first.0);
        self.value.push(first.1);
        if second.0 != first.0 {
            self.time.push(second.0);
            self.value.push(second.1);
        }
        self.filled = 0;
    }

    /// Number of output points so far (the partial bucket not counted).
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when no bucket has been completed.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Flushes the last partial bucket and returns `(time, value)`.
    pub fn finish(mut self) -> (Vec<f64>, Vec<f64>) {
        self.flush();
        (self.time, self.value)
    }
}

/// Min/max decimation of a whole history to at most `max_points` points (≥ 2); returns copies
/// when the history is already short enough.
pub fn decimate_min_max(
    time: &[f64],
    value: &[f64],
    max_points: usize,
) -> Result<(Vec<f64>, Vec<f64>)> {
    if time.len() != value.len() {
        return Err(Error::invalid(
            "value",
            format!("{} values for {} times", value.len(), time.len()),
            "time and value must have the same length",
        ));
    }
    if max_points < 2 {
        return Err(Error::invalid(
            "max_points",
            max_points,
            "must be at least 2 points",
        ));
    }
    if time.len() <= max_points {
        return Ok((time.to_vec(), value.to_vec()));
    }
    let factor = time.len().div_ceil(max_points / 2);
    let mut d = MinMaxDecimator::with_capacity(factor, time.len())?;
    for (&t, &v) in time.iter().zip(value) {
        d.push(t, v);
    }
    Ok(d.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single impact spike in a long smooth history survives decimation; the point count is
    /// within the limit and the output stays in time order.
    #[test]
    fn keeps_extremes_and_order() {
        let n = 100_003;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-4).collect();
        let mut v: Vec<f64> = t.iter().map(|t| (2.0 * t).sin()).collect();
        v[54_321] = 50.0;
        v[77_777] = -40.0;
        let (td, vd) = decimate_min_max(&t, &v, 1000).unwrap();
        assert!(td.len() <= 1000 && td.len() > 900, "{}", td.len());
        assert!(td.windows(2).all(|w| w[0] < w[1]));
        let max = vd.iter().cloned().fold(f64::MIN, f64::max);
        let min = vd.iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!((max, min), (50.0, -40.0));
        let i = vd.iter().position(|x| *x == 50.0).unwrap();
        assert_eq!(td[i], t[54_321]);
    }

    #[test]
    fn short_history_and_nan() {
        let (t, v) = decimate_min_max(&[0.0, 1.0], &[3.0, 4.0], 10).unwrap();
        assert_eq!((t, v), (vec![0.0, 1.0], vec![3.0, 4.0]));
        let mut d = MinMaxDecimator::new(4).unwrap();
        for (i, x) in [1.0, f64::NAN, 2.0, 0.5, 7.0].into_iter().enumerate() {
            d.push(i as f64, x);
        }
        let (_, v) = d.finish();
        assert!(v.iter().any(|x| x.is_nan()));
        assert_eq!(*v.last().unwrap(), 7.0);
        assert!(MinMaxDecimator::new(0).is_err());
        assert!(decimate_min_max(&[0.0], &[], 4).is_err());
    }
}
