//! Background jobs: one named thread per job, a result channel, a progress
//! fraction and a cancel flag. The UI polls and never waits; dropping the
//! handle cancels the job without blocking (the thread notices at its next
//! check and its result is thrown away).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};

/// What a running job sees: whether to stop, where to report progress, and
/// a way to hand back partial results.
pub struct JobContext<P> {
    state: Arc<Shared>,
    partial: Sender<P>,
    repaint: Option<eframe::egui::Context>,
}

struct Shared {
    cancelled: AtomicBool,
    /// Progress 0 to 1, as f32 bits.
    progress: AtomicU32,
}

impl<P> JobContext<P> {
    /// Whether the job should stop now.
    #[must_use]
    pub fn cancelled(&self) -> bool {
        self.state.cancelled.load(Ordering::Relaxed)
    }

    /// Reports progress (0 to 1) and asks the UI to redraw.
    pub fn set_progress(&self, fraction: f32) {
        self.state.progress.store(fraction.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
        self.repaint();
    }

    /// Hands one partial result to the UI; false when nobody listens any more.
    pub fn send(&self, partial: P) -> bool {
        let ok = self.partial.send(partial).is_ok();
        self.repaint();
        ok
    }

    fn repaint(&self) {
        if let Some(ctx) = &self.repaint {
            ctx.request_repaint();
        }
    }
}

/// A job running in the background: partial results of type `P`, a final
/// result of type `R`.
pub struct Job<P, R> {
    state: Arc<Shared>,
    partial: Receiver<P>,
    done: Receiver<R>,
    finished: bool,
}

impl<P: Send + 'static, R: Send + 'static> Job<P, R> {
    /// Starts `work` on a thread named `patina-{name}`; `repaint` is asked
    /// to redraw whenever the job reports.
    pub fn start(
        name: &str,
        repaint: Option<eframe::egui::Context>,
        work: impl FnOnce(&JobContext<P>) -> R + Send + 'static,
    ) -> Self {
        let state = Arc::new(Shared { cancelled: AtomicBool::new(false), progress: AtomicU32::new(0) });
        let (partial_tx, partial) = channel();
        let (done_tx, done) = channel();
        let context = JobContext { state: state.clone(), partial: partial_tx, repaint };
        let spawned = std::thread::Builder::new().name(format!("patina-{name}")).spawn(move || {
            let result = work(&context);
            let _ = done_tx.send(result);
            context.repaint();
        });
        // Without a thread the job simply never finishes; `failed` says so.
        Self { state, partial, done, finished: spawned.is_err() }
    }

    /// Partial results that have arrived since the last call.
    pub fn partials(&self) -> Vec<P> {
        self.partial.try_iter().collect()
    }

    /// The final result, once, when it has arrived.
    pub fn poll(&mut self) -> Option<R> {
        if self.finished {
            return None;
        }
        match self.done.try_recv() {
            Ok(r) => {
                self.finished = true;
                Some(r)
            }
            Err(TryRecvError::Disconnected) => {
                self.finished = true;
                None
            }
            Err(TryRecvError::Empty) => None,
        }
    }

    /// The job's last reported progress, 0 to 1.
    #[must_use]
    pub fn progress(&self) -> f32 {
        f32::from_bits(self.state.progress.load(Ordering::Relaxed))
    }

    /// Asks the job to stop.
    pub fn cancel(&self) {
        self.state.cancelled.store(true, Ordering::Relaxed);
    }
}

impl<P, R> Drop for Job<P, R> {
    fn drop(&mut self) {
        self.state.cancelled.store(true, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_partials_and_cancellation_arrive() {
        let mut job = Job::start("test", None, |cx: &JobContext<u32>| {
            for i in 0..3 {
                cx.send(i);
            }
            cx.set_progress(0.5);
            while !cx.cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            "stopped"
        });
        let mut partials = Vec::new();
        while partials.len() < 3 {
            partials.extend(job.partials());
        }
        assert_eq!(partials, [0, 1, 2]);
        assert!(job.poll().is_none(), "still running");
        job.cancel();
        let result = loop {
            if let Some(r) = job.poll() {
                break r;
            }
        };
        assert_eq!(result, "stopped");
        assert!(job.poll().is_none(), "the result comes once");
        assert_eq!(job.progress(), 0.5);
    }
}
