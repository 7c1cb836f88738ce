//! The endpoints: the embedded page, and the library's view calls as JSON.
//!
//! | method and path | body | answer |
//! |---|---|---|
//! | `GET /` , `/app.js`, `/app.css` | | the page |
//! | `GET /api/start` | | shipped robots, settings, the paper's data, defaults |
//! | `POST /api/map` | `{client, view}` | [`MapView`](crate::run::explore::MapView) |
//! | `POST /api/point` | `{client, view, ratio, frequency_hz}` | [`PointView`](crate::run::explore::PointView) |
//! | `POST /api/design` | `{client, view, target_hz}` | [`DesignView`](crate::run::explore::DesignView) |
//! | `POST /api/reproduce` | `{client, view}` | [`Reproduction`](crate::run::explore::Reproduction) |
//! | `POST /api/export` | `{client, view, what}` | the file (`csv`, `svg`, `png`, `robot`) |
//! | `POST /api/time-domain` | `{client, view, ratio, frequency_hz}` | `{job}` |
//! | `POST /api/job` | `{client, job, cancel}` | its progress, or its [`TimeDomainView`](crate::run::explore::TimeDomainView) |
//!
//! An error is `{"error": {"setting", "message"}}`: 400 for bad input,
//! 409 for a call cancelled by a newer one, 422 for a numerical failure.

use super::calls::{Calls, Jobs, Running, check_client};
use super::guard::{self, Allowed};
use crate::error::{Error, Result};
use crate::run::explore::{Export, View};
use crate::run::threads::PoolCache;
use axum::Router;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use std::sync::Arc;

/// The pools the calls run on, one per call at a time, kept.
static POOLS: PoolCache = PoolCache::new();

/// The server's state.
pub struct Server {
    calls: Arc<Calls>,
    jobs: Jobs,
    running: Arc<tokio::sync::Semaphore>,
    allowed: Arc<Allowed>,
}

impl Server {
    /// A server that accepts the hosts `allowed`.
    pub fn new(allowed: Allowed) -> Server {
        Server {
            calls: Arc::new(Calls::default()),
            jobs: Jobs::default(),
            running: Arc::new(tokio::sync::Semaphore::new(super::MAX_RUNNING)),
            allowed: Arc::new(allowed),
        }
    }
}

/// The routes, the body cap and the guard.
pub fn router(server: Arc<Server>) -> Router {
    let allowed = server.allowed.clone();
    Router::new()
        .route(
            "/",
            get(|| {
                asset(
                    "text/html; charset=utf-8",
                    include_str!("assets/index.html"),
                )
            }),
        )
        .route(
            "/app.js",
            get(|| {
                asset(
                    "text/javascript; charset=utf-8",
                    include_str!("assets/app.js"),
                )
            }),
        )
        .route(
            "/app.css",
            get(|| asset("text/css; charset=utf-8", include_str!("assets/app.css"))),
        )
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/start", get(start))
        .route("/api/map", post(map))
        .route("/api/point", post(point))
        .route("/api/design", post(design))
        .route("/api/reproduce", post(reproduce))
        .route("/api/export", post(export))
        .route("/api/time-domain", post(time_domain))
        .route("/api/job", post(job))
        .layer(DefaultBodyLimit::max(super::MAX_BODY_BYTES))
        .layer(axum::middleware::from_fn_with_state(allowed, guard::check))
        .with_state(server)
}

/// An embedded asset.
async fn asset(media_type: &'static str, text: &'static str) -> Response {
    ([(header::CONTENT_TYPE, media_type)], text).into_response()
}

/// A JSON answer.
fn json(status: StatusCode, body: Vec<u8>) -> Response {
    (status, [(header::CONTENT_TYPE, "application/json")], body).into_response()
}

/// The answer of a call: its value as JSON, or its error.
fn answer<T: serde::Serialize>(result: Result<T>) -> (u16, Vec<u8>) {
    let failed = |e: &Error| {
        let status = match e {
            Error::Cancelled => 409,
            e if e.is_input_error() => 400,
            _ => 422,
        };
        (status, error_body(e.setting(), &e.to_string()))
    };
    match result
        .and_then(|v| serde_json::to_vec(&v).map_err(|e| Error::input("answer", e.to_string())))
    {
        Ok(bytes) => (200, bytes),
        Err(e) => failed(&e),
    }
}

