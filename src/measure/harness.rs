//! The one harness of the measurement modes (`painterly bench sweep | effects | accuracy |
//! anchors | scenes`): what every mode reads ([`Harness`]: the renderer, a quick or full run, the
//! measured frames per case, the progress line), the steps they share (interleaved timed rounds
//! after a warm-up round, `Harness::timed_rounds`; per-pass medians, `pass_medians`) and
//! where their outputs go ([`Outputs`]: one folder, each CSV built by [`Csv`], each Markdown file
//! under the same line naming the command, the adapter and the date, each plot's path).

use std::fmt::Display;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::render::{Frame, Readback, Renderer};
use crate::scene::Scene;
use crate::settings::RenderSettings;

/// One frame's GPU milliseconds by pass (or the frame's wall time, as `"frame"`).
pub(crate) type PassTimes = Vec<(&'static str, f64)>;

/// A measurement run: the renderer, its size and its progress line.
pub struct Harness<'a> {
    /// The renderer every case is measured on (each timed case gets its own on the same
    /// device).
    pub renderer: &'a Renderer,
    /// A small run (320x180 and fewer cases) that finishes in seconds.
    pub quick: bool,
    /// Measured frames per case, after one warm-up frame.
    pub frames: usize,
    progress: Box<dyn FnMut(&str) + 'a>,
}

impl<'a> Harness<'a> {
    /// A run of `frames` measured frames per case on `renderer`, telling `progress` how it goes.
    pub fn new(
        renderer: &'a Renderer,
        quick: bool,
        frames: usize,
        progress: impl FnMut(&str) + 'a,
    ) -> Self {
        Self {
            renderer,
            quick,
            frames,
            progress: Box::new(progress),
        }
    }

    /// Says how the run goes, one line.
    pub fn progress(&mut self, line: &str) {
        (self.progress)(line)
    }

    /// Renders every `(scene, settings)` once per round, [`Harness::frames`] rounds after a
    /// warm-up round, interleaved so that drift on the machine hits all alike; returns each
    /// one's timed frames. The cases whose index is in `bench` are rendered with the
    /// benchmark's extra passes ([`Renderer::render_bench`]: their floors are timed in the same
    /// frames), and those in `outputs` read back their outputs (and run the passes that make
    /// them: the Cryptomatte's). Every object of a scene is drawn, the model and its others.
    /// Each round is reported as `what: round N of M`.
    pub(crate) fn timed_rounds(
        &mut self,
        what: &str,
        cases: &[(&Scene, &RenderSettings)],
        bench: &[usize],
        outputs: &[(usize, Readback)],
    ) -> Result<Vec<Vec<PassTimes>>> {
        let frames = self.frames;
        let mut times = vec![Vec::new(); cases.len()];
        // A renderer per case on the same device: a renderer keeps the last frame's resources,
        // and one shared by interleaved cases of different sizes would make them anew every
        // frame (a fresh texture's first writes cost page faults inside the timed passes).
        let renderers: Vec<Renderer> = cases
            .iter()
            .map(|_| Renderer::from_gpu(self.renderer.gpu().clone()))
            .collect();
        // Each scene's meshes go to the GPU once; the rounds only draw.
        let mut meshes = Vec::with_capacity(cases.len());
        for ((scene, _), r) in cases.iter().zip(&renderers) {
            let others = (scene.others.iter())
                .map(|o| r.upload_mesh(&o.mesh))
                .collect::<Result<Vec<_>, _>>()?;
            meshes.push((r.upload_mesh(&scene.mesh)?, others));
        }
        for round in 0..=frames {
            for (i, (scene, s)) in cases.iter().enumerate() {
                let objects = crate::render::scene_objects(scene, &meshes[i].0, &meshes[i].1);
                let f = Frame::orbit(&objects, &scene.camera, s);
                let readback =
                    (outputs.iter().find(|(k, _)| *k == i)).map_or(Readback::NONE, |o| o.1);
                let frame = if bench.contains(&i) {
                    renderers[i].render_bench(&f)?
                } else {
                    renderers[i].render_frame(&f, readback)?
                };
                if round > 0 {
                    times[i].push(match frame.timings {
                        crate::gpu::Timings::Gpu(p) => p,
                        crate::gpu::Timings::Wall(ms) => vec![("frame", ms)],
                    });
                }
            }
            self.progress(&format!("{what}: round {round} of {frames}"));
        }
        Ok(times)
    }
}

