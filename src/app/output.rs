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
    write_atomic(out, |tmp| {
        image
            .save_with_format(tmp, image::ImageFormat::Png)
            .with_context(|| format!("cannot write {}", tmp.display()))
    })
}

/// Writes `text` next to its destination, then renames it, so a failure leaves no partial file.
pub fn write_text(text: &str, out: &Path) -> Result<()> {
    write_atomic(out, |tmp| {
        std::fs::write(tmp, text).with_context(|| format!("cannot write {}", tmp.display()))
    })
}

/// Whether `out` is there and is neither a regular file nor a folder: a device such as
/// `/dev/null`, a pipe or a socket, which a file renamed over it would replace (as root,
/// `-o /dev/null` would have turned the system's null device into a PNG).
pub fn is_special(out: &Path) -> bool {
    std::fs::metadata(out).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// `write` fills a hidden file beside `out`, which is then renamed to `out`; on any failure the
/// hidden file is removed and `out` is untouched. A device or pipe ([`is_special`]) is written
/// into directly instead.
pub fn write_atomic(out: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    if is_special(out) {
        return write(out);
    }
    let dir = output_dir(out)?;
    let name = out
        .file_name()
        .with_context(|| format!("{} is not a file path", out.display()))?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let result = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, out).with_context(|| format!("cannot write {}", out.display()))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// What a stroke export is written as: by the file's extension (`render --strokes`), or
/// named (`animate --strokes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StrokeFormat {
    /// `.json`: every stroke's data (docs/STROKES.md).
    Json,
    /// `.svg`: every stroke as a vector shape.
    Svg,
}

impl StrokeFormat {
    /// The format of `path`, or an error naming the two it may be.
    pub fn of(path: &Path) -> Result<Self> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
        {
            Some(e) if e == "json" => Ok(Self::Json),
            Some(e) if e == "svg" => Ok(Self::Svg),
            _ => bail!(
                "cannot export strokes to {}: give a .json (data) or .svg (vectors) file",
                path.display()
            ),
        }
    }

    /// The file extension of this format.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Json => "json",
            Self::Svg => "svg",
        }
    }

    /// Writes `export` to `path` in this format.
    pub fn write(self, export: &crate::export::StrokeExport, path: &Path) -> Result<()> {
        write_text(
            &match self {
                Self::Json => export.to_json(),
                Self::Svg => export.to_svg(),
            },
            path,
        )
    }
}
