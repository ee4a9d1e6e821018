//! `turret serve`: the report's site and its recordings in a browser.
//!
//! Serves the results dir over HTTP on localhost (`/` is the site's index;
//! the site links its data files beside it), and starts the rerun 0.36.3 web
//! viewer (`rerun --serve-web`, from the pinned `rerun-sdk`) on ports of its
//! own, so a stage page's "open the recording" loads that stage's `.rrd` into
//! the viewer, which applies the recording's blueprint. The page learns where
//! the viewer is, or why there is none, from `/serve.json`. Every port is one
//! the system reports free; Ctrl-C (or SIGTERM) stops the viewer and the
//! server and exits 0.

use std::io::{BufRead as _, BufReader, Read as _, Write as _};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::os::unix::process::CommandExt as _;
use std::path::{Component, Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, anyhow};
use turret_pipeline::error::{InputError, PipelineError};
use turret_pipeline::paths::Paths;
use turret_pipeline::site;

/// The rerun release the recordings are written with (the `rerun` crate's pin).
const RERUN_VERSION: &str = "0.36.3";

/// How to get the viewer, for the page and the terminal.
const HOW_TO_GET: &str = "install it with `tools/viewer-setup.sh` (which runs `pip install \
                          rerun-sdk==0.36.3`), then restart `turret serve`";

/// Where the site is served from: the results dir, with the site inside.
pub struct ServeArgs {
    /// The site's port; 0 lets the system pick a free one.
    pub port: u16,
    /// Serve the site only, without starting the viewer.
    pub no_viewer: bool,
}

pub fn serve(paths: &Paths, args: &ServeArgs) -> Result<ExitCode, PipelineError> {
    let index = paths.out.join(site::DIR).join("index.html");
    if !index.is_file() {
        return Err(InputError::new(format!(
            "no site at {}: run `turret report` (or `turret reproduce`) first",
            index.display()
        ))
        .into());
    }
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("handling Ctrl-C")?;
    }
    let listener = TcpListener::bind(("127.0.0.1", args.port))
        .with_context(|| format!("listening on 127.0.0.1:{}", args.port))?;
    let addr = listener.local_addr().context("the server's address")?;
    let viewer = if args.no_viewer {
        Viewer::Absent {
            why: "this server was started with --no-viewer; run `turret serve` without it to \
                  open recordings in the browser"
                .into(),
        }
    } else {
        Viewer::start()
    };
    println!(
        "serving {} at http://{addr}/",
        paths.out.join(site::DIR).display()
    );
    match &viewer {
        Viewer::Running { url, .. } => println!("rerun {RERUN_VERSION} web viewer at {url}"),
        Viewer::Absent { why } => println!("no recording viewer: {why}"),
    }
    println!("Ctrl-C stops both");
    let state = Arc::new(State {
        root: paths.out.clone(),
        serve_json: viewer.json(),
    });
    // Non-blocking accept, so Ctrl-C is seen within a tenth of a second.
    listener
        .set_nonblocking(true)
        .context("configuring the listener")?;
    while !stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((stream, _)) => {
                let state = Arc::clone(&state);
                std::thread::spawn(move || {
                    let _ = stream
                        .set_nonblocking(false)
                        .and_then(|()| state.handle(stream));
                });
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(100));
            }
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(anyhow!("serving: {e}").into()),
        }
    }
    viewer.stop();
    println!("stopped");
    Ok(ExitCode::SUCCESS)
}

/// The rerun web viewer, or why there is none.
enum Viewer {
    Running { url: String, child: Child },
    Absent { why: String },
}

