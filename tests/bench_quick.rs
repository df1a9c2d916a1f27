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

#[test]
fn quick_bench_writes_well_formed_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(["bench", "--quick", "--frames", "1", "--out-dir"])
        .arg(dir.path())
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stdout}\n{stderr}");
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
    for &pass in painterly::render::BENCH_PASSES {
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
