//! The `swingtwist._native` extension: the library's joints, batches and volumes for NumPy
//! arrays. The Python package (`swingtwist/__init__.py`) wraps it: dicts from the JSON strings
//! returned here, keyword defaults, docstrings.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::borrow::Cow;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};
use swingtwist::Classification;
use swingtwist::devices::finish::{Clamped, Precision};
use swingtwist::evaluator::{Device, Evaluator};
use swingtwist::sampling::{Sampler, Shard};
use swingtwist::summary::StatusCounts;
use swingtwist::summary::VolumeCounts;

create_exception!(
    _native,
    JointError,
    PyValueError,
    "A joint file or definition is malformed (the message names the key and line)."
);

fn error(e: swingtwist::Error) -> PyErr {
    use swingtwist::Error as E;
    match e {
        E::JointFile { .. } | E::UnknownJoint { .. } | E::RigFile { .. } => JointError::new_err(e.to_string()),
        E::Gpu(_) | E::CpuPath(_) => PyRuntimeError::new_err(e.to_string()),
        E::Io { .. } | E::Output { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// The evaluator of a device and adapter, made on first use and kept for the process: a GPU's
/// device and pipelines are set up once, not on every call.
fn evaluator(device: &str, adapter: Option<&str>) -> PyResult<Arc<Evaluator>> {
    type Made = Mutex<HashMap<(String, Option<String>), Arc<Evaluator>>>;
    static MADE: OnceLock<Made> = OnceLock::new();
    let key = (device.to_string(), adapter.map(String::from));
    let mut made = MADE.get_or_init(Made::default).lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(e) = made.get(&key) {
        return Ok(e.clone());
    }
    let e = Arc::new(new_evaluator(device, adapter)?);
    made.insert(key, e.clone());
    Ok(e)
}

fn new_evaluator(device: &str, adapter: Option<&str>) -> PyResult<Evaluator> {
    let device: Device = device.parse().map_err(|e: swingtwist::Error| PyValueError::new_err(e.to_string()))?;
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

/// An (N, 4) array's rows as f64 quaternions, a chunk at a time (the device's chunk, so that
/// the working set is bounded): a C-contiguous float64 array read in place, float32 widened a
/// chunk at a time.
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

    /// The rows as f64, `size` a chunk: slices of a float64 array, float32 rows widened a
    /// chunk at a time (on all threads).
    fn chunks(&self, size: usize) -> impl Iterator<Item = Cow<'_, [[f64; 4]]>> + '_ {
        let (wide, narrow) = match self {
            Rows::F64(rows) => (Some(rows.chunks(size)), None),
            Rows::F32(rows) => (None, Some(rows.chunks(size))),
        };
        let widened = |c: &[[f32; 4]]| Cow::Owned(c.par_iter().map(|q| q.map(f64::from)).collect());
        wide.into_iter().flatten().map(Cow::Borrowed).chain(narrow.into_iter().flatten().map(widened))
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
            let mut counts = StatusCounts::default();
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
                let mut first = 0;
                let sink = |classes: &[Classification]| {
                    let end = first + classes.len();
                    let margins =
                        sw.as_mut().zip(tw.as_mut()).map(|(sw, tw)| (&mut sw[first..end], &mut tw[first..end]));
                    counts = counts.merge(scatter(classes, &mut st[first..end], &mut si[first..end], margins));
                    first = end;
                    Ok(())
                };
                let chunks = rows.chunks(evaluator.chunk_rows()).map(Ok);
                py.detach(|| {
                    if status_only {
                        evaluator.status_chunks(joint, chunks, sink)
                    } else {
                        evaluator.classify_chunks(joint, chunks, sink)
                    }
                })
                .map_err(error)?;
            }
            let mut summary = counts.json();
            summary["joint"] = self.joint.name.clone().into();
            evaluator.report_run(&mut summary, started);
            let summary = summary.to_string();
            Ok((status, swing, twist, singular, summary))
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
        with_rows(q, |rows| match rows {
            Rows::F32(_) => clamped(py, &evaluator, &self.joint, &rows, Precision::F32, |v| v as f32),
            Rows::F64(_) => clamped(py, &evaluator, &self.joint, &rows, Precision::F64, |v| v),
        })
    }
}

/// Rows a task of the copies into the result arrays: they are written on all threads, so
/// that neither the copy nor the first touch of the arrays' pages runs on one.
const COPY_ROWS: usize = 1 << 13;

/// `classes` into the arrays of statuses, singular flags and (unless status only) margins;
/// their status counts.
fn scatter(
    classes: &[Classification],
    status: &mut [u8],
    singular: &mut [bool],
    margins: Option<(&mut [f64], &mut [f64])>,
) -> StatusCounts {
    let counted = |c: &[Classification]| {
        let mut counts = StatusCounts::default();
        counts.add(c.iter().map(|c| (c.status, c.singular)));
        counts
    };
    let flags =
        classes.par_chunks(COPY_ROWS).zip(status.par_chunks_mut(COPY_ROWS)).zip(singular.par_chunks_mut(COPY_ROWS));
    match margins {
        Some((swing, twist)) => flags
            .zip(swing.par_chunks_mut(COPY_ROWS))
            .zip(twist.par_chunks_mut(COPY_ROWS))
            .map(|((((c, st), si), sw), tw)| {
                for (k, c) in c.iter().enumerate() {
                    (st[k], si[k], sw[k], tw[k]) = (c.status as u8, c.singular, c.swing_margin, c.twist_margin);
                }
                counted(c)
            })
            .reduce(StatusCounts::default, StatusCounts::merge),
        None => flags
            .map(|((c, st), si)| {
                for (k, c) in c.iter().enumerate() {
                    (st[k], si[k]) = (c.status as u8, c.singular);
                }
                counted(c)
            })
            .reduce(StatusCounts::default, StatusCounts::merge),
    }
}

/// The clamp of `rows` to `precision` in a new (N, 4) array of `T`, each value `narrow`ed.
fn clamped<'py, T: numpy::Element + Copy + Send>(
    py: Python<'py>,
    evaluator: &Evaluator,
    joint: &swingtwist::Joint,
    rows: &Rows,
    precision: Precision,
    narrow: fn(f64) -> T,
) -> PyResult<Bound<'py, PyAny>> {
    let out = PyArray2::<T>::zeros(py, [rows.len(), 4], false);
    {
        let mut w = out.readwrite();
        let flat = w.as_slice_mut().unwrap();
        let mut first = 0;
        let sink = |clamped: &[Clamped]| {
            let end = first + clamped.len();
            flat[4 * first..4 * end].par_chunks_mut(4 * COPY_ROWS).zip(clamped.par_chunks(COPY_ROWS)).for_each(
                |(out, rows)| {
                    for (o, c) in out.as_chunks_mut::<4>().0.iter_mut().zip(rows) {
                        *o = c.q.map(narrow);
                    }
                },
            );
            first = end;
            Ok(())
        };
        let chunks = rows.chunks(evaluator.chunk_rows()).map(Ok);
        py.detach(|| evaluator.clamp_chunks(joint, chunks, precision, sink)).map_err(error)?;
    }
    Ok(out.into_any())
}

