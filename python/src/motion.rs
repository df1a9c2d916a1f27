//! Motion vectors between frames of placed objects: `render_objects(..., aov=[..., "motion"],
//! previous=)`, and the surface each such frame leaves for the next (`MotionFrame`).

use numpy::{PyArray1, PyArrayMethods};
use painterly_rs::motion::FrameData;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The surface of a frame `render_objects` painted with the `motion` layer, from its result's
/// `motion_frame`: its camera, depth buffer and every object's mesh in world space. Given as
/// `previous=` to the next frame's `render_objects`, it makes that frame's motion vectors;
/// `motion_to` gives the motion towards another frame.
#[pyclass(frozen, module = "painterly", name = "MotionFrame")]
pub struct MotionFrame {
    pub data: FrameData,
}

#[pymethods]
impl MotionFrame {
    /// Frame width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.data.width
    }

    /// Frame height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.data.height
    }

    /// Per pixel of this frame: where its surface point is in `other` (a later or an earlier
    /// frame) minus where it is here, in pixels (x right, y down), as a dict of (height, width)
    /// float32 arrays `X`, `Y` and `valid` (1 where the point is the visible surface in
    /// `other`; 0 on the background, where it is hidden or off `other`'s frame, or where
    /// `other` has other objects or meshes of another size, with X and Y 0 where it cannot be
    /// carried).
    fn motion_to<'py>(
        &self,
        py: Python<'py>,
        other: PyRef<'_, MotionFrame>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let other = &other.data;
        let (moved, valid) = py.detach(|| self.data.displacement_to(other));
        arrays(py, &self.data, &moved, valid, ["X", "Y", "valid"])
    }

    fn __repr__(&self) -> String {
        format!(
            "painterly.MotionFrame({}x{})",
            self.data.width, self.data.height
        )
    }
}

/// The motion layer of `now` against `previous` (none: a sequence's first frame, every pixel
/// 0 and not valid), set into `aov` under the EXR's channel names.
pub fn add_layer(
    py: Python<'_>,
    aov: &Bound<'_, PyDict>,
    now: &FrameData,
    previous: Option<&FrameData>,
) -> PyResult<()> {
    let (motion, valid) = py.detach(|| now.motion(previous));
    let names = painterly_rs::aov::AovLayer::Motion.channels();
    let layer = arrays(py, now, &motion, valid, [names[0], names[1], names[2]])?;
    for (k, v) in layer.iter() {
        aov.set_item(k, v)?;
    }
    Ok(())
}

/// Two vector components and their validity as (height, width) float32 arrays under `names`.
fn arrays<'py>(
    py: Python<'py>,
    frame: &FrameData,
    v: &[[f32; 2]],
    valid: Vec<f32>,
    names: [&str; 3],
) -> PyResult<Bound<'py, PyDict>> {
    let shape = [frame.height as usize, frame.width as usize];
    let out = PyDict::new(py);
    for (k, name) in names.iter().take(2).enumerate() {
        let axis: Vec<f32> = v.iter().map(|m| m[k]).collect();
        out.set_item(*name, PyArray1::from_vec(py, axis).reshape(shape)?)?;
    }
    out.set_item(names[2], PyArray1::from_vec(py, valid).reshape(shape)?)?;
    Ok(out)
}
