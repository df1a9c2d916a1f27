//! `painterly bench --quick` runs a tiny sweep and writes a well-formed CSV, a summary and a plot.

use std::process::Command;

/// Splits one CSV line on commas outside double quotes.
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for ch in line.chars() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// `painterly bench --quick --frames 1 [BENCH] --out-dir DIR MORE`, which must succeed; its
/// stdout and stderr.
fn quick_bench(
    extra: &[&str],
    dir: &std::path::Path,
    more: &[&std::ffi::OsStr],
) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(["bench", "--quick", "--frames", "1"])
        .args(extra)
        .arg("--out-dir")
        .arg(dir)
        .args(more)
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "{stdout}\n{stderr}");
    (stdout, stderr)
}

#[test]
fn quick_bench_writes_well_formed_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let (stdout, stderr) = quick_bench(&[], dir.path(), &[]);
    assert!(
        stdout.contains("| resolution |") && stderr.contains("[9/9]"),
        "{stdout}\n{stderr}"
    );

    let csv = std::fs::read_to_string(dir.path().join("passes.csv")).unwrap();
    let mut lines = csv.lines();
    let header = fields(lines.next().unwrap());
    assert_eq!(header.len(), 16);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    // 9 configurations x 2 pipelines, each a frame line plus its passes.
    let frames = rows.iter().filter(|r| r[col("pass")] == "frame").count();
    assert_eq!(frames, 18);
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
        let ms: f64 = r[col("median_ms")].parse().unwrap();
        assert!(ms.is_finite() && ms >= 0.0, "{r:?}");
        let (cov, target): (f64, f64) = (
            r[col("coverage_measured")].parse().unwrap(),
            r[col("coverage_target")].parse().unwrap(),
        );
        assert!(
            (cov - target).abs() < 0.1,
            "coverage {cov} for target {target}"
        );
        assert!(r[col("date")].len() == 10 && r[col("adapter")].len() > 2);
    }
    for pass in painterly::render::passes::names(&painterly::render::core::FrameShape::BENCH) {
        assert!(
            rows.iter()
                .any(|r| r[col("pipeline")] == "Compute" && r[col("pass")] == pass),
            "no {pass}"
        );
    }
    assert!(
        std::fs::read_to_string(dir.path().join("summary.md"))
            .unwrap()
            .contains("Generate/floor(a)")
    );
    if std::path::Path::new("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").exists() {
        let plot = image::open(dir.path().join("frame_time.png")).unwrap();
        assert_eq!((plot.width(), plot.height()), (900, 600));
    }
}

