//! Closed intervals of the real line, possibly unbounded: ranges of torque (R_edge, R_fc and
//! their intersection, plateaus) and of contact position.

/// A closed interval (of τ4, usually); `f64::NEG_INFINITY` / `f64::INFINITY` for unbounded ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end (may be −∞).
    pub min: f64,
    /// Upper end (may be +∞).
    pub max: f64,
}

impl Interval {
    /// `[min, max]`.
    pub fn new(min: f64, max: f64) -> Self {
        Interval { min, max }
    }

    /// Whether `t` lies in the closed interval.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.min && t <= self.max
    }

    /// The intersection, `None` when empty.
    pub fn intersect(&self, other: &Interval) -> Option<Interval> {
        let min = self.min.max(other.min);
        let max = self.max.min(other.max);
        if min <= max {
            Some(Interval { min, max })
        } else {
            None
        }
    }

    /// Whether both ends are finite.
    pub fn is_bounded(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// The point of the interval nearest to `t`.
    pub fn clamp(&self, t: f64) -> f64 {
        t.max(self.min).min(self.max)
    }

    /// Length (∞ when unbounded).
    pub fn len(&self) -> f64 {
        self.max - self.min
    }

    /// Whether the interval is a single point.
    pub fn is_empty(&self) -> bool {
        self.max <= self.min
    }
}
