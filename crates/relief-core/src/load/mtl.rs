//! Wavefront MTL material libraries.
//!
//! Parsed here rather than by `tobj`, which panics on a short colour (`Kd 0.5`, legal MTL
//! meaning grey), keeps texture options (`-bm 0.5 file.png`) inside the file name and reports
//! no line numbers.

use glam::{Vec2, Vec3};

/// Which map statement a texture came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MapKind {
    /// `map_Kd`: albedo.
    Diffuse,
    /// `bump`, `map_Bump`: a height map in the MTL specification, a normal map in practice as
    /// often as not (Blender writes its normal maps there).
    Bump,
    /// `norm`, `map_Kn`: a tangent-space normal map (a common extension).
    Normal,
    /// `disp`: a displacement (height) map.
    Displacement,
    /// `map_d`: opacity, read from `-imfchan`'s channel.
    Opacity,
    /// Any other map (`map_Ks`, `map_Ns`, `map_Ka`, `map_Ke`, `refl`, ...).
    Unsupported,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MapRef {
    pub kind: MapKind,
    /// The statement as written (`map_Bump`), for messages.
    pub keyword: String,
    pub file: String,
    /// `-bm`: bump multiplier.
    pub bump_multiplier: Option<f32>,
    /// `-o` and `-s`: UV offset and scale.
    pub offset: Vec2,
    pub scale: Vec2,
    /// `-imfchan`: the channel a scalar map is read from.
    pub channel: Option<char>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct MtlMaterial {
    pub name: String,
    pub line: usize,
    pub kd: Option<Vec3>,
    pub ks: Option<Vec3>,
    pub ns: Option<f32>,
    /// Opacity: `d`, or `1 − Tr`.
    pub opacity: Option<f32>,
    pub illum: Option<u32>,
    pub maps: Vec<MapRef>,
}

/// Parses a library; errors are `(line, message)`, warnings name their line.
pub(crate) fn parse(text: &str) -> Result<(Vec<MtlMaterial>, Vec<String>), (usize, String)> {
    let mut out: Vec<MtlMaterial> = Vec::new();
    let mut warnings = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        let Some(keyword) = content.split_whitespace().next() else {
            continue;
        };
        let rest = content[keyword.len()..].trim_start();
        if keyword == "newmtl" {
            if rest.is_empty() {
                return Err((line, "newmtl without a name".to_owned()));
            }
            out.push(MtlMaterial {
                name: rest.to_owned(),
                line,
                ..Default::default()
            });
            continue;
        }
        let Some(mat) = out.last_mut() else {
            return Err((line, format!("{keyword} before any newmtl")));
        };
        let number = |s: &str| -> Result<f32, (usize, String)> {
            s.parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| (line, format!("{keyword}: '{s}' is not a number")))
        };
        match keyword {
            "Kd" | "Ks" | "Ka" | "Ke" | "Tf" => {
                let mut words: Vec<&str> = rest.split_whitespace().collect();
                if words.first() == Some(&"spectral") {
                    warnings.push(format!("line {line}: {keyword} spectral is not supported"));
                    continue;
                }
                if words.first() == Some(&"xyz") {
                    warnings.push(format!("line {line}: {keyword} xyz read as RGB"));
                    words.remove(0);
                }
                // `Kd r` alone is legal and means grey.
                let c = match words.as_slice() {
                    [r] => Vec3::splat(number(r)?),
                    [r, g, b] => Vec3::new(number(r)?, number(g)?, number(b)?),
                    _ => {
                        return Err((
                            line,
                            format!("{keyword} needs 1 or 3 numbers, found '{rest}'"),
                        ));
                    }
                };
                match keyword {
                    "Kd" => mat.kd = Some(c),
                    "Ks" => mat.ks = Some(c),
                    _ => {}
                }
            }
            "Ns" => mat.ns = Some(number(rest)?),
            "d" => {
                let v = rest.strip_prefix("-halo").map(str::trim).unwrap_or(rest);
                mat.opacity = Some(number(v)?);
            }
            "Tr" => mat.opacity = Some(1.0 - number(rest)?),
            "illum" => {
                mat.illum = Some(
                    rest.parse()
                        .map_err(|_| (line, format!("illum: '{rest}' is not an integer")))?,
                );
            }
            "Ni" | "sharpness" | "Pr" | "Pm" | "Ps" | "Pc" | "Pcr" | "aniso" | "anisor" => {}
            k if is_map(k) => {
                let kind = match k.to_ascii_lowercase().as_str() {
                    "map_kd" => MapKind::Diffuse,
                    "bump" | "map_bump" => MapKind::Bump,
                    "norm" | "map_kn" => MapKind::Normal,
                    "disp" => MapKind::Displacement,
                    "map_d" => MapKind::Opacity,
                    _ => MapKind::Unsupported,
                };
                let map = parse_map(kind, keyword, rest, line, &mut warnings)?;
                mat.maps.push(map);
            }
            other => warnings.push(format!("line {line}: unknown statement {other} ignored")),
        }
    }
    Ok((out, warnings))
}

fn is_map(keyword: &str) -> bool {
    let k = keyword.to_ascii_lowercase();
    k.starts_with("map_") || matches!(k.as_str(), "bump" | "norm" | "disp" | "decal" | "refl")
}