/// `{"error": {"setting", "message"}}`.
pub fn error_body(setting: Option<&str>, message: &str) -> Vec<u8> {
    let body = serde_json::json!({"error": {"setting": setting, "message": message}});
    body.to_string().into_bytes()
}

/// The answer of a call run on a blocking thread: a panic is an internal
/// error (500), not the user's.
fn answer_joined<T: serde::Serialize>(
    joined: std::result::Result<Result<T>, tokio::task::JoinError>,
) -> (u16, Vec<u8>) {
    match joined {
        Ok(result) => answer(result),
        Err(e) => (
            500,
            error_body(None, &format!("internal error in twotail: {e}")),
        ),
    }
}

/// [`answer`] as a response.
fn respond<T: serde::Serialize>(result: Result<T>) -> Response {
    let (status, body) = answer(result);
    json_status(status, body)
}

/// A JSON body with `status`.
fn json_status(status: u16, body: Vec<u8>) -> Response {
    json(
        StatusCode::from_u16(status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR),
        body,
    )
}

/// The body parsed as `T`; an error names the field it is in
/// (`view.ratio`, as the setting `ratio`), or `request`.
fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T> {
    let mut json = serde_json::Deserializer::from_slice(body);
    serde_path_to_error::deserialize(&mut json).map_err(|e| {
        let path = e.path().to_string();
        let name = match path.as_str() {
            "." | "" => "request",
            p => p.strip_prefix("view.").unwrap_or(p),
        };
        Error::input(name, e.inner().to_string())
    })
}

/// A call about a view.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Call {
    client: String,
    view: View,
    #[serde(default)]
    ratio: Option<f64>,
    #[serde(default)]
    frequency_hz: Option<f64>,
    #[serde(default)]
    target_hz: Option<f64>,
    #[serde(default)]
    what: Option<Export>,
}

impl Call {
    /// A number the call needs, or an input error naming it.
    fn needs(value: Option<f64>, name: &str) -> Result<f64> {
        value.ok_or_else(|| Error::input(name, "is required"))
    }
}

