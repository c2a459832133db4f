//! SIGINT and SIGTERM during a batch: the first one asks the batch to stop after the records
//! already solved (so the output ends on a whole record and the summary says how far it got);
//! a second one ends the process at once, as the signal's default action would.
//!
//! The handlers only store into atomics (async-signal-safe, through `signal-hook`); the batch
//! polls [`requested`] between inputs, and a long `synth` search polls [`flag`] inside one
//! input and stops within milliseconds. A record whose input was still running when the signal
//! came is not written (it may be incomplete): the output stays a prefix of the full output,
//! and `--resume` runs that input again.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The signal that asked to stop (0: none).
static SIGNAL: AtomicUsize = AtomicUsize::new(0);
/// Set by the first signal: a second one takes the default action.
static ARMED: AtomicBool = AtomicBool::new(false);

/// Installs the handlers (once; later calls do nothing). A failure to install leaves the
/// default actions, which is what the process had before.
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        #[cfg(unix)]
        let signals = [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM];
        #[cfg(not(unix))]
        let signals = [signal_hook::consts::SIGINT];
        for sig in signals {
            // The default action must be registered first: it runs only once ARMED is set,
            // that is, on the second signal.
            let _ = signal_hook::flag::register_conditional_default(sig, &ARMED);
            let _ = signal_hook::flag::register_usize(sig, &SIGNAL, sig as usize);
            let _ = signal_hook::flag::register(sig, &ARMED);
        }
    });
}

/// The signal that asked the batch to stop, if one did.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s as i32),
    }
}

/// The flag the first signal sets, for work that can stop early inside one input (a long
/// `synth` search reads it: `SynthOptions::cancel`). Its result is then discarded by the batch.
pub fn flag() -> &'static AtomicBool {
    &ARMED
}

/// The signal's name (`SIGINT`, `SIGTERM`).
pub fn name(sig: i32) -> String {
    signal_hook::low_level::signal_name(sig)
        .map(str::to_string)
        .unwrap_or_else(|| format!("signal {sig}"))
}
