//! What one frame draws: a camera, a list of objects (mesh handle, transform, colour) and the
//! render settings ([`Frame`]), into a colour target ([`Target`]).

use glam::{Mat4, Vec3};

use super::mesh::MeshHandle;
use crate::frame::types::ObjectUniforms;
use crate::scene::camera::Camera;
use crate::settings::{RenderSettings, StrokeStyle};

/// One object of a frame.
#[derive(Clone, Debug)]
pub struct Object<'a> {
    /// The mesh, uploaded once.
    pub mesh: &'a MeshHandle,
    /// Object to world.
    pub transform: Mat4,
    /// The object's diffuse colour `kd` for its Gooch tones; `None`: the settings'
    /// `gooch.object_color`.
    pub color: Option<Vec3>,
    /// Seconds into an animated mesh's first animation: the pose drawn (ignored for a static
    /// mesh). A mesh drawn twice in one frame is drawn in one pose, the last object's.
    pub time: f32,
    /// The object's own stroke style; `None`: the settings' `style`. A frame of several
    /// objects reads each one's from its styles buffer (with object ids); a lone object's
    /// is the frame's own uniform.
    pub style: Option<StrokeStyle>,
    /// Its name, as Cryptomatte's `CryptoObject` layer and manifest give it; `None`:
    /// `object N` (its place in the frame, from 1).
    pub name: Option<String>,
}

impl<'a> Object<'a> {
    /// Whether no back face of the object can be the nearest surface in `camera`'s view, so
    /// the G-buffer may skip them with the same picture: its mesh is closed and wound outwards
    /// ([`MeshHandle::is_closed`]), static (a pose can leave the mesh's bounds and fold it), not
    /// mirrored by the transform or the camera (the standard projections reverse handedness,
    /// so their object-to-clip matrix has a negative determinant), and its bounds lie wholly
    /// past the near plane (the eye is then outside it, and no near cut opens it).
    pub fn back_faces_hidden(&self, camera: &Camera) -> bool {
        self.back_faces_hidden_through(camera.projection * camera.view)
    }

    /// As [`Object::back_faces_hidden`], for a view whose clip space is `clip_from_world` of the
    /// world (the camera's projection times its view, or the shadow pass's light).
    pub fn back_faces_hidden_through(&self, clip_from_world: Mat4) -> bool {
        if !self.mesh.is_closed() || self.mesh.is_deforming() {
            return false;
        }
        let clip_from_object = clip_from_world * self.transform;
        // (NaN, from a broken matrix, is not negative.)
        if clip_from_object.determinant().partial_cmp(&0.0) != Some(std::cmp::Ordering::Less) {
            return false;
        }
        let b = self.mesh.bounds();
        (0..8).all(|k| {
            let pick = |bit: u32, lo: f32, hi: f32| if k & bit == 0 { lo } else { hi };
            let corner = Vec3::new(
                pick(1, b.min.x, b.max.x),
                pick(2, b.min.y, b.max.y),
                pick(4, b.min.z, b.max.z),
            );
            let clip = clip_from_object * corner.extend(1.0);
            clip.w > 0.0 && clip.z > 0.0
        })
    }

    /// `mesh` where it is, in the settings' colour.
    pub fn new(mesh: &'a MeshHandle) -> Self {
        Self {
            mesh,
            transform: Mat4::IDENTITY,
            color: None,
            time: 0.0,
            style: None,
            name: None,
        }
    }

    /// The same object under `name` (Cryptomatte's object name).
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The same object painted with its own stroke style.
    pub fn with_style(mut self, style: StrokeStyle) -> Self {
        self.style = Some(style);
        self
    }

    /// The same object posed at `seconds` into its mesh's animation.
    pub fn at_time(mut self, seconds: f32) -> Self {
        self.time = seconds;
        self
    }

    /// The same object moved by `transform` (object to world).
    pub fn with_transform(mut self, transform: Mat4) -> Self {
        self.transform = transform;
        self
    }

    /// The same object in diffuse colour `kd` (linear 0..1 per channel).
    pub fn with_color(mut self, kd: Vec3) -> Self {
        self.color = Some(kd);
        self
    }

