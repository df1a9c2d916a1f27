//! Writing PNGs safely: the destination is checked before any work, and the file is written
//! beside it and renamed, so a failure never leaves a partial or corrupt PNG.

use std::path::Path;

use anyhow::{Context, Result, bail};

/// The folder a PNG goes into, checked before any work is done: it must exist, and the path
/// must not be a folder itself.
pub fn output_dir(out: &Path) -> Result<&Path> {
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        bail!(
            "cannot write {}: the folder {} does not exist",
            out.display(),
            dir.display()
        );
    }
    if out.is_dir() {
        bail!(
            "cannot write {}: it is a folder; give a file name such as {}",
            out.display(),
            out.join("painterly.png").display()
        );
    }
    Ok(dir)
}

/// Writes the PNG next to its destination, then renames it, so a failure leaves no partial file.
pub fn write_png(image: &image::RgbaImage, out: &Path) -> Result<()> {
    let dir = output_dir(out)?;
    let name = out
        .file_name()
        .with_context(|| format!("{} is not a file path", out.display()))?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let result = image
        .save_with_format(&tmp, image::ImageFormat::Png)
        .with_context(|| format!("cannot write {}", tmp.display()))
        .and_then(|()| {
            std::fs::rename(&tmp, out).with_context(|| format!("cannot write {}", out.display()))
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
