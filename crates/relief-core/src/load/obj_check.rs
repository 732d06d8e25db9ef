//! The pass over an OBJ file's face lines that runs before `tobj` sees them.
//!
//! It checks every index against the vertices defined (relative indices against those defined
//! so far), so that a bad index is an error naming its line and never reaches `tobj`, whose
//! index arithmetic overflows on some (`f 1/-5 …` in a file with 2 texture coordinates). It
//! works on bytes: it is on the load path of every OBJ, and `str::split_whitespace` with
//! `str::parse` made it a third of the load time of a million-triangle file.

use super::LoadError;

const KINDS: [&str; 3] = ["position", "texture coordinate", "normal"];

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
}

fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| is_space(b)).filter(|w| !w.is_empty())
}

/// A decimal integer with an optional sign; `None` for anything else (or over 18 digits).
fn parse_index(s: &[u8]) -> Option<i64> {
    let (negative, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v = 0i64;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (d - b'0') as i64;
    }
    Some(if negative { -v } else { v })
}

/// Checks one `v/vt/vn` corner of a face against the counts so far.
fn check_corner(
    corner: &[u8],
    counts: &[usize; 3],
    highest: &mut [(usize, usize); 3],
    line: usize,
) -> Result<(), String> {
    let shown = || String::from_utf8_lossy(corner).into_owned();
    for (k, part) in corner.split(|&b| b == b'/').enumerate() {
        if k > 2 {
            return Err(format!("face vertex '{}' has more than 3 parts", shown()));
        }
        if part.is_empty() {
            if k == 0 {
                return Err(format!("face vertex '{}' has no position", shown()));
            }
            continue;
        }
        let Some(v) = parse_index(part) else {
            let part = String::from_utf8_lossy(part);
            return Err(format!(
                "face vertex '{}': '{part}' is not an index",
                shown()
            ));
        };
        let n = counts[k];
        if v == 0 || (v < 0 && v.unsigned_abs() > n as u64) {
            return Err(format!(
                "{} index {v} is out of range ({n} defined so far)",
                KINDS[k]
            ));
        }
        if v > 0 && v as usize > highest[k].0 {
            highest[k] = (v as usize, line);
        }
    }
    Ok(())
}

/// Checks the indices of every `f` and `l` line, and lists the `usemtl` statements with their
/// lines (for warnings about materials that do not exist).
pub(crate) fn check_faces(text: &str, file: &str) -> Result<Vec<(usize, String)>, LoadError> {
    let mut counts = [0usize; 3];
    // Highest absolute index of each kind, and its line: checked once the totals are known.
    let mut highest = [(0usize, 0usize); 3];
    let mut usemtl = Vec::new();
    let err = |line: usize, message: String| LoadError::Invalid {
        file: file.to_owned(),
        element: format!("line {line}"),
        message,
    };
    // `str::split` finds line ends with memchr; a byte predicate was the slowest part here.
    for (i, raw) in text.split('\n').map(str::as_bytes).enumerate() {
        let line = i + 1;
        // Vertex lines are most of a file: count them without splitting them into words.
        if let [b'v', second, ..] = raw {
            match second {
                b if is_space(*b) => counts[0] += 1,
                b't' if raw.get(2).is_none_or(|&b| is_space(b)) => counts[1] += 1,
                b'n' if raw.get(2).is_none_or(|&b| is_space(b)) => counts[2] += 1,
                _ => {}
            }
            continue;
        }
        let mut w = words(raw);
        let keyword = w.next().unwrap_or(b"");
        match keyword {
            b"v" => counts[0] += 1,
            b"vt" => counts[1] += 1,
            b"vn" => counts[2] += 1,
            b"usemtl" => {
                let name = String::from_utf8_lossy(raw)
                    .trim()
                    .strip_prefix("usemtl")
                    .unwrap_or("")
                    .trim()
                    .to_owned();
                usemtl.push((line, name));
            }
            b"f" | b"l" => {
                let mut corners = 0;
                for corner in w {
                    corners += 1;
                    check_corner(corner, &counts, &mut highest, line).map_err(|m| err(line, m))?;
                }
                if keyword == b"f" && corners < 3 {
                    return Err(err(line, format!("face with {corners} vertices")));
                }
            }
            _ => {}
        }
    }
    for k in 0..3 {
        let (v, line) = highest[k];
        if v > counts[k] {
            return Err(err(
                line,
                format!(
                    "{} index {v} is out of range ({} defined)",
                    KINDS[k], counts[k]
                ),
            ));
        }
    }
    Ok(usemtl)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_indices_are_checked_with_their_line() {
        let ok = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\r\nf -3 -2 -1\nl 1 +2\n";
        assert!(check_faces(ok, "a.obj").is_ok());
        let e = check_faces("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "a.obj").unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.obj: line 4: position index 4 is out of range (3 defined)"
        );
        let e = check_faces("v 0 0 0\nf -2 1 1\nv 1 0 0\n", "a.obj").unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.obj: line 2: position index -2 is out of range (1 defined so far)"
        );
        let e = check_faces("v 0 0 0\nf 1/1 1 1\n", "a.obj").unwrap_err();
        assert!(
            e.to_string()
                .contains("texture coordinate index 1 is out of range"),
            "{e}"
        );
        let e = check_faces("v 0 0 0\nvt 0 0\nl 1/1 1/-2\n", "a.obj").unwrap_err();
        assert!(
            e.to_string()
                .contains("line 3: texture coordinate index -2"),
            "{e}"
        );
        let e = check_faces("v 0 0 0\nf 0 1 1\n", "a.obj").unwrap_err();
        assert!(
            e.to_string().starts_with("a.obj: line 2: position index 0"),
            "{e}"
        );
        let e = check_faces("v 0 0 0\nf 1 1 -9223372036854775808\n", "a.obj").unwrap_err();
        assert!(
            e.to_string()
                .contains("'-9223372036854775808' is not an index"),
            "{e}"
        );
        let e = check_faces("v 0 0 0\nf 1 1 -999999999999999999\n", "a.obj").unwrap_err();
        assert!(
            e.to_string()
                .contains("index -999999999999999999 is out of range"),
            "{e}"
        );
        let e = check_faces("v 0 0 0\nf 1 1\n", "a.obj").unwrap_err();
        assert!(e.to_string().contains("face with 2 vertices"), "{e}");
        let e = check_faces("v 0 0 0\nf 1/2/3/4 1 1\n", "a.obj").unwrap_err();
        assert!(e.to_string().contains("has more than 3 parts"), "{e}");
        let names = check_faces("usemtl  brick wall \r\n", "a.obj").unwrap();
        assert_eq!(names, [(1, "brick wall".to_owned())]);
    }
}
