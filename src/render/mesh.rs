//! Meshes on the GPU: uploaded once by [`crate::render::Renderer::upload_mesh`] into a handle the
//! caller keeps; a frame refers to handles and never uploads vertex data again.

use std::sync::{Arc, Mutex};

use glam::Vec3;

use crate::scene::mesh::seed_cache::{CacheOutcome, SeedCache};
use crate::scene::mesh::seeds::{SeedError, SeedSet, seeds};
use crate::scene::mesh::{Bounds, PreparedMesh};

/// A mesh's vertex and index buffers on the GPU. Cloning is cheap (a reference count); the
/// buffers are freed when the last clone is dropped.
#[derive(Clone, Debug)]
pub struct MeshHandle(Arc<GpuMesh>);

#[derive(Debug)]
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// Its bounds now (an update moves them).
    bounds: Mutex<Bounds>,
    /// The queue it was uploaded through, which [`MeshHandle::update`] writes with.
    queue: wgpu::Queue,
    /// Its positions were updated in place: its seeds' clusters no longer bound them.
    deformed: std::sync::atomic::AtomicBool,
    /// A closed surface wound outwards ([`crate::scene::mesh::closed`]): seen from outside,
    /// its back faces may be skipped.
    closed: bool,
    /// Object-space positions and triangles, kept for the surface seeds.
    positions: Vec<Vec3>,
    /// The positions of its last update in place, where it had one.
    moved: Mutex<Option<Vec<Vec3>>>,
    triangles: Vec<u32>,
    /// The seeds of the last (count, seed) asked for, made on first use.
    seeds: Mutex<Option<Arc<GpuSeeds>>>,
    /// Vertex colours and textures, where the mesh has them.
    material: Option<GpuMaterial>,
    /// Joints, weights, the rig and the posed vertex buffer, where the mesh is animated.
    skin: Option<GpuSkin>,
    /// The painted maps, where a style painted them.
    maps: Option<GpuMaps>,
    /// The flow texture, where a style's flow reads one: one UV a vertex (a vertex buffer),
    /// the image and its sampler.
    flow_texture: Option<(wgpu::Buffer, wgpu::TextureView, wgpu::Sampler)>,
    /// Its materials' names and triangle runs (the Cryptomatte pass draws each run apart).
    materials: crate::scene::mesh::MaterialRuns,
    /// Its morph targets, where it has them: moved at each frame's time.
    morph: Option<CpuMorph>,
}

/// A mesh's painted maps on the GPU, and as prepared (each seed set's maps are made from them).
#[derive(Debug)]
struct GpuMaps {
    /// Four floats a vertex: the G-buffer's vertex buffer on the screen anchor.
    vertices: wgpu::Buffer,
    /// The texture maps: one UV a vertex (a vertex buffer), the image (Rgba8Unorm) and its
    /// sampler (bilinear, addressed by the image's wrap modes).
    texture: Option<(wgpu::Buffer, wgpu::TextureView, wgpu::Sampler)>,
    cpu: crate::scene::mesh::painted::PreparedMaps,
}

/// A buffer made from (what, label, bytes, usage), or why not (past the device's limit).
type MakeBuffer<'a> =
    dyn Fn(&'static str, &str, &[u8], wgpu::BufferUsages) -> Result<wgpu::Buffer, UploadError> + 'a;

impl GpuMaps {
    /// The maps `m` uploaded, each buffer made by `buffer` (what, label, bytes, usage).
    fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        m: &crate::scene::mesh::painted::PreparedMaps,
        buffer: &MakeBuffer<'_>,
    ) -> Result<Self, UploadError> {
        let texture = match &m.texture {
            None => None,
            Some((image, uvs)) => Some(uv_texture(device, queue, image, uvs, "map", buffer)?),
        };
        Ok(Self {
            vertices: buffer(
                "painted map",
                "painterly.mesh.maps",
                bytemuck::cast_slice(&m.vertices),
                // Read by the G-buffer on the screen anchor (the surface's reads its seeds').
                wgpu::BufferUsages::VERTEX,
            )?,
            texture,
            cpu: m.clone(),
        })
    }
}

