//! What an input that was read and answered gave, and how bad an input's outcome is: shared
//! by the batch machinery (`batch.rs`, which sums them into the exit code and `--summary`) and
//! the records (`output`), which say what they answered. Its own module, so that neither of the
//! two imports the other for it.

/// Severity of one input's outcome, ordered so that the worst wins (it is the exit code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// An optimum (`solve`) or a force-closure grasp (`quality`).
    Solved = 0,
    /// A valid input without force closure.
    NoForceClosure = 1,
    /// A bad input.
    Bad = 2,
}

/// What an input that was read and answered gave (an answer: with or without force closure).
#[derive(Debug, Clone, Copy)]
pub struct Answer {
    /// Solved or no force closure.
    pub outcome: Severity,
    /// Proposition 3's case (`solve` with force closure).
    pub case: Option<u8>,
}

impl Answer {
    /// A good input with or without force closure, and its case (`solve`).
    pub fn new(force_closure: bool, case: Option<u8>) -> Self {
        Answer {
            outcome: if force_closure {
                Severity::Solved
            } else {
                Severity::NoForceClosure
            },
            case,
        }
    }
}