/// Runs `work` on a call of its own (superseding the client's previous one
/// of `kind`), off the async threads, when a turn is free; the turn is
/// held until the work ends, also when the request is dropped first.
async fn compute<T, F>(server: &Server, client: &str, kind: &'static str, work: F) -> Response
where
    T: serde::Serialize + Send + 'static,
    F: FnOnce() -> Result<T> + Send + 'static,
{
    if let Err(e) = check_client(client) {
        return respond::<()>(Err(e));
    }
    let running: Running = server.calls.start(client, kind);
    let token = running.token.clone();
    let (status, body) = answer_joined(blocking(server, token, work).await);
    json_status(status, body)
}

/// `work` on a blocking thread and a pool carrying `token`, once a turn
/// is free (the turn moves with the work).
async fn blocking<T, F>(
    server: &Server,
    token: crate::cancel::Token,
    work: F,
) -> std::result::Result<Result<T>, tokio::task::JoinError>
where
    T: Send + 'static,
    F: FnOnce() -> Result<T> + Send + 'static,
{
    let Ok(turn) = server.running.clone().acquire_owned().await else {
        return Ok(Err(Error::Cancelled));
    };
    tokio::task::spawn_blocking(move || {
        let _turn = turn;
        token.check()?;
        POOLS.install(None, &token, work).and_then(|r| r)
    })
    .await
}

/// Parses a [`Call`] and runs `work` on its view as [`compute`] does.
async fn call<T, F>(server: Arc<Server>, body: Bytes, kind: &'static str, work: F) -> Response
where
    T: serde::Serialize + Send + 'static,
    F: FnOnce(Call) -> Result<T> + Send + 'static,
{
    let call: Call = match parse(&body) {
        Ok(c) => c,
        Err(e) => return respond::<()>(Err(e)),
    };
    let client = call.client.clone();
    compute(&server, &client, kind, move || work(call)).await
}

/// What the page needs first: the shipped robots, the settings, the
/// paper's data and the defaults.
async fn start() -> Response {
    use crate::run::explore as x;
    let robots: Vec<_> = x::shipped_robots()
        .into_iter()
        .map(|(name, robot)| serde_json::json!({"name": name, "robot": robot}))
        .collect();
    let body = serde_json::json!({
        "robots": robots,
        "settings": x::settings(),
        "overlays": x::overlays(),
        "beams": ["timoshenko-rayleigh", "euler-bernoulli"],
        "ratio": crate::study::sweep::DEFAULT_RATIOS,
        "freq": crate::study::sweep::DEFAULT_FREQUENCIES,
        "max_points": crate::run::memory::MAX_POINTS_IN_MEMORY,
        "version": env!("CARGO_PKG_VERSION"),
    });
    json(StatusCode::OK, body.to_string().into_bytes())
}

async fn map(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    call(s, body, "map", |c| c.view.map(&crate::progress::Silent)).await
}

async fn point(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    call(s, body, "point", |c| {
        let ratio = Call::needs(c.ratio, "ratio")?;
        c.view
            .point(ratio, Call::needs(c.frequency_hz, "frequency_hz")?)
    })
    .await
}

async fn design(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    call(s, body, "design", |c| {
        c.view.design(Call::needs(c.target_hz, "target_hz")?)
    })
    .await
}

async fn reproduce(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    call(s, body, "reproduce", |c| c.view.reproduce()).await
}

async fn export(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    let call: Call = match parse(&body) {
        Ok(c) => c,
        Err(e) => return respond::<()>(Err(e)),
    };
    let client = call.client.clone();
    let Some(what) = call.what else {
        return respond::<()>(Err(Error::input(
            "what",
            "is required: csv, svg, png or robot",
        )));
    };
    // Each kind of file its own call: downloading one does not cancel another.
    let kind = match what {
        Export::Csv => "export-csv",
        Export::Svg => "export-svg",
        Export::Png => "export-png",
        Export::Robot => "export-robot",
    };
    if let Err(e) = check_client(&client) {
        return respond::<()>(Err(e));
    }
    let running = s.calls.start(&client, kind);
    let done = blocking(&s, running.token.clone(), move || call.view.export(what)).await;
    match done {
        Ok(Ok(d)) => {
            let disposition = format!("attachment; filename=\"{}\"", d.name);
            let headers = [
                (header::CONTENT_TYPE, d.media_type.to_string()),
                (header::CONTENT_DISPOSITION, disposition),
            ];
            (headers, d.bytes).into_response()
        }
        failed => {
            let (status, body) = answer_joined(failed.map(|r| r.map(|_| ())));
            json_status(status, body)
        }
    }
}

/// Starts a time-domain run as a job: checks the point, then answers
/// `{job}` at once and runs it on the job's own token (a newer run of the
/// client cancels it).
async fn time_domain(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    let started = parse::<Call>(&body).and_then(|c| {
        check_client(&c.client)?;
        let (ratio, f) = (
            Call::needs(c.ratio, "ratio")?,
            Call::needs(c.frequency_hz, "frequency_hz")?,
        );
        c.view.check_time_domain(ratio, f)?;
        let (id, job) = s.jobs.add(&c.client)?;
        Ok((id, job, c.view, ratio, f))
    });
    let (id, job, view, ratio, f) = match started {
        Ok(s) => s,
        Err(e) => return respond::<()>(Err(e)),
    };
    let server = s.clone();
    tokio::spawn(async move {
        let j = job.clone();
        let run = move || view.time_domain(ratio, f, j.counter.as_ref());
        let (status, body) = answer_joined(blocking(&server, job.token.clone(), run).await);
        job.end(status, body);
    });
    respond(Ok(serde_json::json!({"job": id})))
}

/// A poll of a job (or its cancellation).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JobCall {
    client: String,
    job: u64,
    #[serde(default)]
    cancel: bool,
}

/// A job's progress `{running, done, total}` or, once ended, its answer
/// (then forgotten).
async fn job(State(s): State<Arc<Server>>, body: Bytes) -> Response {
    let asked: JobCall = match parse(&body) {
        Ok(c) => c,
        Err(e) => return respond::<()>(Err(e)),
    };
    let Some(job) = s.jobs.get(asked.job, &asked.client, true) else {
        return respond::<()>(Err(Error::input(
            "job",
            format!("no job {} of this client", asked.job),
        )));
    };
    if asked.cancel {
        job.token.cancel();
    }
    let ended = job.answer.lock().ok().and_then(|a| a.clone());
    if let Some((status, body, _)) = ended {
        return json_status(status, body);
    }
    let (done, total) = job.counter.get();
    respond(Ok(
        serde_json::json!({"running": true, "done": done, "total": total}),
    ))
}
