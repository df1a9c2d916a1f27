//! What a USD stage says of how its meshes look and how it is seen: the bound
//! `UsdPreviewSurface`'s diffuse colour or texture (a package's read from inside it), the
//! cameras and the lights.

use glam::{DVec3, Vec3};
use openusd::{schemas, sdf};

use super::Reader;
use super::values::{floats, token};
use crate::pod::NO_TEXTURE;
use crate::scene::mesh::gltf::{FileCamera, FileLight, FileLightKind, FileProjection};
use crate::scene::mesh::material::{AlbedoTexture, Wrap};

impl Reader<'_> {
    /// The bound material's `UsdPreviewSurface` diffuse colour or texture, and the material's
    /// name (none without a binding).
    pub(super) fn surface(&self, prim: &sdf::Path) -> (Option<Surface>, Option<String>) {
        use schemas::shade::{MaterialBindingAPI, read_preview_surface};
        let mut at = Some(prim.clone());
        let mut bound = None;
        while let Some(p) = at.filter(|p| *p != sdf::Path::abs_root()) {
            if let Ok(Some(api)) = MaterialBindingAPI::get(self.stage, p.clone()) {
                bound = api.compute_bound_material("").ok().flatten();
                break;
            }
            at = p.parent();
        }
        let Some(material) = bound else {
            return (None, None);
        };
        let name = material.name().map(str::to_string);
        let surface = match read_preview_surface(self.stage, &material) {
            Ok(Some(ps)) => match ps.diffuse_color {
                schemas::shade::Channel::Value(c) => Some(Surface::Color(Vec3::new(c.x, c.y, c.z))),
                schemas::shade::Channel::Texture(file) => Some(Surface::Texture(file)),
                schemas::shade::Channel::Unset => Some(Surface::Color(Vec3::splat(0.18))),
            },
            _ => {
                self.warn(format!(
                    "{material}: not a UsdPreviewSurface material; {prim} keeps its displayColor"
                ));
                None
            }
        };
        (surface, name)
    }

    /// The index of texture `file` (relative to the scene's folder) in `out`, read at first
    /// use; [`NO_TEXTURE`] with a warning where it cannot be read.
    pub(super) fn texture(
        &self,
        file: &str,
        seen: &mut Vec<(String, u32)>,
        out: &mut Vec<AlbedoTexture>,
    ) -> u32 {
        if let Some((_, i)) = seen.iter().find(|(f, _)| f == file) {
            return *i;
        }
        let path = match self.dir {
            Some(d) => d.join(file),
            None => file.into(),
        };
        let read = match self.usdz_entry(file) {
            Some(bytes) => {
                bytes.and_then(|b| image::load_from_memory(&b).map_err(|e| e.to_string()))
            }
            None => image::open(&path).map_err(|e| e.to_string()),
        };
        let index = match read {
            Ok(img) => {
                out.push(AlbedoTexture {
                    image: img.to_rgba8(),
                    wrap: [Wrap::Repeat; 2],
                    nearest: false,
                });
                out.len() as u32 - 1
            }
            Err(e) => {
                let at = match self.archive {
                    Some(a) => format!("{file} in {}", a.display()),
                    None => path.display().to_string(),
                };
                self.warn(format!("texture {at}: {e}; drawn untextured"));
                NO_TEXTURE
            }
        };
        seen.push((file.to_string(), index));
        index
    }

    /// The bytes of `file` inside the `.usdz` the scene is (`None` for another file): a
    /// package's textures are its entries, named from its root.
    fn usdz_entry(&self, file: &str) -> Option<Result<Vec<u8>, String>> {
        use std::io::Read;
        let archive = self.archive?;
        let name = file.trim_start_matches("./");
        Some((|| {
            let f = std::fs::File::open(archive).map_err(|e| e.to_string())?;
            let mut zip = zip::ZipArchive::new(f).map_err(|e| e.to_string())?;
            let mut entry = zip
                .by_name(name)
                .map_err(|_| "the package has no such entry".to_string())?;
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
            Ok(bytes)
        })())
    }

    /// Camera `path` at the start, with UsdGeom's fallbacks for what it leaves unauthored.
    pub(super) fn camera(&self, path: &sdf::Path) -> Result<FileCamera, String> {
        let prim = self.stage.prim(path.clone());
        let get = |n: &str| {
            let v = prim
                .attribute(n)
                .get_at::<sdf::Value>(self.time())
                .ok()
                .flatten();
            v.and_then(|v| floats(&v))
        };
        let one =
            |n: &str, fallback: f64| get(n).and_then(|v| v.first().copied()).unwrap_or(fallback);
        let focal = one("focalLength", 50.0);
        let (h, v) = (
            one("horizontalAperture", 20.955),
            one("verticalAperture", 15.2908),
        );
        let clip = get("clippingRange")
            .filter(|c| c.len() == 2)
            .unwrap_or(vec![1.0, 1e6]);
        if one("horizontalApertureOffset", 0.0) != 0.0 || one("verticalApertureOffset", 0.0) != 0.0
        {
            self.warn(format!(
                "{path}: its aperture offsets are not applied (painterly's cameras look through \
                 the centre of the frame)"
            ));
        }
        let times = self.xform_times(path);
        let mut moves = Vec::new();
        if times.len() > 1 {
            for &t in &times {
                let world = self.to_world * self.file_world(path, t)?;
                moves.push((self.seconds(t), world.inverse().as_mat4()));
            }
        }
        let unit = self.to_world.x_axis.truncate().length();
        let world = self.to_world * self.file_world(path, self.start)?;
        let ortho = matches!(
            prim.attribute("projection").get_at::<sdf::Value>(self.time()),
            Ok(Some(p)) if token(&p).as_deref() == Some("orthographic")
        );
        let (near, far) = ((clip[0] * unit) as f32, (clip[1] * unit) as f32);
        Ok(FileCamera {
            name: path.as_str().to_string(),
            view: world.inverse().as_mat4(),
            moves,
            projection: if ortho {
                // Orthographic apertures are in tenths of a scene unit.
                FileProjection::Orthographic {
                    xmag: (0.05 * h * unit) as f32,
                    ymag: (0.05 * v * unit) as f32,
                    znear: near,
                    zfar: far,
                }
            } else {
                FileProjection::Perspective {
                    yfov: (2.0 * (0.5 * v / focal).atan()) as f32,
                    aspect: Some((h / v) as f32),
                    znear: near,
                    zfar: Some(far),
                }
            },
        })
    }

    /// Light `path` at the start: a distant light shines along its -z, a sphere light from
    /// its centre, rect and disk lights from their centre along their -z.
    pub(super) fn light(&self, path: &sdf::Path, kind: &str) -> Result<FileLight, String> {
        let world = self.to_world * self.file_world(path, self.start)?;
        Ok(FileLight {
            name: path.as_str().to_string(),
            kind: match kind {
                "DistantLight" => FileLightKind::Directional,
                "SphereLight" => FileLightKind::Point,
                _ => FileLightKind::Spot,
            },
            position: world.transform_point3(DVec3::ZERO).as_vec3(),
            direction: (world.transform_vector3(-DVec3::Z).as_vec3())
                .try_normalize()
                .unwrap_or(-Vec3::Z),
        })
    }
}

/// A material's surface, as painterly paints it.
pub(super) enum Surface {
    /// A diffuse colour (linear).
    Color(Vec3),
    /// A diffuse texture's file.
    Texture(String),
}
