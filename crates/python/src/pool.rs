//! The rayon threads of the per-agent work: rayon's global pool unless `set_threads(n)` chose a
//! pool of `n` threads, which every entry point then runs in.

use std::sync::{Arc, RwLock};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

static POOL: RwLock<Option<Arc<rayon::ThreadPool>>> = RwLock::new(None);

fn current() -> Option<Arc<rayon::ThreadPool>> {
    match POOL.read() {
        Ok(guard) => guard.clone(),
        Err(poisoned) => poisoned.into_inner().clone(),
    }
}

/// Runs `work` in the chosen pool (or rayon's global one).
pub(crate) fn install<T: Send>(work: impl FnOnce() -> T + Send) -> T {
    match current() {
        Some(pool) => pool.install(work),
        None => work(),
    }
}

/// Sets the number of threads for the per-agent work (GV cells, footprints, gradient terms) of
/// every later call; `None` goes back to rayon's default (one per core, or `RAYON_NUM_THREADS`).
/// Results do not depend on it.
#[pyfunction]
#[pyo3(signature = (n))]
pub(crate) fn set_threads(n: Option<i64>) -> PyResult<()> {
    let pool = match n {
        None => None,
        Some(n) if n < 1 => {
            return Err(PyValueError::new_err(format!(
                "n: the number of threads must be at least 1, got {n}"
            )));
        }
        Some(n) if n > 4096 => {
            return Err(PyValueError::new_err(format!(
                "n: the number of threads must be at most 4096, got {n}"
            )));
        }
        Some(n) => {
            let threads = usize::try_from(n).map_err(|e| PyValueError::new_err(e.to_string()))?;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| {
                    PyRuntimeError::new_err(format!("cannot start {threads} threads: {e}"))
                })?;
            Some(Arc::new(pool))
        }
    };
    match POOL.write() {
        Ok(mut guard) => *guard = pool,
        Err(poisoned) => *poisoned.into_inner() = pool,
    }
    Ok(())
}

/// The number of threads the per-agent work uses now.
#[pyfunction]
pub(crate) fn get_threads() -> usize {
    install(rayon::current_num_threads)
}
