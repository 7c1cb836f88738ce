//! `twotail serve`: the explorer's endpoints against the library and the
//! CLI, its security checks, concurrency, malformed requests and memory,
//! over real HTTP to the binary (a raw client: each request on its own
//! connection).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A running `twotail serve --port 0`, killed when dropped.
struct Server {
    child: Child,
    addr: SocketAddr,
}

impl Server {
    fn start(extra: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_twotail"))
            .args(["serve", "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line.split_whitespace().nth(3).expect("the URL is printed");
        let addr = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .parse()
            .unwrap();
        Server { child, addr }
    }

    fn host(&self) -> String {
        self.addr.to_string()
    }

    /// Sends `raw` and reads the whole answer: status, head, body.
    fn raw(&self, raw: &[u8]) -> (u16, String, Vec<u8>) {
        let mut s = TcpStream::connect(self.addr).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
        let _ = s.write_all(raw);
        let mut out = Vec::new();
        let _ = s.read_to_end(&mut out);
        let split = out
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .unwrap_or(out.len());
        let head = String::from_utf8_lossy(&out[..split]).to_string();
        let body = out.get(split + 4..).unwrap_or_default().to_vec();
        let status = head
            .split_whitespace()
            .nth(1)
            .and_then(|c| c.parse().ok())
            .unwrap_or(0);
        (status, head, body)
    }

    fn get(&self, path: &str) -> (u16, String, Vec<u8>) {
        let host = self.host();
        self.raw(
            format!("GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n").as_bytes(),
        )
    }

    fn post_with(&self, path: &str, body: &str, headers: &str) -> (u16, String, Vec<u8>) {
        let host = self.host();
        let req = format!(
            "POST {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n{headers}Content-Length: {}\r\n\r\n{body}",
            body.len()
        );
        self.raw(req.as_bytes())
    }

    fn post(&self, path: &str, body: &str) -> (u16, String, Vec<u8>) {
        self.post_with(path, body, "Content-Type: application/json\r\n")
    }

    fn rss_kib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn robot() -> String {
    std::fs::read_to_string(super::common::robots_dir().join("figure2a.json")).unwrap()
}

/// A call's body: `client`, the view of the default robot on `grid`
/// (`ratio`, `freq`) and `more` fields.
fn call(client: &str, grid: (&str, &str), more: &str) -> String {
    let (ratio, freq) = grid;
    format!(
        r#"{{"client":"{client}","view":{{"robot":{},"ratio":"{ratio}","freq":"{freq}"}}{more}}}"#,
        robot()
    )
}

fn json(body: &[u8]) -> serde_json::Value {
    serde_json::from_slice(body)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(body)))
}

#[test]
fn the_page_and_its_assets_are_served_with_a_strict_policy() {
    let s = Server::start(&[]);
    for (path, kind) in [
        ("/", "text/html"),
        ("/app.js", "text/javascript"),
        ("/app.css", "text/css"),
    ] {
        let (status, head, body) = s.get(path);
        assert_eq!(status, 200, "{path}: {head}");
        let head = head.to_ascii_lowercase();
        assert!(head.contains(&format!("content-type: {kind}")), "{head}");
        assert!(
            head.contains("content-security-policy: default-src 'none'; script-src 'self'"),
            "{head}"
        );
        assert!(
            head.contains("x-frame-options: deny") && head.contains("nosniff"),
            "{head}"
        );
        assert!(!body.is_empty());
    }
    // Nothing of the page is fetched from elsewhere.
    let (_, _, page) = s.get("/");
    let page = String::from_utf8(page).unwrap();
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "{page}"
    );
    let start = json(&s.get("/api/start").2);
    assert!(start["robots"].as_array().unwrap().len() >= 3);
    assert_eq!(start["settings"].as_array().unwrap().len(), 16);
}

