//! The clock of the parallel scatter phases: how long their tasks ran and how
//! long the pool's threads spent in them ([`crate::CellList::scatter_times`]).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Time of the parallel phases of the scatter passes ([`crate::CellList::scatter_times`]).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct ScatterTimes {
    /// The tasks' running time, summed over tasks.
    pub busy: Duration,
    /// Each phase's wall time times the pool's threads, summed over phases.
    pub span: Duration,
}

impl ScatterTimes {
    /// The share of the threads' time in the parallel phases since `before`
    /// that no task ran on them (`None` without a parallel phase since).
    pub fn waiting_since(&self, before: ScatterTimes) -> Option<f64> {
        let span = self.span.saturating_sub(before.span).as_secs_f64();
        let busy = self.busy.saturating_sub(before.busy).as_secs_f64();
        (span > 0.0).then(|| (1.0 - busy / span).clamp(0.0, 1.0))
    }
}

/// A running total of nanoseconds that parallel tasks add to.
#[derive(Debug, Default)]
pub(crate) struct Nanos(AtomicU64);

impl Nanos {
    pub(crate) fn add(&self, d: Duration) {
        self.0.fetch_add(d.as_nanos() as u64, Ordering::Relaxed);
    }
    pub(crate) fn get(&self) -> Duration {
        Duration::from_nanos(self.0.load(Ordering::Relaxed))
    }
}

/// The running totals behind [`ScatterTimes`].
#[derive(Debug, Default)]
pub(crate) struct ScatterClock {
    pub(crate) busy: Nanos,
    pub(crate) span: Nanos,
}

/// A copy of a list counts on from the totals of the original.
impl Clone for ScatterClock {
    fn clone(&self) -> Self {
        let c = ScatterClock::default();
        c.busy.add(self.busy.get());
        c.span.add(self.span.get());
        c
    }
}
