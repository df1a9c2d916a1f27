//! What is drawn: meshes (loaded, validated, prepared once on the CPU), the camera, and the brush.

pub mod brush;
pub mod camera;
pub mod canvas;
pub mod mesh;

use camera::OrbitCamera;
use mesh::PreparedMesh;

/// A mesh ready for the GPU and the camera that looks at it.
pub struct Scene {
    /// The mesh, prepared on the CPU.
    pub mesh: PreparedMesh,
    /// The camera looking at it.
    pub camera: OrbitCamera,
    /// The camera at times (seconds, increasing) where a file camera it looks through moves
    /// (a USD camera's time samples; [`Scene::camera_at`]); empty: `camera` throughout.
    pub camera_moves: Vec<(f32, OrbitCamera)>,
    /// Seconds into an animated mesh's animation (its pose); ignored for a static mesh.
    pub time: f32,
    /// Further objects drawn with the model (a scene file's `[[object]]` entries).
    pub others: Vec<SceneObject>,
    /// The model file's light that shades the scene (`KHR_lights_punctual`), in world space:
    /// it stays where it is as the camera moves. `None`: the settings' `light_dir`, fixed to
    /// the view.
    pub light: Option<SceneLight>,
    /// The model's own stroke style (its first part's material and node); `None`: the
    /// frame's.
    pub style: Option<crate::settings::StrokeStyle>,
    /// Where the model's style came from.
    pub own: OwnStyle,
}

/// An object's name and the keys that make its own style, each with where it was set (what
/// `render --explain` lists).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OwnStyle {
    /// How `--explain` names the object: `[[object]] 2 node 'Body' (Skin)`.
    pub label: String,
    /// Its name: its glTF node's, else its file's stem (Cryptomatte's object name; empty:
    /// `object N`).
    pub name: String,
    /// Its keys over the scene's style.
    pub keys: crate::settings::style::Style,
}

impl OwnStyle {
    /// The style these keys make over `scene` (`None` where they set none).
    pub fn style(
        &self,
        scene: &crate::settings::StrokeStyle,
    ) -> Option<crate::settings::StrokeStyle> {
        (!self.keys.is_empty()).then(|| self.keys.apply(scene))
    }
}

/// A scene's own light.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneLight {
    /// Its name in the file.
    pub name: String,
    /// The direction towards it in world space (unit): against a directional light, towards
    /// a point or spot light from the centre of the scene's bounds.
    pub towards: glam::Vec3,
}

impl Scene {
    /// `s` with its light as `camera` sees the scene's own light (unchanged without one).
    pub fn lit(&self, s: &crate::RenderSettings, camera: &glam::Mat4) -> crate::RenderSettings {
        let mut s = s.clone();
        if let Some(l) = &self.light {
            s.light_dir = camera
                .transform_vector3(l.towards)
                .try_normalize()
                .unwrap_or(s.light_dir);
        }
        s
    }
}

/// An object of a scene beside its model: a mesh, where it is and its colour.
pub struct SceneObject {
    /// The mesh, prepared on the CPU.
    pub mesh: PreparedMesh,
    /// Object to world.
    pub transform: glam::Mat4,
    /// Its diffuse colour `kd`; `None`: its own material, else the scene's object colour.
    pub color: Option<glam::Vec3>,
    /// Its own stroke style; `None`: the frame's.
    pub style: Option<crate::settings::StrokeStyle>,
    /// Where its style came from.
    pub own: OwnStyle,
}

impl SceneObject {
    /// The world-space box around its mesh's bounds.
    pub fn world_bounds(&self) -> mesh::Bounds {
        self.mesh.bounds.transformed(&self.transform)
    }
}

impl Scene {
    /// A scene whose camera is fitted to the mesh's bounding box for a frame of `aspect`
    /// (width / height), seen from `yaw`/`pitch` degrees.
    pub fn fitted(mesh: PreparedMesh, yaw_deg: f32, pitch_deg: f32, aspect: f32) -> Self {
        let camera = OrbitCamera::fit(&mesh.bounds, yaw_deg, pitch_deg, 35.0, aspect);
        Self {
            mesh,
            camera,
            camera_moves: Vec::new(),
            time: 0.0,
            others: Vec::new(),
            light: None,
            style: None,
            own: OwnStyle::default(),
        }
    }

    /// The camera at `t` seconds: [`Scene::camera`] where it does not move, else its moves'
    /// (clamped to the first and last, linear between them: the target, distance, field of view
    /// and radius, the yaw the shorter way round).
    pub fn camera_at(&self, t: f32) -> OrbitCamera {
        let m = &self.camera_moves;
        let Some(last) = m.last() else {
            return self.camera;
        };
        if t <= m[0].0 {
            return m[0].1;
        }
        if t >= last.0 {
            return last.1;
        }
        let i = m.partition_point(|k| k.0 <= t) - 1;
        let ((t0, a), (t1, b)) = (m[i], m[i + 1]);
        let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        let lerp = |x: f32, y: f32| x + (y - x) * u;
        let turn = (b.yaw_deg - a.yaw_deg + 180.0).rem_euclid(360.0) - 180.0;
        OrbitCamera {
            target: a.target.lerp(b.target, u),
            distance: lerp(a.distance, b.distance),
            yaw_deg: a.yaw_deg + turn * u,
            pitch_deg: lerp(a.pitch_deg, b.pitch_deg),
            fov_y_deg: lerp(a.fov_y_deg, b.fov_y_deg),
            radius: a.radius.max(b.radius),
        }
    }

    /// Each object's name in frame order (the model first): its own, else `object N`.
    pub fn object_names(&self) -> Vec<String> {
        let owns = std::iter::once(&self.own).chain(self.others.iter().map(|o| &o.own));
        (owns.enumerate())
            .map(|(i, o)| match o.name.as_str() {
                "" => format!("object {}", i + 1),
                n => n.to_string(),
            })
            .collect()
    }

    /// `render --explain`'s list of the styles in use: one line per object with its own
    /// style, each key with where it was set (none where every object paints in the scene's).
    pub fn style_lines(&self) -> Vec<String> {
        let ids = std::iter::once(&self.own).chain(self.others.iter().map(|o| &o.own));
        ids.enumerate()
            .filter(|(_, o)| !o.keys.is_empty())
            .map(|(i, o)| {
                format!(
                    "object {} {}: {}",
                    i + 1,
                    o.label,
                    o.keys.describe().join("; ")
                )
            })
            .collect()
    }
}