/// The median of each pass over timed frames (all frames time the same passes).
pub(crate) fn pass_medians(frames: &[PassTimes]) -> PassTimes {
    let names: Vec<&'static str> = frames[0].iter().map(|(n, _)| *n).collect();
    names
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let mut v: Vec<f64> = frames.iter().map(|t| t[k].1).collect();
            (*n, median(&mut v))
        })
        .collect()
}

/// The median of `v` (sorted in place; the mean of the middle two of an even count).
pub(crate) fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A CSV table being built: a header, then rows of as many cells.
#[derive(Clone, Debug)]
pub struct Csv {
    text: String,
    columns: usize,
}

impl Csv {
    /// A table with the columns `header`.
    pub fn new(header: &[&str]) -> Self {
        Self {
            text: header.join(",") + "\n",
            columns: header.len(),
        }
    }

    /// Adds a row of one cell per column.
    pub fn row(&mut self, cells: &[&dyn Display]) {
        assert_eq!(
            cells.len(),
            self.columns,
            "a CSV row of {} cells",
            cells.len()
        );
        let cells: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
        self.text += &cells.join(",");
        self.text += "\n";
    }

    /// A text cell, quoted (a quote inside it becomes an apostrophe).
    pub fn quote(s: &str) -> String {
        format!("\"{}\"", s.replace('"', "'"))
    }
}

/// Where a measurement's outputs go: one folder, the files written so far.
pub struct Outputs<'a> {
    dir: &'a Path,
    /// The adapter's name, as the CSV rows give it.
    pub adapter: &'a str,
    /// The run's date, YYYY-MM-DD.
    pub date: &'a str,
    /// The line every Markdown output opens with.
    header: String,
    written: Vec<PathBuf>,
}

impl<'a> Outputs<'a> {
    /// The outputs of `painterly bench {mode}` on `adapter` (described as `described`: its
    /// name and driver), `date`, in `dir` (made if missing).
    pub fn new(
        dir: &'a Path,
        mode: &str,
        (adapter, described): (&'a str, &str),
        date: &'a str,
    ) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self {
            dir,
            adapter,
            date,
            header: format!("Measured by `painterly bench {mode}` on {described}, {date}."),
            written: Vec::new(),
        })
    }

    /// Writes `csv` as `name` in the folder.
    pub fn csv(&mut self, name: &str, csv: &Csv) -> Result<()> {
        self.text(name, &csv.text)
    }

    /// Writes `text` (a CSV or table built elsewhere) as `name` in the folder.
    pub fn text(&mut self, name: &str, text: &str) -> Result<()> {
        let path = self.dir.join(name);
        self.file(&path, text)
    }

    /// Writes `body` as the Markdown file `name` in the folder, under the header line.
    pub fn markdown(&mut self, name: &str, body: &str) -> Result<()> {
        let text = format!("{}\n\n{body}", self.header);
        self.text(name, &text)
    }

    /// Writes `text` as `path` (anywhere: a report outside the folder), counted as written.
    pub fn file(&mut self, path: &Path, text: &str) -> Result<()> {
        crate::measure::write_text(path, text)?;
        self.written.push(path.to_path_buf());
        Ok(())
    }

    /// A plot drawn by `draw` into the file `name` of the folder; one that cannot be drawn
    /// (no font) is a warning, not a failed run.
    pub fn plot(&mut self, name: &str, draw: impl FnOnce(&Path) -> Result<()>) {
        let path = self.dir.join(name);
        match draw(&path) {
            Ok(()) => self.written.push(path),
            Err(e) => log::warn!("no plot written: {e:#}"),
        }
    }

    /// The folder's path of `name`.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The files written, in order.
    pub fn written(self) -> Vec<PathBuf> {
        self.written
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_and_csv_rows() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        let t: Vec<PassTimes> = vec![
            vec![("a", 1.0), ("b", 9.0)],
            vec![("a", 3.0), ("b", 7.0)],
            vec![("a", 2.0), ("b", 8.0)],
        ];
        assert_eq!(pass_medians(&t), [("a", 2.0), ("b", 8.0)]);
        let mut csv = Csv::new(&["name", "ms"]);
        csv.row(&[&Csv::quote("a \"b\""), &format!("{:.2}", 1.0)]);
        assert_eq!(csv.text, "name,ms\n\"a 'b'\",1.00\n");
    }

    #[test]
    #[should_panic(expected = "a CSV row of 1 cells")]
    fn a_short_csv_row_is_refused() {
        Csv::new(&["a", "b"]).row(&[&1]);
    }
}
