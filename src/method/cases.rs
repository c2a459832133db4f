//! The four cases of Proposition 3 and the paper's efficient procedure (§III-B, §III-D).
//!
//! Notation of Proposition 3: the fixed fingers are `i, j, k` with C_ij the internal bound that
//! does not involve f4 (so `k` is the fixed finger opposite f4 in P_f), and `D_p` is the distance
//! to the face through w4 and the two fixed wrenches other than `w_p` (the face "opposite" p).
//!
//! | case | R_fc | bound | candidates for τ4opt |
//! |---|---|---|---|
//! | 1 | infinite | C_ij ≥ Q_f | ±∞ (towards the infinite end) |
//! | 2 | limited | C_ij ≥ Q_f | D_i = D_j, D_i = D_k, D_j = D_k (eqs. (20)–(22)) |
//! | 3 | limited | C_ij < Q_f | those of case 2 and ∂D_k/∂τ4 = 0 (eq. (23)) |
//! | 4 | infinite | C_ij < Q_f | D_k = D_i, D_k = D_j, ∂D_k/∂τ4 = 0 (eqs. (24)–(26)), else ±∞ |
//!
//! [`paper_procedure`] follows §III-D step by step (with §III-C's clamping to the edge) and is
//! kept *separate* from the crate's solver: the solver (`crate::method::solver`) returns the true global
//! optimum from a complete candidate set, and uses this procedure only to report what the
//! paper's rules alone would give. Where the two differ, the instance is a finding, recorded in
//! `docs/method.md`.

use crate::interval::Interval;
use crate::method::force::ForceSpace;
use crate::method::range::{ForceClosureRange, RangeType};
use crate::method::wrench::FaceDistance;
use crate::roots::Roots;

/// The case of Proposition 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// R_fc infinite, C_ij ≥ Q_f.
    One = 1,
    /// R_fc limited, C_ij ≥ Q_f.
    Two = 2,
    /// R_fc limited, C_ij < Q_f.
    Three = 3,
    /// R_fc infinite, C_ij < Q_f.
    Four = 4,
}

impl Case {
    /// 1–4.
    pub fn number(self) -> u8 {
        self as u8
    }
}

/// The internal bound of Proposition 3 and the case it implies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Classification {
    /// The case.
    pub case: Case,
    /// C_ij.
    pub c_ij: f64,
    /// `[i, j]`, 0-based fixed finger indices.
    pub pair: [usize; 2],
    /// `k`, the fixed finger opposite f4.
    pub k: usize,
    /// Q_f.
    pub q_f: f64,
}

/// Proposition 3's case from the type of R_fc and the comparison C_ij vs Q_f. `None` if the
/// forces do not positively span the plane.
pub fn classify(r_fc: &ForceClosureRange, fs: &ForceSpace) -> Option<Classification> {
    if !fs.positively_spans() {
        return None;
    }
    let (c_ij, pair, k) = fs.internal_bound()?;
    // C_ij = Q_f in exact arithmetic (e.g. a regular hexagon) must not be decided by roundoff:
    // ties go to cases 1 and 2 (the proof of Prop. 3 only needs L_p ≥ Q_f there).
    let big = c_ij >= fs.q_f - crate::math::EPS_QUALITY;
    let case = match (r_fc.kind(), big) {
        (RangeType::Infinite, true) => Case::One,
        (RangeType::Limited, true) => Case::Two,
        (RangeType::Limited, false) => Case::Three,
        (RangeType::Infinite, false) => Case::Four,
    };
    Some(Classification {
        case,
        c_ij,
        pair,
        k,
        q_f: fs.q_f,
    })
}

/// Which rule of the procedure produced a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// §III-D step 2: τ4' from D_j = D_k (faces 0-based).
    Prime(usize, usize),
    /// §III-D step 3b: τ4'' / τ4''' from D_i = D_j or D_i = D_k.
    Second(usize, usize),
    /// §III-D step 4: τ4'''' maximising D_k (eq. (23)/(26)).
    Max(usize),
}

/// A candidate of the paper's procedure: its τ4 and min(D1, D2, D3) there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCandidate {
    /// The rule that produced it.
    pub step: Step,
    /// τ4.
    pub tau: f64,
    /// min(D1, D2, D3) at τ4 (the paper's Q(τ4), without the fixed face).
    pub q: f64,
    /// Whether it lies in R_fc (only those are kept, step 5).
    pub in_range: bool,
}

