//! The farm jobs: the Open Job Description template (`jobs/painterly-sequence.yaml`, run with
//! `openjd run`) and the Slurm array script (`jobs/slurm.sh`, run task by task) render a
//! sequence in chunks that are byte for byte the frames of one process.

mod common;

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_painterly");
const JOBS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/jobs");
const SMALL: &str = "--width 160 --height 90";

/// The frames one process writes for `0..frames` of the torus.
fn reference(dir: &Path, frames: u32) -> Vec<Vec<u8>> {
    let out = dir.join("one");
    let status = Command::new(BIN)
        .args([
            "animate",
            "--scene",
            "torus",
            "--frames",
            &format!("0..{frames}"),
        ])
        .args(SMALL.split(' '))
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    read_frames(&out, frames)
}

fn read_frames(dir: &Path, frames: u32) -> Vec<Vec<u8>> {
    (0..frames)
        .map(|n| {
            let p = dir.join(format!("frame-{n:05}.png"));
            std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        })
        .collect()
}

/// The `openjd` command (`PAINTERLY_OPENJD`, which .ci/run sets, else `openjd`), or `None`
/// after [`common::skip_or_fail`] where it does not run.
fn openjd() -> Option<String> {
    let openjd = std::env::var("PAINTERLY_OPENJD").unwrap_or_else(|_| "openjd".into());
    let runs = Command::new(&openjd)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !runs {
        common::skip_or_fail(&format!(
            "{openjd} does not run (pip install openjd-cli; .ci/run sets PAINTERLY_OPENJD)"
        ));
    }
    runs.then_some(openjd)
}

/// `openjd run` of the template's Render step with these job parameters (`NAME=VALUE`; the
/// binary is this build's): its log, after it succeeded.
fn run_job(openjd: &str, params: &[String]) -> String {
    let mut cmd = Command::new(openjd);
    cmd.arg("run")
        .arg(format!("{JOBS}/painterly-sequence.yaml"))
        .args(["--step", "Render", "-p", &format!("Painterly={BIN}")]);
    for p in params {
        cmd.args(["-p", p]);
    }
    let out = cmd.output().unwrap();
    let log = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{log}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    log
}

#[test]
fn the_openjd_job_renders_the_frames_of_one_process() {
    let Some(openjd) = openjd() else { return };
    let dir = tempfile::tempdir().unwrap();
    let chunks = dir.path().join("chunks");
    // Frames 0 to 4 and 6 (a range expression with a gap) in chunks of at most three: a
    // chunk never spans the gap, so frame 6 is a lone frame's chunk.
    let log = run_job(
        &openjd,
        &[
            "Scene=torus".into(),
            "Frames=0-4,6".into(),
            "ChunkSize=3".into(),
            format!("ExtraArgs={SMALL}"),
            format!("OutDir={}", chunks.display()),
        ],
    );
    assert!(log.contains("Chunks run: 3"), "{log}");
    // The chunks (as openjd balances them) cover the frames once each, none over three.
    let mut ranges: Vec<(u32, u32)> = log
        .lines()
        .filter_map(|l| {
            l.split("frames ")
                .nth(1)?
                .split(" at ")
                .next()?
                .split_once("..")
        })
        .map(|(a, b)| (a.parse().unwrap(), b.parse().unwrap()))
        .collect();
    ranges.sort();
    assert_eq!(ranges.len(), 3, "{ranges:?}");
    let mut frames: Vec<u32> = ranges.iter().flat_map(|&(a, b)| a..b).collect();
    frames.sort();
    assert_eq!(frames, [0, 1, 2, 3, 4, 6], "{ranges:?}");
    assert!(ranges.iter().all(|(a, b)| b - a <= 3), "{ranges:?}");
    assert!(ranges.contains(&(6, 7)), "{ranges:?}");
    let (got, want) = (read_frames(&chunks, 5), reference(dir.path(), 7));
    assert_eq!(got, want[..5]);
    assert_eq!(
        std::fs::read(chunks.join("frame-00006.png")).unwrap(),
        want[6]
    );
    assert!(!chunks.join("frame-00005.png").exists());
}

#[test]
fn the_slurm_array_renders_the_frames_of_one_process() {
    let dir = tempfile::tempdir().unwrap();
    let chunks = dir.path().join("chunks");
    // Seven frames in chunks of two: array tasks 0..=3, the last one frame; task 4 has none.
    for k in 0..5 {
        let out = Command::new("bash")
            .arg(format!("{JOBS}/slurm.sh"))
            .args(["--scene", "torus"])
            .args(SMALL.split(' '))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("FRAMES", "0..7")
            .env("CHUNK", "2")
            .env("OUT", &chunks)
            .env("PAINTERLY", BIN)
            .output()
            .unwrap();
        let log = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "task {k}: {log}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        if k == 4 {
            assert!(log.contains("nothing to render"), "{log}");
        }
    }
    assert_eq!(read_frames(&chunks, 7), reference(dir.path(), 7));
    assert_eq!(std::fs::read_dir(&chunks).unwrap().count(), 7);
}

/// The OpenJD job renders a USD model (time samples and all) in chunks, byte for byte as one
/// process does.
#[test]
fn the_openjd_job_renders_a_usd_scene() {
    let Some(openjd) = openjd() else { return };
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("spin.usda");
    std::fs::write(
        &model,
        r#"#usda 1.0
(
    startTimeCode = 0
    endTimeCode = 8
    timeCodesPerSecond = 8
)
def Mesh "Tet" {
    point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    int[] faceVertexCounts = [3, 3, 3, 3]
    int[] faceVertexIndices = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    double xformOp:rotateY.timeSamples = { 0: 0, 8: 90 }
    uniform token[] xformOpOrder = ["xformOp:rotateY"]
}
"#,
    )
    .unwrap();
    let extra = format!("{SMALL} --time 0..0.5 --fps 8");
    let chunks = dir.path().join("chunks");
    run_job(
        &openjd,
        &[
            "Frames=0-4".into(),
            "ChunkSize=2".into(),
            format!("Model={}", model.display()),
            format!("ExtraArgs={extra}"),
            format!("OutDir={}", chunks.display()),
        ],
    );
    let one = dir.path().join("one");
    let status = Command::new(BIN)
        .arg("animate")
        .arg("--model")
        .arg(&model)
        .args(extra.split(' '))
        .args(["--frames", "0..5", "--out"])
        .arg(&one)
        .status()
        .unwrap();
    assert!(status.success());
    let (got, want) = (read_frames(&chunks, 5), read_frames(&one, 5));
    assert_eq!(got, want);
    assert_ne!(want[0], want[4], "the time samples turn the model");
}
