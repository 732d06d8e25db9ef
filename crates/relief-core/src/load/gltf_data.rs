//! glTF's binary side: the GLB container, buffers (GLB chunk, data URI or file) and accessors.
//!
//! The `gltf` crate parses and validates the JSON, but its own importer and accessor readers
//! trust byte counts (a short buffer or a header shorter than 12 bytes makes them slice out of
//! range and panic) and read files wherever a URI points. These readers check every offset,
//! stride and count against the bytes actually present before touching them.

use gltf::accessor::{DataType, Dimensions};

use super::LoadError;
use super::paths::{AssetRoot, percent_decode};

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;
/// An accessor without a buffer view is all zeros; its count is then bounded only by this.
const MAX_ZERO_ELEMENTS: usize = 1 << 26;

/// Splits a `.glb` into its JSON chunk and its optional BIN chunk.
pub(crate) fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), String> {
    let word = |at: usize| -> Option<u32> {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    if bytes.len() < 12 || &bytes[..4] != GLB_MAGIC {
        return Err(format!(
            "not a binary glTF file ({} bytes, no glTF header)",
            bytes.len()
        ));
    }
    let version = word(4).unwrap_or(0);
    if version != 2 {
        return Err(format!(
            "binary glTF version {version} is not supported (only 2)"
        ));
    }
    let declared = word(8).unwrap_or(0) as usize;
    if declared > bytes.len() {
        return Err(format!(
            "truncated .glb: its header declares {declared} bytes but the file has {}",
            bytes.len()
        ));
    }
    let bytes = &bytes[..declared.max(12)];
    let mut at = 12;
    let mut json = None;
    let mut bin = None;
    while at < bytes.len() {
        let (Some(len), Some(kind)) = (word(at), word(at + 4)) else {
            return Err(format!(
                "truncated .glb: chunk header at byte {at} is cut off"
            ));
        };
        let start = at + 8;
        let end = start
            .checked_add(len as usize)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated .glb: chunk at byte {at} declares {len} bytes, only {} remain",
                    bytes.len().saturating_sub(start)
                )
            })?;
        match kind {
            CHUNK_JSON if json.is_none() && at == 12 => json = Some(&bytes[start..end]),
            CHUNK_BIN if bin.is_none() && json.is_some() => bin = Some(&bytes[start..end]),
            CHUNK_JSON | CHUNK_BIN => {
                return Err(format!("misplaced or repeated chunk at byte {at}"));
            }
            _ => {} // Unknown chunks must be ignored.
        }
        // Chunks are 4-byte aligned; a sloppy writer that did not pad still loads.
        at = end.next_multiple_of(4).max(end);
    }
    let json = json.ok_or("binary glTF has no JSON chunk")?;
    Ok((json, bin))
}

/// Decodes standard base64 (padding optional, ASCII whitespace ignored).
pub(crate) fn base64_decode(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let mut acc = 0u32;
    let mut bits = 0;
    let mut padding = false;
    for (i, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => {
                padding = true;
                continue;
            }
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return Err(format!("invalid base64 character at {i}")),
        };
        if padding {
            return Err(format!("base64 data continues after padding at {i}"));
        }
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// The payload of a `data:` URI, or `None` for any other URI.
pub(crate) fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    Some(match rest.split_once(',') {
        Some((meta, payload)) if meta.ends_with(";base64") => base64_decode(payload),
        Some((_, payload)) => percent_decode(payload).map(String::into_bytes),
        None => Err("data URI has no ',' before its payload".to_owned()),
    })
}

/// Bytes named by a glTF URI: a data URI, or a file inside the asset folder.
pub(crate) fn read_uri(
    uri: &str,
    file: &std::path::Path,
    root: &AssetRoot,
    what: &'static str,
    element: &str,
) -> Result<Vec<u8>, LoadError> {
    let shown = || file.display().to_string();
    if let Some(data) = data_uri(uri) {
        return data.map_err(|message| LoadError::Invalid {
            file: shown(),
            element: element.to_owned(),
            message,
        });
    }
    let scheme = uri.split_once(':').map(|(s, _)| s).filter(|s| {
        s.len() > 1
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
    });
    if let Some(scheme) = scheme {
        return Err(LoadError::Invalid {
            file: shown(),
            element: element.to_owned(),
            message: format!(
                "URI scheme {scheme}: is not supported (only relative paths and data URIs)"
            ),
        });
    }
    let decoded = percent_decode(uri).map_err(|message| LoadError::Invalid {
        file: shown(),
        element: element.to_owned(),
        message,
    })?;
    let path = root.resolve(file, &decoded, what)?;
    root.read(&path, &shown())
}

/// The bytes of one buffer view, checked against the buffer's data.
fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [Vec<u8>]) -> Result<&'b [u8], String> {
    let b = view.buffer().index();
    let data = buffers
        .get(b)
        .ok_or_else(|| format!("buffer {b} is not loaded"))?;
    let (offset, length) = (view.offset(), view.length());
    offset
        .checked_add(length)
        .and_then(|end| data.get(offset..end))
        .ok_or_else(|| {
            format!(
                "buffer view {} needs bytes {offset}..{} of buffer {b}, which has {}",
                view.index(),
                offset.saturating_add(length),
                data.len()
            )
        })
}

