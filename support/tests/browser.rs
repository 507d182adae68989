//! The mission-control page in a real browser: `htn serve ... --simulate 4` on
//! 127.0.0.1, headless Chromium driven through chromedriver (WebDriver). The page loads
//! with no error, the robots move, a click drops a rock in front of a robot, a revision
//! appears and the robot's drawn trajectory goes around the rock. A screenshot is written
//! to target/browser/ on every run. Without Chromium or chromedriver the test fails and
//! says how to install them.

use std::io::{BufRead, BufReader};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use fantoccini::actions::{InputSource, MOUSE_BUTTON_LEFT, MouseActions, PointerAction};
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{Value, json};

const WAREHOUSE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/mission/warehouse.toml");
const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// The longest any one wait may take.
const WAIT: Duration = Duration::from_secs(45);

/// How far ahead of the robot, along its path, the rock is dropped (m): at 4 times real
/// time the warehouse robots cover 1.6 to 2 m a second, so the rock is still ahead when
/// the click reaches the server.
const AHEAD: f64 = 5.0;

/// A child process killed when dropped (a failing test leaves nothing running).
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).map(|a| a.port()).expect("a free port")
}

/// `htn serve MISSION --listen 127.0.0.1:0 ARGS..`, and the address it listens on.
fn server(mission: &str, args: &[&str]) -> (Killed, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_htn"))
        .args(["serve", mission, "--listen", "127.0.0.1:0"])
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("htn serve starts");
    let stderr = BufReader::new(child.stderr.take().expect("its stderr"));
    let child = Killed(child);
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in stderr.lines().map_while(Result::ok) {
            eprintln!("{line}");
            let _ = tx.send(line);
        }
    });
    let started = Instant::now();
    loop {
        let left = WAIT.saturating_sub(started.elapsed());
        let line = rx.recv_timeout(left).expect("the server says where it listens");
        if let Some(a) = line.split("listening on ws://").nth(1) {
            return (child, a.trim().to_owned());
        }
    }
}

/// chromedriver on a free port of 127.0.0.1, once it answers; fails with how to install
/// it (and Chromium) when either is missing.
fn chromedriver() -> (Killed, String) {
    for (path, what) in [(CHROMIUM, "Chromium"), (CHROMEDRIVER, "chromedriver")] {
        assert!(
            Path::new(path).exists(),
            "{what} is not at {path}: the browser test needs Debian's chromium and chromium-driver \
             (apt-get update && apt-get install -y chromium chromium-driver; .ci/run does it)"
        );
    }
    let port = free_port();
    let child = Command::new(CHROMEDRIVER)
        .args([format!("--port={port}"), "--allowed-ips=127.0.0.1".into()])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let started = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(started.elapsed() < WAIT, "chromedriver did not listen on 127.0.0.1:{port} within {WAIT:?}");
        std::thread::sleep(Duration::from_millis(50));
    }
    (Killed(child), format!("http://127.0.0.1:{port}"))
}

/// Headless Chromium of its own (a fresh profile), as the flags say.
async fn browser(driver: &str, profile: &Path) -> Client {
    let args = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1400,900",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("--user-data-dir={}", profile.display())])
    .collect::<Vec<_>>();
    let caps = json!({"goog:chromeOptions": {"binary": CHROMIUM, "args": args}});
    let Value::Object(caps) = caps else { unreachable!() };
    let connector = hyper_util::client::legacy::connect::HttpConnector::new();
    tokio::time::timeout(WAIT, ClientBuilder::new(connector).capabilities(caps).connect(driver))
        .await
        .expect("a browser session within the wait")
        .expect("chromedriver starts Chromium")
}

/// Runs `script` in the page (its `return` value).
async fn js(client: &Client, script: &str) -> Result<Value, String> {
    tokio::time::timeout(WAIT, client.execute(script, vec![]))
        .await
        .map_err(|_| format!("the page did not answer within {WAIT:?}: {script}"))?
        .map_err(|e| format!("{script}: {e}"))
}

