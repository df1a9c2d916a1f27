//! `animate --video FILE.mp4`: the frames piped to ffmpeg as raw RGBA, encoded as H.264 in an
//! MP4 beside its destination and renamed when ffmpeg finishes, so a failure (ffmpeg missing
//! or failing, a full disk) leaves no partial video.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use anyhow::{Context, Result, bail};

/// Frames per second of a video when `--fps` gives none.
pub const DEFAULT_FPS: f32 = 24.0;

/// A video being written: ffmpeg reading frames on its standard input.
pub struct VideoWriter {
    child: Child,
    stdin: Option<ChildStdin>,
    tmp: PathBuf,
    out: PathBuf,
    size: (u32, u32),
}

/// The ffmpeg to run: `PAINTERLY_FFMPEG` if set, else `ffmpeg` on PATH.
fn ffmpeg() -> String {
    std::env::var("PAINTERLY_FFMPEG").unwrap_or_else(|_| "ffmpeg".into())
}

/// An error unless ffmpeg runs (checked before any frame is rendered).
pub fn check_ffmpeg() -> Result<()> {
    let exe = ffmpeg();
    let probe = Command::new(&exe)
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    if !probe.is_ok_and(|s| s.success()) {
        bail!(
            "--video needs ffmpeg: '{exe}' does not run (install it, e.g. `apt-get install \
             ffmpeg`, or set PAINTERLY_FFMPEG to its path)"
        );
    }
    Ok(())
}

impl VideoWriter {
    /// Starts ffmpeg for `size` frames at `fps` into `out` (whose folder must exist). Call
    /// [`check_ffmpeg`] first to fail before any frame is rendered.
    pub fn start(out: &Path, size: (u32, u32), fps: f32) -> Result<Self> {
        if crate::app::output::is_special(out) {
            bail!(
                "cannot write the video to {}: it is a device or a pipe, and an MP4 is written as a file (its index goes at the front when it is done); give a file name",
                out.display()
            );
        }
        let dir = crate::app::output::output_dir(out)?;
        let exe = ffmpeg();
        let name = out
            .file_name()
            .with_context(|| format!("{} is not a file path", out.display()))?;
        let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
        let (w, h) = size;
        let mut child = Command::new(&exe)
            .args([
                "-y",
                "-loglevel",
                "error",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgba",
            ])
            .args(["-s", &format!("{w}x{h}"), "-framerate", &fps.to_string()])
            .args(["-i", "-", "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p"])
            // H.264 in 4:2:0 needs even sizes: pad an odd edge by one pixel.
            .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
            .args(["-movflags", "+faststart", "-f", "mp4"])
            .arg(&tmp)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .with_context(|| format!("cannot start {exe}"))?;
        let stdin = child.stdin.take();
        Ok(Self {
            child,
            stdin,
            tmp,
            out: out.to_path_buf(),
            size,
        })
    }

    /// Sends one frame.
    pub fn push(&mut self, frame: &image::RgbaImage) -> Result<()> {
        if frame.dimensions() != self.size {
            bail!(
                "a {}x{} frame in a {}x{} video",
                frame.width(),
                frame.height(),
                self.size.0,
                self.size.1
            );
        }
        let stdin = self.stdin.as_mut().context("the video is finished")?;
        if let Err(e) = stdin.write_all(frame.as_raw()) {
            // ffmpeg stopped reading: its own message says why.
            let why = self.stop();
            bail!("ffmpeg stopped taking frames ({e}): {why}");
        }
        Ok(())
    }

    /// Closes the input, waits for ffmpeg and renames the video into place.
    pub fn finish(mut self) -> Result<PathBuf> {
        drop(self.stdin.take());
        let output = wait(&mut self.child)?;
        if !output.0.success() {
            let _ = std::fs::remove_file(&self.tmp);
            bail!("ffmpeg failed ({}): {}", output.0, output.1.trim());
        }
        if let Err(e) = std::fs::rename(&self.tmp, &self.out) {
            let _ = std::fs::remove_file(&self.tmp);
            bail!("cannot write {}: {e}", self.out.display());
        }
        Ok(self.out.clone())
    }

    /// Stops ffmpeg, removes the partial file and returns what ffmpeg printed.
    fn stop(&mut self) -> String {
        drop(self.stdin.take());
        let why = wait(&mut self.child)
            .map(|(_, err)| err)
            .unwrap_or_default();
        let _ = std::fs::remove_file(&self.tmp);
        why.trim().to_string()
    }
}

impl Drop for VideoWriter {
    /// A video dropped unfinished (an error mid-sequence) leaves no partial file.
    fn drop(&mut self) {
        if self.stdin.is_some() {
            self.stop();
        }
    }
}

/// Waits for ffmpeg (its input closed), with what it printed on stderr.
fn wait(child: &mut Child) -> Result<(std::process::ExitStatus, String)> {
    use std::io::Read;
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut err);
    }
    Ok((child.wait().context("waiting for ffmpeg")?, err))
}
