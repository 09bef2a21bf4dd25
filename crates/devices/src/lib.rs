//! swingtwist's devices: everything that evaluates a batch of orientations fast, and the
//! contract between them.
//!
//! - [`shader_abi`]: each stage's uniform and row structs (vec4-sized fields, checked against
//!   naga's layout of the WGSL in tests) and `shader_abi/constants.rs`, every constant the WGSL
//!   and the Rust share, prepended to each stage.
//! - [`gpu`]: the WGSL stages (`shaders/`, one file per stage, shared code by `#import`), their
//!   assembly and the wgpu device, batches and sample streams.
//! - [`twin`]: the f32 twin of the shaders, one file per shared WGSL file, reading like them
//!   (and `status_groups.rs`, its f32 status test eight orientations at a time).
//! - [`kernels`]: the f64 kernels over SIMD lanes (`swingtwist_core::simd`: AVX-512, AVX2, NEON,
//!   scalar), the CPU path chosen at run time.
//! - [`finish`]: the host's finishing of f32 rows (the reference where f32 cannot decide), so
//!   that every device keeps the contract stated once in the README ("The contract on every
//!   device"; the `swingtwist` crate's documentation shows it).
//! - [`tally`]: the reductions every device produces (tallies, comparison counts, volume counts
//!   and their exact merge).
//!
//! It builds on `swingtwist-core`; the `swingtwist` crate chooses among these devices
//! (its `evaluator` and `backend`). The `test-hooks` feature adds what the workspace's tests
//! plant and count (`twin::TwinFaults`, `gpu::Gpu::with_planted_faults`, poisoned outputs);
//! no user's build has it.

#![warn(missing_docs)]

pub mod finish;
pub mod gpu;
pub mod kernels;
pub mod shader_abi;
pub mod tally;
pub mod twin;
