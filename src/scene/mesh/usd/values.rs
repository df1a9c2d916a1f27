//! USD attribute values as plain numbers, whatever precision the file authored them in.

use openusd::{sdf, usd};

/// Integers (`int[]`, `uint[]`, `int64[]`), `None` for any other type.
pub(super) fn ints(v: &sdf::Value) -> Option<Vec<i32>> {
    use sdf::Value as V;
    Some(match v {
        V::IntVec(a) => a.clone(),
        V::UintVec(a) => a.iter().map(|&x| i32::try_from(x).unwrap_or(-1)).collect(),
        V::Int64Vec(a) => a.iter().map(|&x| i32::try_from(x).unwrap_or(-1)).collect(),
        V::Int(x) => vec![*x],
        _ => return None,
    })
}

/// Floats (`float`, `double`, `half`, and their arrays).
pub(super) fn floats(v: &sdf::Value) -> Option<Vec<f64>> {
    use sdf::Value as V;
    Some(match v {
        V::Float(x) => vec![*x as f64],
        V::Double(x) => vec![*x],
        V::Half(x) => vec![x.to_f64()],
        V::Int(x) => vec![*x as f64],
        V::FloatVec(a) => a.iter().map(|&x| x as f64).collect(),
        V::DoubleVec(a) => a.clone(),
        V::HalfVec(a) => a.iter().map(|x| x.to_f64()).collect(),
        _ => return None,
    })
}

/// Three-vectors (`point3f[]`, `normal3f[]`, `color3f[]`, ... in any precision; a single one
/// as an array of one).
pub(super) fn vec3s(v: &sdf::Value) -> Option<Vec<[f64; 3]>> {
    use sdf::Value as V;
    Some(match v {
        V::Vec3fVec(a) => a.iter().map(|p| [p.x, p.y, p.z].map(f64::from)).collect(),
        V::Vec3dVec(a) => a.iter().map(|p| [p.x, p.y, p.z]).collect(),
        V::Vec3hVec(a) => a
            .iter()
            .map(|p| [p.x, p.y, p.z].map(|c| c.to_f64()))
            .collect(),
        V::Vec3f(p) => vec![[p.x, p.y, p.z].map(f64::from)],
        V::Vec3d(p) => vec![[p.x, p.y, p.z]],
        V::Vec3h(p) => vec![[p.x, p.y, p.z].map(|c| c.to_f64())],
        _ => return None,
    })
}

/// Two-vectors (`texCoord2f[]` and the like).
pub(super) fn vec2s(v: &sdf::Value) -> Option<Vec<[f64; 2]>> {
    use sdf::Value as V;
    Some(match v {
        V::Vec2fVec(a) => a.iter().map(|p| [p.x, p.y].map(f64::from)).collect(),
        V::Vec2dVec(a) => a.iter().map(|p| [p.x, p.y]).collect(),
        V::Vec2hVec(a) => a.iter().map(|p| [p.x, p.y].map(|c| c.to_f64())).collect(),
        V::Vec2f(p) => vec![[p.x, p.y].map(f64::from)],
        V::Vec2d(p) => vec![[p.x, p.y]],
        _ => return None,
    })
}

/// Quaternions as (w, x, y, z).
pub(super) fn quats(v: &sdf::Value) -> Option<Vec<[f64; 4]>> {
    use sdf::Value as V;
    Some(match v {
        V::QuathVec(a) => a
            .iter()
            .map(|q| [q.w, q.x, q.y, q.z].map(|c| c.to_f64()))
            .collect(),
        V::QuatfVec(a) => a
            .iter()
            .map(|q| [q.w, q.x, q.y, q.z].map(f64::from))
            .collect(),
        V::QuatdVec(a) => a.iter().map(|q| [q.w, q.x, q.y, q.z]).collect(),
        _ => return None,
    })
}

/// A token- or string-valued metadata field of `attr` (`interpolation`).
pub(super) fn token_metadata(attr: &usd::Attribute, key: &str) -> Option<String> {
    match attr.get_metadata::<sdf::Value>(key).ok()?? {
        sdf::Value::Token(t) => Some(t.as_str().to_string()),
        sdf::Value::String(s) => Some(s),
        _ => None,
    }
}

/// A token- or string-valued attribute or stage field.
pub(super) fn token(v: &sdf::Value) -> Option<String> {
    match v {
        sdf::Value::Token(t) => Some(t.as_str().to_string()),
        sdf::Value::String(s) => Some(s.clone()),
        _ => None,
    }
}
