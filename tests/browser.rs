//! The browser build in a real browser: `web/build.sh` builds the page, a loopback server here
//! serves it, headless Chromium (WebGPU on SwiftShader, driven by `web/test/browser.mjs`)
//! loads it, and what it drew is compared with the native render of the same scene and
//! settings: the strokes the page reports, the object's outline and its mean colour (not the
//! bytes: the rasterisers differ). A broken OBJ picked on the page shows its error there, and
//! the page keeps painting.
//!
//! Needs Debian's chromium, Node.js with `web/node_modules` (`npm ci` there), the
//! wasm32-unknown-unknown target and wasm-bindgen-cli at web/Cargo.lock's version (`.ci/run`
//! installs them all); skips with the reason where one is missing, fails instead under CI.

mod common;

use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::Command;

use painterly::Readback;
use painterly::settings::params::{PARAMS, Param};
use painterly::settings::scene_file::SceneSpec;

const WIDTH: u32 = 480;
const HEIGHT: u32 = 300;
/// Largest difference of the mean object colour, per channel (0..1), page against native.
const COLOR_TOLERANCE: f64 = 0.01;
/// Smallest share of object pixels the two pictures agree on (intersection over union).
const OUTLINE_AGREEMENT: f64 = 0.95;
/// Largest difference in strokes drawn, as a share of the native count.
const STROKE_TOLERANCE: f64 = 0.01;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Why the browser test cannot run here, if it cannot.
fn missing_tool() -> Option<String> {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).exists() {
        return Some(format!(
            "no Chromium at {chromium} (Debian: apt-get install chromium)"
        ));
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Some("no Node.js (node) on PATH".into());
    }
    if !root().join("web/node_modules/playwright-core").is_dir() {
        return Some("web/node_modules lacks playwright-core (run npm ci in web)".into());
    }
    if Command::new("wasm-bindgen")
        .arg("--version")
        .output()
        .is_err()
    {
        return Some(
            "no wasm-bindgen-cli (cargo install wasm-bindgen-cli, web/build.sh names the version)"
                .into(),
        );
    }
    let targets = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    if !targets.contains("wasm32-unknown-unknown") {
        return Some("the wasm32-unknown-unknown target is not installed (rustup target add wasm32-unknown-unknown)".into());
    }
    None
}

/// Serves `dir` on a loopback port, GET only, for the test's lifetime; returns the port.
fn serve(dir: PathBuf) -> u16 {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dir = dir.clone();
            std::thread::spawn(move || {
                let mut reader = BufReader::new(&stream);
                let mut line = String::new();
                if reader.read_line(&mut line).is_err() {
                    return;
                }
                // The request's headers are read and ignored.
                let mut header = String::new();
                while reader.read_line(&mut header).is_ok_and(|n| n > 2) {
                    header.clear();
                }
                let path = line.split_whitespace().nth(1).unwrap_or("/");
                let path = path.split('?').next().unwrap_or("/");
                let name = if path == "/" {
                    "index.html"
                } else {
                    path.trim_start_matches('/')
                };
                let file = dir.join(name);
                let inside = !name.contains("..");
                let mut stream = &stream;
                match std::fs::read(&file).ok().filter(|_| inside) {
                    Some(body) => {
                        let kind = match file.extension().and_then(|e| e.to_str()) {
                            Some("html") => "text/html; charset=utf-8",
                            Some("js") => "text/javascript",
                            Some("wasm") => "application/wasm",
                            _ => "application/octet-stream",
                        };
                        let _ = write!(
                            stream,
                            "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                            body.len()
                        );
                        let _ = stream.write_all(&body);
                    }
                    None => {
                        let _ = write!(
                            stream,
                            "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
                        );
                    }
                }
            });
        }
    });
    port
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Object pixels: those further than 0.05 in some channel from the background colour.
fn object_mask(img: &image::RgbaImage, background: [f32; 3]) -> Vec<bool> {
    img.pixels()
        .map(|p| (0..3).any(|c| (p[c] as f32 / 255.0 - background[c]).abs() > 0.05))
        .collect()
}