/// A morphed mesh's rest vertices and offsets, kept on the CPU: each frame at a new time
/// writes the blend into the vertex buffer ([`MeshHandle::morph_to`]).
#[derive(Debug)]
struct CpuMorph {
    data: crate::scene::mesh::morph::MorphData,
    rest: Vec<crate::frame::types::Vertex>,
    /// The weights last written (none yet).
    written: Mutex<Option<Vec<Vec<f32>>>>,
}

impl CpuMorph {
    /// `mesh`'s morphs, where it has them.
    fn of(mesh: &PreparedMesh) -> Option<Self> {
        let data = mesh.morph.clone()?;
        Some(Self {
            data,
            rest: mesh.vertices.clone(),
            written: Mutex::new(None),
        })
    }
}

/// An animated mesh on the GPU: what the skinning pass reads and the buffer it writes.
#[derive(Debug)]
struct GpuSkin {
    /// `SkinVertex` records.
    weights: wgpu::Buffer,
    /// The palette of the pose being drawn (64 bytes a joint).
    palette: wgpu::Buffer,
    /// `SkinParams`.
    params: wgpu::Buffer,
    /// The posed vertices: what the G-buffer draws and Generate reads.
    posed: wgpu::Buffer,
    rig: crate::scene::mesh::rig::Rig,
    vertex_count: u32,
}

/// The buffers of one skinned mesh that the skinning pass binds.
pub(crate) struct SkinBuffers<'a> {
    /// `SkinParams`.
    pub params: &'a wgpu::Buffer,
    /// Rest vertices (`Vertex` records).
    pub rest: &'a wgpu::Buffer,
    /// `SkinVertex` records.
    pub skin: &'a wgpu::Buffer,
    /// The joint palette (column-major 4x4 matrices).
    pub palette: &'a wgpu::Buffer,
    /// Where the posed vertices go (`Vertex` records).
    pub skinned: &'a wgpu::Buffer,
}

/// A mesh's material on the GPU: the second vertex buffer and the texture array.
#[derive(Debug)]
struct GpuMaterial {
    vertices: wgpu::Buffer,
    has_colors: bool,
    texture: Option<wgpu::Texture>,
    /// Every texture asks for nearest magnification.
    nearest: bool,
}

/// A mesh's surface seeds on the GPU (and on the CPU, for the CPU twin).
#[derive(Debug)]
pub struct GpuSeeds {
    /// The seeds, by rank band, cluster and rank ([`SeedSet`]).
    pub set: SeedSet,
    /// `Seed` records.
    pub buffer: wgpu::Buffer,
    /// The seed count and the seed they were made with.
    pub key: (u32, u32),
    /// Whether a frame has warned that a view needs more of them.
    pub warned: std::sync::atomic::AtomicBool,
    /// The painted maps at each seed ([`crate::scene::mesh::painted::seed_maps`]), where the
    /// mesh has maps, and their buffer (Generate's binding 18 on the surface anchor).
    pub maps: Option<(Vec<[f32; 4]>, wgpu::Buffer)>,
}

impl GpuSeeds {
    /// The painted maps at each seed, where the mesh has maps (what the CPU twin reads:
    /// [`crate::cpu::surface::SurfaceObject::maps`]).
    pub fn seed_maps(&self) -> Option<&[[f32; 4]]> {
        self.maps.as_ref().map(|m| m.0.as_slice())
    }
}

/// Why a mesh cannot be updated in place ([`MeshHandle::update`]).
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UpdateError {
    /// The update's vertices or triangles are not the uploaded mesh's.
    #[error(
        "an update keeps the mesh's topology ({vertices} vertices and the same {triangles}          triangles); this one has {got_vertices} vertices and {got_triangles} triangles: upload          it as a new mesh"
    )]
    Topology {
        /// Vertices uploaded.
        vertices: usize,
        /// Triangles uploaded.
        triangles: usize,
        /// Vertices of the update.
        got_vertices: usize,
        /// Triangles of the update.
        got_triangles: usize,
    },
    /// An animated or morphed mesh: the skinning pass or its morph targets pose it.
    #[error(
        "an animated or morphed mesh is posed by its skin or its morph targets each frame; it \
         cannot be updated in place"
    )]
    Animated,
}

