//! The `swingtwist._native` extension: the library's joints, batches and volumes for NumPy
//! arrays. The Python package (`swingtwist/__init__.py`) wraps it: dicts from the JSON strings
//! returned here, keyword defaults, docstrings.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use swingtwist::evaluator::{Device, Evaluator};
use swingtwist::finish::Precision;
use swingtwist::sampling::Sampler;
use swingtwist::volume::VolumeCounts;

create_exception!(
    _native,
    JointError,
    PyValueError,
    "A joint file or definition is malformed (the message names the key and line)."
);

/// Rows handed to the library at a time: float32 rows are widened a chunk at a time, and the
/// GIL is released for each.
const CHUNK: usize = 1 << 16;

fn error(e: swingtwist::Error) -> PyErr {
    use swingtwist::Error as E;
    match e {
        E::JointFile { .. } | E::UnknownJoint { .. } | E::RigFile { .. } => JointError::new_err(e.to_string()),
        E::Gpu(_) | E::CpuPath(_) => PyRuntimeError::new_err(e.to_string()),
        E::Io { .. } | E::Output { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn evaluator(device: &str, adapter: Option<&str>) -> PyResult<Evaluator> {
    let device = match device {
        "auto" => Device::Auto,
        "gpu" => Device::Gpu,
        "cpu" => Device::Cpu,
        "reference" => Device::Reference,
        other => {
            return Err(PyValueError::new_err(format!(
                "device {other:?}: use \"auto\", \"gpu\", \"cpu\" or \"reference\""
            )));
        }
    };
    Evaluator::new(device, adapter).map_err(error)
}

/// `classify`'s arrays (status, swing and twist margins unless status only, singular) and
/// its summary (JSON).
type Classified<'py> = (
    Bound<'py, PyArray1<u8>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Bound<'py, PyArray1<bool>>,
    String,
);

/// A joint's limits.
#[pyclass(module = "swingtwist._native", frozen)]
struct Joint {
    joint: swingtwist::Joint,
}

/// An (N, 4) array's rows as f64 quaternions, a chunk at a time: a C-contiguous float64
/// array read in place, float32 widened a chunk at a time.
enum Rows<'a> {
    F64(&'a [[f64; 4]]),
    F32(&'a [[f32; 4]]),
}

impl Rows<'_> {
    fn len(&self) -> usize {
        match self {
            Rows::F64(r) => r.len(),
            Rows::F32(r) => r.len(),
        }
    }

    /// Calls `f` with each chunk's rows as f64 and the chunk's first row.
    fn chunks(&self, mut f: impl FnMut(usize, &[[f64; 4]]) -> swingtwist::Result<()>) -> swingtwist::Result<()> {
        match self {
            Rows::F64(rows) => rows.chunks(CHUNK).enumerate().try_for_each(|(k, c)| f(k * CHUNK, c)),
            Rows::F32(rows) => {
                let mut wide = Vec::with_capacity(CHUNK);
                rows.chunks(CHUNK).enumerate().try_for_each(|(k, c)| {
                    wide.clear();
                    wide.extend(c.iter().map(|q| q.map(f64::from)));
                    f(k * CHUNK, &wide)
                })
            }
        }
    }
}

fn shape_error(what: String) -> PyErr {
    PyValueError::new_err(format!(
        "q must be an (N, 4) array of float32 or float64 quaternions [x, y, z, w]; got {what}"
    ))
}

/// An (N, 4) array's rows, read in place when C-contiguous, else copied once into C order.
fn c_rows<T: numpy::Element + Copy, R>(
    a: &Bound<'_, PyArray2<T>>,
    f: impl FnOnce(&[[T; 4]]) -> PyResult<R>,
) -> PyResult<R> {
    let a = if a.is_c_contiguous() {
        a.clone()
    } else {
        a.to_owned_array().as_standard_layout().into_owned().into_pyarray(a.py())
    };
    let r = a.readonly();
    if r.shape()[1] != 4 {
        return Err(shape_error(format!("shape {:?}", r.shape())));
    }
    f(bytemuck_rows(r.as_slice().expect("C-contiguous")))
}

/// The rows of `q` (float32 or float64, shape (N, 4)).
fn with_rows<R>(q: &Bound<'_, PyAny>, f: impl FnOnce(Rows) -> PyResult<R>) -> PyResult<R> {
    if let Ok(a) = q.cast::<PyArray2<f64>>() {
        return c_rows(a, |rows| f(Rows::F64(rows)));
    }
    if let Ok(a) = q.cast::<PyArray2<f32>>() {
        return c_rows(a, |rows| f(Rows::F32(rows)));
    }
    let what = match q.getattr("dtype").and_then(|d| d.str()) {
        Ok(dtype) => format!(
            "an array of dtype {dtype} and shape {}",
            q.getattr("shape").map(|s| s.to_string()).unwrap_or_default()
        ),
        Err(_) => format!("a {}", q.get_type().name().map(|n| n.to_string()).unwrap_or_default()),
    };
    Err(shape_error(what))
}

fn bytemuck_rows<T: Copy>(flat: &[T]) -> &[[T; 4]] {
    let (rows, rest) = flat.as_chunks::<4>();
    debug_assert!(rest.is_empty());
    rows
}

#[pymethods]
impl Joint {
    /// A preset by name, or a joint file at that path.
    #[staticmethod]
    fn load(name: &str) -> PyResult<Joint> {
        Ok(Joint { joint: swingtwist::Joint::load(name).map_err(error)? })
    }

    /// A joint from the text of a joint file; `source_name` labels errors.
    #[staticmethod]
    #[pyo3(signature = (text, source_name = "<string>"))]
    fn from_toml(text: &str, source_name: &str) -> PyResult<Joint> {
        Ok(Joint { joint: swingtwist::Joint::from_toml(text, source_name).map_err(error)? })
    }

    #[getter]
    fn name(&self) -> String {
        self.joint.name.clone()
    }

    #[getter]
    fn parametrization(&self) -> &'static str {
        self.joint.parametrization.name()
    }

    /// Statuses, margins and singular flags of `q`, and the summary (JSON).
    #[pyo3(signature = (q, device = "auto", adapter = None, status_only = false))]
    fn classify<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        device: &str,
        adapter: Option<&str>,
        status_only: bool,
    ) -> PyResult<Classified<'py>> {
        let started = std::time::Instant::now();
        let evaluator = evaluator(device, adapter)?;
        with_rows(q, |rows| {
            let n = rows.len();
            let status = PyArray1::<u8>::zeros(py, n, false);
            let singular = PyArray1::<bool>::zeros(py, n, false);
            let swing = (!status_only).then(|| PyArray1::<f64>::zeros(py, n, false));
            let twist = (!status_only).then(|| PyArray1::<f64>::zeros(py, n, false));
            {
                let mut st = status.readwrite();
                let mut si = singular.readwrite();
                let mut sw = swing.as_ref().map(|a| a.readwrite());
                let mut tw = twist.as_ref().map(|a| a.readwrite());
                let (st, si) = (st.as_slice_mut().unwrap(), si.as_slice_mut().unwrap());
                let mut sw = sw.as_mut().map(|a| a.as_slice_mut().unwrap());
                let mut tw = tw.as_mut().map(|a| a.as_slice_mut().unwrap());
                let joint = &self.joint;
                py.detach(|| {
                    rows.chunks(|first, chunk| {
                        let classes = if status_only {
                            evaluator.status_slice(joint, chunk)?
                        } else {
                            evaluator.classify_slice(joint, chunk)?
                        };
                        for (k, c) in classes.iter().enumerate() {
                            st[first + k] = c.status as u8;
                            si[first + k] = c.singular;
                            if let (Some(sw), Some(tw)) = (sw.as_mut(), tw.as_mut()) {
                                sw[first + k] = c.swing_margin;
                                tw[first + k] = c.twist_margin;
                            }
                        }
                        Ok(())
                    })
                })
                .map_err(error)?;
            }
            let counts = {
                let st = status.readonly();
                let si = singular.readonly();
                let mut c = [0usize; 5];
                for s in st.as_slice().unwrap() {
                    c[*s as usize] += 1;
                }
                let singular_count = si.as_slice().unwrap().iter().filter(|s| **s).count();
                let mut m = serde_json::Map::new();
                m.insert("total".into(), n.into());
                for s in swingtwist::Status::ALL {
                    m.insert(s.name().into(), c[s as usize].into());
                }
                m.insert("singular".into(), singular_count.into());
                m.insert("joint".into(), self.joint.name.clone().into());
                m.insert("device".into(), evaluator.device_name().into());
                m.insert("adapter".into(), evaluator.adapter_name().map(String::from).into());
                m.insert("cpu_path".into(), swingtwist::lane::Level::active().name().into());
                m.insert("elapsed_s".into(), started.elapsed().as_secs_f64().into());
                serde_json::Value::Object(m).to_string()
            };
            Ok((status, swing, twist, singular, counts))
        })
    }

    /// The joint's summary (JSON), as `swingtwist check --json`.
    fn check(&self) -> String {
        self.joint.summary().json.to_string()
    }

    /// The nearest valid orientations, in `q`'s dtype and shape.
    #[pyo3(signature = (q, device = "auto", adapter = None))]
    fn clamp<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        device: &str,
        adapter: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let evaluator = evaluator(device, adapter)?;
        with_rows(q, |rows| {
            let is_f32 = matches!(rows, Rows::F32(_));
            let n = rows.len();
            let joint = &self.joint;
            if is_f32 {
                let out = PyArray2::<f32>::zeros(py, [n, 4], false);
                {
                    let mut w = out.readwrite();
                    let flat = w.as_slice_mut().unwrap();
                    py.detach(|| {
                        rows.chunks(|first, chunk| {
                            let c = evaluator.clamp_slice(joint, chunk, Precision::F32)?;
                            for (k, q) in c.iter().enumerate() {
                                for j in 0..4 {
                                    flat[4 * (first + k) + j] = q[j] as f32;
                                }
                            }
                            Ok(())
                        })
                    })
                    .map_err(error)?;
                }
                Ok(out.into_any())
            } else {
                let out = PyArray2::<f64>::zeros(py, [n, 4], false);
                {
                    let mut w = out.readwrite();
                    let flat = w.as_slice_mut().unwrap();
                    py.detach(|| {
                        rows.chunks(|first, chunk| {
                            let c = evaluator.clamp_slice(joint, chunk, Precision::F64)?;
                            flat[4 * first..4 * (first + c.len())].copy_from_slice(c.as_flattened());
                            Ok(())
                        })
                    })
                    .map_err(error)?;
                }
                Ok(out.into_any())
            }
        })
    }
}

