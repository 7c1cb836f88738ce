//! The explorer, `twotail serve`: a local web page over the library
//! (feature `serve`, axum on tokio), a face as the command line and the
//! Python module are.
//!
//! Every endpoint parses its JSON body into the library's view
//! ([`crate::run::explore::View`]) and calls it, so the map, a point, the
//! time-domain model, the inverse design, the downloads and the command
//! line that reproduces them are the library's, validated as the CLI's
//! flags are; a bad value comes back as HTTP 400 with the library's
//! message and the setting it names. The page, its script and its style
//! are embedded in the binary (`assets/`): nothing is fetched from
//! elsewhere, and no request reads or writes a file.
//!
//! Each call runs on a pool carrying a cancel token of its own
//! ([`crate::run::threads::PoolCache`]); a newer call of the same client
//! and kind cancels the older one through its token
//! (`calls::Calls`), and a call whose client went away is cancelled too.
//! A client never cancels another's work. At most [`MAX_RUNNING`] calls
//! compute at once; the rest wait their turn.
//!
//! Security for a page on loopback: requests whose `Host` is not the bound
//! address, `localhost` or an `--allow-host` name are refused (DNS
//! rebinding), as are state-changing requests from another origin; every
//! response carries a restrictive Content-Security-Policy
//! (`guard`). Bodies are capped at [`MAX_BODY_BYTES`] and maps at the
//! library's in-memory cap ([`crate::run::memory::MAX_POINTS_IN_MEMORY`]).

mod api;
mod calls;
mod guard;

use crate::error::{Error, Result};
use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

/// Largest request body (bytes).
pub const MAX_BODY_BYTES: usize = 1 << 20;
/// Calls computing at once; others wait.
pub const MAX_RUNNING: usize = 4;
/// The port `twotail serve` binds by default.
pub const DEFAULT_PORT: u16 = 8765;
/// The address it binds by default (loopback).
pub const DEFAULT_HOST: &str = "127.0.0.1";

/// Where and how to serve (the flags of `twotail serve`).
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct ServeOptions {
    /// The address to bind: an IP address (127.0.0.1, ::1, 0.0.0.0 for
    /// every interface) or localhost. Anything but loopback is warned of:
    /// the page has no authentication.
    #[arg(long, default_value = DEFAULT_HOST)]
    pub host: String,
    /// The port (0: one the system picks; the URL printed names it).
    #[arg(long, default_value_t = DEFAULT_PORT)]
    pub port: u16,
    /// A host name or address the page may be reached by besides the
    /// bound address and localhost (repeatable): with --host 0.0.0.0, the
    /// machine's own names and addresses. Requests naming any other Host
    /// are refused (DNS rebinding).
    #[arg(long = "allow-host", value_name = "NAME")]
    pub allow_hosts: Vec<String>,
    /// Open the page in the desktop's browser.
    #[arg(long)]
    pub open: bool,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions {
            host: DEFAULT_HOST.into(),
            port: DEFAULT_PORT,
            allow_hosts: Vec::new(),
            open: false,
        }
    }
}

impl ServeOptions {
    /// The address to bind.
    ///
    /// # Errors
    /// A host that is neither an IP address nor `localhost` (named `host`),
    /// an empty or malformed `allow-host`.
    pub fn address(&self) -> Result<SocketAddr> {
        self.allowed_names()?;
        let ip: IpAddr = match self.host.as_str() {
            "localhost" => IpAddr::from([127, 0, 0, 1]),
            h => h.parse().map_err(|_| {
                Error::input(
                    "host",
                    format!("'{h}' is not an IP address (127.0.0.1, ::1, 0.0.0.0) or localhost"),
                )
            })?,
        };
        Ok(SocketAddr::new(ip, self.port))
    }

    /// The `--allow-host` names as a `Host` header gives them: lower case,
    /// an IPv6 address in brackets.
    ///
    /// # Errors
    /// A name with a port, or not a host name or address (named
    /// `allow-host`).
    pub fn allowed_names(&self) -> Result<Vec<String>> {
        let refuse = |name: &str, why: &str| Error::input("allow-host", format!("'{name}' {why}"));
        self.allow_hosts
            .iter()
            .map(|name| {
                let bare = name.trim_start_matches('[').trim_end_matches(']');
                if let Ok(v6) = bare.parse::<std::net::Ipv6Addr>() {
                    return Ok(format!("[{v6}]"));
                }
                let ok = !name.is_empty()
                    && name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || ".-".contains(c));
                if name.contains(':') {
                    Err(refuse(
                        name,
                        "has a port: give the name alone (the port is the bound one)",
                    ))
                } else if ok {
                    Ok(name.to_ascii_lowercase())
                } else {
                    Err(refuse(
                        name,
                        "is not a host name or address (letters, digits, '.', '-')",
                    ))
                }
            })
            .collect()
    }

    /// What to warn of before serving: a page without authentication on
    /// an address other machines reach.
    pub fn warnings(&self) -> Vec<String> {
        match self.address() {
            Ok(a) if !a.ip().is_loopback() => vec![format!(
                "warning: serving on {} - the page has no authentication: anyone who reaches this address can use it",
                a.ip()
            )],
            _ => Vec::new(),
        }
    }
}