impl Viewer {
    /// Starts `rerun --serve-web` on two free ports (web viewer and its gRPC
    /// proxy), its log in the temp dir. `TURRET_RERUN` names another `rerun`
    /// executable.
    fn start() -> Self {
        let rerun = std::env::var_os("TURRET_RERUN").unwrap_or_else(|| "rerun".into());
        let version = Command::new(&rerun)
            .arg("--version")
            .stdin(Stdio::null())
            .output();
        let version = match version {
            Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).into_owned(),
            _ => {
                return Viewer::Absent {
                    why: format!("rerun is not installed here; {HOW_TO_GET}"),
                };
            }
        };
        if !version.contains(RERUN_VERSION) {
            return Viewer::Absent {
                why: format!(
                    "the installed rerun is `{}`, but the recordings need {RERUN_VERSION}; {HOW_TO_GET}",
                    version.lines().next().unwrap_or("").trim()
                ),
            };
        }
        match Self::spawn(&rerun) {
            Ok(v) => v,
            Err(e) => Viewer::Absent {
                why: format!("the rerun web viewer did not start: {e:#}"),
            },
        }
    }

    fn spawn(rerun: &std::ffi::OsStr) -> anyhow::Result<Self> {
        let (web, grpc) = (free_port()?, free_port()?);
        let log_path =
            std::env::temp_dir().join(format!("turret-serve-viewer-{}.log", std::process::id()));
        let log = std::fs::File::create(&log_path)
            .with_context(|| format!("creating {}", log_path.display()))?;
        let mut child = Command::new(rerun)
            .args(["--serve-web", "--bind", "127.0.0.1", "--web-viewer-port"])
            .arg(web.to_string())
            .arg("--port")
            .arg(grpc.to_string())
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log)
            // Its own process group: Ctrl-C reaches only this process, which
            // then stops the viewer and everything it started.
            .process_group(0)
            .spawn()
            .context("starting rerun")?;
        let addr = SocketAddr::from(([127, 0, 0, 1], web));
        let deadline = Instant::now() + Duration::from_secs(30);
        while TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_err() {
            if let Some(status) = child.try_wait()? {
                return Err(anyhow!(
                    "rerun exited ({status}); its log: {}",
                    last_lines(&log_path)
                ));
            }
            if Instant::now() > deadline {
                Viewer::Running {
                    url: String::new(),
                    child,
                }
                .stop();
                return Err(anyhow!(
                    "its port {web} did not open in 30 s; its log: {}",
                    last_lines(&log_path)
                ));
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        Ok(Viewer::Running {
            url: format!("http://{addr}"),
            child,
        })
    }

    /// What `/serve.json` says.
    fn json(&self) -> String {
        match self {
            Viewer::Running { url, .. } => {
                serde_json::json!({ "viewer": url, "rerun": RERUN_VERSION })
            }
            Viewer::Absent { why } => serde_json::json!({ "viewer": null, "why": why }),
        }
        .to_string()
    }

    /// Stops the viewer's process group: SIGTERM, then SIGKILL after 3 s.
    fn stop(self) {
        let Viewer::Running { mut child, .. } = self else {
            return;
        };
        let group = child.id() as libc::pid_t;
        // SAFETY: kill(2) on the process group this process created.
        unsafe { libc::kill(-group, libc::SIGTERM) };
        let deadline = Instant::now() + Duration::from_secs(3);
        while Instant::now() < deadline {
            if matches!(child.try_wait(), Ok(Some(_))) && !group_alive(group) {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        // SAFETY: as above.
        unsafe { libc::kill(-group, libc::SIGKILL) };
        let _ = child.wait();
    }
}

/// Whether any process of group `group` is still running.
fn group_alive(group: libc::pid_t) -> bool {
    // SAFETY: signal 0 only checks for existence.
    unsafe { libc::kill(-group, 0) == 0 }
}

/// A port the system reports free on localhost.
fn free_port() -> anyhow::Result<u16> {
    Ok(TcpListener::bind("127.0.0.1:0")
        .context("finding a free port")?
        .local_addr()?
        .port())
}

fn last_lines(path: &Path) -> String {
    let Ok(f) = std::fs::File::open(path) else {
        return "(no log)".into();
    };
    let lines: Vec<String> = BufReader::new(f).lines().map_while(Result::ok).collect();
    lines[lines.len().saturating_sub(5)..].join(" | ")
}

struct State {
    root: PathBuf,
    serve_json: String,
}

impl State {
    /// Answers the one request of a connection, then closes it.
    fn handle(&self, mut stream: TcpStream) -> std::io::Result<()> {
        stream.set_read_timeout(Some(Duration::from_secs(10)))?;
        let Some((method, path)) = read_head(&mut stream)? else {
            return write_head(&mut stream, "400 Bad Request", "text/plain", 0);
        };
        let reply = self.respond(&method, &path);
        let head_only = method == "HEAD";
        match reply {
            Reply::File(path, kind) => {
                let Ok(mut f) = std::fs::File::open(&path) else {
                    return not_found(&mut stream);
                };
                write_head(&mut stream, "200 OK", kind, f.metadata()?.len())?;
                if !head_only {
                    std::io::copy(&mut f, &mut stream)?;
                }
            }
            Reply::Json(body) => {
                write_head(&mut stream, "200 OK", "application/json", body.len() as u64)?;
                if !head_only {
                    stream.write_all(body.as_bytes())?;
                }
            }
            Reply::Redirect(to) => write!(
                stream,
                "HTTP/1.1 302 Found\r\nLocation: {to}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
            )?,
            Reply::NotFound => not_found(&mut stream)?,
            Reply::BadMethod => write_head(&mut stream, "405 Method Not Allowed", "text/plain", 0)?,
        }
        stream.flush()
    }

    fn respond(&self, method: &str, url: &str) -> Reply {
        if method != "GET" && method != "HEAD" {
            return Reply::BadMethod;
        }
        let path = url.split(['?', '#']).next().unwrap_or("/");
        let path = percent_encoding::percent_decode_str(path).decode_utf8_lossy();
        match path.as_ref() {
            "/" | "" => return Reply::Redirect(format!("/{}/index.html", site::DIR)),
            "/serve.json" => return Reply::Json(self.serve_json.clone()),
            _ => {}
        }
        let Some(file) = self.file(&path) else {
            return Reply::NotFound;
        };
        if file.is_dir() {
            return if file.join("index.html").is_file() {
                Reply::Redirect(format!("{}/index.html", path.trim_end_matches('/')))
            } else {
                Reply::NotFound
            };
        }
        Reply::File(file.clone(), content_type(&file))
    }

    /// The file `url_path` names under the root, refusing `..`, absolute
    /// parts and hidden names (the runner's staging dirs).
    fn file(&self, url_path: &str) -> Option<PathBuf> {
        let rel = Path::new(url_path.trim_start_matches('/'));
        let safe = rel.components().all(|c| match c {
            Component::Normal(s) => !s.to_string_lossy().starts_with('.'),
            _ => false,
        });
        let p = self.root.join(rel);
        (safe && p.exists()).then_some(p)
    }
}

/// The method and path of the request on `stream` (httparse reads the
/// head), or `None` when it is not HTTP.
fn read_head(stream: &mut TcpStream) -> std::io::Result<Option<(String, String)>> {
    const MAX: usize = 64 * 1024;
    let mut buf = Vec::with_capacity(2048);
    let mut chunk = [0u8; 2048];
    loop {
        let n = stream.read(&mut chunk)?;
        if n == 0 {
            return Ok(None);
        }
        buf.extend_from_slice(&chunk[..n]);
        let mut headers = [httparse::EMPTY_HEADER; 64];
        let mut req = httparse::Request::new(&mut headers);
        match req.parse(&buf) {
            Ok(httparse::Status::Complete(_)) => {
                return Ok(req
                    .method
                    .zip(req.path)
                    .map(|(m, p)| (m.to_string(), p.to_string())));
            }
            Ok(httparse::Status::Partial) if buf.len() < MAX => {}
            _ => return Ok(None),
        }
    }
}

/// A response head. Every connection carries one request and is closed
/// after its answer, so no client can hold a thread with an idle
/// keep-alive connection. Every answer may be read by the viewer, which
/// runs on another port.
fn write_head(stream: &mut TcpStream, status: &str, kind: &str, len: u64) -> std::io::Result<()> {
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {len}\r\n\
         Access-Control-Allow-Origin: *\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n"
    )
}

fn not_found(stream: &mut TcpStream) -> std::io::Result<()> {
    write_head(stream, "404 Not Found", "text/plain", 9)?;
    stream.write_all(b"not found")
}

enum Reply {
    File(PathBuf, &'static str),
    Json(String),
    Redirect(String),
    NotFound,
    BadMethod,
}

fn content_type(p: &Path) -> &'static str {
    match p.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "json" => "application/json",
        "csv" => "text/csv; charset=utf-8",
        "md" | "log" | "txt" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}
