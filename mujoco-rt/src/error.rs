use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum MjError {
    #[error("cannot open the MuJoCo library {path}: {reason}")]
    Open { path: PathBuf, reason: String },
    #[error("the MuJoCo library {path} lacks the function {symbol}: {reason}")]
    Symbol { path: PathBuf, symbol: &'static str, reason: String },
    #[error("the MuJoCo library {path} is version {found}, this build reads the memory layout of version {expected}")]
    Version { path: PathBuf, found: i32, expected: i32 },
    #[error("MuJoCo cannot load the scene {path}: {message}")]
    Scene { path: PathBuf, message: String },
    #[error("MuJoCo cannot allocate the simulation data of {path}")]
    Data { path: PathBuf },
}
