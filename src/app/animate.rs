//! `painterly animate`: a turntable sequence, one PNG per frame, and the temporal-coherence
//! metrics between consecutive frames ([`crate::measure::coherence`]).
//!
//! A frame depends only on its number: its camera is the scene's frame-0 camera (fitted once,
//! the same way in every process) turned by `number x degrees_per_frame`, an animated model's
//! pose is its animation at `start + number / fps` seconds, and every stroke attribute is a hash
//! of (stroke id, seed). So any split of a range across processes or
//! machines writes the same bytes for each frame.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::measure::coherence::FrameData;
use crate::render::FrameOutput;
use crate::render::Readback;
use crate::render::Renderer;
use crate::scene::Scene;
use crate::scene::camera::OrbitCamera;
use crate::settings::RenderSettings;
use crate::settings::scene_file::SceneSpec;

/// A scene and its turntable.
pub struct Sequence {
    /// The scene at frame 0 (its camera is turned for each frame).
    pub scene: Scene,
    /// The scene's name, for messages.
    pub name: String,
    /// Every frame parameter.
    pub settings: RenderSettings,
    /// Frame 0's camera.
    pub base: OrbitCamera,
    /// Camera yaw added per frame, degrees.
    pub degrees_per_frame: f32,
    /// The model's animation clock: (start seconds, frames per second); `None` keeps the
    /// model at its first pose.
    pub clock: Option<(f32, f32)>,
}

/// The sub-pixel shifts of [`Sequence::floor`], in pixels: a four-rook pattern over a pixel
/// (each quarter of x and of y once), so that their mean stands for the fractional parts of
/// a motion, which a turntable spreads evenly.
pub const FLOOR_SHIFTS: [[f32; 2]; 4] = [
    [0.125, 0.375],
    [0.375, 0.875],
    [0.625, 0.125],
    [0.875, 0.625],
];

/// The file name of frame `n`: five digits at least, so names sort in frame order.
pub fn frame_name(n: u32) -> String {
    format!("frame-{n:05}.png")
}

impl Sequence {
    /// The sequence a scene describes, its camera fitted once.
    pub fn new(spec: &SceneSpec) -> Result<Self> {
        let (scene, name) = spec.build()?;
        Ok(Self {
            base: scene.camera,
            scene,
            name,
            settings: spec.settings.clone(),
            degrees_per_frame: spec.animation.degrees_per_frame,
            clock: None,
        })
    }

    /// Frame `n`'s animation time in seconds: `start + n / fps`, computed from n alone.
    pub fn time(&self, n: u32) -> f32 {
        self.clock.map_or(0.0, |(start, fps)| {
            (start as f64 + n as f64 / fps as f64) as f32
        })
    }

    /// Frame `n`'s camera. The yaw is summed in f64 and reduced modulo 360, so it is the same
    /// value for frame n whichever frames came before.
    pub fn camera(&self, n: u32) -> OrbitCamera {
        self.shifted_camera(n, [0.0; 2])
    }

    /// Frame `n`'s camera with the view moved by `shift_px` pixels (right, down), nothing
    /// turned: camera and target move together in the view plane, so the picture moves by
    /// that many pixels at the target's depth (a little more nearer, less farther).
    pub fn shifted_camera(&self, n: u32, shift_px: [f32; 2]) -> OrbitCamera {
        // A moving file camera is where the animation's clock puts it.
        let base = match self.clock {
            Some(_) if !self.scene.camera_moves.is_empty() => self.scene.camera_at(self.time(n)),
            _ => self.base,
        };
        let yaw =
            (base.yaw_deg as f64 + self.degrees_per_frame as f64 * n as f64).rem_euclid(360.0);
        let turned = OrbitCamera {
            yaw_deg: yaw as f32,
            ..base
        };
        if shift_px == [0.0; 2] {
            return turned;
        }
        let pixel = 2.0 * turned.distance * (turned.fov_y_deg.to_radians() * 0.5).tan()
            / self.settings.height as f32;
        let view = turned.view();
        // The view matrix's rows are the camera's axes in world space.
        let right = view.row(0).truncate();
        let up = view.row(1).truncate();
        // The camera moves against the picture.
        let by = (right * -shift_px[0] + up * shift_px[1]) * pixel;
        OrbitCamera {
            target: turned.target + by,
            ..turned
        }
    }

    /// Renders frame `n`.
    pub fn render(
        &mut self,
        renderer: &Renderer,
        n: u32,
        readback: Readback,
    ) -> Result<FrameOutput> {
        self.render_from(renderer, n, self.camera(n), readback)
    }

