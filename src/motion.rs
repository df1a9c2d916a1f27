//! A frame's visible surface and the motion between two frames: per pixel, where the surface
//! point under it was (or will be) in another frame, from the two frames' cameras and depth
//! buffers and, where the frame has a pose, the surface's own motion.
//!
//! For a rigid scene and a moving camera (a turntable) the motion is exact: the two cameras'
//! projections of the depth buffer, no optical flow. With a pose ([`FrameData::with_pose`]:
//! an animated mesh posed on the CPU, or a frame's placed objects in world space,
//! [`FrameData::of_objects`]) a pixel's point is found on the posed meshes (triangle and
//! barycentric weights, by a CPU rasterisation) and carried to the other frame's pose of the
//! same triangle: transforms, skins, morphs and meshes moved in place move it. The motion
//! layer of `--aov` and Python's `render_objects` ([`FrameData::motion`]) and the coherence
//! metrics ([`crate::measure::coherence`]) both read it.
use glam::{Mat4, Vec3};

use crate::frame::layout::DepthRange;
use crate::scene::camera::{project, unproject};

use crate::frame::types::Stroke;

/// What one frame contributes: its picture, depth, coverage, strokes and camera.
#[derive(Clone)]
pub struct FrameData {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// RGBA8 picture.
    pub image: image::RgbaImage,
    /// Depth-buffer values in [0, 1].
    pub depth: Vec<f32>,
    /// Object coverage per pixel.
    pub object: Vec<bool>,
    /// The strokes drawn, in draw order.
    pub strokes: Vec<Stroke>,
    pub(crate) view_proj: Mat4,
    pub(crate) inv_view_proj: Mat4,
    pub(crate) depth_range: DepthRange,
    /// For an animated mesh: its posed vertices and what is under each pixel.
    pub(crate) pose: Option<Pose>,
}

/// An animated frame's surface: the posed vertices (world space) and, per pixel, the triangle
/// and barycentric weights of the nearest surface, from a CPU rasterisation of the pose. Two
/// frames of the same mesh carry a point from one pose to the other by its triangle and
/// weights: the true motion of the surface, not only the camera's.
#[derive(Clone)]
pub(crate) struct Pose {
    positions: Vec<Vec3>,
    triangles: Vec<u32>,
    /// Per pixel: the triangle under its centre (`u32::MAX`: none).
    under: Vec<u32>,
    /// Its objects in order: [first triangle, triangles, first vertex, vertices]. A point is
    /// carried to the same object of another frame where that object has as many vertices
    /// and triangles; an object whose mesh changed (or is missing) has no motion.
    parts: Vec<[u32; 4]>,
}

/// Screen positions (pixels, y down), 1 / w and depth z / w of a triangle's corners, if all
/// three are in front of the camera.
fn screen_triangle(
    clip: [glam::Vec4; 3],
    (w, h): (u32, u32),
) -> Option<([glam::Vec2; 3], [f32; 3], [f32; 3])> {
    if clip.iter().any(|c| c.w <= 1e-6) {
        return None;
    }
    let s = clip.map(|c| {
        glam::Vec2::new(
            (c.x / c.w + 1.0) * 0.5 * w as f32,
            (1.0 - c.y / c.w) * 0.5 * h as f32,
        )
    });
    Some((s, clip.map(|c| 1.0 / c.w), clip.map(|c| c.z / c.w)))
}

/// Screen-space barycentric weights of `p` in the triangle `s` (negative outside).
fn screen_weights(s: &[glam::Vec2; 3], p: glam::Vec2) -> Option<[f32; 3]> {
    let area = (s[1] - s[0]).perp_dot(s[2] - s[0]);
    if area.abs() < 1e-12 {
        return None;
    }
    let b1 = (p - s[0]).perp_dot(s[2] - s[0]) / area;
    let b2 = (s[1] - s[0]).perp_dot(p - s[0]) / area;
    Some([1.0 - b1 - b2, b1, b2])
}

/// The triangle nearest the camera under each pixel centre (`u32::MAX`: none).
fn rasterise(
    positions: &[Vec3],
    triangles: &[u32],
    view_proj: &Mat4,
    (w, h): (u32, u32),
) -> Vec<u32> {
    let mut under = vec![u32::MAX; (w * h) as usize];
    let mut depth = vec![f32::INFINITY; (w * h) as usize];
    let clip: Vec<glam::Vec4> = positions
        .iter()
        .map(|p| *view_proj * p.extend(1.0))
        .collect();
    for (t, tri) in triangles.chunks_exact(3).enumerate() {
        let Some((s, _, z)) = screen_triangle([0, 1, 2].map(|k| clip[tri[k] as usize]), (w, h))
        else {
            continue;
        };
        let lo = s[0].min(s[1]).min(s[2]).max(glam::Vec2::ZERO);
        let hi = s[0]
            .max(s[1])
            .max(s[2])
            .min(glam::Vec2::new(w as f32 - 1.0, h as f32 - 1.0));
        if hi.x < lo.x || hi.y < lo.y {
            continue;
        }
        for y in lo.y.floor() as u32..=hi.y.ceil() as u32 {
            for x in lo.x.floor() as u32..=hi.x.ceil() as u32 {
                let p = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let Some(b) = screen_weights(&s, p).filter(|b| b.iter().all(|&b| b >= 0.0)) else {
                    continue;
                };
                let d = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
                let i = (y * w + x) as usize;
                if x < w && y < h && d < depth[i] {
                    depth[i] = d;
                    under[i] = t as u32;
                }
            }
        }
    }
    under
}

