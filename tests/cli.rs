//! The command line as a user runs it.

use std::process::Command;

fn painterly(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn the_default_run_writes_a_1280x720_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = painterly(dir.path(), &[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for expected in ["adapter:", "candidates", "drawn", "time:"] {
        assert!(
            stdout.contains(expected),
            "missing '{expected}' in:\n{stdout}"
        );
    }
    let img = image::open(dir.path().join("painterly.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1280, 720));
    // Only the PNG is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn bad_arguments_fail_with_a_clear_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    for (args, expected) in [
        (&["render", "--width", "0"][..], "--width"),
        (&["render", "--brush", "oil"], "unknown brush 'oil'"),
        (&["render", "--light", "1,2"], "three finite numbers"),
        (&["render", "--size-variance", "NaN"], "--size-variance"),
        (
            &["render", "--model", "missing.obj"],
            "missing.obj: no such file",
        ),
        (
            &["render", "--out", "no/such/folder/x.png"],
            "does not exist",
        ),
        (&["render", "--width", "100000"], "maximum texture size"),
        (&["render", "--frobnicate"], "--frobnicate"),
    ] {
        let out = painterly(dir.path(), args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            stderr.contains(expected),
            "{args:?}: expected '{expected}' in:\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "a failed run left a file behind"
    );
}
