//! The checks a glTF file passes before the `gltf` crate reads it: the binary header, the
//! accessors every primitive names, each accessor's shape and extent in its buffer view.

/// Every primitive's `POSITION` accessor exists: gltf-json 1.4.1's validation indexes the
/// accessors with it unchecked (and panics on a bad index), so this runs first.
pub(super) fn check_position_accessors(json: &gltf::json::Root) -> Result<(), String> {
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &prim.attributes {
                let semantic = match semantic {
                    gltf::json::validation::Checked::Valid(s) => format!("{s:?}"),
                    gltf::json::validation::Checked::Invalid => "(unknown)".into(),
                };
                if index.value() >= json.accessors.len() {
                    return Err(format!(
                        "not a valid glTF file: mesh {m} primitive {p}: attribute {semantic:?} names accessor {}, but the file has {}",
                        index.value(),
                        json.accessors.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Every animation channel's target checked as the `gltf` crate's validation does not (its
/// `Animation` validates the samplers and each channel's sampler index, not the target): a
/// node index past the file's nodes, or a `path` that is none of glTF's four, would panic in
/// the crate's `Channel::target()`.
pub(super) fn check_animation_targets(json: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::validation::Checked;
    for (a, animation) in json.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let t = &channel.target;
            if t.node.value() >= json.nodes.len() {
                return Err(format!(
                    "not a valid glTF file: animation {a} channel {c} targets node {}, but the file has {}",
                    t.node.value(),
                    json.nodes.len()
                ));
            }
            if let Checked::Invalid = t.path {
                return Err(format!(
                    "not a valid glTF file: animation {a} channel {c}'s target path is none of \
                     translation, rotation, scale and weights"
                ));
            }
        }
    }
    Ok(())
}

/// A `.glb` whose header claims more bytes than the file has, or fewer than a header, is
/// refused before the `gltf` crate reads its chunks.
pub(super) fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    if bytes.len() < 20 {
        return Err(format!(
            "truncated .glb: {} bytes, less than its 12-byte header and first chunk header",
            bytes.len()
        ));
    }
    let word = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let (version, length, json) = (word(4), word(8) as usize, word(12) as usize);
    if version != 2 {
        return Err(format!(
            ".glb version {version}: only glTF 2.0 is supported"
        ));
    }
    if length > bytes.len() || length < 20 {
        return Err(format!(
            "truncated .glb: its header declares {length} bytes, the file has {}",
            bytes.len()
        ));
    }
    if json.checked_add(20).is_none_or(|end| end > length) {
        return Err(format!(
            "truncated .glb: its JSON chunk declares {json} bytes, past the file's {length}"
        ));
    }
    Ok(())
}

/// Checks that an accessor has one of the shapes the reader of `what` expects (the `gltf`
/// crate's readers assume it, and read garbage or assert otherwise).
pub(super) fn check_type(
    a: &gltf::Accessor,
    what: &str,
    dims: &[gltf::accessor::Dimensions],
    types: &[gltf::accessor::DataType],
) -> Result<(), String> {
    if dims.contains(&a.dimensions()) && types.contains(&a.data_type()) {
        Ok(())
    } else {
        Err(format!(
            "{what} (accessor {}) is {:?} of {:?}, which glTF does not allow there",
            a.index(),
            a.dimensions(),
            a.data_type()
        ))
    }
}

/// The shapes glTF 2.0 allows for a vertex attribute.
type Shape = (
    &'static [gltf::accessor::Dimensions],
    &'static [gltf::accessor::DataType],
);

/// The shapes glTF 2.0 allows for a vertex attribute.
fn attribute_shape(semantic: &gltf::Semantic) -> Shape {
    use gltf::Semantic as S;
    use gltf::accessor::{DataType as T, Dimensions as D};
    match semantic {
        S::Positions | S::Normals => (&[D::Vec3], &[T::F32]),
        S::Tangents => (&[D::Vec4], &[T::F32]),
        S::TexCoords(_) => (&[D::Vec2], &[T::F32, T::U8, T::U16]),
        S::Colors(_) => (&[D::Vec3, D::Vec4], &[T::F32, T::U8, T::U16]),
        S::Joints(_) => (&[D::Vec4], &[T::U8, T::U16]),
        S::Weights(_) => (&[D::Vec4], &[T::F32, T::U8, T::U16]),
        // An application's own attribute (`_NAME`): any shape the format has.
        S::Extras(_) => (
            &[D::Scalar, D::Vec2, D::Vec3, D::Vec4],
            &[T::F32, T::U8, T::U16, T::U32, T::I8, T::I16],
        ),
    }
}

/// Checks that `accessor`'s elements all lie inside its buffer view.
pub(super) fn check_accessor(a: &gltf::Accessor, what: &str) -> Result<(), String> {
    if a.sparse().is_some() {
        return Err(format!(
            "{what} (accessor {}) is sparse, which is not supported",
            a.index()
        ));
    }
    let view = a
        .view()
        .ok_or_else(|| format!("{what} (accessor {}) has no buffer view", a.index()))?;
    let elem = a.size() as u64;
    let stride = view.stride().map_or(elem, |s| s as u64);
    let count = a.count() as u64;
    if count == 0 {
        return Err(format!(
            "{what} (accessor {}) declares no elements",
            a.index()
        ));
    }
    if stride < elem {
        return Err(format!(
            "{what} (accessor {}): buffer view {} has a {stride}-byte stride, less than its {elem}-byte elements",
            a.index(),
            view.index()
        ));
    }
    let end = match count {
        0 => Some(0),
        c => (c - 1)
            .checked_mul(stride)
            .and_then(|b| b.checked_add(a.offset() as u64))
            .and_then(|b| b.checked_add(elem)),
    };
    match end {
        Some(end) if end <= view.length() as u64 => Ok(()),
        _ => Err(format!(
            "{what} (accessor {}) declares {count} elements of {elem} bytes, past the {} bytes of buffer view {}",
            a.index(),
            view.length(),
            view.index()
        )),
    }
}

/// Checks every accessor a primitive reads: each lies inside its buffer view and has a shape
/// glTF allows for its use.
pub(super) fn check_primitive(prim: &gltf::Primitive) -> Result<(), String> {
    let position = prim
        .get(&gltf::Semantic::Positions)
        .ok_or("it has no POSITION attribute")?;
    check_accessor(&position, "POSITION")?;
    for (semantic, a) in prim.attributes() {
        let what = format!("{semantic:?}");
        check_accessor(&a, &what)?;
        let (dims, types) = attribute_shape(&semantic);
        check_type(&a, &what, dims, types)?;
    }
    if let Some(a) = prim.indices() {
        check_accessor(&a, "indices")?;
        use gltf::accessor::DataType as T;
        check_type(
            &a,
            "indices",
            &[gltf::accessor::Dimensions::Scalar],
            &[T::U8, T::U16, T::U32],
        )?;
    }
    Ok(())
}

/// Every element of an attribute accessor of any shape glTF allows (already checked to lie in
/// its buffer view), widened to four floats: missing components 0, normalized integers to
/// 0..1 (or -1..1), other integers as their values.
pub(super) fn read_any(
    a: &gltf::Accessor,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<[f32; 4]>, String> {
    use gltf::accessor::DataType as T;
    let view = a.view().ok_or("it has no buffer view")?;
    let data = &buffers
        .get(view.buffer().index())
        .ok_or("its buffer is missing")?
        .0;
    let comp = a.data_type().size();
    let dims = a.dimensions().multiplicity();
    let stride = view.stride().unwrap_or(a.size());
    let start = view.offset() + a.offset();
    let norm = a.normalized();
    let read = |at: usize| -> f32 {
        let b = &data[at..at + comp];
        let (v, max) = match a.data_type() {
            T::F32 => return f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            T::U8 => (f32::from(b[0]), 255.0),
            T::I8 => (f32::from(b[0] as i8), 127.0),
            T::U16 => (f32::from(u16::from_le_bytes([b[0], b[1]])), 65535.0),
            T::I16 => (f32::from(i16::from_le_bytes([b[0], b[1]])), 32767.0),
            T::U32 => (
                u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
                u32::MAX as f32,
            ),
        };
        if norm { (v / max).max(-1.0) } else { v }
    };
    Ok((0..a.count())
        .map(|i| {
            let at = start + i * stride;
            let mut out = [0.0f32; 4];
            for (c, o) in out.iter_mut().enumerate().take(dims.min(4)) {
                *o = read(at + c * comp);
            }
            out
        })
        .collect())
}
