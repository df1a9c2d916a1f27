//! The camera a frame is seen through ([`Camera`]: view and projection matrices), and an orbit
//! camera fitted to a bounding box that produces one.

use glam::{Mat4, Vec3, Vec4};

use crate::pod::DepthRange;
use crate::scene::mesh::Bounds;
use crate::scene::mesh::gltf::{FileCamera, FileProjection};

/// What is wrong with a [`Camera`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CameraError {
    #[error(
        "the projection is not a perspective projection with depth 0 at the near plane and 1 at \
         a finite far plane (near {near}, far {far}); build it with glam's Mat4::perspective_rh"
    )]
    /// Not a usable perspective projection.
    Projection {
        /// Near plane read from the matrix.
        near: f32,
        /// Far plane read from the matrix.
        far: f32,
    },
    /// A matrix with NaN or infinity.
    #[error("the view or projection matrix has a non-finite element")]
    NonFinite,
}

/// A frame's camera: world to view, view to clip (wgpu's clip space, depth 0..1), and the view
/// depth at which strokes have their nominal size (the depth scale is 1 there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World to view.
    pub view: Mat4,
    /// View to clip.
    pub projection: Mat4,
    /// Linear view depth at which the depth scale is 1.
    pub reference_depth: f32,
}

impl Camera {
    /// The clip planes, read back from the projection matrix, and the reference depth.
    ///
    /// The projection must be a right-handed perspective one with a finite far plane, as
    /// [`Mat4::perspective_rh`] builds: Generate linearises depth with these planes.
    pub fn depth_range(&self) -> Result<DepthRange, CameraError> {
        if !(self.view.is_finite() && self.projection.is_finite()) {
            return Err(CameraError::NonFinite);
        }
        // perspective_rh: z_axis.z = f / (n - f), w_axis.z = n f / (n - f), z_axis.w = -1.
        let (a, b) = (self.projection.z_axis.z, self.projection.w_axis.z);
        let near = b / a;
        let far = b / (a + 1.0);
        let perspective = self.projection.z_axis.w == -1.0 && self.projection.w_axis.w == 0.0;
        if !(perspective && near.is_finite() && far.is_finite() && near > 0.0 && far > near) {
            return Err(CameraError::Projection { near, far });
        }
        Ok(DepthRange {
            near,
            far,
            reference: if self.reference_depth.is_finite() && self.reference_depth > 0.0 {
                self.reference_depth
            } else {
                near
            },
        })
    }

    /// World to clip.
    pub fn view_projection(&self) -> Mat4 {
        self.projection * self.view
    }
}

/// A camera that orbits a target: yaw and pitch in degrees, a distance and a vertical field of
/// view; [`OrbitCamera::camera`] gives its matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point orbited and looked at.
    pub target: Vec3,
    /// Distance from the target.
    pub distance: f32,
    /// Degrees around the vertical axis.
    pub yaw_deg: f32,
    /// Degrees above the horizon.
    pub pitch_deg: f32,
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    /// Radius of the bounding sphere being looked at; sets the clip planes.
    pub radius: f32,
}

impl OrbitCamera {
    /// Looks at the box's centre from the nearest distance at which all eight corners of the
    /// box project inside 90 % of a frame of the given aspect (width / height).
    pub fn fit(bounds: &Bounds, yaw_deg: f32, pitch_deg: f32, fov_y_deg: f32, aspect: f32) -> Self {
        let radius = (0.5 * (bounds.max - bounds.min).length()).max(f32::MIN_POSITIVE);
        let mut cam = Self {
            target: bounds.center(),
            distance: 1.0,
            yaw_deg,
            pitch_deg,
            fov_y_deg,
            radius,
        };
        let ty = (0.5 * fov_y_deg).to_radians().tan() * 0.9;
        let tx = ty * aspect;
        // Camera-space corners (rotation only, camera at the target); the corner at depth z
        // lies inside the frame from distance d when |x| <= tx (d - z) and |y| <= ty (d - z).
        // From the direction itself, not eye - target: far from the origin (a model in large
        // units) the difference of two large coordinates loses the unit vector.
        let rotation = Mat4::look_at_rh(cam.direction(), Vec3::ZERO, cam.up());
        let mut distance = radius * 1e-3;
        for corner in bounds.corners() {
            let c = rotation.transform_vector3(corner - cam.target);
            distance = distance.max(c.z + c.x.abs() / tx).max(c.z + c.y.abs() / ty);
        }
        cam.distance = distance.max(radius * 1.02);
        cam
    }