/// Polls `script` until it returns true, or fails with `what` after [`WAIT`].
async fn until(client: &Client, script: &str, what: &str) -> Result<(), String> {
    let started = Instant::now();
    while started.elapsed() < WAIT {
        if js(client, script).await? == json!(true) {
            return Ok(());
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    Err(format!("{what}: not within {WAIT:?}"))
}

/// The robots where the page draws them: name and `translate(x, y)` in world metres.
async fn drawn_robots(client: &Client) -> Result<Vec<(String, [f64; 2])>, String> {
    let v = js(
        client,
        "return Array.from(document.querySelectorAll('#layer-robots .robot')).map(g => \
         [g.dataset.robot, g.getAttribute('transform') || '', map.flip]);",
    )
    .await?;
    let rows = v.as_array().ok_or("robots: not a list")?;
    let mut out = Vec::new();
    for r in rows {
        let name = r[0].as_str().unwrap_or_default().to_owned();
        let t = r[1].as_str().unwrap_or_default();
        let flip = r[2].as_f64().unwrap_or(0.0);
        let inner =
            t.strip_prefix("translate(").and_then(|s| s.split(')').next()).ok_or(format!("{name}: {t}"))?;
        let xy: Vec<f64> = inner.split(',').filter_map(|s| s.trim().parse().ok()).collect();
        let [x, y] = xy[..] else { return Err(format!("{name}: {t}")) };
        out.push((name, [x, flip - y]));
    }
    Ok(out)
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Whether segments `ab` and `cd` cross or touch.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2], c: f64| {
        c.abs() < 1e-12
            && r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

fn inside(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut odd = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            odd = !odd;
        }
    }
    odd
}

/// Whether the polyline touches the polygon (crosses an edge, or lies inside).
fn polyline_meets(line: &[[f64; 2]], poly: &[[f64; 2]]) -> bool {
    line.iter().any(|p| inside(*p, poly))
        || line
            .windows(2)
            .any(|s| (0..poly.len()).any(|i| segments_meet(s[0], s[1], poly[i], poly[(i + 1) % poly.len()])))
}

/// The polylines the page draws for `robot`, in world metres.
async fn drawn_trajectories(client: &Client, robot: &str) -> Result<Vec<Vec<[f64; 2]>>, String> {
    let script = format!(
        "return [map.flip, Array.from(document.querySelectorAll('#layer-trajectories polyline')) \
         .filter(p => p.dataset.robot === {robot:?}).map(p => p.getAttribute('points'))];"
    );
    let v = js(client, &script).await?;
    let flip = v[0].as_f64().ok_or("no map.flip")?;
    let lines = v[1].as_array().ok_or("no polylines")?;
    Ok(lines
        .iter()
        .map(|l| {
            l.as_str()
                .unwrap_or_default()
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some([x.parse().ok()?, flip - y.parse::<f64>().ok()?])
                })
                .collect()
        })
        .collect())
}

/// A robot under way and a point on its path ahead of it.
struct Ahead {
    robot: String,
    /// The point, in world metres and in the window's pixels.
    at: [f64; 2],
    px: [f64; 2],
    /// Its path from where it is drawn.
    path: Vec<[f64; 2]>,
}

