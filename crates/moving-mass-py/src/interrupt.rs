//! Long calls (sweeps, tunes) off the Python thread: the job runs on a worker thread, in a
//! local rayon pool when `threads` is given, while the calling thread, without the GIL, wakes
//! every [`POLL`] to run Python's signal handlers. A pending `KeyboardInterrupt` sets the
//! job's cancel flag, the worker stops at its next check, and the exception is raised.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the calling thread checks for signals.
const POLL: Duration = Duration::from_millis(50);

/// A local rayon pool of `threads` workers (None: the global pool).
fn pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(crate::argument_error(
            "threads",
            "must be a whole number ≥ 1 (got 0)",
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string())),
    }
}

/// Runs `job(cancel)` on a worker thread as described in the module docs.
pub fn run<T, F>(py: Python<'_>, threads: Option<usize>, job: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&AtomicBool) -> T + Send,
{
    let pool = pool(threads)?;
    let cancel = AtomicBool::new(false);
    let caller = std::thread::current();
    std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let _wake = Wake(&caller);
            match &pool {
                Some(p) => p.install(|| job(&cancel)),
                None => job(&cancel),
            }
        });
        let mut interrupted = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(POLL));
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
        }
        let joined = worker.join();
        match (interrupted, joined) {
            (Some(e), _) => Err(e),
            (None, Ok(v)) => Ok(v),
            (None, Err(payload)) => std::panic::resume_unwind(payload),
        }
    })
}

/// Wakes the calling thread when the worker ends, normally or by unwinding.
struct Wake<'a>(&'a std::thread::Thread);

impl Drop for Wake<'_> {
    fn drop(&mut self) {
        self.0.unpark();
    }
}
