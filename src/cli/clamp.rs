//! `swingtwist clamp`: every orientation of a file moved to the nearest valid one.

use super::args::BatchArgs;
use super::progress::Progress;
use super::report::print_batch;
use super::{evaluator, extension};
use anyhow::{Result, bail};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::path::Path;
use std::time::Instant;
use swingtwist::Joint;
use swingtwist::devices::finish::Precision;
use swingtwist::io::{OrientationReader, QuatWriter, SourceFormat, npy::Dtype};
use swingtwist::summary::{Corrections, StatusCounts};

/// Clamps `batch.input` into `output` (.npy or .csv).
pub fn run(batch: &BatchArgs, output: &Path) -> Result<()> {
    let started = Instant::now();
    // `-` is CSV on standard output.
    let ext = if output == Path::new("-") { "csv".to_string() } else { extension(output) };
    if ext != "npy" && ext != "csv" {
        bail!(
            "--output {}: clamp writes .npy or .csv (or `-`, CSV on standard output); give a path ending in one of them",
            output.display()
        );
    }
    let joint = Joint::load(&batch.joint)?;
    let mut reader = OrientationReader::open(&batch.input)?;
    let evaluator = evaluator(&batch.device)?;
    // float32 input gets float32 output, valid as float32 values; everything else float64.
    let precision = match reader.format() {
        SourceFormat::Npy(Dtype::F32) => Precision::F32,
        _ => Precision::F64,
    };
    let mut writer = match (ext.as_str(), reader.format()) {
        ("csv", SourceFormat::Npy(dtype)) => QuatWriter::csv(output, dtype)?,
        ("csv", SourceFormat::Csv) => QuatWriter::csv(output, Dtype::F64)?,
        (_, SourceFormat::Npy(dtype)) => QuatWriter::npy(output, dtype, reader.rows())?,
        (_, SourceFormat::Csv) => QuatWriter::npy(output, Dtype::F64, reader.rows())?,
    };
    let progress = Progress::new("clamp", reader.rows() as u64);
    let mut counts = StatusCounts::default();
    let mut corrections = Corrections::default();
    // Each chunk's rows kept until their clamps come back (in order), for the corrections.
    let pending = RefCell::new(VecDeque::new());
    let rows = evaluator.chunk_rows();
    let chunks = std::iter::from_fn(|| match reader.next_chunk(rows) {
        Ok(Some(chunk)) => {
            pending.borrow_mut().extend(chunk.iter().copied());
            Some(Ok(chunk))
        }
        Ok(None) => None,
        Err(e) => Some(Err(e)),
    });
    evaluator.clamp_chunks(&joint, chunks, precision, |rows| {
        progress.advance(rows.len() as u64);
        // The summary counts the input's statuses.
        counts.add(rows.iter().map(|c| (c.status, c.singular)));
        let mut pending = pending.borrow_mut();
        for (c, q) in rows.iter().zip(pending.drain(..rows.len())) {
            corrections.add(q, c.q);
        }
        let quats: Vec<[f64; 4]> = rows.iter().map(|c| c.q).collect();
        writer.write(&quats)
    })?;
    writer.commit()?;
    let mut summary = counts.json();
    corrections.report(&mut summary);
    print_batch(summary, &joint, [&batch.input, output], &evaluator, started);
    Ok(())
}