/// Relative depth difference under which a reprojected point counts as the visible surface.
pub const DEPTH_TOLERANCE: f32 = 0.01;

impl FrameData {
    /// A frame's data for the coherence metrics.
    #[allow(clippy::too_many_arguments)] // reason: one call site; each is a distinct readback
    pub fn new(
        width: u32,
        height: u32,
        image: image::RgbaImage,
        depth: Vec<f32>,
        object: Vec<bool>,
        strokes: Vec<Stroke>,
        view_proj: Mat4,
        depth_range: DepthRange,
    ) -> Self {
        Self {
            width,
            height,
            image,
            depth,
            object,
            strokes,
            view_proj,
            inv_view_proj: view_proj.inverse(),
            depth_range,
            pose: None,
        }
    }

    /// The same frame of an animated mesh posed at `positions` (world space, one per vertex of
    /// `triangles`' mesh): its points are carried to another frame of the same mesh by the
    /// surface, not by depth alone.
    pub fn with_pose(self, positions: Vec<Vec3>, triangles: Vec<u32>) -> Self {
        let part = [0, triangles.len() as u32 / 3, 0, positions.len() as u32];
        self.with_posed_parts(positions, triangles, vec![part])
    }

    /// [`FrameData::with_pose`] of several objects, `parts` each one's [first triangle,
    /// triangles, first vertex, vertices] in `triangles` and `positions`, in order.
    fn with_posed_parts(
        mut self,
        positions: Vec<Vec3>,
        triangles: Vec<u32>,
        parts: Vec<[u32; 4]>,
    ) -> Self {
        let under = rasterise(
            &positions,
            &triangles,
            &self.view_proj,
            (self.width, self.height),
        );
        self.pose = Some(Pose {
            positions,
            triangles,
            under,
            parts,
        });
        self
    }

    /// Where the surface point under pixel position `(x, y)` of this frame is at the time of
    /// `other`: the same point of the posed mesh in `other`'s pose when both frames have one,
    /// else the unprojected point (a rigid scene).
    pub(crate) fn carried(&self, x: f32, y: f32, other: &FrameData) -> Option<Vec3> {
        if let (Some(a), Some(b_pose)) = (&self.pose, &other.pose) {
            if !self.inside([x, y]) {
                return None;
            }
            let t = a.under[self.index(x as u32, y as u32)];
            if t == u32::MAX {
                return None;
            }
            // The object of triangle t, and the same object in `other`.
            let o = a.parts.partition_point(|p| p[0] <= t).checked_sub(1)?;
            let (pa, pb) = (a.parts[o], *b_pose.parts.get(o)?);
            if (pa[1], pa[3]) != (pb[1], pb[3]) {
                return None;
            }
            let tri = &a.triangles[3 * t as usize..3 * t as usize + 3];
            let there = |v: u32| (v - pa[2] + pb[2]) as usize;
            // Perspective-correct weights of the exact position (x, y) in this frame's pose.
            let clip = [0, 1, 2].map(|k| self.view_proj * a.positions[tri[k] as usize].extend(1.0));
            let (s, inv_w, _) = screen_triangle(clip, (self.width, self.height))?;
            let b = screen_weights(&s, glam::Vec2::new(x, y))?;
            let q = [b[0] * inv_w[0], b[1] * inv_w[1], b[2] * inv_w[2]];
            let sum = q[0] + q[1] + q[2];
            let p = |k: usize| b_pose.positions[there(tri[k])] * (q[k] / sum);
            return Some(p(0) + p(1) + p(2));
        }
        self.surface_point(x, y)
    }

    /// A frame rendered with [`crate::render::Readback::ALL`] by the orbit camera `camera` and the
    /// settings `s`.
    pub fn of_frame(
        frame: crate::render::FrameOutput,
        camera: &crate::scene::camera::OrbitCamera,
        s: &crate::settings::RenderSettings,
    ) -> anyhow::Result<Self> {
        let g = anyhow::Context::context(frame.gbuffer, "G-buffer readback")?;
        let aspect = s.width as f32 / s.height as f32;
        let view_proj = camera.camera(aspect).view_projection();
        Ok(Self::new(
            g.width,
            g.height,
            frame.image,
            g.depth,
            g.color.iter().map(|c| c[3] > 0.5).collect(),
            frame.strokes.unwrap_or_default(),
            view_proj,
            camera.depth_range(),
        ))
    }