    /// The orbit camera closest to a model file's camera: the same eye, direction and vertical
    /// field of view, orbiting the point of its line of sight nearest the centre of `bounds`
    /// (a file camera's roll is dropped: the orbit keeps +y up). An orthographic camera becomes
    /// a 1° perspective from far enough to see its `ymag`: orthographic to within 0.02 % in
    /// scale across a model that fits its view, since the depth scale needs a perspective.
    pub fn from_file(camera: &FileCamera, bounds: &Bounds) -> Self {
        let to_world = camera.view.inverse();
        let mut eye = to_world.transform_point3(Vec3::ZERO);
        let forward = to_world.transform_vector3(-Vec3::Z).normalize_or(-Vec3::Z);
        let centre = bounds.center();
        let size = (0.5 * (bounds.max - bounds.min).length()).max(f32::MIN_POSITIVE);
        let fov_y_deg = match camera.projection {
            FileProjection::Perspective { yfov, .. } => yfov.to_degrees().clamp(0.01, 179.0),
            FileProjection::Orthographic { ymag, .. } => {
                const ORTHO_FOV: f32 = 1.0;
                // Back off along the line of sight until ymag fills the view at the model.
                let along = (centre - eye).dot(forward);
                let d = ymag.abs().max(1e-6) / (0.5 * ORTHO_FOV).to_radians().tan();
                eye += forward * (along - d);
                ORTHO_FOV
            }
        };
        let distance = (centre - eye).dot(forward).max(size * 1e-3);
        let target = eye + forward * distance;
        let dir = -forward;
        Self {
            target,
            distance,
            yaw_deg: dir.x.atan2(dir.z).to_degrees(),
            pitch_deg: dir.y.clamp(-1.0, 1.0).asin().to_degrees(),
            fov_y_deg,
            radius: size + (target - centre).length(),
        }
    }

    fn up(&self) -> Vec3 {
        if self.pitch_deg.abs() > 89.0 {
            Vec3::Z
        } else {
            Vec3::Y
        }
    }

    /// The unit vector from the target towards the camera.
    pub fn direction(&self) -> Vec3 {
        let (yaw, pitch) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        Vec3::new(
            pitch.cos() * yaw.sin(),
            pitch.sin(),
            pitch.cos() * yaw.cos(),
        )
    }

    /// The camera position.
    pub fn eye(&self) -> Vec3 {
        self.target + self.direction() * self.distance
    }

    /// World to view.
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, self.up())
    }

    /// Near and far planes bracket the bounding sphere; the reference depth is the target's.
    pub fn depth_range(&self) -> DepthRange {
        let near = (self.distance - self.radius * 1.01).max(self.distance * 1e-3);
        let far = self.distance + self.radius * 1.01;
        DepthRange {
            near,
            far,
            reference: self.distance,
        }
    }

    /// View to clip for a frame of `aspect` (width / height).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let d = self.depth_range();
        Mat4::perspective_rh(self.fov_y_deg.to_radians(), aspect, d.near, d.far)
    }

    /// The view and projection for a frame of `aspect` (width / height), with the target's
    /// depth as the reference depth.
    pub fn camera(&self, aspect: f32) -> Camera {
        Camera {
            view: self.view(),
            projection: self.projection(aspect),
            reference_depth: self.distance,
        }
    }
}

/// The world point under pixel position `(x, y)` (pixels, y down) of a `viewport` (width,
/// height) at depth-buffer value `d`, through the inverse of the view-projection matrix.
pub fn unproject(inv_view_proj: &Mat4, viewport: (f32, f32), x: f32, y: f32, d: f32) -> Vec3 {
    let ndc = Vec4::new(
        2.0 * x / viewport.0 - 1.0,
        1.0 - 2.0 * y / viewport.1,
        d,
        1.0,
    );
    let w = *inv_view_proj * ndc;
    w.truncate() / w.w
}

/// Where world point `p` lands: pixel position (y down) and depth-buffer value, if it is in
/// front of the camera.
pub fn project(view_proj: &Mat4, viewport: (f32, f32), p: Vec3) -> Option<([f32; 2], f32)> {
    let c = *view_proj * p.extend(1.0);
    if c.w <= 0.0 {
        return None;
    }
    let ndc = c.truncate() / c.w;
    Some((
        [
            (ndc.x + 1.0) * 0.5 * viewport.0,
            (1.0 - ndc.y) * 0.5 * viewport.1,
        ],
        ndc.z,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_range_is_read_back_from_the_projection() {
        let orbit = OrbitCamera {
            target: Vec3::ZERO,
            distance: 5.0,
            yaw_deg: 10.0,
            pitch_deg: 20.0,
            fov_y_deg: 35.0,
            radius: 1.5,
        };
        let d = orbit.camera(1.5).depth_range().unwrap();
        let want = orbit.depth_range();
        assert!(
            (d.near - want.near).abs() < 1e-4 * want.near,
            "{d:?} vs {want:?}"
        );
        assert!(
            (d.far - want.far).abs() < 1e-4 * want.far,
            "{d:?} vs {want:?}"
        );
        assert_eq!(d.reference, 5.0);
        let bad = |projection| Camera {
            view: Mat4::IDENTITY,
            projection,
            reference_depth: 1.0,
        };
        let ortho = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        assert!(matches!(
            bad(ortho).depth_range(),
            Err(CameraError::Projection { .. })
        ));
        let infinite = Mat4::perspective_infinite_rh(0.6, 1.0, 0.1);
        assert!(matches!(
            bad(infinite).depth_range(),
            Err(CameraError::Projection { .. })
        ));
        let nan = Mat4::from_cols_array(&[f32::NAN; 16]);
        assert_eq!(bad(nan).depth_range(), Err(CameraError::NonFinite));
    }

    #[test]
    fn unproject_inverts_the_projection() {
        let vp = Mat4::perspective_rh(0.6, 1.5, 0.5, 10.0)
            * Mat4::look_at_rh(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO, Vec3::Y);
        let p = Vec3::new(0.3, -0.2, 0.1);
        let (w, h) = (300.0, 200.0);
        let ([x, y], d) = project(&vp, (w, h), p).unwrap();
        let q = unproject(&vp.inverse(), (w, h), x, y, d);
        assert!((p - q).length() < 1e-4, "{p} vs {q}");
    }
}
