//! Reading orientation files (.npy, CSV) in chunks and writing results (.npz, .npy, CSV) as
//! they come, so that memory stays bounded whatever the number of rows. Outputs are written
//! to a temporary file beside the destination and renamed into place when complete: a failed
//! run leaves nothing behind, and an existing file at the destination survives it; an
//! interrupted one can remove what it had begun ([`remove_partial_outputs`]).

mod atomic;
pub mod csv;
pub mod npy;
pub mod npz;
mod reader;
mod writers;

pub use atomic::remove_partial_outputs;
pub use csv::row_place;

pub use npy::NativeRows;
pub use reader::{OrientationReader, SourceFormat, read_orientations};
pub use writers::{ArchiveContents, ClassificationWriter, QuatWriter, TextWriter, write_bytes, write_text};
