//! The Python package (`python/`): built with maturin into the Python that `PAINTERLY_PYTHON`
//! names (.ci/run's venv, which has maturin, pytest, numpy and OpenEXR), then its pytest suite
//! run against this build's `painterly` binary. Without such a Python it skips with the reason
//! (and fails under CI).

mod common;

use std::path::Path;
use std::process::Command;

#[test]
fn the_python_package_builds_and_its_tests_pass() {
    let py = std::env::var("PAINTERLY_PYTHON").unwrap_or_else(|_| "python3".into());
    let ready = Command::new(&py)
        .args(["-c", "import maturin, pytest, numpy, OpenEXR"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ready {
        common::skip_or_fail(&format!(
            "{py} cannot import maturin, pytest, numpy and OpenEXR (pip install 'maturin==1.16.*' pytest numpy OpenEXR; .ci/run sets PAINTERLY_PYTHON)"
        ));
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // maturin runs as a command of the venv; the build shares this build's target folder.
    let bin = Path::new(&py).parent().unwrap_or(Path::new("."));
    let path = std::env::join_paths(std::iter::once(bin.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .unwrap();
    let install = Command::new(&py)
        .args([
            "-m",
            "pip",
            "install",
            "-q",
            "--no-build-isolation",
            "--no-deps",
            "--force-reinstall",
        ])
        .arg(root.join("python"))
        .env("PATH", &path)
        .env("CARGO_TARGET_DIR", root.join("target"))
        .output()
        .unwrap();
    assert!(
        install.status.success(),
        "pip install ./python failed:\n{}",
        String::from_utf8_lossy(&install.stderr)
    );
    let out = Command::new(&py)
        .args(["-m", "pytest", "-q", "-s"])
        .arg(root.join("python/tests"))
        .env("PAINTERLY_BIN", env!("CARGO_BIN_EXE_painterly"))
        .current_dir(root)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "pytest python/tests failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
