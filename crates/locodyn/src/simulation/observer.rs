//! Observers of the time loop: running statistics and decimated recording of output channels.

/// Something that watches the time loop; called after every step with all output channels.
pub trait Observer {
    /// Called after step `step` at time `t_s` (s) with the channel values.
    fn observe(&mut self, step: u64, t_s: f64, channels: &[f64]);
}

/// Mean, RMS, minimum and maximum of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelStats {
    /// Number of samples.
    pub count: u64,
    sum: f64,
    sum_sq: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Default for ChannelStats {
    fn default() -> Self {
        ChannelStats {
            count: 0,
            sum: 0.0,
            sum_sq: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl ChannelStats {
    /// Adds a sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        self.sum += x;
        self.sum_sq += x * x;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Mean value.
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum / self.count as f64
        }
    }

    /// Root mean square (of the values, not of the fluctuation; the paper's RMS of forces).
    pub fn rms(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        }
    }

    /// Standard deviation about the mean.
    pub fn std(&self) -> f64 {
        let m = self.mean();
        (self.rms().powi(2) - m * m).max(0.0).sqrt()
    }
}

/// Running statistics of every channel, from `start_s` on (to skip the start-up transient).
#[derive(Debug, Clone)]
pub struct StatsObserver {
    /// Time from which samples count, s.
    pub start_s: f64,
    /// Statistics per channel.
    pub stats: Vec<ChannelStats>,
}

impl StatsObserver {
    /// Statistics for `channels` channels from `start_s` (s) on.
    pub fn new(channels: usize, start_s: f64) -> Self {
        StatsObserver {
            start_s,
            stats: vec![ChannelStats::default(); channels],
        }
    }
}

impl Observer for StatsObserver {
    fn observe(&mut self, _step: u64, t_s: f64, channels: &[f64]) {
        if t_s + 1e-12 >= self.start_s {
            for (s, &x) in self.stats.iter_mut().zip(channels) {
                s.push(x);
            }
        }
    }
}

/// Records every `every`-th step of every channel (output decimation), preallocated.
#[derive(Debug, Clone)]
pub struct Recorder {
    every: u64,
    start_s: f64,
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// One vector per channel.
    pub data: Vec<Vec<f64>>,
}

impl Recorder {
    /// Records every `every`-th step of `channels` channels from `start_s` (s) on, with room for
    /// `capacity` samples.
    pub fn new(channels: usize, every: u64, capacity: usize, start_s: f64) -> Self {
        Recorder {
            every: every.max(1),
            start_s,
            time_s: Vec::with_capacity(capacity),
            data: (0..channels)
                .map(|_| Vec::with_capacity(capacity))
                .collect(),
        }
    }
}

impl Observer for Recorder {
    fn observe(&mut self, step: u64, t_s: f64, channels: &[f64]) {
        if step.is_multiple_of(self.every) && t_s + 1e-12 >= self.start_s {
            self.time_s.push(t_s);
            for (d, &x) in self.data.iter_mut().zip(channels) {
                d.push(x);
            }
        }
    }
}