    /// The G-buffer's uniform for this object under `settings`; `material` says whether its
    /// draw multiplies in the mesh's own colours (vertex colours or a texture), which then
    /// stand for the object colour: `kd` is white unless the object sets its own. `id` is its
    /// object id (slot + 1).
    pub(crate) fn uniforms(
        &self,
        settings: &RenderSettings,
        material: bool,
        id: u32,
    ) -> ObjectUniforms {
        let g = &settings.gooch;
        let kd = match (self.color, material) {
            (Some(kd), _) => kd,
            (None, true) => Vec3::ONE,
            (None, false) => g.object_color,
        };
        // A singular transform (a zero scale) has no inverse: its normals keep the plain matrix.
        let m = glam::Mat3::from_mat4(self.transform);
        let n = if m.determinant().abs() > f32::MIN_POSITIVE {
            m.inverse().transpose()
        } else {
            m
        };
        let normal = Mat4::from_mat3(n);
        ObjectUniforms {
            model: self.transform.to_cols_array_2d(),
            normal: normal.to_cols_array_2d(),
            kd: kd.to_array(),
            id,
            gooch: [g.k_blue, g.k_yellow, g.alpha, g.beta],
        }
    }
}

/// The objects of `scene` drawn from its uploaded meshes: the model at the origin, then each
/// other object at its transform and in its colour, all at the scene's time.
pub fn scene_objects<'a>(
    scene: &crate::scene::Scene,
    model: &'a MeshHandle,
    others: &'a [MeshHandle],
) -> Vec<Object<'a>> {
    let name = |own: &crate::scene::OwnStyle| (!own.name.is_empty()).then(|| own.name.clone());
    let mut objects = vec![Object {
        style: scene.style.clone(),
        name: name(&scene.own),
        ..Object::new(model).at_time(scene.time)
    }];
    for (o, handle) in scene.others.iter().zip(others) {
        objects.push(Object {
            color: o.color,
            style: o.style.clone(),
            name: name(&o.own),
            ..Object::new(handle)
                .with_transform(o.transform)
                .at_time(scene.time)
        });
    }
    objects
}

/// Everything one frame draws.
#[derive(Clone, Debug)]
pub struct Frame<'a> {
    /// The camera.
    pub camera: Camera,
    /// What is drawn, in order.
    pub objects: &'a [Object<'a>],
    /// Every parameter of the frame; its `width` and `height` are the target's when the frame
    /// is encoded into a caller's [`Target`].
    pub settings: &'a RenderSettings,
}

impl Frame<'_> {
    /// The style of the frame's own uniform: a lone object's own, else the settings'
    /// ([`RenderSettings::frame_style`]).
    pub fn own_style(&self) -> &StrokeStyle {
        self.settings.frame_style(&self.own_styles())
    }

    /// Each object's own style (`None`: the settings').
    pub fn own_styles(&self) -> Vec<Option<&StrokeStyle>> {
        self.objects.iter().map(|o| o.style.as_ref()).collect()
    }
}

/// A caller's colour target: a view of a texture with `RENDER_ATTACHMENT` usage, in one of
/// [`super::core::formats::TARGET_FORMATS`], and its size. Paint clears it to the background.
#[derive(Clone, Copy, Debug)]
pub struct Target<'a> {
    /// The view painted into.
    pub view: &'a wgpu::TextureView,
    /// The view's format.
    pub format: wgpu::TextureFormat,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl<'a> Target<'a> {
    /// `view` of `texture`, in the texture's own format.
    pub fn new(texture: &wgpu::Texture, view: &'a wgpu::TextureView) -> Self {
        Self {
            view,
            format: texture.format(),
            width: texture.width(),
            height: texture.height(),
        }
    }
}

impl<'a> Frame<'a> {
    /// One object seen by an orbit camera, for a frame of the settings' size.
    pub fn orbit(
        objects: &'a [Object<'a>],
        camera: &crate::scene::camera::OrbitCamera,
        settings: &'a RenderSettings,
    ) -> Self {
        Self {
            camera: camera.camera(settings.width as f32 / settings.height.max(1) as f32),
            objects,
            settings,
        }
    }
}
