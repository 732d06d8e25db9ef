//! Whether a JPEG stream is complete. JPEG decoders fill a scan that ends early with grey and
//! report nothing, so a file cut in half would decode "successfully"; a complete stream runs
//! from its start marker (SOI) through its segments and scans to the end marker (EOI).

/// `Ok` when `bytes` hold a JPEG stream that reaches its EOI marker; otherwise what is wrong.
/// Bytes after EOI (some cameras append data) are ignored.
pub(crate) fn check_complete(bytes: &[u8]) -> Result<(), &'static str> {
    const CUT: &str = "the JPEG data ends before its end-of-image marker (the file is cut short)";
    if !bytes.starts_with(&[0xFF, 0xD8]) {
        return Err("not a JPEG stream (no start-of-image marker)");
    }
    let mut i = 2;
    loop {
        // A marker: one or more 0xFF fill bytes, then its code.
        match bytes.get(i) {
            None => return Err(CUT),
            Some(0xFF) => {}
            Some(_) => {
                return Err("the JPEG data is corrupt (a segment does not start with a marker)");
            }
        }
        while bytes.get(i) == Some(&0xFF) {
            i += 1;
        }
        let Some(&code) = bytes.get(i) else {
            return Err(CUT);
        };
        i += 1;
        match code {
            0xD9 => return Ok(()),
            // Restart markers and TEM stand alone.
            0x01 | 0xD0..=0xD7 => continue,
            _ => {}
        }
        let Some(len) = bytes.get(i..i + 2) else {
            return Err(CUT);
        };
        let len = u16::from_be_bytes([len[0], len[1]]) as usize;
        if len < 2 {
            return Err("the JPEG data is corrupt (a segment length under 2)");
        }
        i += len;
        if i > bytes.len() {
            return Err(CUT);
        }
        if code == 0xDA {
            // Entropy-coded data follows a scan header, up to the first marker that is not a
            // stuffed zero (0xFF00), a restart or fill.
            loop {
                match bytes[i..].iter().position(|&b| b == 0xFF) {
                    None => return Err(CUT),
                    Some(p) => i += p,
                }
                match bytes.get(i + 1) {
                    None => return Err(CUT),
                    Some(0x00 | 0xD0..=0xD7) => i += 2,
                    Some(0xFF) => i += 1,
                    Some(_) => break,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jpeg() -> Vec<u8> {
        let img =
            image::RgbImage::from_fn(64, 48, |x, y| image::Rgb([x as u8 * 4, y as u8 * 5, 90]));
        let mut out = Vec::new();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, 90)
            .encode_image(&img)
            .unwrap();
        out
    }

    #[test]
    fn a_whole_jpeg_is_complete_and_every_cut_is_not() {
        let full = jpeg();
        assert_eq!(check_complete(&full), Ok(()));
        let mut trailing = full.clone();
        trailing.extend_from_slice(b"appended by a camera");
        assert_eq!(check_complete(&trailing), Ok(()));
        for cut in 0..full.len() {
            assert!(
                check_complete(&full[..cut]).is_err(),
                "cut at {cut} of {}",
                full.len()
            );
        }
    }
}
