//! Phase timing of a GPU step by CUDA events (`SPHYRNA_PROFILE=1`): an event is recorded on
//! the stream at the end of each phase, and a phase's time is the device time between its
//! event and the one before, so the stream is not stopped after each phase. The events are
//! read in batches (reading one waits for it, and the run goes on in between).
//!
//! Unsynchronised, a phase's time also holds any wait of the card for the host to queue the
//! phase's kernels (after the step's dt copy, say), so a short kernel that follows a wait can
//! look long. `SPHYRNA_PROFILE=sync` waits for the stream at each mark instead: each phase
//! then costs its kernels plus one launch latency, an upper bound for the short ones.

use super::device::cu;
use crate::error::Result;
use cudarc::driver::sys::CUevent_flags;
use cudarc::driver::{CudaEvent, CudaStream};

/// Events recorded before the batch is read.
const BATCH: usize = 64;

pub(super) struct PhaseTimer {
    /// The event that ends the last phase read.
    last: CudaEvent,
    /// Phases ended since, not yet read.
    pending: Vec<(&'static str, CudaEvent)>,
    /// Seconds per phase, in order of first use.
    totals: Vec<(&'static str, f64)>,
    /// Wait for the stream at each mark (`SPHYRNA_PROFILE=sync`).
    sync: bool,
}

/// Books to `totals` the device time of each of `pending`'s phases, the first measured from
/// `last` (waits for the events).
fn book(
    totals: &mut Vec<(&'static str, f64)>,
    last: &CudaEvent,
    pending: &[(&'static str, CudaEvent)],
) -> Result<()> {
    let mut prev = last;
    for (phase, e) in pending {
        let s = prev.elapsed_ms(e).map_err(cu)? as f64 * 1e-3;
        match totals.iter_mut().find(|(n, _)| n == phase) {
            Some(t) => t.1 += s,
            None => totals.push((phase, s)),
        }
        prev = e;
    }
    Ok(())
}

impl PhaseTimer {
    pub(super) fn new(st: &CudaStream, sync: bool) -> Result<Self> {
        Ok(Self {
            last: record(st)?,
            pending: Vec::with_capacity(BATCH),
            totals: Vec::new(),
            sync,
        })
    }

    /// Ends `phase`: the work queued on `st` since the previous mark is booked to it.
    pub(super) fn mark(&mut self, st: &CudaStream, phase: &'static str) -> Result<()> {
        if self.sync {
            st.synchronize().map_err(cu)?;
        }
        self.pending.push((phase, record(st)?));
        if self.pending.len() >= BATCH {
            book(&mut self.totals, &self.last, &self.pending)?;
            if let Some((_, e)) = self.pending.pop() {
                self.last = e;
            }
            self.pending.clear();
        }
        Ok(())
    }

    /// Seconds per phase so far, in order of first use (waits for the pending events).
    pub(super) fn totals(&self) -> Result<Vec<(&'static str, f64)>> {
        let mut t = self.totals.clone();
        book(&mut t, &self.last, &self.pending)?;
        Ok(t)
    }
}

/// An event with timing recorded on `st` now.
fn record(st: &CudaStream) -> Result<CudaEvent> {
    st.record_event(Some(CUevent_flags::CU_EVENT_DEFAULT))
        .map_err(cu)
}
