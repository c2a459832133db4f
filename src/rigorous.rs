//! Outward-rounded interval arithmetic, shared by the two proofs of the crate: `solve --verify`
//! (`crate::method::verify`) and the synthesis certificate (`crate::synth`, `certify.rs`).
//!
//! Every operation returns an interval that contains the exact real result for all real
//! operands in its inputs: the IEEE 754 operations `+ − × ÷ sqrt` are correctly rounded, so the
//! exact result lies within one ulp of the computed one, and each end is moved outward by one
//! ulp (`next_down` of the lower end, `next_up` of the upper). Values of `cos`, `sin` and
//! `atan2` from the platform's libm are assumed within one ulp of the truth and widened by two
//! ([`Iv::approx`]); that assumption is the only one (glibc's are within one ulp).
//! An operation whose result could be NaN (∞ − ∞, 0 · ∞) returns the whole line.

/// A closed interval `[lo, hi]` with outward-rounded arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Iv {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
}

/// A vector of three intervals (a wrench).
pub(crate) type V = [Iv; 3];

impl Iv {
    /// The whole real line.
    pub(crate) const ALL: Iv = Iv {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// The point `x` (a double read as an exact real).
    pub(crate) fn pt(x: f64) -> Iv {
        Iv { lo: x, hi: x }
    }
    /// `[lo, hi]` (the caller guarantees `lo ≤ hi`).
    pub(crate) fn new(lo: f64, hi: f64) -> Iv {
        Iv { lo, hi }
    }
    /// A libm value (`cos`, `sin`, `atan2`) widened by two ulps.
    pub(crate) fn approx(x: f64) -> Iv {
        Iv {
            lo: x.next_down().next_down(),
            hi: x.next_up().next_up(),
        }
    }
    fn or_all(self) -> Iv {
        if self.lo.is_nan() || self.hi.is_nan() {
            Iv::ALL
        } else {
            self
        }
    }
    pub(crate) fn add(self, o: Iv) -> Iv {
        Iv {
            lo: (self.lo + o.lo).next_down(),
            hi: (self.hi + o.hi).next_up(),
        }
        .or_all()
    }
    pub(crate) fn sub(self, o: Iv) -> Iv {
        Iv {
            lo: (self.lo - o.hi).next_down(),
            hi: (self.hi - o.lo).next_up(),
        }
        .or_all()
    }
    pub(crate) fn neg(self) -> Iv {
        Iv {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
    /// The outward-rounded hull of four correctly rounded end products (or quotients); the
    /// whole line if one is NaN.
    fn outward_hull(p: [f64; 4]) -> Iv {
        if p.iter().any(|x| x.is_nan()) {
            return Iv::ALL;
        }
        Iv {
            lo: p.iter().copied().fold(f64::INFINITY, f64::min).next_down(),
            hi: p
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .next_up(),
        }
    }
    pub(crate) fn mul(self, o: Iv) -> Iv {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        Iv::outward_hull(p)
    }
    /// `self / o`; the whole line when `o` contains 0.
    pub(crate) fn div(self, o: Iv) -> Iv {
        if o.lo <= 0.0 && o.hi >= 0.0 {
            return Iv::ALL;
        }
        let p = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        Iv::outward_hull(p)
    }
    pub(crate) fn sqr(self) -> Iv {
        let (a, b) = (self.lo.abs(), self.hi.abs());
        let hi = (a.max(b) * a.max(b)).next_up();
        let lo = if self.lo <= 0.0 && self.hi >= 0.0 {
            0.0
        } else {
            (a.min(b) * a.min(b)).next_down().max(0.0)
        };
        Iv { lo, hi }.or_all()
    }
    /// `sqrt` of the non-negative part.
    pub(crate) fn sqrt(self) -> Iv {
        Iv {
            lo: self.lo.max(0.0).sqrt().next_down().max(0.0),
            hi: self.hi.max(0.0).sqrt().next_up(),
        }
    }
    /// `|x|` for x in the interval: `[min, max]`.
    pub(crate) fn abs(self) -> Iv {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            self.neg()
        } else {
            Iv {
                lo: 0.0,
                hi: (-self.lo).max(self.hi),
            }
        }
    }
    /// The smallest interval containing both.
    pub(crate) fn hull(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
    /// `{max(x, y)}` for x, y in the two intervals.
    pub(crate) fn max(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo.max(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
    /// `{min(x, y)}` for x, y in the two intervals.
    pub(crate) fn min(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo.min(o.lo),
            hi: self.hi.min(o.hi),
        }
    }
    /// Every point is > 0.
    pub(crate) fn pos(self) -> bool {
        self.lo > 0.0
    }
    /// Every point is < 0.
    pub(crate) fn neg_strict(self) -> bool {
        self.hi < 0.0
    }
}

pub(crate) fn vsub(a: V, b: V) -> V {
    [a[0].sub(b[0]), a[1].sub(b[1]), a[2].sub(b[2])]
}

pub(crate) fn cross(a: V, b: V) -> V {
    [
        a[1].mul(b[2]).sub(a[2].mul(b[1])),
        a[2].mul(b[0]).sub(a[0].mul(b[2])),
        a[0].mul(b[1]).sub(a[1].mul(b[0])),
    ]
}

pub(crate) fn dot(a: V, b: V) -> Iv {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

/// `|distance from the origin to the plane through x, y, z|` enclosed: `[lo, hi]` with
/// `hi = ∞` when the face may be degenerate.
pub(crate) fn face_distance(x: V, y: V, z: V) -> Iv {
    let num = dot(x, cross(y, z)).abs();
    let c = cross(vsub(y, x), vsub(z, x));
    let den = c[0].sqr().add(c[1].sqr()).add(c[2].sqr()).sqrt();
    let hi = if den.lo > 0.0 {
        (num.hi / den.lo).next_up()
    } else {
        f64::INFINITY
    };
    let lo = if den.hi.is_finite() && den.hi > 0.0 {
        (num.lo / den.hi).next_down().max(0.0)
    } else {
        0.0
    };
    Iv { lo, hi }
}

/// Force closure from enclosures of the null vector β of four wrenches: `Some(true)` when every
/// component is provably of one sign, `Some(false)` when two provably have opposite signs,
/// `None` when the enclosures cannot tell.
pub(crate) fn closure(beta: &[Iv; 4]) -> Option<bool> {
    if beta.iter().all(|x| x.pos()) || beta.iter().all(|x| x.neg_strict()) {
        Some(true)
    } else if beta.iter().any(|x| x.pos()) && beta.iter().any(|x| x.neg_strict()) {
        Some(false)
    } else {
        None
    }
}

/// An enclosure `[q_lo, q_hi]` of the Ferrari–Canny Q (eq. (2)) of four wrenches given by
/// enclosures: with force closure (every component of the null vector β provably of one sign)
/// Q is the smallest face distance; when two components provably have opposite signs Q = 0;
/// otherwise `q_lo = 0` and `q_hi` is the smallest face distance's upper end.
pub(crate) fn quality4(w: &[V; 4]) -> [f64; 2] {
    let [a, b, c, d] = *w;
    let dist = [
        face_distance(a, b, c),
        face_distance(a, b, d),
        face_distance(a, c, d),
        face_distance(b, c, d),
    ];
    let beta = [
        dot(b, cross(c, d)),
        dot(a, cross(c, d)).neg(),
        dot(a, cross(b, d)),
        dot(a, cross(b, c)).neg(),
    ];
    let closed = match closure(&beta) {
        Some(false) => return [0.0, 0.0],
        c => c == Some(true),
    };
    let hi = dist.iter().map(|x| x.hi).fold(f64::INFINITY, f64::min);
    let lo = if closed {
        dist.iter().map(|x| x.lo).fold(f64::INFINITY, f64::min)
    } else {
        0.0
    };
    [lo, hi.max(lo)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    /// Products, sums and quotients of small integers are exact in f64, so the true result is
    /// known; every enclosure contains it and is at most a few ulps wide.
    #[test]
    fn ops_contain_exact_integer_results() {
        let mut s = Rng::new(3);
        for _ in 0..5000 {
            let a = (s.unit() * 2000.0 - 1000.0).round();
            let b = (s.unit() * 2000.0 - 1000.0).round();
            let (x, y) = (Iv::pt(a), Iv::pt(b));
            for (iv, exact) in [
                (x.add(y), a + b),
                (x.sub(y), a - b),
                (x.mul(y), a * b),
                (x.sqr(), a * a),
                (x.mul(y).sqr().sqrt(), (a * b).abs()),
            ] {
                assert!(iv.lo <= exact && exact <= iv.hi, "{iv:?} ∌ {exact}");
                if exact != 0.0 {
                    // A few ulps wide (the chain of the last one widens five times).
                    let ulp = exact.abs().next_up() - exact.abs();
                    assert!(iv.hi - iv.lo <= 12.0 * ulp, "{iv:?} around {exact}");
                }
            }
            if b != 0.0 {
                // (a·b)/b = a exactly.
                let q = x.mul(y).div(y);
                assert!(q.lo <= a && a <= q.hi, "{q:?} ∌ {a}");
            }
        }
    }

    /// Operations on inexact operands: `[x.next_down(), x.next_up()]` brackets, and the result
    /// brackets the results at the operands' ends (monotone checks by the float operations
    /// rounded both ways are contained).
    #[test]
    fn ops_contain_results_over_the_operands() {
        let mut s = Rng::new(4);
        for _ in 0..5000 {
            let a = s.unit() * 10.0 - 5.0;
            let b = s.unit() * 10.0 - 5.0;
            let x = Iv::new(a.min(b), a.max(b));
            let c = s.unit() * 4.0 - 2.0;
            let y = Iv::new(c, c + s.unit());
            let m = x.mul(y);
            let d = x.div(y);
            for t in [0.0, 0.3, 1.0] {
                let p = (x.lo + t * (x.hi - x.lo)).clamp(x.lo, x.hi);
                let q = (y.lo + t * (y.hi - y.lo)).clamp(y.lo, y.hi);
                assert!(m.lo <= p * q && p * q <= m.hi);
                if !(y.lo <= 0.0 && y.hi >= 0.0) {
                    assert!(d.lo <= p / q && p / q <= d.hi);
                }
            }
        }
        // The two-ulp widening of a libm value contains the neighbouring doubles.
        let c = Iv::approx(1.0f64.cos());
        assert!(c.lo < 1.0f64.cos().next_down() && c.hi > 1.0f64.cos().next_up());
        // 2 is not a perfect square of a double: the enclosure brackets √2 strictly.
        let r = Iv::pt(2.0).sqrt();
        assert!(r.lo < std::f64::consts::SQRT_2 && r.hi > std::f64::consts::SQRT_2);
        assert!(r.lo.next_up().next_up() >= r.hi);
        assert_eq!(Iv::pt(1.0).div(Iv::new(-1.0, 1.0)).lo, f64::NEG_INFINITY);
        assert_eq!(Iv::pt(f64::INFINITY).sub(Iv::pt(f64::INFINITY)), Iv::ALL);
    }

    /// The enclosure of Q of four wrenches contains the float Q of `quality_value`, and proves
    /// force closure (q_lo > 0) whenever Q is clearly positive.
    #[test]
    fn quality4_encloses_the_float_quality() {
        let mut s = Rng::new(6);
        let mut closed = 0;
        for _ in 0..3000 {
            let w: [crate::Wrench; 4] = std::array::from_fn(|_| {
                crate::Wrench::new(s.unit() * std::f64::consts::TAU, s.unit() * 2.0 - 1.0)
            });
            let q = crate::method::quality::quality_value(&w);
            let iv: [V; 4] = std::array::from_fn(|i| {
                [
                    Iv::approx(w[i].alpha.cos()),
                    Iv::approx(w[i].alpha.sin()),
                    Iv::pt(w[i].tau),
                ]
            });
            let [lo, hi] = quality4(&iv);
            assert!(lo <= q + 1e-12 && q <= hi + 1e-15, "{q} ∉ [{lo}, {hi}]");
            assert!(hi - lo <= 1e-12 || lo == 0.0, "[{lo}, {hi}]");
            if q > 1e-6 {
                assert!(lo > 0.0);
                closed += 1;
            }
        }
        assert!(closed > 200, "{closed}");
    }
}
