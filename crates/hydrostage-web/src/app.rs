//! The server's shared state, and running work off the async threads.
//!
//! Flights run on tokio's blocking threads (`spawn_blocking`), at most
//! [`Limits::concurrent_flights`] at once; studies run on their own rayon pool, which
//! leaves one core to the flights when there are two or more, at most
//! [`Limits::concurrent_studies`] at once. A request waiting for its turn waits on the
//! async side and is told the server is busy after [`Limits::queue_wait`]: so a sweep
//! never stalls the other requests, and a flood of them queues instead of piling up
//! threads.

use std::sync::Arc;

use axum::http::StatusCode;
use tokio::sync::Semaphore;

use crate::cache::AnswerCache;
use crate::error::ApiError;
use crate::limits::Limits;

/// The state every handler shares.
#[derive(Clone)]
pub struct App(Arc<Inner>);

struct Inner {
    limits: Limits,
    flights: Semaphore,
    studies: Semaphore,
    pool: Option<rayon::ThreadPool>,
    answers: AnswerCache,
}

impl App {
    /// The state for `limits`.
    pub fn new(limits: Limits) -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(cores.saturating_sub(1).max(1))
            .thread_name(|i| format!("hydrostage-study-{i}"))
            .build()
            // Without a pool of our own (threads refused), studies use rayon's global one.
            .ok();
        Self(Arc::new(Inner {
            flights: Semaphore::new(limits.concurrent_flights.max(1)),
            studies: Semaphore::new(limits.concurrent_studies.max(1)),
            answers: AnswerCache::new(limits.cache_bytes),
            limits,
            pool,
        }))
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.0.limits
    }

    /// The answers of recent flights, by request.
    pub fn answers(&self) -> &AnswerCache {
        &self.0.answers
    }

    /// Runs `work` (one or a few flights) on a blocking thread, in turn.
    ///
    /// # Errors
    /// The server stayed busy, `work`'s error, or a panic inside it (500).
    pub async fn flight<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
    {
        let _turn = self.turn(&self.0.flights).await?;
        join(tokio::task::spawn_blocking(work).await)
    }

    /// Runs `work` (a study) on the study pool, in turn.
    ///
    /// # Errors
    /// As [`App::flight`].
    pub async fn study<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
    {
        let _turn = self.turn(&self.0.studies).await?;
        let app = self.clone();
        join(
            tokio::task::spawn_blocking(move || match &app.0.pool {
                Some(pool) => pool.install(work),
                None => work(),
            })
            .await,
        )
    }

    async fn turn<'a>(
        &self,
        queue: &'a Semaphore,
    ) -> Result<tokio::sync::SemaphorePermit<'a>, ApiError> {
        let busy = || {
            ApiError::whole(
                StatusCode::SERVICE_UNAVAILABLE,
                "the server is busy with other flights; try again in a moment",
            )
        };
        match tokio::time::timeout(self.0.limits.queue_wait, queue.acquire()).await {
            Ok(Ok(permit)) => Ok(permit),
            _ => Err(busy()),
        }
    }
}

fn join<T>(r: Result<Result<T, ApiError>, tokio::task::JoinError>) -> Result<T, ApiError> {
    r.unwrap_or_else(|e| {
        Err(ApiError::whole(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("the computation failed ({e}); this is a bug, please report the request"),
        ))
    })
}
