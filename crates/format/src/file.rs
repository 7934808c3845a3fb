//! Packing files on disk: their bytes, gunzipped where they are gzip; atomic writes.

use std::io::{Read, Write};
use std::path::Path;

use crate::error::FormatError;

/// The two bytes a gzip stream starts with.
const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// The bytes of a packing file, gunzipped if they are gzip (told by the magic bytes, not
/// the name: the shipped packings in results/packings/ are `.json.gz`).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, FormatError> {
    let raw = std::fs::read(path).map_err(|source| FormatError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if !raw.starts_with(&GZIP_MAGIC) {
        return Ok(raw);
    }
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(&raw[..])
        .read_to_end(&mut out)
        .map_err(|source| FormatError::Gzip {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(out)
}

/// Writes a file through a temporary sibling (`NAME.EXT.tmp`) and a rename: never
/// half-written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}
