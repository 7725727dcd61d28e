//! The threads one simulation may use (issue 25): [`Threads`], a rayon pool of its own or
//! none.
//!
//! Decision: parallel work is split so that **nothing a thread computes depends on which
//! thread runs it or on how the work is cut**: each s-element program, each sender's radio
//! state and each receiver's ranging stream is touched by one task, and whatever is summed or
//! listed across them (counters, the air, the receptions per receiver) is merged afterwards
//! in the one sequential order. A run is therefore byte-identical at any thread count
//! (`tests/threads.rs`, and `snet reproduce --quick` at `--threads 1, 2, 3` in `.ci/run`).
//! With one thread (the default) no pool exists and the loop runs the sequential code it
//! always ran. The pool is the simulation's own, not rayon's global one, so a campaign's
//! `--jobs` pool and a run's `--threads` pool do not share workers. On `wasm32` there are no
//! threads: [`Threads::new`] gives the sequential loop whatever it is asked.

#[cfg(not(target_arch = "wasm32"))]
use std::sync::Arc;

/// Why a thread pool could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ThreadsError {
    /// The operating system refused the worker threads.
    #[error("cannot start {threads} worker threads: {reason}")]
    Pool {
        /// Threads asked for.
        threads: usize,
        /// What the thread pool builder said.
        reason: String,
    },
}

/// The threads of one simulation: sequential, or a rayon pool of `n > 1` workers.
#[derive(Clone, Default)]
pub struct Threads {
    #[cfg(not(target_arch = "wasm32"))]
    pool: Option<Arc<rayon::ThreadPool>>,
}

impl std::fmt::Debug for Threads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Threads({})", self.count())
    }
}

/// Items per task below which splitting costs more than it gains (a task is a chunk of
/// s-elements, senders or receivers; measured on `peers formation`, about 20 µs of work).
pub const MIN_CHUNK: usize = 512;

impl Threads {
    /// `n` threads: `1` is the sequential loop, `0` as many as the machine has
    /// ([`std::thread::available_parallelism`]).
    ///
    /// # Errors
    /// [`ThreadsError::Pool`] when the worker threads cannot be started.
    pub fn new(n: usize) -> Result<Self, ThreadsError> {
        let n = if n == 0 { available() } else { n };
        #[cfg(target_arch = "wasm32")]
        let _ = n;
        #[cfg(not(target_arch = "wasm32"))]
        if n > 1 {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .thread_name(|k| format!("snet-step-{k}"))
                .build()
                .map_err(|e| ThreadsError::Pool {
                    threads: n,
                    reason: e.to_string(),
                })?;
            return Ok(Self {
                pool: Some(Arc::new(pool)),
            });
        }
        Ok(Self::default())
    }

    /// The sequential loop (no pool).
    #[must_use]
    pub fn sequential() -> Self {
        Self::default()
    }

    /// Threads in use (1 when sequential).
    #[must_use]
    pub fn count(&self) -> usize {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(p) = &self.pool {
            return p.current_num_threads();
        }
        1
    }

    /// The pool, when there is more than one thread.
    #[cfg(not(target_arch = "wasm32"))]
    #[must_use]
    pub(crate) fn pool(&self) -> Option<&rayon::ThreadPool> {
        self.pool.as_deref()
    }

    /// The length of the chunks that `len` items are cut into: about four per thread (so a
    /// slow task is balanced by the others), never below [`MIN_CHUNK`].
    #[must_use]
    pub(crate) fn chunk_len(&self, len: usize) -> usize {
        len.div_ceil(4 * self.count()).max(MIN_CHUNK)
    }
}

/// The machine's cores as the standard library sees them (1 when it cannot tell).
#[must_use]
pub fn available() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_thread_is_the_sequential_loop_and_zero_is_the_machine() {
        assert_eq!(Threads::new(1).map(|t| t.count()).ok(), Some(1));
        assert_eq!(Threads::sequential().count(), 1);
        #[cfg(not(target_arch = "wasm32"))]
        {
            assert_eq!(Threads::new(3).map(|t| t.count()).ok(), Some(3));
            assert_eq!(Threads::new(0).map(|t| t.count()).ok(), Some(available()));
            assert!(Threads::new(1).is_ok_and(|t| t.pool().is_none()));
        }
    }

    #[test]
    fn chunks_are_never_below_the_minimum() {
        let t = Threads::sequential();
        assert_eq!(t.chunk_len(10), MIN_CHUNK);
        assert_eq!(t.chunk_len(100 * MIN_CHUNK), 25 * MIN_CHUNK);
    }
}
