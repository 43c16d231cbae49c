//! MuJoCo at run time: the library is opened with `dlopen` from a path the caller gives (the
//! MujocoPlant FMU ships `libmujoco.so` in its own `binaries/`), so nothing that links this crate
//! depends on MuJoCo until it asks for it. Struct fields are read at the byte offsets of [`abi`],
//! generated from the pinned headers and checked against them by `tests/abi.rs`; a library of
//! another version is refused at load.
//!
//! Nothing here allocates after [`Model::load`] / [`Data::new`]: stepping, reading and writing
//! state use MuJoCo's own arena and caller-owned buffers.

pub mod abi;
mod data;
mod error;
mod library;
mod log;
mod model;

pub use data::{Data, Warnings};
pub use error::MjError;
pub use library::MuJoCo;
pub use log::{clear as clear_log_message, take as take_log_message};
pub use model::Model;