/// Seconds that the library call `Joint.classify` (op "classify" or "status") or
/// `Joint.clamp` ("clamp") wraps takes over the whole of `q` (float64) at once, its results
/// kept in Rust: the baseline of the Python benchmark (`python/benchmarks/bench_python.py`),
/// in builds with the `test-hooks` feature only (scripts/test.sh's).
#[cfg(feature = "test-hooks")]
#[pyfunction]
#[pyo3(signature = (joint, q, op, device = "auto", adapter = None))]
fn library_seconds(
    py: Python<'_>,
    joint: &Joint,
    q: &Bound<'_, PyAny>,
    op: &str,
    device: &str,
    adapter: Option<&str>,
) -> PyResult<f64> {
    if !["classify", "status", "clamp"].contains(&op) {
        return Err(PyValueError::new_err(format!("op {op:?}: use \"classify\", \"status\" or \"clamp\"")));
    }
    let evaluator = evaluator(device, adapter)?;
    let j = &joint.joint;
    with_rows(q, |rows| {
        let Rows::F64(rows) = rows else {
            return Err(PyValueError::new_err("the library call takes float64 rows"));
        };
        let started = std::time::Instant::now();
        let done = py
            .detach(|| match op {
                "classify" => evaluator.classify_slice(j, rows).map(|r| r.len()),
                "status" => evaluator.status_slice(j, rows).map(|r| r.len()),
                _ /* "clamp" */ => evaluator.clamp_slice(j, rows, Precision::F64).map(|r| r.len()),
            })
            .map_err(error)?;
        std::hint::black_box(done);
        Ok(started.elapsed().as_secs_f64())
    })
}

fn sampler(name: &str, samples: u64) -> PyResult<(Sampler, u64)> {
    let sampler = Sampler::named(name, samples).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((sampler, sampler.stream_samples(samples)))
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
    let shard = Shard::new(k, n).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let (sampler, samples) = sampler(sampler_name, samples)?;
    let evaluator = evaluator(device, adapter)?;
    let range = shard.range(samples);
    let j = &joint.joint;
    let tallies = py.detach(|| evaluator.volume(j, sampler, seed, range.clone(), |_| {})).map_err(error)?;
    let total = range.end - range.start;
    let counts = VolumeCounts::of_run(j, sampler, seed, samples, range, tallies);
    let mut summary = swingtwist::summary::volume_run(&counts, shard);
    summary["samples_per_s"] = (total as f64 / started.elapsed().as_secs_f64()).into();
    evaluator.report_run(&mut summary, started);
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
    Ok(swingtwist::summary::merged(&merged).to_string())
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
    let mut summary = swingtwist::summary::comparison(&comparison, [ja, jb], sampler, seed);
    evaluator.report_run(&mut summary, started);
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
        // Float32 rows widened 65,536 at a time.
        for chunk in rows.chunks(1 << 16) {
            for q in chunk.iter() {
                let parts = param.decompose(glam::DQuat::from_array(*q).normalize());
                swing.extend(parts.swing);
                twist.push(parts.twist);
            }
        }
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
    #[cfg(feature = "test-hooks")]
    m.add_function(wrap_pyfunction!(library_seconds, m)?)?;
    m.add("JointError", m.py().get_type::<JointError>())?;
    Ok(())
}
