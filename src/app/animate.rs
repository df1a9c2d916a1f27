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
use crate::scene::camera::OrbitCamera;
use crate::settings::scene_file::SceneSpec;
use crate::{FrameOutput, Readback, RenderSettings, Renderer, Scene};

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
        let yaw =
            (self.base.yaw_deg as f64 + self.degrees_per_frame as f64 * n as f64).rem_euclid(360.0);
        OrbitCamera {
            yaw_deg: yaw as f32,
            ..self.base
        }
    }

    /// Renders frame `n`.
    pub fn render(
        &mut self,
        renderer: &Renderer,
        n: u32,
        readback: Readback,
    ) -> Result<FrameOutput> {
        self.scene.camera = self.camera(n);
        self.scene.time = self.time(n);
        renderer.render(&self.scene, &self.settings, readback)
    }

    /// What the coherence metrics need from a frame rendered with [`Readback::ALL`].
    pub fn frame_data(&self, n: u32, frame: FrameOutput) -> Result<FrameData> {
        let data = FrameData::of_frame(frame, &self.camera(n), &self.settings)?;
        let mesh = &self.scene.mesh;
        Ok(match &mesh.skin {
            // The surface's true motion: the pose of frame n, from the CPU twin of skinning.
            Some(k) => {
                let posed = crate::scene::mesh::rig::skin_vertices(
                    &mesh.vertices,
                    &k.vertices,
                    &k.rig.palette(self.time(n)),
                );
                let positions = posed.iter().map(|v| glam::Vec3::from(v.position)).collect();
                data.with_pose(positions, mesh.indices.clone())
            }
            None => data,
        })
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