/// Checks that `count` elements of `elem` bytes, `stride` apart from `offset`, fit in `len`.
fn check_span(
    what: &str,
    len: usize,
    offset: usize,
    stride: usize,
    count: usize,
    elem: usize,
) -> Result<(), String> {
    if count == 0 {
        return Ok(());
    }
    let end = stride
        .checked_mul(count - 1)
        .and_then(|s| s.checked_add(offset))
        .and_then(|s| s.checked_add(elem));
    match end {
        Some(end) if end <= len => Ok(()),
        _ => Err(format!(
            "{what}: {count} elements of {elem} bytes (stride {stride}, offset {offset}) \
             overrun its buffer view of {len} bytes"
        )),
    }
}

fn component(data: &[u8], ty: DataType, normalized: bool) -> f32 {
    match (ty, normalized) {
        (DataType::F32, _) => f32::from_le_bytes([data[0], data[1], data[2], data[3]]),
        (DataType::U8, false) => data[0] as f32,
        (DataType::U8, true) => data[0] as f32 / 255.0,
        (DataType::I8, false) => data[0] as i8 as f32,
        (DataType::I8, true) => (data[0] as i8 as f32 / 127.0).max(-1.0),
        (DataType::U16, false) => u16::from_le_bytes([data[0], data[1]]) as f32,
        (DataType::U16, true) => u16::from_le_bytes([data[0], data[1]]) as f32 / 65535.0,
        (DataType::I16, false) => i16::from_le_bytes([data[0], data[1]]) as f32,
        (DataType::I16, true) => {
            (i16::from_le_bytes([data[0], data[1]]) as f32 / 32767.0).max(-1.0)
        }
        (DataType::U32, _) => u32::from_le_bytes([data[0], data[1], data[2], data[3]]) as f32,
    }
}

fn dims_len(d: Dimensions) -> Option<usize> {
    match d {
        Dimensions::Scalar => Some(1),
        Dimensions::Vec2 => Some(2),
        Dimensions::Vec3 => Some(3),
        Dimensions::Vec4 => Some(4),
        // Only float matrices read as 16 components: narrower ones pad their columns.
        Dimensions::Mat4 => Some(16),
        _ => None,
    }
}