#[test]
fn foreign_hosts_origins_and_non_json_bodies_are_refused() {
    let s = Server::start(&["--allow-host", "lab-pc"]);
    let port = s.addr.port();
    let get = |host: &str| {
        s.raw(format!("GET / HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n").as_bytes())
            .0
    };
    assert_eq!(get("evil.example"), 403, "DNS rebinding");
    assert_eq!(get(&format!("evil.example:{port}")), 403);
    assert_eq!(get(&format!("127.0.0.1:{}", port.wrapping_add(1))), 403);
    assert_eq!(get(&format!("localhost:{port}")), 200);
    assert_eq!(get(&format!("lab-pc:{port}")), 200);
    let body = call("o1", ("1:2:3", "1:20:3"), "");
    let json_type = "Content-Type: application/json\r\n";
    let foreign = format!("{json_type}Origin: http://evil.example:{port}\r\n");
    assert_eq!(s.post_with("/api/map", &body, &foreign).0, 403);
    let cross = format!("{json_type}Sec-Fetch-Site: cross-site\r\n");
    assert_eq!(s.post_with("/api/map", &body, &cross).0, 403);
    let form = "Content-Type: application/x-www-form-urlencoded\r\n";
    assert_eq!(s.post_with("/api/map", &body, form).0, 415);
    let own = format!("{json_type}Origin: http://localhost:{port}\r\n");
    assert_eq!(s.post_with("/api/map", &body, &own).0, 200);
    let typed = "Content-Type: Application/JSON; charset=utf-8\r\n";
    assert_eq!(s.post_with("/api/map", &body, typed).0, 200);
    let lookalike = "Content-Type: application/jsonfoo\r\n";
    assert_eq!(s.post_with("/api/map", &body, lookalike).0, 415);
    let host = s.host();
    let two = format!(
        "GET / HTTP/1.1\r\nHost: {host}\r\nHost: evil.example\r\nConnection: close\r\n\r\n"
    );
    assert_eq!(s.raw(two.as_bytes()).0, 400);
    let absolute =
        format!("GET http://evil.example/ HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n");
    let (status, head, body) = s.raw(absolute.as_bytes());
    assert_eq!(status, 403);
    assert!(
        head.to_ascii_lowercase()
            .contains("content-security-policy")
    );
    assert!(
        json(&body)["error"]["message"]
            .as_str()
            .unwrap()
            .contains("evil.example")
    );
}