/// What the paper's rules give.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperOutcome {
    /// The case.
    pub class: Classification,
    /// τ4opt before the edge constraint (±∞ in cases 1 and 4).
    pub tau_unconstrained: f64,
    /// τ4 after §III-C: the nearest end of R_edge ∩ R_fc when τ4opt is outside it.
    pub tau: f64,
    /// The candidates it computed, in order.
    pub candidates: Vec<PaperCandidate>,
    /// Set when the procedure's rules do not determine τ4 and a fallback was used.
    pub fallback: Option<&'static str>,
}

fn min3(faces: &[FaceDistance; 3], t: f64) -> f64 {
    faces
        .iter()
        .map(|f| f.eval(t))
        .fold(f64::INFINITY, f64::min)
}

/// The efficient procedure of §III-D, then the edge constraint of §III-C.
///
/// `faces[p]` is D_p (0-based), `feasible` is R_edge ∩ R_fc (non-empty).
pub fn paper_procedure(
    faces: &[FaceDistance; 3],
    r_fc: &ForceClosureRange,
    class: Classification,
    feasible: Interval,
) -> PaperOutcome {
    let range = r_fc.range;
    // The crossings it needs, on the whole of R_fc, computed on first use.
    let mut cache: [Option<Roots>; 3] = [None; 3];
    let mut cross = |a: usize, b: usize| -> Roots {
        *cache[a + b - 1].get_or_insert_with(|| faces[a].crossings(&faces[b], range.min, range.max))
    };
    let toward_infinity = if range.max.is_infinite() {
        f64::INFINITY
    } else {
        f64::NEG_INFINITY
    };
    let mut cands: Vec<PaperCandidate> = Vec::new();
    let push = |step: Step, tau: f64, cands: &mut Vec<PaperCandidate>| {
        cands.push(PaperCandidate {
            step,
            tau,
            q: min3(faces, tau),
            in_range: range.contains(tau),
        });
    };
    let k = class.k;
    let mut fallback = None;
    let tau_opt = match class.case {
        Case::One => toward_infinity,
        _ => {
            // Step 2: the faces j, k of the first crossing.
            let (j, kk) = match class.case {
                Case::Two | Case::Three => (r_fc.min_face.unwrap_or(0), r_fc.max_face.unwrap_or(1)),
                _ => {
                    let j = r_fc.min_face.or(r_fc.max_face).unwrap_or(0);
                    (j, k)
                }
            };
            if j != kk {
                let i = 3 - j - kk;
                for t in cross(j, kk).iter() {
                    push(Step::Prime(j, kk), t, &mut cands);
                    // Step 3: a) D_i(τ') ≥ D_j(τ') = D_k(τ') → τ' is a candidate (kept);
                    // b) otherwise solve D_i = D_j and D_i = D_k.
                    if faces[i].eval(t) < faces[j].eval(t) {
                        for (x, y) in [(i, j), (i, kk)] {
                            for t2 in cross(x, y).iter() {
                                push(Step::Second(x, y), t2, &mut cands);
                            }
                        }
                    }
                }
            } else {
                fallback =
                    Some("step 2 undefined: the face vanishing at the finite end of R_fc is D_k");
                // Step 2 is undefined (the face that vanishes at the finite end is the one
                // that tends to C_ij): fall back to D_k against both others.
                for x in (0..3).filter(|&x| x != kk) {
                    for t2 in cross(x, kk).iter() {
                        push(Step::Second(x, kk), t2, &mut cands);
                    }
                }
            }
            // Step 4 (cases 3 and 4): the maximum of D_k.
            if matches!(class.case, Case::Three | Case::Four)
                && let Some(t) = faces[k].stationary()
            {
                push(Step::Max(k), t, &mut cands);
            }
            // Step 5: the candidate in R_fc with the largest min(D1, D2, D3).
            let best = cands.iter().filter(|c| c.in_range).fold(
                None::<PaperCandidate>,
                |acc, c| match acc {
                    Some(a) if a.q >= c.q => Some(a),
                    _ => Some(*c),
                },
            );
            match (best, class.case) {
                (Some(b), _) => b.tau,
                (None, Case::Four) => toward_infinity,
                // No candidate in R_fc: the rules give nothing; take the centre of R_fc.
                (None, _) => {
                    fallback = Some("no candidate in R_fc: the centre of R_fc is used");
                    0.5 * (range.min + range.max)
                }
            }
        }
    };
    // §III-C: the nearest end of R_edge ∩ R_fc.
    let tau = feasible.clamp(tau_opt);
    PaperOutcome {
        class,
        tau_unconstrained: tau_opt,
        tau,
        candidates: cands,
        fallback,
    }
}
