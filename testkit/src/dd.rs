//! Ferrari–Canny Q of four wrenches in double-double arithmetic (about 106 bits), for the
//! cross-check where double precision itself may run out (torques of 1e9, or of 1e-9).
//!
//! Independent of the library and of `oracle.rs`: the four faces of the tetrahedron are taken
//! directly (normal `n = (b − a) × (c − a)`, origin offset `n · a`, opposite vertex `n · (d − a)`),
//! with every operation in double-double (Dekker / Knuth error-free transformations with FMA).
//! The inputs are the f64 coordinates of the wrenches, so the only error is that of the
//! double-double operations: about 1e-30 relative to the size of the terms.

/// A double-double number `hi + lo`, `|lo| ≤ ulp(hi) / 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

// Named methods rather than operator traits: every double-double step reads as a call. (Public
// since the module moved into the testkit; the lint applies to public methods only.)
#[allow(clippy::should_implement_trait)]
impl Dd {
    pub fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    pub fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    pub fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    pub fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }

    pub fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::from(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::from(q2)));
        let q3 = r.hi / o.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }.add(Dd::from(q3))
    }

    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::from(0.0);
        }
        let x = self.hi.sqrt();
        // One Newton step in double-double: x + (a − x²) / (2x).
        let xx = Dd::from(x);
        let r = self.sub(xx.mul(xx));
        xx.add(Dd::from(r.hi / (2.0 * x)))
    }

    pub fn is_pos(self) -> bool {
        self.hi > 0.0 || (self.hi == 0.0 && self.lo > 0.0)
    }

    pub fn is_neg(self) -> bool {
        self.neg().is_pos()
    }
}

type V = [Dd; 3];

fn v(p: [f64; 3]) -> V {
    [Dd::from(p[0]), Dd::from(p[1]), Dd::from(p[2])]
}

fn vsub(a: V, b: V) -> V {
    [a[0].sub(b[0]), a[1].sub(b[1]), a[2].sub(b[2])]
}

fn vdot(a: V, b: V) -> Dd {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

fn vcross(a: V, b: V) -> V {
    [
        a[1].mul(b[2]).sub(a[2].mul(b[1])),
        a[2].mul(b[0]).sub(a[0].mul(b[2])),
        a[0].mul(b[1]).sub(a[1].mul(b[0])),
    ]
}

/// Q of the tetrahedron `p[0..4]` (f64 wrench coordinates): the smallest distance from the
/// origin to a face plane when the origin is strictly inside, else 0. Returned in double-double.
pub fn q_tetra(p: [[f64; 3]; 4]) -> Dd {
    let p = p.map(v);
    let mut best: Option<Dd> = None;
    for skip in 0..4 {
        let idx: Vec<usize> = (0..4).filter(|&i| i != skip).collect();
        let (a, b, c, d) = (p[idx[0]], p[idx[1]], p[idx[2]], p[skip]);
        let n = vcross(vsub(b, a), vsub(c, a));
        let n2 = vdot(n, n);
        if !n2.is_pos() {
            return Dd::from(0.0); // a degenerate face: flat tetrahedron
        }
        let h = vdot(n, vsub(d, a)); // side of the opposite vertex
        let o = vdot(n, a).neg(); // side of the origin: n · (0 − a)
        // The origin must be strictly on the side of d.
        let inside = (h.is_pos() && o.is_pos()) || (h.is_neg() && o.is_neg());
        if !inside {
            return Dd::from(0.0);
        }
        let dist = if o.is_pos() { o } else { o.neg() }.div(n2.sqrt());
        best = Some(match best {
            Some(b) if b.to_f64() <= dist.to_f64() => b,
            _ => dist,
        });
    }
    best.unwrap_or(Dd::from(0.0))
}

/// The distance from the origin to the plane through three points (f64 coordinates), in
/// double-double: |n · a| / |n| with n = (b − a) × (c − a); 0 for a degenerate triple.
pub fn plane_distance(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (a, b, c) = (v(a), v(b), v(c));
    let n = vcross(vsub(b, a), vsub(c, a));
    let n2 = vdot(n, n);
    if !n2.is_pos() {
        return 0.0;
    }
    let o = vdot(n, a);
    let o = if o.is_neg() { o.neg() } else { o };
    o.div(n2.sqrt()).to_f64()
}

/// Q of three fixed wrenches `(α, τ)` and the fourth `(α4, τ4)`, in double-double, from the same
/// f64 coordinates (`cos α`, `sin α`, `τ`) as every other evaluator.
pub fn q4(fixed: [(f64, f64); 3], alpha4: f64, tau4: f64) -> f64 {
    let w = |a: f64, t: f64| [a.cos(), a.sin(), t];
    q_tetra([
        w(fixed[0].0, fixed[0].1),
        w(fixed[1].0, fixed[1].1),
        w(fixed[2].0, fixed[2].1),
        w(alpha4, tau4),
    ])
    .to_f64()
}

#[test]
fn dd_arithmetic_is_exact_where_f64_is_not() {
    // (1 + 2^-60)² − 1 = 2^-59 + 2^-120: lost in f64, kept in double-double.
    let x = Dd::from(1.0).add(Dd::from(2f64.powi(-60)));
    let y = x.mul(x).sub(Dd::from(1.0));
    assert_eq!(y.to_f64(), 2f64.powi(-59) + 2f64.powi(-120));
    let s = Dd::from(2.0).sqrt();
    let r = s.mul(s).sub(Dd::from(2.0));
    assert!(r.to_f64().abs() < 1e-30, "{r:?}");
    let q = Dd::from(1.0).div(Dd::from(3.0));
    assert!(q.mul(Dd::from(3.0)).sub(Dd::from(1.0)).to_f64().abs() < 1e-31);
}

#[test]
fn dd_quality_of_a_regular_grasp() {
    // Four unit forces 90° apart with torques ±1: by symmetry Q = 1/√3 (plane through
    // (1,0,1), (0,1,−1), (−1,0,1)... checked against the f64 oracle instead of by hand).
    let fixed = [
        (0.0, 1.0),
        (std::f64::consts::FRAC_PI_2, -1.0),
        (std::f64::consts::PI, 1.0),
    ];
    let a4 = 1.5 * std::f64::consts::PI;
    let q = q4(fixed, a4, -1.0);
    let o = crate::oracle::quality(&[fixed[0], fixed[1], fixed[2], (a4, -1.0)]);
    assert!(q > 0.1 && (q - o).abs() < 1e-14, "{q} vs {o}");
    // Outside force closure: all torques equal and positive (the origin is below the hull).
    assert_eq!(q4([(0.0, 1.0), (2.0, 1.0), (4.0, 1.0)], 5.0, 1.0), 0.0);
}
