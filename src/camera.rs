//! An orbit camera fitted to a bounding box.

use glam::{Mat4, Vec3, Vec4};

use crate::layout::DepthRange;
use crate::mesh::Bounds;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub distance: f32,
    pub yaw_deg: f32,
    pub pitch_deg: f32,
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
        let rotation = Mat4::look_at_rh(cam.eye() - cam.target, Vec3::ZERO, cam.up());
        let mut distance = radius * 1e-3;
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 {
                    bounds.min.x
                } else {
                    bounds.max.x
                },
                if i & 2 == 0 {
                    bounds.min.y
                } else {
                    bounds.max.y
                },
                if i & 4 == 0 {
                    bounds.min.z
                } else {
                    bounds.max.z
                },
            );
            let c = rotation.transform_vector3(corner - cam.target);
            distance = distance.max(c.z + c.x.abs() / tx).max(c.z + c.y.abs() / ty);
        }
        cam.distance = distance.max(radius * 1.02);
        cam
    }

    fn up(&self) -> Vec3 {
        if self.pitch_deg.abs() > 89.0 {
            Vec3::Z
        } else {
            Vec3::Y
        }
    }

    pub fn eye(&self) -> Vec3 {
        let (yaw, pitch) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        let dir = Vec3::new(
            pitch.cos() * yaw.sin(),
            pitch.sin(),
            pitch.cos() * yaw.cos(),
        );
        self.target + dir * self.distance
    }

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

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let d = self.depth_range();
        Mat4::perspective_rh(self.fov_y_deg.to_radians(), aspect, d.near, d.far)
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