/// Why a mesh cannot go to the GPU.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UploadError {
    /// No triangles.
    #[error("the mesh has no triangles to draw")]
    Empty,
    /// More textures than the device's texture array holds.
    #[error(
        "the mesh has {textures} textures, past this device's {max} texture array layers; merge \
         its materials' textures"
    )]
    TooManyTextures {
        /// Textures the mesh has.
        textures: usize,
        /// The device's `max_texture_array_layers`.
        max: u32,
    },
    /// A texture map past the device's texture size.
    #[error(
        "the mesh's texture maps are {width}x{height}, past this device's {max} texels a side; \
         paint them at a smaller size"
    )]
    MapTooLarge {
        /// The maps' width.
        width: u32,
        /// Their height.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        max: u32,
    },
    /// An animated mesh past what one skinning dispatch covers.
    #[error(
        "the animated mesh has {vertices} vertices, past the {max} one skinning dispatch covers on \
         this device; decimate the mesh"
    )]
    TooManySkinnedVertices {
        /// Vertices of the mesh.
        vertices: usize,
        /// Workgroups per dimension times the workgroup size.
        max: u64,
    },
    #[error(
        "the mesh's {what} buffer needs {bytes} bytes, past this device's {max}-byte buffer limit; \
         decimate the mesh"
    )]
    /// A buffer past the device's limit.
    TooLarge {
        /// Which buffer.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The device's limit.
        max: u64,
    },
}