/// Splits `[options] file name` of a map statement.
fn parse_map(
    kind: MapKind,
    keyword: &str,
    rest: &str,
    line: usize,
    warnings: &mut Vec<String>,
) -> Result<MapRef, (usize, String)> {
    let mut map = MapRef {
        kind,
        keyword: keyword.to_owned(),
        file: String::new(),
        bump_multiplier: None,
        offset: Vec2::ZERO,
        scale: Vec2::ONE,
        channel: None,
        line,
    };
    let mut s = rest.trim_start();
    let next_word = |s: &mut &str| -> Option<String> {
        let t = s.trim_start();
        let end = t.find(char::is_whitespace).unwrap_or(t.len());
        let (w, r) = t.split_at(end);
        *s = r.trim_start();
        (!w.is_empty()).then(|| w.to_owned())
    };
    let is_number = |w: &str| w.parse::<f32>().is_ok_and(f32::is_finite);
    loop {
        let peek = s.split_whitespace().next().unwrap_or("");
        // A negative number is an option's argument, never an option.
        if !peek.starts_with('-') || is_number(peek) {
            break;
        }
        let opt = next_word(&mut s).unwrap_or_default();
        let numbers = |max: usize, s: &mut &str| -> Vec<f32> {
            let mut v = Vec::new();
            while v.len() < max {
                match s.split_whitespace().next() {
                    Some(w) if is_number(w) => {
                        v.push(w.parse().unwrap_or(0.0));
                        next_word(s);
                    }
                    _ => break,
                }
            }
            v
        };
        match opt.as_str() {
            "-bm" => {
                let v = numbers(1, &mut s);
                map.bump_multiplier = Some(
                    *v.first()
                        .ok_or((line, format!("{keyword}: -bm needs a number")))?,
                );
            }
            "-o" | "-s" => {
                let v = numbers(3, &mut s);
                let uv = match v.as_slice() {
                    [u] => Vec2::new(*u, if opt == "-s" { 1.0 } else { 0.0 }),
                    [u, v, ..] => Vec2::new(*u, *v),
                    [] => return Err((line, format!("{keyword}: {opt} needs numbers"))),
                };
                if opt == "-o" {
                    map.offset = uv
                } else {
                    map.scale = uv
                }
            }
            "-t" => {
                numbers(3, &mut s);
                warnings.push(format!("line {line}: {keyword} -t (turbulence) ignored"));
            }
            "-mm" => {
                numbers(2, &mut s);
                warnings.push(format!("line {line}: {keyword} -mm ignored"));
            }
            "-boost" | "-texres" => {
                numbers(1, &mut s);
            }
            "-imfchan" => {
                map.channel = next_word(&mut s).and_then(|w| w.chars().next());
            }
            "-blendu" | "-blendv" | "-cc" | "-clamp" | "-type" => {
                let v = next_word(&mut s).unwrap_or_default();
                if opt == "-clamp" && v == "on" {
                    warnings.push(format!(
                        "line {line}: {keyword} -clamp on ignored (textures repeat)"
                    ));
                }
            }
            other => {
                warnings.push(format!(
                    "line {line}: {keyword}: unknown option {other} ignored"
                ));
            }
        }
    }
    if s.is_empty() {
        return Err((line, format!("{keyword} has no file name")));
    }
    map.file = s.to_owned();
    Ok(map)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_numbers_and_maps_with_options() {
        let text = "# lib\r\nnewmtl brick wall\r\nKd 0.5\r\nKs 0.1 0.2 0.3\r\nNs 64\r\nd 0.5\r\n\
                    map_Kd -o 0.5 0.25 -s 2 2 tex/albedo file.png\r\n\
                    map_Bump -bm 0.3 bump.png\r\nnorm n.png\r\ndisp -imfchan m h.png\r\nmap_d a.png\r\nmap_Ks s.png\r\n";
        let (mats, warnings) = parse(text).unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        let m = &mats[0];
        assert_eq!(m.name, "brick wall");
        assert_eq!(m.kd, Some(Vec3::splat(0.5)));
        assert_eq!(m.ks, Some(Vec3::new(0.1, 0.2, 0.3)));
        assert_eq!(m.ns, Some(64.0));
        assert_eq!(m.opacity, Some(0.5));
        let kinds: Vec<MapKind> = m.maps.iter().map(|m| m.kind).collect();
        use MapKind::*;
        assert_eq!(
            kinds,
            [Diffuse, Bump, Normal, Displacement, Opacity, Unsupported]
        );
        assert_eq!(m.maps[0].file, "tex/albedo file.png");
        assert_eq!(m.maps[0].offset, Vec2::new(0.5, 0.25));
        assert_eq!(m.maps[0].scale, Vec2::new(2.0, 2.0));
        assert_eq!(m.maps[1].bump_multiplier, Some(0.3));
        assert_eq!(m.maps[3].channel, Some('m'));
        assert_eq!(m.maps[3].line, 10);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            parse("Kd 1 1 1").unwrap_err(),
            (1, "Kd before any newmtl".to_owned())
        );
        let e = parse("newmtl a\nKd 1 x 1\n").unwrap_err();
        assert_eq!(e, (2, "Kd: 'x' is not a number".to_owned()));
        let e = parse("newmtl a\nKd 1 1\n").unwrap_err();
        assert_eq!(e.0, 2);
        let e = parse("newmtl a\n\nmap_Kd -bm 2\n").unwrap_err();
        assert_eq!(e, (3, "map_Kd has no file name".to_owned()));
    }
}