/// `twotail serve`: warns on stderr of an address other machines reach,
/// prints the page's URL on stdout, opens it with `open`, and serves until
/// Ctrl-C ([`serve`]).
///
/// # Errors
/// As [`serve`].
pub fn run(options: &ServeOptions) -> Result<()> {
    for w in options.warnings() {
        eprintln!("twotail: {w}");
    }
    serve(options, |url| {
        use std::io::Write;
        let mut out = std::io::stdout();
        let _ =
            writeln!(out, "twotail explorer at {url} (Ctrl-C stops it)").and_then(|()| out.flush());
        if options.open
            && let Err(e) = open_in_browser(url)
        {
            eprintln!("twotail: could not open a browser: {e}");
        }
    })
}

/// Serves the explorer until Ctrl-C (or `stop` resolves), then stops
/// cleanly: binds, calls `ready` with the page's URL, and answers requests.
///
/// # Errors
/// Bad options ([`ServeOptions::address`]); an address that cannot be
/// bound ([`Error::Io`]).
pub fn serve(options: &ServeOptions, ready: impl FnOnce(&str)) -> Result<()> {
    let address = options.address()?;
    let io = |what: &str, e: std::io::Error| Error::Io {
        path: what.into(),
        source: e,
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| io("the server's runtime", e))?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(address)
            .await
            .map_err(|e| io(&format!("address {address}"), e))?;
        let bound = listener.local_addr().map_err(|e| io("address", e))?;
        let allowed = guard::Allowed::new(bound, &options.allowed_names()?);
        ready(&url(bound));
        let app = api::router(Arc::new(api::Server::new(allowed)));
        let stop = async {
            let _ = tokio::signal::ctrl_c().await;
        };
        axum::serve(listener, app)
            .with_graceful_shutdown(stop)
            .await
            .map_err(|e| io("serving", e))
    })
}

/// The page's URL at `bound` (loopback for an unspecified address).
fn url(bound: SocketAddr) -> String {
    let ip = if bound.ip().is_unspecified() {
        IpAddr::from([127, 0, 0, 1])
    } else {
        bound.ip()
    };
    match ip {
        IpAddr::V6(v6) => format!("http://[{v6}]:{}/", bound.port()),
        IpAddr::V4(v4) => format!("http://{v4}:{}/", bound.port()),
    }
}

/// Opens `url` in the desktop's browser (`xdg-open`, `open` on macOS,
/// `start` on Windows), without waiting for it.
///
/// # Errors
/// [`Error::Io`] if no opener could be started.
pub fn open_in_browser(url: &str) -> Result<()> {
    let (program, args): (&str, Vec<&str>) = if cfg!(target_os = "macos") {
        ("open", vec![url])
    } else if cfg!(windows) {
        ("cmd", vec!["/C", "start", "", url])
    } else {
        ("xdg-open", vec![url])
    };
    std::process::Command::new(program)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .map(|_| ())
        .map_err(|e| Error::Io {
            path: program.into(),
            source: e,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hosts_are_checked_and_other_addresses_warned_of() {
        let mut o = ServeOptions::default();
        assert!(o.address().unwrap().ip().is_loopback());
        assert!(o.warnings().is_empty());
        o.host = "0.0.0.0".into();
        assert!(o.warnings()[0].contains("no authentication"));
        o.host = "example.org".into();
        assert!(o.address().unwrap_err().to_string().starts_with("host:"));
        o.host = "::1".into();
        o.allow_hosts = vec!["lab-pc:5555".into()];
        assert!(o.address().unwrap_err().to_string().contains("has a port"));
        o.allow_hosts = vec!["::1".into(), "Lab-PC".into()];
        assert_eq!(o.allowed_names().unwrap(), ["[::1]", "lab-pc"]);
        o.allow_hosts = vec!["bad host".into()];
        assert!(
            o.address()
                .unwrap_err()
                .to_string()
                .starts_with("allow-host:")
        );
        assert_eq!(url("[::1]:80".parse().unwrap()), "http://[::1]:80/");
        assert_eq!(url("0.0.0.0:8".parse().unwrap()), "http://127.0.0.1:8/");
    }
}