/// An accessor's elements as raw bytes, tightly packed (`count × element size`), whatever
/// their type; for copying attributes relief does not interpret. Sparse accessors are refused.
pub(crate) fn read_elements(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> Result<(Vec<u8>, usize), String> {
    let name = format!("accessor {}", acc.index());
    let elem = acc.size();
    let count = acc.count();
    if acc.sparse().is_some() {
        return Err(format!("{name} is sparse"));
    }
    let Some(view) = acc.view() else {
        if count > MAX_ZERO_ELEMENTS {
            return Err(format!("{name}: {count} elements without a buffer view"));
        }
        return Ok((vec![0; count * elem], elem));
    };
    let data = view_bytes(&view, buffers)?;
    let stride = view.stride().unwrap_or(elem);
    check_span(&name, data.len(), acc.offset(), stride, count, elem)?;
    let mut out = Vec::with_capacity(count * elem);
    for i in 0..count {
        let at = acc.offset() + i * stride;
        out.extend_from_slice(&data[at..at + elem]);
    }
    Ok((out, elem))
}

/// Reads a float accessor of `N` components (integer types are converted, normalised or not,
/// as glTF and `KHR_mesh_quantization` define), sparse substitutions included.
pub(crate) fn read_floats<const N: usize>(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> Result<Vec<[f32; N]>, String> {
    let name = format!("accessor {}", acc.index());
    if dims_len(acc.dimensions()) != Some(N) {
        return Err(format!(
            "{name} is {:?}, expected {N} components",
            acc.dimensions()
        ));
    }
    let (ty, normalized) = (acc.data_type(), acc.normalized());
    let csize = ty.size();
    let elem = csize * N;
    let decode = |bytes: &[u8]| -> [f32; N] {
        std::array::from_fn(|c| component(&bytes[c * csize..], ty, normalized))
    };
    let count = acc.count();
    let mut out = match acc.view() {
        Some(view) => {
            let data = view_bytes(&view, buffers).map_err(|e| format!("{name}: {e}"))?;
            let stride = view.stride().unwrap_or(elem);
            if stride < elem {
                return Err(format!(
                    "{name}: stride {stride} is shorter than its {elem}-byte elements"
                ));
            }
            check_span(&name, data.len(), acc.offset(), stride, count, elem)?;
            (0..count)
                .map(|i| decode(&data[acc.offset() + i * stride..]))
                .collect::<Vec<_>>()
        }
        None if count <= MAX_ZERO_ELEMENTS => vec![[0.0; N]; count],
        None => return Err(format!("{name}: {count} elements without data")),
    };
    if let Some(sparse) = acc.sparse() {
        let targets = sparse_indices(&name, &sparse, buffers, count)?;
        let values = sparse.values();
        let data = view_bytes(&values.view(), buffers).map_err(|e| format!("{name}: {e}"))?;
        check_span(
            &name,
            data.len(),
            values.offset(),
            elem,
            targets.len(),
            elem,
        )?;
        for (k, &t) in targets.iter().enumerate() {
            out[t as usize] = decode(&data[values.offset() + k * elem..]);
        }
    }
    Ok(out)
}

fn sparse_indices(
    name: &str,
    sparse: &gltf::accessor::sparse::Sparse,
    buffers: &[Vec<u8>],
    count: usize,
) -> Result<Vec<u32>, String> {
    use gltf::accessor::sparse::IndexType;
    let idx = sparse.indices();
    let data = view_bytes(&idx.view(), buffers).map_err(|e| format!("{name}: {e}"))?;
    let size = idx.index_type().size();
    check_span(name, data.len(), idx.offset(), size, sparse.count(), size)?;
    (0..sparse.count())
        .map(|k| {
            let b = &data[idx.offset() + k * size..];
            let i = match idx.index_type() {
                IndexType::U8 => b[0] as u32,
                IndexType::U16 => u16::from_le_bytes([b[0], b[1]]) as u32,
                IndexType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            };
            if (i as usize) < count {
                Ok(i)
            } else {
                Err(format!(
                    "{name}: sparse index {i} is out of range (count {count})"
                ))
            }
        })
        .collect()
}

/// Reads an index accessor (unsigned 8, 16 or 32-bit scalars).
pub(crate) fn read_indices(acc: &gltf::Accessor, buffers: &[Vec<u8>]) -> Result<Vec<u32>, String> {
    let name = format!("index accessor {}", acc.index());
    if acc.dimensions() != Dimensions::Scalar {
        return Err(format!(
            "{name} is {:?}, expected scalars",
            acc.dimensions()
        ));
    }
    let ty = acc.data_type();
    if !matches!(ty, DataType::U8 | DataType::U16 | DataType::U32) {
        return Err(format!(
            "{name} has component type {ty:?}, expected an unsigned integer"
        ));
    }
    if acc.sparse().is_some() {
        // Sparse index buffers are legal but never written in practice; reading them as
        // floats would round indices above 2^24.
        let f = read_floats::<1>(acc, buffers)?;
        return Ok(f.into_iter().map(|[v]| v as u32).collect());
    }
    let size = ty.size();
    let count = acc.count();
    let Some(view) = acc.view() else {
        return Err(format!("{name} has no buffer view"));
    };
    let data = view_bytes(&view, buffers).map_err(|e| format!("{name}: {e}"))?;
    let stride = view.stride().unwrap_or(size).max(size);
    check_span(&name, data.len(), acc.offset(), stride, count, size)?;
    let at = |i: usize| &data[acc.offset() + i * stride..];
    Ok(match ty {
        DataType::U8 => (0..count).map(|i| at(i)[0] as u32).collect(),
        DataType::U16 => (0..count)
            .map(|i| u16::from_le_bytes([at(i)[0], at(i)[1]]) as u32)
            .collect(),
        _ => (0..count)
            .map(|i| {
                let b = at(i);
                u32::from_le_bytes([b[0], b[1], b[2], b[3]])
            })
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trip_and_errors() {
        assert_eq!(base64_decode("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(base64_decode("aGVsbG8").unwrap(), b"hello");
        assert_eq!(base64_decode("AAEC/w==").unwrap(), [0, 1, 2, 255]);
        assert!(base64_decode("aGV*bG8=").is_err());
        assert!(base64_decode("aG==Vs").is_err());
    }

    #[test]
    fn glb_headers_are_checked_before_use() {
        assert!(split_glb(b"glTF").unwrap_err().contains("no glTF header"));
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(1000u32.to_le_bytes());
        assert!(split_glb(&glb).unwrap_err().contains("declares 1000 bytes"));
        // A header claiming fewer than 12 bytes must not underflow.
        glb.truncate(8);
        glb.extend(3u32.to_le_bytes());
        assert!(split_glb(&glb).unwrap_err().contains("no JSON chunk"));
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(24u32.to_le_bytes());
        glb.extend(100u32.to_le_bytes());
        glb.extend(CHUNK_JSON.to_le_bytes());
        glb.extend(b"{}  ");
        assert!(split_glb(&glb).unwrap_err().contains("declares 100 bytes"));
    }

    #[test]
    fn spans_that_overflow_are_errors() {
        assert!(check_span("a", 10, 0, 4, 3, 4).is_err());
        assert!(check_span("a", 12, 0, 4, 3, 4).is_ok());
        assert!(check_span("a", 12, 0, usize::MAX, 3, 4).is_err());
        assert!(check_span("a", 0, 5, 4, 0, 4).is_ok());
    }
}
