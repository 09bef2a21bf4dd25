//! `swingtwist classify`: statuses, margins (and gradients) of a file of orientations, into an
//! .npz.

use super::args::BatchArgs;
use super::progress::Progress;
use super::report::print_batch;
use super::{evaluator, extension};
use anyhow::{Result, bail};
use std::path::Path;
use std::time::Instant;
use swingtwist::io::{ArchiveContents, ClassificationWriter, OrientationReader};
use swingtwist::summary::StatusCounts;
use swingtwist::{Classification, Joint};

/// Classifies `batch.input` into the .npz `output`.
pub fn run(batch: &BatchArgs, output: &Path, contents: ArchiveContents) -> Result<()> {
    let started = Instant::now();
    if extension(output) != "npz" {
        bail!("--output {}: classify writes an .npz archive; give a path ending in .npz", output.display());
    }
    let joint = Joint::load(&batch.joint)?;
    let mut reader = OrientationReader::open(&batch.input)?;
    let evaluator = evaluator(&batch.device)?;
    let mut writer = ClassificationWriter::create(output, reader.rows(), contents)?;
    let progress = Progress::new("classify", reader.rows() as u64);
    let mut counts = StatusCounts::default();
    // Each chunk's statuses and singular flags counted as it is written.
    let mut note = |chunk: &[Classification]| {
        counts.add(chunk.iter().map(|c| (c.status, c.singular)));
        progress.advance(chunk.len() as u64);
    };
    match contents {
        ArchiveContents::StatusOnly => evaluator.status_codes(&joint, &mut reader, |codes| {
            counts.add_codes(codes);
            progress.advance(codes.len() as u64);
            writer.write_codes(codes)
        })?,
        ArchiveContents::Margins => evaluator.classify(&joint, &mut reader, |chunk| {
            note(chunk);
            writer.write(chunk, None)
        })?,
        ArchiveContents::Gradients => evaluator.classify_with_gradients(&joint, &mut reader, |rows| {
            let (classes, gradients): (Vec<Classification>, Vec<swingtwist::Gradients>) = rows.iter().copied().unzip();
            note(&classes);
            writer.write(&classes, Some(&gradients))
        })?,
    };
    writer.commit()?;
    print_batch(counts.json(), &joint, [&batch.input, output], &evaluator, started);
    Ok(())
}