#[test]
fn the_page_paints_what_the_native_renderer_paints() {
    if let Some(reason) = missing_tool() {
        common::skip_or_fail(&format!("browser test: {reason}"));
        return;
    }
    let build = Command::new("bash")
        .arg(root().join("web/build.sh"))
        .status()
        .expect("web/build.sh runs");
    assert!(build.success(), "web/build.sh failed");
    let port = serve(root().join("web/dist"));
    let out = root().join("target/browser-test");
    std::fs::create_dir_all(&out).unwrap();
    // The screen grid, named: fixed cells, each kept where the G-buffer covers it, so the two
    // devices' counts agree within a few strokes. (With `anchor=surface` the page drew 1,338
    // strokes against 1,317 natively on 2026-12-17: 1.6 %, not explained yet.)
    let url = format!("http://127.0.0.1:{port}/?width={WIDTH}&height={HEIGHT}&anchor=screen");
    let run = Command::new("node")
        .arg(root().join("web/test/browser.mjs"))
        .args([url.as_str(), out.to_str().unwrap(), "5"])
        .output()
        .expect("node runs");
    assert!(
        run.status.success(),
        "the browser run failed:\n{}\n{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    let report = json(&out.join("report.json"));
    let (start, end) = (&report["start"], &report["end"]);
    assert_eq!(end["error"], serde_json::Value::Null, "{report:?}");
    let page_strokes = end["strokes"]
        .as_f64()
        .expect("the page reports its strokes");

    // The same scene natively: the default scene (the knot) at the page's size and anchor.
    let spec = SceneSpec::builtin("knot").unwrap();
    let mut s = spec.settings.clone();
    (s.width, s.height) = (WIDTH, HEIGHT);
    s.anchor = painterly::settings::effects::Anchor::Screen;
    let scene = spec.build().unwrap().0;
    let native = common::renderer()
        .render(&scene, &s, Readback::default())
        .expect("the native frame renders");
    let native_strokes = native.args.instance_count as f64;

    let page = image::open(out.join("page.png"))
        .expect("the page's screenshot")
        .to_rgba8();
    assert_eq!(
        page.dimensions(),
        (WIDTH, HEIGHT),
        "the canvas screenshot's size"
    );
    let background = s.background.to_array();
    let (a, b) = (
        object_mask(&page, background),
        object_mask(&native.image, background),
    );
    let both = a.iter().zip(&b).filter(|(x, y)| **x && **y).count();
    let either = a.iter().zip(&b).filter(|(x, y)| **x || **y).count();
    let agreement = both as f64 / either.max(1) as f64;
    let mean = |img: &image::RgbaImage| -> [f64; 3] {
        let mut sum = [0.0f64; 3];
        for (p, (x, y)) in img.pixels().zip(a.iter().zip(&b)) {
            if *x && *y {
                for c in 0..3 {
                    sum[c] += p[c] as f64 / 255.0;
                }
            }
        }
        sum.map(|v| v / both.max(1) as f64)
    };
    let (mp, mn) = (mean(&page), mean(&native.image));
    let color_diff = (0..3).map(|c| (mp[c] - mn[c]).abs()).fold(0.0, f64::max);
    let frames = end["frames"].as_f64().unwrap() - start["frames"].as_f64().unwrap();
    eprintln!(
        "browser: {} on {}: {page_strokes} strokes (native {native_strokes}), outline agreement {:.4}, \
         mean colour page {mp:.4?} native {mn:.4?} (largest difference {color_diff:.4}); \
         {frames} frames in 5 s, {} ms a frame over the last half second",
        report["browser"], report["adapter"], agreement, end["frame_ms"]
    );
    assert!(
        (page_strokes - native_strokes).abs() <= STROKE_TOLERANCE * native_strokes,
        "strokes: page {page_strokes}, native {native_strokes}"
    );
    assert!(
        agreement >= OUTLINE_AGREEMENT,
        "outline agreement {agreement}"
    );
    assert!(
        color_diff <= COLOR_TOLERANCE,
        "mean colour: page {mp:?}, native {mn:?}"
    );
    assert!(frames > 0.0, "the page stopped painting");

    // The page's sliders carry their parameter rows' ranges, steps and defaults.
    let sliders = end["controls"]
        .as_array()
        .expect("the page reports its sliders");
    assert_eq!(sliders.len(), 3, "{sliders:?}");
    for c in sliders {
        let p = Param::by_key(c["key"].as_str().unwrap());
        let number = |k: &str| c[k].as_str().and_then(|v| v.parse::<f64>().ok());
        assert_eq!(number("min"), Some(p.min), "{c}");
        assert_eq!(number("max"), Some(p.max), "{c}");
        assert_eq!(number("default"), Some(p.default), "{c}");
        let step = if p.integer { "1" } else { "any" };
        assert_eq!(c["step"].as_str(), Some(step), "{c}");
    }

    // The controls: the density slider reaches the frame (fewer, larger strokes at cell 8) and
    // a drag across the canvas turns the model.
    let controls = json(&out.join("controls.json"));
    let coarse = &controls["coarse"];
    assert_eq!(coarse["cell"].as_f64(), Some(8.0), "{controls:?}");
    assert!(
        coarse["strokes"].as_f64().unwrap() < page_strokes / 2.0,
        "cell 8 draws {} strokes against {page_strokes} at cell 5",
        coarse["strokes"]
    );
    assert_eq!(
        controls["orbit_changed_picture"].as_bool(),
        Some(true),
        "dragging did not turn the model"
    );

    // A broken OBJ: its error on the page, and the page still painting the knot.
    let bad = json(&out.join("bad.json"));
    let error = bad["error"].as_str().unwrap_or_default();
    assert!(
        error.contains("broken.obj cannot be loaded") && error.contains("out of range"),
        "the page's error: {error}"
    );
    assert_eq!(bad["after"]["model"].as_str(), Some("built-in knot"));
    assert!(
        bad["after"]["frames"].as_f64() > bad["before"]["frames"].as_f64(),
        "the page stopped painting after the broken file: {bad:?}"
    );
}

/// The page states no range of its own: each slider in web/index.html names a row of the
/// parameter table (`data-param`) and has no `min`, `max`, `step` or `value` (the page sets
/// them from the row), and web/src/lib.rs's slider list names the same rows. Runs without a
/// browser.
#[test]
fn the_page_takes_its_slider_ranges_from_the_table() {
    let html = std::fs::read_to_string(root().join("web/index.html")).unwrap();
    let code = std::fs::read_to_string(root().join("web/src/lib.rs")).unwrap();
    let mut named = Vec::new();
    for tag in html.split('<').filter(|t| t.starts_with("input")) {
        let tag = &tag[..tag.find('>').unwrap()];
        if !tag.contains("type=\"range\"") {
            continue;
        }
        for attr in ["min=", "max=", "step=", "value="] {
            assert!(
                !tag.contains(attr),
                "web/index.html states its own {attr}: <{tag}>"
            );
        }
        let key = tag
            .split("data-param=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap_or_else(|| panic!("a slider without data-param: <{tag}>"));
        assert!(
            PARAMS.iter().any(|p| p.key == key),
            "web/index.html: no parameter {key}"
        );
        let id = tag
            .split("id=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap();
        assert!(
            code.contains(&format!("(\"{id}\", \"{key}\")")),
            "web/src/lib.rs's SLIDERS lacks (\"{id}\", \"{key}\")"
        );
        named.push(key.to_string());
    }
    assert_eq!(named.len(), 3, "{named:?}");
    let list = code
        .split("const SLIDERS")
        .nth(1)
        .and_then(|r| r.split("];").next())
        .expect("web/src/lib.rs has its SLIDERS list");
    assert_eq!(
        list.matches("(\"").count(),
        named.len(),
        "web/src/lib.rs lists sliders that web/index.html lacks: {list}"
    );
}