fn sampler(name: &str, samples: u64) -> PyResult<(Sampler, u64)> {
    match name {
        "random" => Ok((Sampler::Random, samples)),
        "qmc" => Ok((Sampler::Qmc, samples)),
        "grid" => {
            let grid =
                Sampler::grid(samples).ok_or_else(|| PyValueError::new_err("a grid has at most 4294967295 points"))?;
            let (twists, directions) = grid.grid_shape();
            Ok((grid, twists as u64 * directions as u64))
        }
        other => Err(PyValueError::new_err(format!("sampler {other:?}: use \"random\", \"qmc\" or \"grid\""))),
    }
}

/// The volume summary (JSON) of shard `k` of `n` of a sample stream, as `swingtwist volume`.
#[pyfunction]
#[pyo3(signature = (joint, samples, sampler_name, seed, device, adapter, k, n))]
#[allow(clippy::too_many_arguments)]
fn volume(
    py: Python<'_>,
    joint: &Joint,
    samples: u64,
    sampler_name: &str,
    seed: u64,
    device: &str,
    adapter: Option<&str>,
    k: u64,
    n: u64,
) -> PyResult<String> {
    let started = std::time::Instant::now();
    if !(n >= 1 && (1..=n).contains(&k)) {
        return Err(PyValueError::new_err(format!("shard ({k}, {n}): give (K, N) with 1 <= K <= N")));
    }
    let (sampler, samples) = sampler(sampler_name, samples)?;
    let evaluator = evaluator(device, adapter)?;
    let range = swingtwist::sampling::shard_range(samples, k, n);
    let j = &joint.joint;
    let tallies = py.detach(|| evaluator.volume(j, sampler, seed, range.clone(), |_| {})).map_err(error)?;
    let counts = VolumeCounts {
        joint: j.name.clone(),
        fingerprint: swingtwist::volume::fingerprint(j),
        sampler,
        seed,
        stream_samples: samples,
        ranges: vec![range.clone()],
        tallies,
    };
    let mut summary = counts.summary();
    summary["shard"] = format!("{k}/{n}").into();
    summary["device"] = evaluator.device_name().into();
    summary["adapter"] = evaluator.adapter_name().map(String::from).into();
    summary["cpu_path"] = swingtwist::lane::Level::active().name().into();
    summary["elapsed_s"] = started.elapsed().as_secs_f64().into();
    Ok(summary.to_string())
}

