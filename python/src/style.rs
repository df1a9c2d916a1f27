//! Styles from Python: a dict of the parameter table's dotted per-stroke keys, the file form
//! scene files and glTF extras use (`{"brush.size": 2.0, "strokes.density": 0}`), read through
//! the library's own parser; and a mesh's named attributes for its painted maps and flow.

use painterly_rs::scene::mesh::painted::VertexAttribute;
use painterly_rs::settings::style::Style;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::Error;

/// `obj` (a dict) as a style; `what` names it in errors, which name the key.
pub fn style(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Style> {
    let text: String = obj
        .py()
        .import("json")?
        .call_method1("dumps", (obj,))
        .and_then(|t| t.extract())
        .map_err(|e| Error::new_err(format!("{what} must be a dict of style keys ({e})")))?;
    Style::from_json_text(&text, what).map_err(|e| Error::new_err(format!("{e:#}")))
}

/// A placed copy's style: its keys only (maps and flow belong to the mesh, `Renderer.mesh`).
pub fn placed_style(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Style> {
    let s = style(obj, what)?;
    if !s.maps.is_empty() || s.flow.is_some() {
        return Err(Error::new_err(format!(
            "{what}: maps and flow read a mesh's attributes; give them to Renderer.mesh \
             (attributes=, maps=, flow=), not to one placed copy"
        )));
    }
    Ok(s)
}

/// `Renderer.mesh`'s `attributes=`: a dict of names to (n,) or (n, k) float arrays, k up to 4.
pub fn attributes(obj: Option<&Bound<'_, PyDict>>, n: usize) -> PyResult<Vec<VertexAttribute>> {
    let mut out = Vec::new();
    for (name, values) in obj.into_iter().flat_map(|d| d.iter()) {
        let name: String = name
            .extract()
            .map_err(|_| Error::new_err("attributes must map names (str) to arrays"))?;
        let what = format!("attributes['{name}']");
        let (shape, data) = crate::frame::array::<f32>(&values, "float32", &what)?;
        let k = match shape.as_slice() {
            [m] if *m == n => 1,
            [m, k @ 1..=4] if *m == n => *k,
            _ => {
                return Err(Error::new_err(format!(
                    "{what} must have shape (n,) or (n, 1..4), a row per position (got {shape:?}; \
                     the mesh has {n} positions)"
                )));
            }
        };
        out.push(VertexAttribute {
            name,
            values: data
                .chunks_exact(k)
                .map(|c| {
                    let mut v = [0.0; 4];
                    v[..k].copy_from_slice(c);
                    Some(v)
                })
                .collect(),
        });
    }
    Ok(out)
}