    /// Renders frame `n` (its time, its pose) seen by `camera`.
    fn render_from(
        &mut self,
        renderer: &Renderer,
        n: u32,
        camera: OrbitCamera,
        readback: Readback,
    ) -> Result<FrameOutput> {
        self.scene.camera = camera;
        self.scene.time = self.time(n);
        renderer.render(&self.scene, &self.settings, readback)
    }

    /// What the coherence metrics need from a frame rendered with [`Readback::ALL`].
    pub fn frame_data(&self, n: u32, frame: FrameOutput) -> Result<FrameData> {
        self.frame_data_from(n, &self.camera(n), frame)
    }

    /// [`Sequence::frame_data`] of frame `n` rendered by `camera`.
    fn frame_data_from(
        &self,
        n: u32,
        camera: &OrbitCamera,
        frame: FrameOutput,
    ) -> Result<FrameData> {
        let data = FrameData::of_frame(frame, camera, &self.settings)?;
        let mesh = &self.scene.mesh;
        // The surface's true motion: the pose of frame n, from the CPU twins of morphing and
        // skinning.
        Ok(match mesh.posed_vertices(self.time(n)) {
            Some(posed) => {
                let positions = posed.iter().map(|v| glam::Vec3::from(v.position)).collect();
                data.with_pose(positions, mesh.indices.clone())
            }
            None => data,
        })
    }

    /// The coherence metric's floor at frame `n` (`still`: its data, as [`Sequence::frame_data`]
    /// gave it): frame n against itself moved by each of
    /// [`FLOOR_SHIFTS`], nothing turned and the pose the same. Every surface-anchored stroke is
    /// carried exactly and the shading does not change, yet the difference is not 0: the
    /// metric compares each pixel with the earlier picture resampled between pixels, and a
    /// picture's own sub-pixel content (stroke edges, bristles, the aliased detail of the
    /// model) does not survive the resampling. No picture of the same content carried with its
    /// surface scores less under the metric. (For the screen grid, whose strokes stay on the
    /// screen, the shifts measure its shower door as well.)
    pub fn floor(
        &mut self,
        renderer: &Renderer,
        n: u32,
        still: &FrameData,
    ) -> Result<Vec<([f32; 2], crate::measure::coherence::Coherence)>> {
        let mut out = Vec::with_capacity(FLOOR_SHIFTS.len());
        for shift in FLOOR_SHIFTS {
            let camera = self.shifted_camera(n, shift);
            let frame = self.render_from(renderer, n, camera, Readback::ALL)?;
            let moved = self.frame_data_from(n, &camera, frame)?;
            out.push((shift, crate::measure::coherence::between(still, &moved)));
        }
        Ok(out)
    }
}

/// Makes `dir` (and its parents) and checks a file can be written there.
pub fn prepare_dir(dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    if !dir.is_dir() {
        anyhow::bail!("{} is not a folder", dir.display());
    }
    Ok(dir.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::camera::project;

    #[test]
    fn a_shift_moves_the_picture_by_that_many_pixels_at_the_target() {
        let seq = Sequence::new(&SceneSpec::builtin("torus").unwrap()).unwrap();
        let (w, h) = (seq.settings.width as f32, seq.settings.height as f32);
        let at = |n: u32, shift: [f32; 2], p: glam::Vec3| {
            let cam = seq.shifted_camera(n, shift).camera(w / h);
            project(&cam.view_projection(), (w, h), p).unwrap().0
        };
        for n in [0, 7] {
            // The target of the unshifted camera, and a point nearer the camera than it.
            let target = seq.camera(n).target;
            let near = target + (seq.camera(n).eye() - target) * 0.3;
            let (before, near_before) = (at(n, [0.0; 2], target), at(n, [0.0; 2], near));
            let (after, near_after) = (at(n, [0.375, 0.875], target), at(n, [0.375, 0.875], near));
            assert!(
                (after[0] - before[0] - 0.375).abs() < 1e-3,
                "{before:?} {after:?}"
            );
            assert!(
                (after[1] - before[1] - 0.875).abs() < 1e-3,
                "{before:?} {after:?}"
            );
            // Nearer points move more (parallax), in the same direction.
            assert!(near_after[0] - near_before[0] > 0.375 + 1e-3);
            // The yaw is the turntable's, unchanged by the shift.
            assert_eq!(
                seq.camera(n).yaw_deg,
                seq.shifted_camera(n, [0.5, 0.5]).yaw_deg
            );
        }
    }
}
