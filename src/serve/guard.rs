//! What every request passes before it reaches an endpoint, and what every
//! response carries.
//!
//! - `Host` must name the bound address, `localhost` (or a loopback
//!   address) or an `--allow-host` name, with the bound port if it gives
//!   one: a page of another site that a DNS name rebinds to this address
//!   is refused (403).
//! - A state-changing request (anything but GET and HEAD) must come from
//!   the page itself: an `Origin` other than one of those hosts at the
//!   bound port, or `Sec-Fetch-Site: cross-site`, is refused (403), and its
//!   body must be JSON (415), which a cross-origin form cannot send.
//! - Every response carries a Content-Security-Policy that allows the
//!   page's own script, style and pictures and nothing else, and forbids
//!   framing; `nosniff`, `no-referrer` and `no-store`.

use axum::extract::{Request, State};
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::net::SocketAddr;
use std::sync::Arc;

/// The policy every response carries.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// The hosts a request may name, and the bound port.
#[derive(Debug, Clone)]
pub struct Allowed {
    names: Vec<String>,
    port: u16,
}

impl Allowed {
    /// The bound address's own name, the loopback names and `extra`.
    pub fn new(bound: SocketAddr, extra: &[String]) -> Allowed {
        let mut names: Vec<String> = ["localhost", "127.0.0.1", "[::1]"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let ip = bound.ip();
        if !ip.is_unspecified() {
            names.push(match ip {
                std::net::IpAddr::V6(v6) => format!("[{v6}]"),
                v4 => v4.to_string(),
            });
        }
        names.extend(extra.iter().map(|h| h.to_ascii_lowercase()));
        Allowed {
            names,
            port: bound.port(),
        }
    }

    /// True if `host` (a `Host` header: a name, with or without a port)
    /// is one of these at the bound port.
    pub fn host(&self, host: &str) -> bool {
        let host = host.trim().to_ascii_lowercase();
        let (name, port) = split_port(&host);
        let port_ok = port.is_none_or(|p| p == self.port.to_string());
        port_ok && self.names.iter().any(|n| *n == name)
    }

    /// True if `origin` (`http://host:port`) is this server's.
    pub fn origin(&self, origin: &str) -> bool {
        origin
            .strip_prefix("http://")
            .is_some_and(|rest| split_port(rest).1.is_some() && self.host(rest))
    }
}

/// `name` and `port` of `host[:port]` (IPv6 in brackets).
fn split_port(host: &str) -> (&str, Option<&str>) {
    let colon = if host.starts_with('[') {
        host.find("]:").map(|i| i + 1)
    } else {
        host.rfind(':')
    };
    match colon {
        Some(i) => (&host[..i], Some(&host[i + 1..])),
        None => (host, None),
    }
}

/// Refuses what the module's doc says, and adds its headers to the rest.
pub async fn check(State(allowed): State<Arc<Allowed>>, request: Request, next: Next) -> Response {
    let authority = request.uri().authority().map(|a| a.as_str().to_owned());
    let refused = refusal(&allowed, request.method(), request.headers()).or_else(|| {
        // An absolute-form target (`GET http://host/`) names a host too.
        let a = authority.filter(|a| !allowed.host(a))?;
        Some((
            StatusCode::FORBIDDEN,
            format!("refused: '{a}' is not this server"),
        ))
    });
    let mut response = match refused {
        Some((status, why)) => {
            let body = super::api::error_body(None, &why);
            (status, [(header::CONTENT_TYPE, "application/json")], body).into_response()
        }
        None => next.run(request).await,
    };
    let headers = response.headers_mut();
    let fixed = [
        (header::CONTENT_SECURITY_POLICY, CONTENT_SECURITY_POLICY),
        (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        (header::REFERRER_POLICY, "no-referrer"),
        (header::CACHE_CONTROL, "no-store"),
        (header::X_FRAME_OPTIONS, "DENY"),
    ];
    for (name, value) in fixed {
        headers.insert(name, HeaderValue::from_static(value));
    }
    response
}

/// Why a request is refused, if it is.
fn refusal(
    allowed: &Allowed,
    method: &Method,
    headers: &HeaderMap,
) -> Option<(StatusCode, String)> {
    let text = |name: header::HeaderName| headers.get(name).and_then(|v| v.to_str().ok());
    if headers.get_all(header::HOST).iter().count() > 1 {
        return Some((
            StatusCode::BAD_REQUEST,
            "refused: more than one Host".into(),
        ));
    }
    let host = text(header::HOST).unwrap_or("");
    if !allowed.host(host) {
        let why =
            format!("refused: Host '{host}' is not this server's (allow it with --allow-host)");
        return Some((StatusCode::FORBIDDEN, why));
    }
    if method == Method::GET || method == Method::HEAD {
        return None;
    }
    if let Some(origin) = text(header::ORIGIN).filter(|o| !allowed.origin(o)) {
        return Some((
            StatusCode::FORBIDDEN,
            format!("refused: a request from another origin ({origin})"),
        ));
    }
    if headers
        .get("sec-fetch-site")
        .is_some_and(|v| v == "cross-site")
    {
        return Some((
            StatusCode::FORBIDDEN,
            "refused: a cross-site request".into(),
        ));
    }
    let media_type = |t: &str| {
        t.split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase()
    };
    let json = text(header::CONTENT_TYPE).is_some_and(|t| media_type(t) == "application/json");
    if !json {
        let why = "a request body must be JSON (Content-Type: application/json)";
        return Some((StatusCode::UNSUPPORTED_MEDIA_TYPE, why.into()));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_this_servers_hosts_and_origins_pass() {
        let a = Allowed::new("127.0.0.1:8765".parse().unwrap(), &["lab-pc".into()]);
        for ok in [
            "127.0.0.1:8765",
            "localhost:8765",
            "LOCALHOST",
            "[::1]:8765",
            "lab-pc:8765",
        ] {
            assert!(a.host(ok), "{ok}");
        }
        for bad in [
            "evil.example:8765",
            "127.0.0.1:80",
            "",
            "localhost.evil:8765",
            "127.0.0.2:8765",
        ] {
            assert!(!a.host(bad), "{bad}");
        }
        assert!(a.origin("http://localhost:8765"));
        assert!(!a.origin("http://localhost"));
        assert!(!a.origin("https://localhost:8765"));
        assert!(!a.origin("http://evil.example:8765"));
        assert!(!a.origin("null"));
        let any = Allowed::new("0.0.0.0:9".parse().unwrap(), &[]);
        assert!(!any.host("0.0.0.0:9") && any.host("127.0.0.1:9"));
    }
}