/// Volume summaries (JSON) of shards of one stream merged exactly, as `swingtwist merge`.
#[pyfunction]
fn merge(summaries: Vec<String>) -> PyResult<String> {
    let mut merged: Option<VolumeCounts> = None;
    for (i, text) in summaries.iter().enumerate() {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("shard {i}: {e}")))?;
        let counts = VolumeCounts::from_summary(&value, &format!("shard {i}")).map_err(error)?;
        merged = Some(match merged {
            None => counts,
            Some(m) => m.merge(counts).map_err(error)?,
        });
    }
    let merged = merged.ok_or_else(|| PyValueError::new_err("nothing to merge: give at least one shard"))?;
    Ok(merged.summary().to_string())
}

/// The comparison summary (JSON) of two joints over one sample stream, as `swingtwist compare`.
#[pyfunction]
#[pyo3(signature = (a, b, samples, sampler_name, seed, device, adapter))]
#[allow(clippy::too_many_arguments)]
fn compare(
    py: Python<'_>,
    a: &Joint,
    b: &Joint,
    samples: u64,
    sampler_name: &str,
    seed: u64,
    device: &str,
    adapter: Option<&str>,
) -> PyResult<String> {
    let started = std::time::Instant::now();
    let (sampler, samples) = sampler(sampler_name, samples)?;
    let evaluator = evaluator(device, adapter)?;
    let (ja, jb) = (&a.joint, &b.joint);
    let comparison = py.detach(|| evaluator.compare(ja, jb, sampler, seed, 0..samples, |_| {})).map_err(error)?;
    let mut summary = comparison.summary();
    summary["first"] = ja.name.clone().into();
    summary["second"] = jb.name.clone().into();
    summary["sampler"] = sampler.name().into();
    summary["seed"] = seed.into();
    summary["device"] = evaluator.device_name().into();
    summary["adapter"] = evaluator.adapter_name().map(String::from).into();
    summary["elapsed_s"] = started.elapsed().as_secs_f64().into();
    Ok(summary.to_string())
}