#[test]
fn bad_values_come_back_as_400_with_the_librarys_message_and_setting() {
    let s = Server::start(&[]);
    let bad = robot().replace("\"radius_um\": 2.2", "\"radius_um\": -2");
    let body = format!(r#"{{"client":"b1","view":{{"robot":{bad}}}}}"#);
    let (status, _, answer) = s.post("/api/map", &body);
    assert_eq!(status, 400);
    let e = &json(&answer)["error"];
    assert_eq!(e["setting"], "tails.radius_um");
    assert_eq!(
        e["message"],
        "tails.radius_um = -2 is out of range: expected a value in [1e-3, 1e3]"
    );
    let (status, _, answer) = s.post("/api/map", &call("b1", ("1:2:3", "1:20:0"), ""));
    assert_eq!(status, 400);
    assert!(
        json(&answer)["error"]["setting"]
            .as_str()
            .unwrap()
            .starts_with("freq")
    );
    // The library's in-memory cap on the grid, before any work.
    let t = Instant::now();
    let (status, _, answer) = s.post("/api/map", &call("b1", ("1:2:5000", "1:20:2000"), ""));
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&answer));
    assert!(
        json(&answer)["error"]["message"]
            .as_str()
            .unwrap()
            .contains("5000000")
    );
    assert!(t.elapsed() < Duration::from_secs(5));
    let (status, _, answer) = s.post(
        "/api/point",
        &call("b1", ("1:2:3", "1:20:3"), r#","ratio":1.5"#),
    );
    assert_eq!(
        (status, json(&answer)["error"]["setting"].as_str()),
        (400, Some("frequency_hz"))
    );
    let (status, _, answer) = s.post(
        "/api/map",
        r#"{"client":"b1","view":{"robot":{}},"extra":1}"#,
    );
    assert_eq!(
        (status, json(&answer)["error"]["setting"].as_str()),
        (400, Some("extra"))
    );
    let (status, _, _) = s.post("/api/map", &call("bad client", ("1:2:3", "1:20:3"), ""));
    assert_eq!(status, 400);
    // Wrong types name their field.
    let typed = robot().replace("\"radius_um\": 2.2", "\"radius_um\": \"2.2\"");
    let body = format!(r#"{{"client":"b1","view":{{"robot":{typed}}}}}"#);
    let (status, _, answer) = s.post("/api/map", &body);
    assert_eq!(
        (status, json(&answer)["error"]["setting"].as_str()),
        (400, Some("tails.radius_um"))
    );
    let body = format!(
        r#"{{"client":"b1","view":{{"robot":{},"ratio":1.5}}}}"#,
        robot()
    );
    let (status, _, answer) = s.post("/api/map", &body);
    assert_eq!(
        (status, json(&answer)["error"]["setting"].as_str()),
        (400, Some("ratio"))
    );
    // A time-domain point is checked before it is given a job.
    let more = r#","ratio":1.5,"frequency_hz":1e5"#;
    let (status, _, answer) = s.post("/api/time-domain", &call("b1", ("1:2:3", "1:20:3"), more));
    assert_eq!(
        (status, json(&answer)["error"]["setting"].as_str()),
        (400, Some("frequency_hz"))
    );
}

#[test]
fn bodies_over_a_megabyte_are_refused() {
    let s = Server::start(&[]);
    let big = format!(
        r#"{{"client":"m","view":{{"robot":{{"provenance":"{}"}}}}}}"#,
        "x".repeat(1 << 20)
    );
    assert_eq!(s.post("/api/map", &big).0, 413);
    assert_eq!(s.get("/").0, 200);
}

#[test]
fn the_map_is_the_librarys_sweep_and_its_export_reproduces_the_cli_csv() {
    let s = Server::start(&[]);
    let grid = ("1.25,1.5,1.75,2", "1:20:39");
    let map = json(&s.post("/api/map", &call("e1", grid, "")).2);
    let roots: Vec<f64> = map["reversals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["reversal_hz"][0].as_f64().unwrap_or(f64::NAN))
        .collect();
    // The README's reversal frequencies of the default robot.
    for (got, want) in roots.iter().zip([5.86, 4.38, 3.51, 3.02]) {
        assert!((got - want).abs() < 0.006, "{roots:?}");
    }
    let (status, head, csv) = s.post("/api/export", &call("e1", grid, r#","what":"csv""#));
    assert_eq!(status, 200);
    assert!(head.contains("filename=\"map.csv\""), "{head}");
    let (_, _, robot_file) = s.post("/api/export", &call("e1", grid, r#","what":"robot""#));
    let r = json(&s.post("/api/reproduce", &call("e1", grid, "")).2);
    let dir = super::common::tempdir();
    std::fs::write(dir.path().join("robot.json"), robot_file).unwrap();
    for line in [&r["command"], &r["command_with_set"]] {
        let words: Vec<&str> = line.as_str().unwrap().split(' ').collect();
        assert_eq!(words[0], "twotail");
        let done = super::common::twotail(dir.path())
            .args(&words[1..])
            .output()
            .unwrap();
        assert!(
            done.status.success(),
            "{line}: {}",
            String::from_utf8_lossy(&done.stderr)
        );
        assert_eq!(
            std::fs::read(dir.path().join("map.csv")).unwrap(),
            csv,
            "{line}"
        );
    }
    for (what, magic) in [("svg", &b"<svg"[..]), ("png", &b"\x89PNG"[..])] {
        let (status, _, bytes) = s.post(
            "/api/export",
            &call("e1", grid, &format!(r#","what":"{what}""#)),
        );
        assert_eq!(status, 200);
        assert!(
            bytes.windows(magic.len()).take(200).any(|w| w == magic),
            "{what}"
        );
    }
}

#[test]
fn a_point_a_design_and_a_time_domain_run() {
    let s = Server::start(&[]);
    let grid = ("1:2:11", "1:20:20");
    let p = json(
        &s.post(
            "/api/point",
            &call("p1", grid, r#","ratio":1.5,"frequency_hz":2.0"#),
        )
        .2,
    );
    assert!(
        p["velocity_um_s"].as_f64().unwrap() > 0.0,
        "below the reversal the long tail wins: {p}"
    );
    assert!(p["strobe_svg"].as_str().unwrap().starts_with("<svg"));
    let thrusts = p["thrust_short_n"].as_f64().unwrap() + p["thrust_long_n"].as_f64().unwrap();
    assert!(thrusts > 0.0, "{p}");
    let d = json(
        &s.post("/api/design", &call("p1", grid, r#","target_hz":4.38"#))
            .2,
    );
    let ratio = d["designs"][0]["ratio"].as_f64().unwrap();
    assert!((ratio - 1.5).abs() < 0.01, "{d}");
    let more = r#","ratio":1.5,"frequency_hz":8.0"#;
    let job = json(&s.post("/api/time-domain", &call("p1", grid, more)).2)["job"].clone();
    let poll = format!(r#"{{"client":"p1","job":{job}}}"#);
    let t = Instant::now();
    let done = loop {
        let (status, _, body) = s.post("/api/job", &poll);
        let a = json(&body);
        if a["running"] != true {
            assert_eq!(status, 200, "{a}");
            break a;
        }
        assert!(t.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(
        done["velocity_um_s"].as_f64().unwrap() < 0.0,
        "above the reversal: {done}"
    );
    assert!(done["strobe_svg"].as_str().unwrap().starts_with("<svg"));
    // Collected once: the job is gone.
    assert_eq!(s.post("/api/job", &poll).0, 400);
    // Another client cannot read or cancel a job.
    let job = json(&s.post("/api/time-domain", &call("p1", grid, more)).2)["job"].clone();
    let theirs = format!(r#"{{"client":"p2","job":{job},"cancel":true}}"#);
    assert_eq!(s.post("/api/job", &theirs).0, 400);
    let cancel = format!(r#"{{"client":"p1","job":{job},"cancel":true}}"#);
    let t = Instant::now();
    let status = loop {
        let (status, _, body) = s.post("/api/job", &cancel);
        if json(&body)["running"] != true {
            break status;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status == 409 || status == 200, "{status}");
    assert!(t.elapsed() < Duration::from_secs(5));
}

#[test]
fn a_newer_map_cancels_the_older_of_its_client_and_no_other() {
    let s = std::sync::Arc::new(Server::start(&[]));
    let big = ("1:2:501", "1:20:2000");
    let spawn = |client: &'static str| {
        let s = s.clone();
        std::thread::spawn(move || {
            let t = Instant::now();
            (s.post("/api/map", &call(client, big, "")).0, t.elapsed())
        })
    };
    let (mine, theirs) = (spawn("a"), spawn("b"));
    std::thread::sleep(Duration::from_millis(400));
    let (status, _, _) = s.post("/api/map", &call("a", ("1:2:3", "1:20:3"), ""));
    assert_eq!(status, 200);
    let (mine, theirs) = (mine.join().unwrap(), theirs.join().unwrap());
    assert_eq!(mine.0, 409, "the superseded map is cancelled");
    assert_eq!(theirs.0, 200, "another client's map is not");
    assert!(mine.1 < theirs.1, "{mine:?} {theirs:?}");
}

#[test]
fn fifty_concurrent_clients_get_the_same_bytes() {
    let s = std::sync::Arc::new(Server::start(&[]));
    let threads: Vec<_> = (0..50)
        .map(|k| {
            let s = s.clone();
            std::thread::spawn(move || {
                s.post(
                    "/api/map",
                    &call(&format!("c{k}"), ("1:2:21", "1:20:40"), ""),
                )
            })
        })
        .collect();
    let answers: Vec<_> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert!(answers.iter().all(|a| a.0 == 200));
    assert!(
        answers.iter().all(|a| a.2 == answers[0].2),
        "deterministic whatever the load"
    );
}

#[test]
fn malformed_requests_do_not_bring_it_down() {
    let s = Server::start(&[]);
    let host = s.host();
    let bad: Vec<Vec<u8>> = vec![
        b"GARBAGE\r\n\r\n".to_vec(),
        b"\x00\xff\xfe\r\n\r\n".to_vec(),
        b"GET / HTTP/1.1\r\n".to_vec(),
        format!("GET / HTTP/1.1\r\nHost: {host}\r\nX: {}\r\n\r\n", "y".repeat(1_200_000)).into_bytes(),
        format!("POST /api/map HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{{\"cl").into_bytes(),
        [format!("POST /api/map HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: 4\r\n\r\n").as_bytes(), b"\xff\xfe{}"].concat(),
        format!("POST /api/map HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: -1\r\n\r\n").into_bytes(),
        format!("GET /../../etc/passwd HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n").into_bytes(),
    ];
    for (k, req) in bad.iter().enumerate() {
        let mut c = TcpStream::connect(s.addr).unwrap();
        c.set_read_timeout(Some(Duration::from_millis(300)))
            .unwrap();
        let _ = c.write_all(req);
        let mut out = Vec::new();
        let _ = c.read_to_end(&mut out);
        let head = String::from_utf8_lossy(&out);
        assert!(
            !head.starts_with("HTTP/1.1 200") && !head.starts_with("HTTP/1.1 5"),
            "{k}: {head}"
        );
    }
    for body in ["", "{", "[1,2]", "{\"client\":1}", "null"] {
        assert_eq!(s.post("/api/map", body).0, 400, "{body}");
    }
    assert_eq!(s.get("/").0, 200, "still serving");
}

/// Resident memory after 10,000 requests within 10 % of that after 1,000.
#[test]
fn memory_stays_flat_over_ten_thousand_requests() {
    let s = Server::start(&[]);
    let small = call("r", ("1:2:3", "1:20:4"), "");
    let requests = |n: usize| {
        for k in 0..n {
            let status = if k % 4 == 0 {
                s.post("/api/map", &small).0
            } else {
                s.get("/api/start").0
            };
            assert_eq!(status, 200);
        }
    };
    requests(1_000);
    let after_1k = s.rss_kib();
    requests(9_000);
    let after_10k = s.rss_kib();
    assert!(
        after_10k as f64 <= 1.10 * after_1k as f64,
        "{after_1k} KiB after 1,000 requests, {after_10k} KiB after 10,000"
    );
}

#[test]
fn ctrl_c_stops_it_cleanly() {
    let mut s = Server::start(&[]);
    assert_eq!(s.get("/").0, 200);
    let pid = s.child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let t = Instant::now();
    let status = loop {
        if let Some(status) = s.child.try_wait().unwrap() {
            break status;
        }
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "still running after Ctrl-C"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "{status:?}");
    assert!(TcpStream::connect(s.addr).is_err(), "the port is closed");
}