    /// The surface of a frame of placed `objects` seen by `camera` (the frame rendered with a
    /// G-buffer readback), for its motion against another such frame: its depth and
    /// coverage, and every object's mesh in world space as its pose, so that a point is
    /// carried by the camera, each object's transform and a mesh moved in place
    /// ([`crate::render::MeshHandle::update`]). Objects are matched by their place in the
    /// list: one whose mesh has other vertex or triangle counts in the other frame has no
    /// motion there (not valid), the others keep theirs. An animated or morphed mesh, whose pose is
    /// made on the GPU, is an error: [`crate::app::animate`] carries those by their CPU twins.
    pub fn of_objects(
        frame: &crate::render::FrameOutput,
        camera: &crate::scene::camera::Camera,
        objects: &[crate::render::Object<'_>],
    ) -> anyhow::Result<Self> {
        let g = anyhow::Context::context(frame.gbuffer.as_ref(), "G-buffer readback")?;
        let (mut positions, mut triangles, mut parts) = (Vec::new(), Vec::new(), Vec::new());
        for (i, o) in objects.iter().enumerate() {
            let Some(local) = o.mesh.positions() else {
                anyhow::bail!(
                    "object {} is animated or morphed: its motion is made by `painterly \
                     animate`, which poses it on the CPU too",
                    i + 1
                );
            };
            let base = positions.len() as u32;
            let tris = o.mesh.triangles();
            parts.push([
                triangles.len() as u32 / 3,
                tris.len() as u32 / 3,
                base,
                local.len() as u32,
            ]);
            triangles.extend(tris.iter().map(|k| k + base));
            positions.extend(local.into_iter().map(|p| o.transform.transform_point3(p)));
        }
        let data = Self::new(
            g.width,
            g.height,
            frame.image.clone(),
            g.depth.clone(),
            g.color.iter().map(|c| c[3] > 0.5).collect(),
            Vec::new(),
            camera.view_projection(),
            camera.depth_range()?,
        );
        Ok(data.with_posed_parts(positions, triangles, parts))
    }

    pub(crate) fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }

    pub(crate) fn viewport(&self) -> (f32, f32) {
        (self.width as f32, self.height as f32)
    }

    pub(crate) fn inside(&self, [x, y]: [f32; 2]) -> bool {
        x >= 0.0 && y >= 0.0 && x < self.width as f32 && y < self.height as f32
    }

    /// The world point under pixel position `(x, y)` (pixels, y down), if it is on the object.
    pub fn surface_point(&self, x: f32, y: f32) -> Option<Vec3> {
        if !self.inside([x, y]) || !self.object[self.index(x as u32, y as u32)] {
            return None;
        }
        let d = self.depth[self.index(x as u32, y as u32)];
        Some(unproject(&self.inv_view_proj, self.viewport(), x, y, d))
    }

    /// Where world point `p` lands in this frame (pixels), if it is the visible surface there.
    pub fn visible_at(&self, p: Vec3) -> Option<[f32; 2]> {
        let (at, d) = project(&self.view_proj, self.viewport(), p)?;
        if !self.inside(at) {
            return None;
        }
        let i = self.index(at[0] as u32, at[1] as u32);
        let (z, here) = (
            self.depth_range.linear(d),
            self.depth_range.linear(self.depth[i]),
        );
        (self.object[i] && (z - here).abs() <= DEPTH_TOLERANCE * here).then_some(at)
    }

    /// Motion vectors of this frame against `earlier` (its previous frame of the sequence):
    /// per pixel, row-major from the top, the pixel centre minus where the surface point under
    /// it was in `earlier`, in pixels (x right, y down), from the two cameras and, for an
    /// animated mesh, its two poses; and whether that point was the visible surface there (1)
    /// or hidden, off the frame or new (0). The background's motion is 0 and not valid. With
    /// no earlier frame (a sequence's first), every pixel's motion is 0 and not valid.
    pub fn motion(&self, earlier: Option<&FrameData>) -> (Vec<[f32; 2]>, Vec<f32>) {
        let Some(earlier) = earlier else {
            let n = (self.width * self.height) as usize;
            return (vec![[0.0f32; 2]; n], vec![0.0f32; n]);
        };
        let (mut motion, valid) = self.displacement_to(earlier);
        for m in &mut motion {
            *m = [-m[0], -m[1]];
        }
        (motion, valid)
    }

    /// Per pixel, row-major from the top: where the surface point under its centre is in
    /// `other` (earlier or later) minus the centre, in pixels (x right, y down), and whether
    /// it is the visible surface there (1) or hidden, off the frame or not in it (0, with a
    /// displacement of 0 where it cannot be carried). The background's is 0 and not valid.
    pub fn displacement_to(&self, other: &FrameData) -> (Vec<[f32; 2]>, Vec<f32>) {
        let n = (self.width * self.height) as usize;
        let (mut moved, mut valid) = (vec![[0.0f32; 2]; n], vec![0.0f32; n]);
        for y in 0..self.height {
            for x in 0..self.width {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                let Some(p) = self.carried(px, py, other) else {
                    continue;
                };
                let Some((at, _)) = project(&other.view_proj, other.viewport(), p) else {
                    continue;
                };
                let i = self.index(x, y);
                moved[i] = [at[0] - px, at[1] - py];
                valid[i] = other.visible_at(p).is_some() as u32 as f32;
            }
        }
        (moved, valid)
    }
}