/// The twist map over `directions` equal-area directions: (directions (M, 3), swing_inside,
/// twist min and max (radians; NaN where unlimited), allowed twist (radians)).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn twist_map<'py>(
    py: Python<'py>,
    joint: &Joint,
    directions: u32,
) -> (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
) {
    let rows = swingtwist::twist_map::twist_map(&joint.joint, directions);
    let d: Vec<f64> = rows.iter().flat_map(|r| r.direction.to_array()).collect();
    let d = numpy::ndarray::Array2::from_shape_vec((rows.len(), 3), d).expect("three a row");
    (
        d.into_pyarray(py),
        rows.iter().map(|r| r.swing_inside).collect::<Vec<_>>().into_pyarray(py),
        rows.iter().map(|r| r.range.map_or(f64::NAN, |r| r.min)).collect::<Vec<_>>().into_pyarray(py),
        rows.iter().map(|r| r.range.map_or(f64::NAN, |r| r.max)).collect::<Vec<_>>().into_pyarray(py),
        rows.iter().map(|r| r.allowed).collect::<Vec<_>>().into_pyarray(py),
    )
}

/// Swing parameters (N, 2) and twists (N,).
type Decomposed<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// The swing parameters (N, 2) and twists (N,) of `q` (float64, (N, 4)) in a
/// parametrization, radians, as the library decomposes them (q = q_swing ⊗ q_twist).
#[pyfunction]
fn decompose<'py>(py: Python<'py>, q: &Bound<'py, PyAny>, parametrization: &str) -> PyResult<Decomposed<'py>> {
    let param = match parametrization {
        "axis-angle" => swingtwist::Parametrization::AxisAngle,
        "euler-xy" => swingtwist::Parametrization::EulerXy,
        other => {
            return Err(PyValueError::new_err(format!(
                "parametrization {other:?}: use \"axis-angle\" or \"euler-xy\""
            )));
        }
    };
    with_rows(q, |rows| {
        let mut swing = Vec::with_capacity(2 * rows.len());
        let mut twist = Vec::with_capacity(rows.len());
        rows.chunks(|_, chunk| {
            for q in chunk {
                let parts = param.decompose(glam::DQuat::from_array(*q).normalize());
                swing.extend(parts.swing);
                twist.push(parts.twist);
            }
            Ok(())
        })
        .map_err(error)?;
        let swing = numpy::ndarray::Array2::from_shape_vec((twist.len(), 2), swing).expect("two a row");
        Ok((swing.into_pyarray(py), twist.into_pyarray(py)))
    })
}

/// The presets: (name, title) pairs.
#[pyfunction]
fn presets() -> PyResult<Vec<(String, String)>> {
    swingtwist::presets::names()
        .into_iter()
        .map(|n| Ok((n.to_string(), swingtwist::Joint::load(n).map_err(error)?.name)))
        .collect()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Joint>()?;
    m.add_function(wrap_pyfunction!(volume, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(twist_map, m)?)?;
    m.add_function(wrap_pyfunction!(decompose, m)?)?;
    m.add("JointError", m.py().get_type::<JointError>())?;
    Ok(())
}