#[test]
fn quick_accuracy_bench_writes_its_report_table_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("ACCURACY.md");
    quick_bench(
        &["accuracy"],
        dir.path(),
        &["--report".as_ref(), report.as_os_str()],
    );
    let csv = std::fs::read_to_string(dir.path().join("accuracy.csv")).unwrap();
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(fields).collect();
    // Every knob and both recommendations, each with finite, sane metrics.
    for knob in [
        "direction (surface field)",
        "direction (noisy surface field)",
        "direction (UV field)",
        "colour",
        "precision",
        "density",
        "layers",
        "bleed",
        "recommended",
    ] {
        assert!(rows.iter().any(|r| r[2] == knob), "no {knob} row:\n{csv}");
    }
    for r in &rows {
        let num = |k: usize| r[k].parse::<f64>().unwrap();
        assert!(num(5) > 0.0, "frame ms {r:?}");
        assert!((0.0..=90.0).contains(&num(7)), "orientation {r:?}");
        assert!(
            (0.0..=100.0).contains(&num(12)) && (0.0..=100.0).contains(&num(13)),
            "{r:?}"
        );
        assert!(num(14) >= 0.0 && num(14) < 30.0, "dE {r:?}");
        // The UV field is exact: well under a degree on trusted strokes.
        if r[2] == "direction (UV field)" {
            assert!(num(10) < 1.0, "{r:?}");
        }
    }
    // The temporal knobs: the surface anchor's strokes persist across a 1-degree turn, the
    // screen grid's (re-dealt every frame) mostly do not; the bilinear brush is the noisier.
    let csv = std::fs::read_to_string(dir.path().join("accuracy-temporal.csv")).unwrap();
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(fields).collect();
    let get = |knob: &str, option: &str, k: usize| -> f64 {
        let r = rows
            .iter()
            .find(|r| r[2] == knob && r[3] == option)
            .unwrap_or_else(|| panic!("no {knob} {option} row:\n{csv}"));
        r[k].parse().unwrap()
    };
    for knob in ["fade band", "depth tolerance", "seeds"] {
        assert!(rows.iter().any(|r| r[2] == knob), "no {knob} row:\n{csv}");
    }
    assert!(get("anchor", "surface", 7) > 95.0, "{csv}");
    assert!(
        get("anchor", "screen", 7) < get("anchor", "surface", 7),
        "{csv}"
    );
    assert!(
        get("brush filter", "bilinear", 6) > get("brush filter", "trilinear", 6),
        "{csv}"
    );
    for r in &rows {
        let num = |k: usize| r[k].parse::<f64>().unwrap();
        assert!(num(5) > 0.0 && num(6) >= 0.0 && num(6) < 20.0, "{r:?}");
    }
    let md = std::fs::read_to_string(&report).unwrap();
    assert!(md.contains("**preview**") && md.contains("**final**") && md.contains("accuracy.png"));
    assert!(md.contains("## The knobs that decide how a sequence moves"));
    let png = image::open(dir.path().join("accuracy.png")).unwrap();
    assert_eq!((png.width(), png.height()), (1200, 560));
}

#[test]
fn quick_effects_bench_prices_every_effect() {
    let dir = tempfile::tempdir().unwrap();
    quick_bench(&["effects"], dir.path(), &[]);
    let md = std::fs::read_to_string(dir.path().join("effects.md")).unwrap();
    for row in [
        "all on",
        "TangentAlign off",
        "DepthScale off",
        "ColorVariance off",
        "Highlight off",
        "Underpainting off",
        "Impasto on",
        "Canvas on",
        "all on (again)",
        "all on, paint's floor beside",
        "all off",
        "style: density 0.5",
        "style: opacity 0.8",
        "screen anchor",
        "screen anchor, style: density 0.5",
        "painted maps of ones",
        "screen anchor, painted maps of ones",
        "two knots",
        "two knots, two brushes",
    ] {
        assert!(md.contains(&format!("| {row} |")), "{row}:\n{md}");
    }
    // The paint floor, timed in the frames of its row (the surface anchor's Generate).
    assert!(
        md.contains("Paint's floor, timed in the frames of \"all on, paint's floor beside\""),
        "{md}"
    );
}

#[test]
fn quick_anchors_bench_times_both_generators_and_the_dolly() {
    let dir = tempfile::tempdir().unwrap();
    let (stdout, _) = quick_bench(&["anchors"], dir.path(), &[]);
    let md = std::fs::read_to_string(dir.path().join("anchors.md")).unwrap();
    for row in [
        "| screen |",
        "| surface, 50000 seeds |",
        "| surface, 200000 seeds |",
        "| CV |",
        "| 150° |",
        "| mean |",
    ] {
        assert!(md.contains(row), "{row}:\n{md}");
    }
    // Four times the seeds dispatch no more: the bound depends on the surface's area, not on
    // how many seeds cover it (and the finer clusters of the larger set bound it tighter).
    let dispatched: Vec<u64> = md
        .lines()
        .filter(|l| l.starts_with("| surface"))
        .map(|l| l.split('|').nth(2).unwrap().trim().parse().unwrap())
        .collect();
    assert_eq!(dispatched.len(), 2);
    let (a, b) = (dispatched[0] as f64, dispatched[1] as f64);
    assert!(b <= 1.02 * a && a < 25_000.0, "{dispatched:?}");
    assert!(
        stdout.contains("| knot |") && stdout.contains("CPU seconds"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.path().join("anchors.csv")).unwrap();
    assert!(csv.lines().count() > 10, "{csv}");
}
