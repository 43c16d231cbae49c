//! The one reader of every file a parameter names (`model`, `sigma_profile`, `robot`, `rig` and its
//! arms, MujocoPlant's `scene`): only a regular file of at most [`MAX_BYTES`] is read, so that a
//! parameter naming `/dev/zero` cannot exhaust memory and a FIFO cannot block
//! fmi2EnterInitializationMode forever. Every message names the parameter, its value and the path.

use std::io::Read;
use std::path::Path;

/// Largest file a parameter may name: 64 MiB. The largest packed ones are 78 kB (BimanualDmp's
/// skill), 70 kB (SymmetricProMp's), 30 kB (rig_baxter.json), 12 kB (a generated scene); a file is
/// read and parsed whole, so the cap bounds what one fmi2EnterInitializationMode can allocate.
pub const MAX_BYTES: u64 = 64 << 20;

/// Why `path` may not be read, if it is not a regular file of at most [`MAX_BYTES`] (symbolic links
/// followed). The prefix of the message is `param = "value"`.
pub fn check(param: &str, value: &str, path: &Path) -> Result<(), String> {
    let meta =
        std::fs::metadata(path).map_err(|e| format!("{param} = \"{value}\": cannot read {} ({e})", path.display()))?;
    check_meta(param, value, path, &meta)
}

fn check_meta(param: &str, value: &str, path: &Path, meta: &std::fs::Metadata) -> Result<(), String> {
    if !meta.is_file() {
        let kind = if meta.is_dir() { "a directory" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(format!(
            "{param} = \"{value}\" refused: {} is {kind}; it must name a regular file",
            path.display()
        ));
    }
    if meta.len() > MAX_BYTES {
        return Err(format!(
            "{param} = \"{value}\" refused: {} has {} bytes, more than the {MAX_BYTES} bytes (64 MiB) a parameter file may have",
            path.display(),
            meta.len()
        ));
    }
    Ok(())
}

/// The text of `path`, named by the parameter `param` = `value`, after [`check`]. At most
/// [`MAX_BYTES`] + 1 bytes are read even if the file grows meanwhile.
pub fn read(param: &str, value: &str, path: &Path) -> Result<String, String> {
    check(param, value, path)?;
    let cannot = |e: std::io::Error| format!("{param} = \"{value}\": cannot read {} ({e})", path.display());
    let file = std::fs::File::open(path).map_err(cannot)?;
    // The opened file itself, in case the path was replaced after the check.
    check_meta(param, value, path, &file.metadata().map_err(cannot)?)?;
    let mut text = String::new();
    file.take(MAX_BYTES + 1).read_to_string(&mut text).map_err(cannot)?;
    if text.len() as u64 > MAX_BYTES {
        return Err(format!(
            "{param} = \"{value}\" refused: {} grew beyond {MAX_BYTES} bytes while read",
            path.display()
        ));
    }
    Ok(text)
}
