//! Data parallelism behind the default `parallel` feature.
//!
//! With the feature (the default) this is rayon's prelude: `par_iter()` / `into_par_iter()`
//! run sweeps, tune searches and modal position sweeps on all cores. Without it (for an
//! embedding that brings its own threads, or a target without them) the same calls are plain
//! sequential iterators, so the code that uses them is written once. Results never depend on
//! the choice: every parallel map in the library is collected in input order.

#[cfg(feature = "parallel")]
pub(crate) use rayon::prelude::*;

/// Number of worker threads a parallel map uses (1 without the `parallel` feature).
#[cfg(feature = "parallel")]
pub(crate) fn threads() -> usize {
    rayon::current_num_threads()
}

#[cfg(not(feature = "parallel"))]
pub(crate) use sequential::*;

/// Number of worker threads a parallel map uses (1 without the `parallel` feature).
#[cfg(not(feature = "parallel"))]
pub(crate) fn threads() -> usize {
    1
}

#[cfg(not(feature = "parallel"))]
mod sequential {
    /// `into_par_iter()` as a sequential `into_iter()`.
    pub(crate) trait IntoParallelIterator: IntoIterator + Sized {
        fn into_par_iter(self) -> Self::IntoIter {
            self.into_iter()
        }
    }
    impl<I: IntoIterator> IntoParallelIterator for I {}

    /// `par_iter()` on a slice (and so on a `Vec`) as a sequential `iter()`.
    pub(crate) trait ParallelSlice<T> {
        fn par_iter(&self) -> std::slice::Iter<'_, T>;
    }
    impl<T> ParallelSlice<T> for [T] {
        fn par_iter(&self) -> std::slice::Iter<'_, T> {
            self.iter()
        }
    }
}
