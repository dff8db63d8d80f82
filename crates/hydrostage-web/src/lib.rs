//! `hydrostage serve`: a web page for the hydrostage water-rocket simulator, and the JSON
//! API it uses.
//!
//! - [`router`]: the axum router (the page, its assets and `/api/*`); [`serve`] runs it.
//! - The page (`static/`: plain HTML, CSS and JS, with uPlot vendored from npm) is embedded
//!   in the binary, so it needs no network.
//! - Rockets arrive as JSON in the rocket file's schema and go through
//!   [`hydrostage_config::parse_json`], so a bad value gets the same key and message as the
//!   command line gives for the same rocket file.
//! - Work runs off the async threads and within [`Limits`] (see [`app`]).
//!
//! The API (documented in the README, "The web page"):
//!
//! | route | body | answer |
//! |---|---|---|
//! | `GET /api/presets` | | `{"presets": [...]}` |
//! | `POST /api/simulate[?points=N\|all]` | a rocket | `{"summary", "branches"}` |
//! | `POST /api/check` | a rocket | `{"rocket", "stages", "toml", "resolved_toml"}` |
//! | `POST /api/compare` | a rocket | as `hydrostage compare --format json` |
//! | `POST /api/sweep` | `{"rocket", "path", "from", "to", "points"}` | `{"rows", "best", ...}` |
//! | `POST /api/optimize` | `{"rocket", "variables": [{"path", "lower", "upper"}]}` | `{"values", "objective", "summary", ...}` |
//! | `POST /api/montecarlo` | `{"rocket", "vary": ["PATH=DISTRIBUTION"], "samples", "seed"}` | as `hydrostage montecarlo --format json`: statistics, `landing` per branch |
//! | `POST /api/thrust` | `{"rocket", "stage", "threshold_n", "model", "measured": [{"name", "text"}], "processing"}` | as `hydrostage thrust --format json`, with the curves |
//! | `POST /api/fit` | `{"rocket", "vary": [{"path", "lower", "upper"}], "observed": ["apogee_m=76.67±0.62"], "thrust": {"records": [{"name", "text"}], ...}}` | as `hydrostage fit --format json` |
//!
//! Errors: a 4xx status with `{"error": {"field": ..., "message": ...}}`.

pub mod app;
pub mod assets;
pub mod cache;
pub mod conn;
pub mod error;
pub mod fit;
pub mod flight;
pub mod limits;
pub mod open_files;
pub mod presets;
pub mod request;
pub mod studies;
pub mod thrust;

use std::future::Future;
use std::net::SocketAddr;

use axum::extract::{DefaultBodyLimit, Request};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::{self, Next};
use axum::response::Response;
use axum::routing::{get, post};
use axum::Router;

pub use app::{App, Queue};
pub use error::ApiError;
pub use limits::{FlightWeight, Limits};

/// The whole site: the page, its assets and the API, with `limits`.
pub fn router(limits: Limits) -> Router {
    router_with(App::new(limits))
}

/// [`router`] on the state `app` (which a caller may also use: to hold places in its
/// queues, [`App::turn`]).
pub fn router_with(app: App) -> Router {
    let body_bytes = app.limits().body_bytes;
    let mut r = Router::new()
        .route("/api/presets", get(presets::presets))
        .route("/api/simulate", post(flight::simulate))
        .route("/api/check", post(flight::check))
        .route("/api/compare", post(flight::compare))
        .route("/api/sweep", post(studies::sweep))
        .route("/api/optimize", post(studies::optimize))
        .route("/api/montecarlo", post(studies::montecarlo))
        .route(
            "/api/thrust",
            post(thrust::thrust).layer(DefaultBodyLimit::max(app.limits().thrust_body_bytes)),
        )
        .route(
            "/api/fit",
            post(fit::fit_route).layer(DefaultBodyLimit::max(app.limits().thrust_body_bytes)),
        );
    for asset in &assets::ASSETS {
        r = r.route(
            asset.path,
            get(move || async move { assets::respond(asset) }),
        );
    }
    r.route(
        "/index.html",
        get(|| async { assets::respond(&assets::ASSETS[0]) }),
    )
    .fallback(not_found)
    .method_not_allowed_fallback(method_not_allowed)
    .layer(DefaultBodyLimit::max(body_bytes))
    .layer(middleware::from_fn(security_headers))
    .with_state(app)
}

async fn not_found(req: Request) -> ApiError {
    ApiError::whole(
        StatusCode::NOT_FOUND,
        format!(
            "no such page or route: {} {}",
            req.method(),
            req.uri().path()
        ),
    )
}

async fn method_not_allowed(req: Request) -> ApiError {
    ApiError::whole(
        StatusCode::METHOD_NOT_ALLOWED,
        format!(
            "{} is not allowed on {} (the API's routes take POST, /api/presets GET)",
            req.method(),
            req.uri().path()
        ),
    )
}

/// Everything the page loads comes from this server (no network), and nothing is sniffed.
async fn security_headers(req: Request, next: Next) -> Response {
    let mut r = next.run(req).await;
    let h = r.headers_mut();
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(
            "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'",
        ),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    r
}

/// Serves [`router`] on `listener` until `shutdown` completes (in-flight requests finish),
/// its connections held to `limits` ([`conn`]).
///
/// # Errors
/// The listener fails.
pub async fn serve(
    listener: tokio::net::TcpListener,
    limits: Limits,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let listener = conn::GuardedListener::new(listener, &limits);
    axum::serve(listener, router(limits))
        .with_graceful_shutdown(shutdown)
        .await
}

/// Binds `addr`, calls `ready` with the bound address (port 0 picks a free one), and serves
/// until Ctrl-C, on a tokio runtime of its own: what `hydrostage serve` runs.
///
/// # Errors
/// The runtime cannot start, or the address cannot be bound.
pub fn serve_blocking(
    addr: SocketAddr,
    limits: Limits,
    ready: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(listener.local_addr()?);
        serve(listener, limits, async {
            // Without a signal handler the server runs until it is killed.
            if tokio::signal::ctrl_c().await.is_err() {
                std::future::pending::<()>().await;
            }
        })
        .await
    })
}