impl MeshHandle {
    pub(crate) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &PreparedMesh,
        max_buffer_size: u64,
    ) -> Result<Self, UploadError> {
        if mesh.indices.len() < 3 || mesh.vertices.is_empty() {
            return Err(UploadError::Empty);
        }
        let index_count = u32::try_from(mesh.indices.len()).map_err(|_| UploadError::TooLarge {
            what: "index",
            bytes: std::mem::size_of_val(mesh.indices.as_slice()) as u64,
            max: max_buffer_size,
        })?;
        // STORAGE too: the surface anchor's Generate reads the mesh.
        let buffer = |what: &'static str, label: &str, bytes: &[u8], usage: wgpu::BufferUsages| {
            if bytes.len() as u64 > max_buffer_size {
                return Err(UploadError::TooLarge {
                    what,
                    bytes: bytes.len() as u64,
                    max: max_buffer_size,
                });
            }
            Ok(wgpu::util::DeviceExt::create_buffer_init(
                device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage: usage | wgpu::BufferUsages::STORAGE,
                },
            ))
        };
        let limits = device.limits();
        if let Some(m) = &mesh.material {
            if m.textures.len() > limits.max_texture_array_layers as usize {
                return Err(UploadError::TooManyTextures {
                    textures: m.textures.len(),
                    max: limits.max_texture_array_layers,
                });
            }
        }
        let most_skinned = limits.max_compute_workgroups_per_dimension as u64
            * crate::frame::types::WORKGROUP_SIZE as u64;
        if mesh.skin.is_some() && mesh.vertices.len() as u64 > most_skinned {
            return Err(UploadError::TooManySkinnedVertices {
                vertices: mesh.vertices.len(),
                max: most_skinned,
            });
        }
        let material = match &mesh.material {
            None => None,
            Some(m) => Some(GpuMaterial {
                vertices: buffer(
                    "material",
                    "painterly.mesh.material",
                    bytemuck::cast_slice(&m.vertices),
                    wgpu::BufferUsages::VERTEX,
                )?,
                has_colors: m.has_colors,
                texture: (!m.textures.is_empty()).then(|| texture_array(device, queue, m)),
                nearest: m.textures.iter().all(|t| t.nearest),
            }),
        };
        let skin = match &mesh.skin {
            None => None,
            Some(k) => {
                let palette_len = k.rig.palette.len().max(1);
                let posed = crate::scene::mesh::rig::skin_vertices(
                    &mesh.vertices,
                    &k.vertices,
                    &k.rig.palette(0.0),
                );
                let params = crate::frame::types::SkinParams {
                    vertex_count: mesh.vertices.len() as u32,
                    palette_len: k.rig.palette.len() as u32,
                    _pad: [0; 2],
                };
                Some(GpuSkin {
                    weights: buffer(
                        "skin",
                        "painterly.mesh.skin",
                        bytemuck::cast_slice(&k.vertices),
                        wgpu::BufferUsages::empty(),
                    )?,
                    palette: device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("painterly.mesh.palette"),
                        size: 64 * palette_len as u64,
                        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    }),
                    params: wgpu::util::DeviceExt::create_buffer_init(
                        device,
                        &wgpu::util::BufferInitDescriptor {
                            label: Some("painterly.mesh.skin_params"),
                            contents: bytemuck::bytes_of(&params),
                            usage: wgpu::BufferUsages::UNIFORM,
                        },
                    ),
                    posed: buffer(
                        "posed vertex",
                        "painterly.mesh.posed",
                        bytemuck::cast_slice(&posed),
                        wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC,
                    )?,
                    rig: k.rig.clone(),
                    vertex_count: mesh.vertices.len() as u32,
                })
            }
        };
        let positions: Vec<Vec3> = (mesh.vertices.iter()).map(|v| v.position.into()).collect();
        let closed = crate::scene::mesh::closed::closed_outward(&positions, &mesh.indices);
        let maps = match &mesh.maps {
            Some(m) => Some(GpuMaps::new(device, queue, m, &buffer)?),
            None => None,
        };
        let flow_texture = match &mesh.flow_texture {
            Some((image, uvs)) => Some(uv_texture(device, queue, image, uvs, "flow", &buffer)?),
            None => None,
        };
        Ok(Self(Arc::new(GpuMesh {
            material,
            skin,
            maps,
            flow_texture,
            closed,
            vertices: buffer(
                "vertex",
                "painterly.mesh.vertices",
                bytemuck::cast_slice(&mesh.vertices),
                wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            )?,
            indices: buffer(
                "index",
                "painterly.mesh.indices",
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            )?,
            index_count,
            bounds: Mutex::new(mesh.bounds),
            queue: queue.clone(),
            deformed: Default::default(),
            positions,
            moved: Mutex::new(None),
            triangles: mesh.indices.clone(),
            seeds: Mutex::new(None),
            materials: mesh.materials.clone(),
            morph: CpuMorph::of(mesh),
        })))
    }

    /// Bytes of its vertex and index buffers.
    pub fn buffer_sizes(&self) -> (u64, u64) {
        (self.0.vertices.size(), self.0.indices.size())
    }

    /// `count` surface seeds made from `seed`: made (or read from `disk`) and uploaded on the
    /// first call with these values (then the outcome says which), then kept.
    pub fn seeds(
        &self,
        device: &wgpu::Device,
        count: u32,
        seed: u32,
        disk: Option<&SeedCache>,
    ) -> Result<(Arc<GpuSeeds>, Option<CacheOutcome>), SeedError> {
        let mut cache = self.0.seeds.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = cache.as_ref().filter(|s| s.key == (count, seed)) {
            return Ok((s.clone(), None));
        }
        let (set, outcome) = match disk {
            Some(d) => d.seeds(&self.0.positions, &self.0.triangles, count, seed)?,
            None => (
                seeds(&self.0.positions, &self.0.triangles, count, seed)?,
                CacheOutcome::Made,
            ),
        };
        let buffer = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("painterly.mesh.seeds"),
                contents: bytemuck::cast_slice(&set.seeds),
                usage: wgpu::BufferUsages::STORAGE,
            },
        );
        let maps = self.0.maps.as_ref().map(|m| {
            let values =
                crate::scene::mesh::painted::seed_maps(&m.cpu, &self.0.triangles, &set.seeds);
            let buffer = wgpu::util::DeviceExt::create_buffer_init(
                device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some("painterly.mesh.seed_maps"),
                    contents: bytemuck::cast_slice(&values),
                    usage: wgpu::BufferUsages::STORAGE,
                },
            );
            (values, buffer)
        });
        let s = Arc::new(GpuSeeds {
            set,
            buffer,
            key: (count, seed),
            warned: Default::default(),
            maps,
        });
        *cache = Some(s.clone());
        Ok((s, Some(outcome)))
    }

    /// The vertex buffer drawn ([`crate::frame::types::Vertex`] records): the posed vertices
    /// of an animated mesh (as its last frame's skinning pass left them), else the mesh's own.
    pub fn vertices(&self) -> &wgpu::Buffer {
        self.0.skin.as_ref().map_or(&self.0.vertices, |k| &k.posed)
    }

    /// The vertices as uploaded (an animated mesh's rest pose).
    pub fn rest_vertices(&self) -> &wgpu::Buffer {
        &self.0.vertices
    }

    /// Whether the mesh is animated (its vertices are posed by the skinning pass each frame).
    pub fn is_skinned(&self) -> bool {
        self.0.skin.is_some()
    }

    /// Whether its surface moves under its seeds: animated, or updated in place
    /// ([`MeshHandle::update`]). Its seeds' clusters then do not bound it, and the frame's
    /// culling takes the object's bound instead.
    pub fn is_deforming(&self) -> bool {
        self.is_skinned()
            || self.0.morph.is_some()
            || self.0.deformed.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Moves a morphed mesh to its weights at `time` seconds (the rest vertices plus the
    /// weighted offsets, written over its vertex buffer; an animated mesh's skinning pass
    /// then poses that), where they differ from those last written; nothing for a mesh
    /// without morph targets. Its seeds stay: its strokes keep their ids.
    pub(crate) fn morph_to(&self, time: f32) {
        let Some(m) = &self.0.morph else { return };
        let weights = m.data.weights_at(time);
        let mut written = m.written.lock().unwrap_or_else(|e| e.into_inner());
        if written.as_ref() == Some(&weights) {
            return;
        }
        let posed = crate::scene::mesh::morph::morph_vertices(&m.rest, &m.data.vertices, &weights);
        self.0
            .queue
            .write_buffer(&self.0.vertices, 0, bytemuck::cast_slice(&posed));
        *written = Some(weights);
    }

    /// Moves the mesh to `mesh`'s vertices (positions, normals and stroke directions), in
    /// place: the same vertices and triangles as uploaded, so its surface seeds (a triangle
    /// and barycentric weights each, made once on the pose first uploaded) stay and ride the
    /// new surface, and its strokes keep their ids from frame to frame. A mesh of other
    /// topology, or an animated one (its skinning pass poses it), is an error; upload it
    /// instead. Written through the queue: it reaches the next frame encoded after it.
    pub fn update(&self, mesh: &PreparedMesh) -> Result<(), UpdateError> {
        let g = &self.0;
        if g.skin.is_some() || g.morph.is_some() {
            return Err(UpdateError::Animated);
        }
        if mesh.vertices.len() != g.positions.len() || mesh.indices != g.triangles {
            return Err(UpdateError::Topology {
                vertices: g.positions.len(),
                triangles: g.triangles.len() / 3,
                got_vertices: mesh.vertices.len(),
                got_triangles: mesh.indices.len() / 3,
            });
        }
        g.queue
            .write_buffer(&g.vertices, 0, bytemuck::cast_slice(&mesh.vertices));
        *g.bounds.lock().unwrap_or_else(|e| e.into_inner()) = mesh.bounds;
        *g.moved.lock().unwrap_or_else(|e| e.into_inner()) =
            Some(mesh.vertices.iter().map(|v| v.position.into()).collect());
        g.deformed.store(true, std::sync::atomic::Ordering::Relaxed);
        Ok(())
    }

    /// Its object-space positions now, on the CPU: those of its last [`MeshHandle::update`],
    /// else as uploaded; `None` for an animated or morphed mesh, whose pose its passes make
    /// on the GPU at each frame's time.
    pub fn positions(&self) -> Option<Vec<Vec3>> {
        if self.0.skin.is_some() || self.0.morph.is_some() {
            return None;
        }
        let moved = self.0.moved.lock().unwrap_or_else(|e| e.into_inner());
        Some(moved.clone().unwrap_or_else(|| self.0.positions.clone()))
    }

    /// Its triangles (three vertex indices each), as uploaded.
    pub fn triangles(&self) -> &[u32] {
        &self.0.triangles
    }

    /// Whether the mesh is a closed surface wound outwards (every edge shared by two
    /// triangles running it in opposite directions, a positive volume): seen from outside, no
    /// back face of it is ever the nearest surface ([`crate::scene::mesh::closed`]).
    pub fn is_closed(&self) -> bool {
        self.0.closed
    }

    /// The animation's rig, where the mesh is animated.
    pub fn rig(&self) -> Option<&crate::scene::mesh::rig::Rig> {
        self.0.skin.as_ref().map(|k| &k.rig)
    }

    /// Writes the joint palette of the pose at `time` seconds and returns the buffers the
    /// skinning pass binds and the vertices it poses (`None` for a static mesh).
    pub(crate) fn pose(&self, queue: &wgpu::Queue, time: f32) -> Option<(SkinBuffers<'_>, u32)> {
        let k = self.0.skin.as_ref()?;
        let palette: Vec<[[f32; 4]; 4]> = k
            .rig
            .palette(time)
            .iter()
            .map(|m| m.to_cols_array_2d())
            .collect();
        if !palette.is_empty() {
            queue.write_buffer(&k.palette, 0, bytemuck::cast_slice(&palette));
        }
        let buffers = SkinBuffers {
            params: &k.params,
            rest: &self.0.vertices,
            skin: &k.weights,
            palette: &k.palette,
            skinned: &k.posed,
        };
        Some((buffers, k.vertex_count))
    }

    /// The index buffer (u32, three per triangle).
    pub fn indices(&self) -> &wgpu::Buffer {
        &self.0.indices
    }

    /// The painted maps (density, size, opacity and colour-variance scales, four floats a
    /// vertex), if a style painted them.
    pub fn maps(&self) -> Option<&wgpu::Buffer> {
        self.0.maps.as_ref().map(|m| &m.vertices)
    }

    /// The texture maps, where a style's maps read textures: the UVs' vertex buffer (two floats
    /// a vertex), the image and its sampler.
    pub fn map_texture(&self) -> Option<(&wgpu::Buffer, &wgpu::TextureView, &wgpu::Sampler)> {
        let (uvs, view, sampler) = self.0.maps.as_ref()?.texture.as_ref()?;
        Some((uvs, view, sampler))
    }

    /// The flow texture, where a style's flow reads one: the UVs' vertex buffer, the image and
    /// its sampler.
    pub fn flow_texture(&self) -> Option<(&wgpu::Buffer, &wgpu::TextureView, &wgpu::Sampler)> {
        let (uvs, view, sampler) = self.0.flow_texture.as_ref()?;
        Some((uvs, view, sampler))
    }

    /// Its materials' names and the runs of triangles of each, as uploaded.
    pub fn materials(&self) -> &crate::scene::mesh::MaterialRuns {
        &self.0.materials
    }

    /// Indices drawn.
    pub fn index_count(&self) -> u32 {
        self.0.index_count
    }

    /// The mesh's bounds in object space (for fitting a camera), as last updated.
    pub fn bounds(&self) -> Bounds {
        *self.0.bounds.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Bytes of vertex, index and material data on the GPU.
    pub fn bytes(&self) -> u64 {
        let material = self.0.material.as_ref().map_or(0, |m| {
            m.vertices.size()
                + m.texture.as_ref().map_or(0, |t| {
                    (0..t.mip_level_count())
                        .map(|l| {
                            let e = t.size().mip_level_size(l, wgpu::TextureDimension::D2);
                            4 * e.width as u64 * e.height as u64 * e.depth_or_array_layers as u64
                        })
                        .sum()
                })
        });
        self.0.vertices.size() + self.0.indices.size() + material
    }

    /// The material vertex buffer ([`crate::frame::types::MaterialVertex`] records), where the
    /// mesh has vertex colours or a texture.
    pub fn material_vertices(&self) -> Option<&wgpu::Buffer> {
        self.0.material.as_ref().map(|m| &m.vertices)
    }

    /// Whether the mesh has vertex colours other than white.
    pub fn has_colors(&self) -> bool {
        self.0.material.as_ref().is_some_and(|m| m.has_colors)
    }

    /// Whether the texture array is magnified nearest (every texture asks so) rather than
    /// bilinearly.
    pub fn texture_nearest(&self) -> bool {
        self.0.material.as_ref().is_some_and(|m| m.nearest)
    }

    /// The base-colour texture array (Rgba8Unorm, one layer per texture, mipmapped).
    pub fn texture(&self) -> Option<&wgpu::Texture> {
        self.0.material.as_ref().and_then(|m| m.texture.as_ref())
    }
}

/// The mesh's textures as one mipmapped 2D array.
/// A texture read at the mesh's UVs (the texture maps, `what` "map", or the flow texture,
/// "flow"): the UVs' vertex buffer, the image and its sampler.
fn uv_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: &crate::scene::mesh::painted::MapImage,
    uvs: &[[f32; 2]],
    what: &str,
    buffer: &MakeBuffer<'_>,
) -> Result<(wgpu::Buffer, wgpu::TextureView, wgpu::Sampler), UploadError> {
    let uv_label = format!("painterly.mesh.{what}_uvs");
    Ok((
        buffer(
            "texture uv",
            &uv_label,
            bytemuck::cast_slice(uvs),
            wgpu::BufferUsages::VERTEX,
        )?,
        map_texture(
            device,
            queue,
            image,
            &format!("painterly.mesh.{what}_texture"),
        )?,
        map_sampler(
            device,
            image.wrap,
            &format!("painterly.mesh.{what}_sampler"),
        ),
    ))
}

/// The texture maps' image on the GPU: Rgba8Unorm (data, not colour), no mips (a map is read
/// at the resolution it was painted at, as the seeds read it).
fn map_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    m: &crate::scene::mesh::painted::MapImage,
    label: &str,
) -> Result<wgpu::TextureView, UploadError> {
    let (width, height) = m.image.dimensions();
    let max = device.limits().max_texture_dimension_2d;
    if width > max || height > max {
        return Err(UploadError::MapTooLarge { width, height, max });
    }
    let texture = wgpu::util::DeviceExt::create_texture_with_data(
        device,
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        m.image.as_raw(),
    );
    Ok(texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some(label),
        ..Default::default()
    }))
}

/// The texture maps' sampler: bilinear, each axis addressed by its wrap mode (what
/// [`crate::scene::mesh::painted::MapImage::sample`] does on the CPU).
fn map_sampler(
    device: &wgpu::Device,
    wrap: [crate::scene::mesh::material::Wrap; 2],
    label: &str,
) -> wgpu::Sampler {
    use crate::scene::mesh::material::Wrap;
    let mode = |w| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        address_mode_u: mode(wrap[0]),
        address_mode_v: mode(wrap[1]),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

fn texture_array(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    m: &crate::scene::mesh::material::MaterialData,
) -> wgpu::Texture {
    let (w, h) = m.layer_size();
    let mips = m.layer_mips();
    let data: Vec<u8> = mips
        .iter()
        .flatten()
        .flat_map(|l| l.as_raw().iter().copied())
        .collect();
    wgpu::util::DeviceExt::create_texture_with_data(
        device,
        queue,
        &wgpu::TextureDescriptor {
            label: Some("painterly.mesh.texture"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: mips.len() as u32,
            },
            mip_level_count: mips[0].len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        &data,
    )
}
