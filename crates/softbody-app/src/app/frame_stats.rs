//! Frame timing for the HUD and for `--measure-frames`.

use std::collections::VecDeque;

/// The durations of recent frames, and of every frame of a measurement.
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    recent: VecDeque<f64>,
    all: Vec<f64>,
}

const RECENT: usize = 60;

impl FrameStats {
    /// Records a frame that took `seconds`.
    pub fn push(&mut self, seconds: f64) {
        if !(seconds.is_finite() && seconds > 0.0) {
            return;
        }
        if self.recent.len() == RECENT {
            self.recent.pop_front();
        }
        self.recent.push_back(seconds);
        self.all.push(seconds);
    }

    /// Mean frames per second over the last second or so.
    pub fn fps(&self) -> f64 {
        let total: f64 = self.recent.iter().sum();
        if total > 0.0 {
            self.recent.len() as f64 / total
        } else {
            0.0
        }
    }

    /// Mean frame time of the recent frames, seconds.
    pub fn frame_time(&self) -> f64 {
        if self.recent.is_empty() {
            0.0
        } else {
            self.recent.iter().sum::<f64>() / self.recent.len() as f64
        }
    }

    /// Forgets everything (the start of a measurement).
    pub fn reset(&mut self) {
        self.recent.clear();
        self.all.clear();
    }

    /// A one-line summary of every frame since the last reset: count, mean fps, median, 95th
    /// percentile and worst frame time.
    pub fn summary(&self) -> String {
        if self.all.is_empty() {
            return "frames: 0".into();
        }
        let mut v = self.all.clone();
        v.sort_by(f64::total_cmp);
        let total: f64 = v.iter().sum();
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] * 1e3;
        format!(
            "frames: {}, seconds: {:.2}, fps: {:.1}, frame time ms: median {:.2}, p95 {:.2}, max {:.2}",
            v.len(),
            total,
            v.len() as f64 / total,
            at(0.5),
            at(0.95),
            at(1.0)
        )
    }
}
