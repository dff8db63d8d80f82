//! The server's shared state, and running work off the async threads.
//!
//! Flights run on tokio's blocking threads (`spawn_blocking`) in two queues: light ones at
//! most [`Limits::concurrent_flights`] at once, heavy ones (a record that could hold more
//! than [`Limits::heavy_flight_samples`], [`Limits::weigh`]) at most
//! [`Limits::concurrent_heavy_flights`]; studies run on their own rayon pool, which leaves
//! one core to the flights when there are two or more, at most
//! [`Limits::concurrent_studies`] at once. A request waiting for its turn waits on the
//! async side and is told the server is busy after [`Limits::queue_wait`]: so a sweep or a
//! run of heavy flights never stalls the light requests, and a flood of them queues
//! instead of piling up threads.

use std::sync::Arc;

use axum::http::StatusCode;
use tokio::sync::Semaphore;

use crate::cache::AnswerCache;
use crate::error::ApiError;
use crate::limits::{FlightWeight, Limits};

/// One of the queues work waits in for its turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Queue {
    /// Light flights (and `/api/check`).
    Flights,
    /// Heavy flights.
    HeavyFlights,
    /// Studies (sweep, optimisation, comparison).
    Studies,
}

/// A place in a [`Queue`], held until dropped.
pub type Turn<'a> = tokio::sync::SemaphorePermit<'a>;

/// The state every handler shares.
#[derive(Clone)]
pub struct App(Arc<Inner>);

struct Inner {
    limits: Limits,
    flights: Semaphore,
    heavy_flights: Semaphore,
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
            heavy_flights: Semaphore::new(limits.concurrent_heavy_flights.max(1)),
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

    /// Runs `work` (one or a few flights, of `weight`) on a blocking thread, in its turn
    /// in the queue of its weight.
    ///
    /// # Errors
    /// The server stayed busy, `work`'s error, or a panic inside it (500).
    pub async fn flight<T, F>(&self, weight: FlightWeight, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
    {
        let queue = match weight {
            FlightWeight::Light => Queue::Flights,
            FlightWeight::Heavy => Queue::HeavyFlights,
        };
        let _turn = self.turn(queue).await?;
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
        let _turn = self.turn(Queue::Studies).await?;
        let app = self.clone();
        join(
            tokio::task::spawn_blocking(move || match &app.0.pool {
                Some(pool) => pool.install(work),
                None => work(),
            })
            .await,
        )
    }

    /// A place in `queue`, once one is free.
    ///
    /// # Errors
    /// None came free within [`Limits::queue_wait`]: the server is busy (503).
    pub async fn turn(&self, queue: Queue) -> Result<Turn<'_>, ApiError> {
        let (semaphore, message) = match queue {
            Queue::Flights => (
                &self.0.flights,
                "the server is busy with other flights; try again in a moment",
            ),
            Queue::HeavyFlights => (
                &self.0.heavy_flights,
                "the server is busy with other heavy flights (records of many samples); try \
                 again in a moment, or record fewer samples (a larger output_interval or dt)",
            ),
            Queue::Studies => (
                &self.0.studies,
                "the server is busy with other studies; try again in a moment",
            ),
        };
        match tokio::time::timeout(self.0.limits.queue_wait, semaphore.acquire()).await {
            Ok(Ok(permit)) => Ok(permit),
            _ => Err(ApiError::whole(StatusCode::SERVICE_UNAVAILABLE, message)),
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
