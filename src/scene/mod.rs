//! What is drawn: meshes (loaded, validated, prepared once on the CPU), the camera, and the brush.

pub mod brush;
pub mod camera;
pub mod mesh;

use camera::OrbitCamera;
use mesh::PreparedMesh;

/// A mesh ready for the GPU and the camera that looks at it.
pub struct Scene {
    /// The mesh, prepared on the CPU.
    pub mesh: PreparedMesh,
    /// The camera looking at it.
    pub camera: OrbitCamera,
    /// Seconds into an animated mesh's animation (its pose); ignored for a static mesh.
    pub time: f32,
}

impl Scene {
    /// A scene whose camera is fitted to the mesh's bounding box for a frame of `aspect`
    /// (width / height), seen from `yaw`/`pitch` degrees.
    pub fn fitted(mesh: PreparedMesh, yaw_deg: f32, pitch_deg: f32, aspect: f32) -> Self {
        let camera = OrbitCamera::fit(&mesh.bounds, yaw_deg, pitch_deg, 35.0, aspect);
        Self {
            mesh,
            camera,
            time: 0.0,
        }
    }
}