/// A robot under way, the point [`AHEAD`] metres along its path from where the page
/// draws it (with at least 1.5 m of its path left after that point), and that point in
/// the window's pixels. One round trip: the robots move while the test looks.
async fn target_ahead(client: &Client) -> Result<Option<Ahead>, String> {
    let v = js(
        client,
        "const t = mc.now(); const m = map.svg.getScreenCTM(); return [[m.a, m.b, m.c, m.d, m.e, m.f, map.flip], \
         mc.steps.filter(s => s.status === 'started' && s.trajectory.length > 1 \
         && s.trajectory[s.trajectory.length - 1][0] > t).map(s => [s.robot, t, s.trajectory])];",
    )
    .await?;
    let m: [f64; 7] = serde_json::from_value(v[0].clone()).map_err(|e| e.to_string())?;
    let client_px = |p: [f64; 2]| {
        let y = m[6] - p[1];
        [m[0] * p[0] + m[2] * y + m[4], m[1] * p[0] + m[3] * y + m[5]]
    };
    for s in v[1].as_array().into_iter().flatten() {
        let robot = s[0].as_str().unwrap_or_default().to_owned();
        let t = s[1].as_f64().unwrap_or(0.0);
        let traj: Vec<[f64; 3]> = serde_json::from_value::<Vec<[f64; 4]>>(s[2].clone())
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        // The path from the robot's point at `t` on.
        let mut path: Vec<[f64; 2]> = Vec::new();
        for w in traj.windows(2) {
            if w[1][0] <= t {
                continue;
            }
            if path.is_empty() {
                let f = if w[1][0] > w[0][0] {
                    ((t - w[0][0]) / (w[1][0] - w[0][0])).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                path.push([w[0][1] + f * (w[1][1] - w[0][1]), w[0][2] + f * (w[1][2] - w[0][2])]);
            }
            path.push([w[1][1], w[1][2]]);
        }
        let length: f64 = path.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        if length < AHEAD + 1.5 {
            continue;
        }
        let mut left = AHEAD;
        for w in path.windows(2) {
            let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            if d >= left && d > 0.0 {
                let f = left / d;
                let at = [w[0][0] + f * (w[1][0] - w[0][0]), w[0][1] + f * (w[1][1] - w[0][1])];
                return Ok(Some(Ahead { robot, at, px: client_px(at), path }));
            }
            left -= d;
        }
    }
    Ok(None)
}

async fn click_at(client: &Client, x: f64, y: f64) -> Result<(), String> {
    let mouse = MouseActions::new("mouse".into())
        .then(PointerAction::MoveTo { duration: None, x: x.round(), y: y.round() })
        .then(PointerAction::Down { button: MOUSE_BUTTON_LEFT })
        .then(PointerAction::Up { button: MOUSE_BUTTON_LEFT });
    tokio::time::timeout(WAIT, client.perform_actions(mouse))
        .await
        .map_err(|_| "the click timed out".to_owned())?
        .map_err(|e| format!("click: {e}"))
}

/// Loads the page at `addr` and waits for it to show the plan.
async fn open_page(client: &Client, addr: &str) -> Result<(), String> {
    tokio::time::timeout(WAIT, client.goto(&format!("http://{addr}/")))
        .await
        .map_err(|_| "the page did not load in time")?
        .map_err(|e| format!("loading the page: {e}"))?;
    until(client, "return Boolean(window.mc && mc.ready && mc.steps.length > 0)", "the page shows the plan")
        .await?;
    Ok(())
}

/// Waits for a robot under way with path enough ahead (see [`target_ahead`]).
async fn wait_target(client: &Client) -> Result<Ahead, String> {
    let started = Instant::now();
    while started.elapsed() < WAIT {
        if let Some(found) = target_ahead(client).await? {
            return Ok(found);
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    Err(format!("no robot with {} m of path ahead within {WAIT:?}", AHEAD + 1.5))
}

/// The checks, in order; `Err` says which failed and how.
async fn mission_control(client: &Client, addr: &str) -> Result<(), String> {
    open_page(client, addr).await?;
    // The robots move: two reads of where the page draws them, 1 s apart.
    let first = drawn_robots(client).await?;
    tokio::time::sleep(Duration::from_secs(1)).await;
    let second = drawn_robots(client).await?;
    assert_eq!(first.len(), 2, "{first:?}");
    let moved: Vec<&str> = first
        .iter()
        .zip(&second)
        .filter(|(a, b)| (a.1[0] - b.1[0]).hypot(a.1[1] - b.1[1]) > 0.05)
        .map(|(a, _)| a.0.as_str())
        .collect();
    if moved.is_empty() {
        return Err(format!("no robot moved in 1 s: {first:?} then {second:?}"));
    }
    // The rock tool; a robot under way, a point on its path ahead of it; a click there.
    let radio = client.find(Locator::Css("input[name=tool][value=rock]")).await.map_err(|e| e.to_string())?;
    radio.click().await.map_err(|e| e.to_string())?;
    let Ahead { robot, at, px: [x, y], path: before } = wait_target(client).await?;
    click_at(client, x, y).await?;
    eprintln!("a rock dropped at {at:?}, ahead of {robot}");
    until(
        client,
        "return mc.revisions.length > 0 && mc.latencies.length > 0 && !mc.dirty && \
         mc.scene.obstacles.some(o => o.name === 'rock 1')",
        "a revision after the rock",
    )
    .await?;
    let rock: Vec<[f64; 2]> = serde_json::from_value(
        js(client, "return mc.scene.obstacles.find(o => o.name === 'rock 1').vertices;").await?,
    )
    .map_err(|e| e.to_string())?;
    let centre = [rock.iter().map(|p| p[0]).sum::<f64>() / 4.0, rock.iter().map(|p| p[1]).sum::<f64>() / 4.0];
    if (centre[0] - at[0]).hypot(centre[1] - at[1]) > 0.1 {
        return Err(format!("the rock is at {centre:?}, the click was for {at:?}"));
    }
    if !polyline_meets(&before, &rock) {
        return Err(format!("{robot}'s trajectory did not meet the rock before it was dropped: {before:?}"));
    }
    let revision = js(client, "const r = mc.revisions[0]; return [r.revision, r.robots, r.valid, r.explanation, \
         document.querySelectorAll('#gantt .bar.added').length, document.querySelectorAll('#log li.revision').length];")
    .await?;
    eprintln!("revision: {revision}");
    if revision[0] != json!(1)
        || revision[2] != json!(true)
        || !revision[1].as_array().is_some_and(|r| r.contains(&json!(robot)))
    {
        return Err(format!("revision 1, valid, changing {robot}: {revision}"));
    }
    if revision[4].as_u64().unwrap_or(0) == 0 || revision[5] != json!(1) {
        return Err(format!(
            "the Gantt chart outlines the added steps and the log tells the revision: {revision}"
        ));
    }
    let after = drawn_trajectories(client, &robot).await?;
    if after.is_empty() {
        return Err(format!("{robot} has no trajectory drawn after the revision"));
    }
    if let Some(l) = after.iter().find(|l| polyline_meets(l, &rock)) {
        return Err(format!("{robot}'s new trajectory crosses the rock {rock:?}: {l:?}"));
    }
    let measured = js(client, "return [mc.latencies, mc.fpsLog];").await?;
    eprintln!("observation to revision drawn (ms) and frames per second: {measured}");
    let errors = js(client, "return window.mcErrors;").await?;
    if errors != json!([]) {
        return Err(format!("the page met errors: {errors}"));
    }
    Ok(())
}

/// The replay of the journal the live run wrote: the scrubber at the end shows the rock
/// and the revision, at the start neither, the robots where they started.
async fn replay(client: &Client, addr: &str) -> Result<(), String> {
    tokio::time::timeout(WAIT, client.goto(&format!("http://{addr}/")))
        .await
        .map_err(|_| "the replay did not load in time")?
        .map_err(|e| format!("loading the replay: {e}"))?;
    until(
        client,
        "return Boolean(window.mc && mc.ready && replay.entries.length > 1)",
        "the replay shows its timeline",
    )
    .await?;
    let scrub = |to: &str| {
        format!(
            "const s = document.getElementById('replay-scrub'); s.value = {to}; s.dispatchEvent(new Event('input')); \
             return [log.entries.map(e => e.text), mc.revisions.length, \
             document.querySelectorAll('#layer-obstacles .observed').length, mc.steps.length];"
        )
    };
    let end = js(client, &scrub("s.max")).await?;
    let texts: Vec<String> = serde_json::from_value(end[0].clone()).map_err(|e| e.to_string())?;
    if !texts.iter().any(|t| t == "observed: obstacle rock 1") || end[1] != json!(1) || end[2] != json!(1) {
        return Err(format!("at its end the replay shows the rock and revision 1: {end}"));
    }
    let start = js(client, &scrub("0")).await?;
    if start[0] != json!([]) || start[1] != json!(0) || start[2] != json!(0) || start[3] != json!(5) {
        return Err(format!("at its start the replay shows the first plan, no rock, no revision: {start}"));
    }
    // A frame to draw the robots at 0 s.
    tokio::time::sleep(Duration::from_millis(300)).await;
    let robots = drawn_robots(client).await?;
    let expected = [("picker", [1.2, 7.2]), ("sampler", [15.7, 1.2])];
    for ((name, at), (want, [x, y])) in robots.iter().zip(expected) {
        if name != want || (at[0] - x).hypot(at[1] - y) > 0.05 {
            return Err(format!("at 0 s the robots are where they start: {robots:?}"));
        }
    }
    let errors = js(client, "return window.mcErrors;").await?;
    if errors != json!([]) {
        return Err(format!("the replay met errors: {errors}"));
    }
    Ok(())
}

fn screenshot_path(name: &str) -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).parent().unwrap_or(Path::new("target"));
    target.join("browser").join(name)
}

async fn save_screenshot(client: &Client, name: &str) {
    let path = screenshot_path(name);
    match tokio::time::timeout(WAIT, client.screenshot()).await {
        Ok(Ok(png)) => {
            let _ = std::fs::create_dir_all(path.parent().unwrap_or(Path::new(".")));
            std::fs::write(&path, png).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            eprintln!("screenshot: {}", path.display());
        }
        Ok(Err(e)) => eprintln!("no screenshot: {e}"),
        Err(_) => eprintln!("no screenshot within {WAIT:?}"),
    }
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread().enable_all().build().expect("a tokio runtime")
}

/// The 32-robot fleet: frames per second over 10 s, then five rocks, each ahead of a
/// robot under way, with the time from the click's observation to its revision drawn.
async fn fleet_speed(client: &Client, addr: &str) -> Result<(), String> {
    // The browser's own pace on this machine now: an empty page counting its frames.
    let empty = "data:text/html,<script>window.f=[];let n=0;(function t(){n++;requestAnimationFrame(t)})();\
                 setInterval(()=>{f.push(n);n=0},1000)</script>";
    tokio::time::timeout(WAIT, client.goto(empty))
        .await
        .map_err(|_| "no empty page")?
        .map_err(|e| e.to_string())?;
    tokio::time::sleep(Duration::from_millis(5500)).await;
    let idle = js(client, "return window.f;").await?;
    open_page(client, addr).await?;
    let robots = drawn_robots(client).await?.len();
    tokio::time::sleep(Duration::from_secs(11)).await;
    let fps: Vec<u64> =
        serde_json::from_value(js(client, "return mc.fpsLog;").await?).map_err(|e| e.to_string())?;
    let radio = client.find(Locator::Css("input[name=tool][value=rock]")).await.map_err(|e| e.to_string())?;
    radio.click().await.map_err(|e| e.to_string())?;
    for k in 1..=5 {
        let ahead = wait_target(client).await?;
        click_at(client, ahead.px[0], ahead.px[1]).await?;
        until(
            client,
            &format!("return mc.latencies.length >= {k} && !mc.dirty"),
            "a revision after the rock",
        )
        .await?;
    }
    let latencies = js(client, "return mc.latencies;").await?;
    let spent = js(client, "return mc.spent;").await?;
    eprintln!("the page's own time (ms, summed): {spent}");
    let errors = js(client, "return window.mcErrors;").await?;
    let fleet = js(client, "return mc.steps.length;").await?;
    eprintln!("an empty page, frames per second, each second of 5: {idle}");
    eprintln!("| robots | steps | frames per second, each second of 10 |");
    eprintln!("| {robots} | {fleet} | {fps:?} |");
    eprintln!("| revision | observation to revision pushed (ms) | to the new plan drawn (ms) |");
    for l in latencies.as_array().into_iter().flatten() {
        eprintln!(
            "| {} | {:.1} | {:.1} |",
            l["revision"],
            l["push"].as_f64().unwrap_or(0.0),
            l["drawn"].as_f64().unwrap_or(0.0)
        );
    }
    if errors != json!([]) {
        return Err(format!("the page met errors: {errors}"));
    }
    Ok(())
}

/// A fresh headless Chromium's session, given to `run`; closed after, whatever `run`
/// says; fails with what it says.
fn in_browser<F>(name: &str, run: F)
where
    F: AsyncFnOnce(&Client) -> Result<(), String>,
{
    let (_driver, driver_url) = chromedriver();
    let profile = std::env::temp_dir().join(format!("htn-browser-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    let result = runtime().block_on(async {
        let client = browser(&driver_url, &profile).await;
        let result = run(&client).await;
        let _ = tokio::time::timeout(WAIT, client.close()).await;
        result
    });
    let _ = std::fs::remove_dir_all(&profile);
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The speed measurement (prints a table; times are never asserted): `cargo test
/// --release -p htn-support --test browser -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement: run it with --release --ignored --nocapture"]
fn fleet_of_32_in_headless_chromium() {
    let dir = std::env::temp_dir().join(format!("htn-fleet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join("fleet-32.toml");
    let text = htn_support::mission::fleet_mission::generated(32, 1).expect("the 32-robot mission");
    std::fs::write(&path, text).expect("the mission file written");
    let (_server, addr) = server(&path.display().to_string(), &["--simulate", "4"]);
    in_browser("fleet", async |client| {
        let result = fleet_speed(client, &addr).await;
        save_screenshot(client, "fleet-32.png").await;
        result
    });
    let _ = std::fs::remove_dir_all(&dir);
}

/// The warehouse live (journaled), then the replay of its journal, in one browser.
#[test]
fn mission_control_in_headless_chromium() {
    let journal = std::env::temp_dir().join(format!("htn-browser-journal-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&journal);
    let dir = journal.display().to_string();
    in_browser("warehouse", async |client| {
        let live = server(WAREHOUSE, &["--simulate", "4", "--journal", &dir]);
        let result = mission_control(client, &live.1).await;
        save_screenshot(client, "mission-control.png").await;
        result?;
        drop(live);
        let (_replay, addr) = server(WAREHOUSE, &["--replay", &dir]);
        let result = replay(client, &addr).await;
        save_screenshot(client, "replay.png").await;
        result
    });
    let _ = std::fs::remove_dir_all(&journal);
}
