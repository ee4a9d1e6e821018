//! The report's site end to end through the `turret` binary: `reproduce`
//! writes it, a write-up naming a figure the run did not write (or a missing
//! recording) fails `report` with exit 1 and leaves the previous site as it
//! was, and `turret serve` answers on a free port and stops on Ctrl-C.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::repo_root;

/// A scratch copy of the repo's inputs, so a test can break a write-up.
fn sandbox() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["pipelines", "paper"] {
        std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        for e in std::fs::read_dir(repo_root().join(sub)).unwrap().flatten() {
            std::fs::copy(e.path(), dir.path().join(sub).join(e.file_name())).unwrap();
        }
    }
    dir
}

fn turret(root: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_turret"))
        .arg("--root")
        .arg(root)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn report_writes_the_site_and_a_bad_writeup_or_recording_leaves_it_as_it_was() {
    let sb = sandbox();
    let root = sb.path();
    let out = root.join("results");
    let o = turret(
        root,
        &["reproduce", "--profile", "quick", "--only", "one-drone"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let site = out.join("site");
    for page in [
        "index.html",
        "one-drone.html",
        "readings.html",
        "provenance.html",
    ] {
        assert!(site.join(page).is_file(), "{page} missing");
    }
    assert!(site.join("fig/one-drone/fig-safety-regions.svg").is_file());
    let before = std::fs::read(site.join("one-drone.html")).unwrap();

    let writeup = root.join("paper/one-drone.md");
    let text = std::fs::read_to_string(&writeup).unwrap();
    std::fs::write(&writeup, format!("{text}\nSee also `fig-not-drawn`.\n")).unwrap();
    let o = turret(root, &["report"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("paper/one-drone.md") && err.contains("`fig-not-drawn`"),
        "{err}"
    );
    assert_eq!(std::fs::read(site.join("one-drone.html")).unwrap(), before);
    assert_no_staging_left(&out);

    std::fs::write(&writeup, &text).unwrap();
    std::fs::remove_file(out.join("one-drone/one-drone.rrd")).unwrap();
    let o = turret(root, &["report"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("one-drone.rrd is missing"), "{err}");
    assert_eq!(std::fs::read(site.join("one-drone.html")).unwrap(), before);
    assert_no_staging_left(&out);
}

fn assert_no_staging_left(out: &Path) {
    let left: Vec<_> = std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// `GET path` on a new connection: the whole answer (the server closes it).
fn get(port: u16, path: &str) -> String {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap();
    let mut answer = String::new();
    s.read_to_string(&mut answer).unwrap();
    answer
}

#[test]
fn serve_answers_on_a_free_port_says_how_to_get_the_viewer_and_stops_on_ctrl_c() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    std::fs::create_dir_all(out.join("site")).unwrap();
    std::fs::write(out.join("site/index.html"), "<p>the index</p>").unwrap();
    std::fs::create_dir_all(out.join("one-drone")).unwrap();
    std::fs::write(out.join("one-drone/one-drone.rrd"), b"RRD").unwrap();
    std::fs::write(out.join("secret.txt"), b"outside the tree").unwrap();

    let mut child = Command::new(env!("CARGO_BIN_EXE_turret"))
        .arg("--out")
        .arg(out)
        .arg("serve")
        .env("TURRET_RERUN", out.join("no-such-rerun"))
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let mut printed = Vec::new();
    while let Some(Ok(line)) = lines.next() {
        let done = line.contains("Ctrl-C stops");
        printed.push(line);
        if done {
            break;
        }
    }
    let first = printed.first().cloned().unwrap_or_default();
    let port: u16 = first
        .rsplit(':')
        .next()
        .and_then(|p| p.trim_end_matches('/').parse().ok())
        .unwrap_or_else(|| panic!("no URL in {printed:?}"));
    assert!(
        printed
            .iter()
            .any(|l| l.contains("pip install rerun-sdk==0.36.3")),
        "{printed:?}"
    );

    // Idle connections (a browser's preconnects) hold no one up.
    let idle: Vec<TcpStream> = (0..12)
        .map(|_| TcpStream::connect(("127.0.0.1", port)).unwrap())
        .collect();
    let started = Instant::now();
    let index = get(port, "/site/index.html");
    assert!(
        index.starts_with("HTTP/1.1 200") && index.ends_with("<p>the index</p>"),
        "{index}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?}",
        started.elapsed()
    );
    drop(idle);

    assert!(get(port, "/").contains("Location: /site/index.html"));
    let json = get(port, "/serve.json");
    assert!(
        json.contains("\"viewer\":null") && json.contains("rerun-sdk==0.36.3"),
        "{json}"
    );
    let rrd = get(port, "/one-drone/one-drone.rrd");
    assert!(
        rrd.contains("Access-Control-Allow-Origin: *") && rrd.ends_with("RRD"),
        "{rrd}"
    );
    for path in [
        "/site/../secret.txt",
        "/site/%2e%2e/secret.txt",
        "/nope.html",
        "/.tmp-x",
    ] {
        assert!(get(port, path).starts_with("HTTP/1.1 404"), "{path}");
    }

    // Ctrl-C: exit 0, saying so.
    // SAFETY: kill(2) on the child this test started.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    let deadline = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < deadline, "serve did not stop on SIGINT");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{status}");
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    assert!(rest.iter().any(|l| l == "stopped"), "{rest:?}");
}

#[test]
fn serve_without_a_site_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_turret"))
        .arg("--out")
        .arg(dir.path())
        .arg("serve")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no site at") && err.contains("turret report"),
        "{err}"
    );
}
