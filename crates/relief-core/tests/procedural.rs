//! Generated materials: deterministic, seamless, sane maps at any size.

use relief_core::procedural::{ProceduralKind, generate};
use relief_core::{ColorSpace, Texels, Texture};

/// Mean |difference| between column `a` and column `b` of red, over all rows.
fn column_gap(t: &Texture, a: u32, b: u32) -> f32 {
    (0..t.height)
        .map(|r| (t.texel_raw(a, r).x - t.texel_raw(b, r).x).abs())
        .sum::<f32>()
        / t.height as f32
}

fn row_gap(t: &Texture, a: u32, b: u32) -> f32 {
    (0..t.width)
        .map(|c| (t.texel_raw(c, a).x - t.texel_raw(c, b).x).abs())
        .sum::<f32>()
        / t.width as f32
}

/// Whether the wrap-around step (last column to first, last row to first) looks like any other
/// step between neighbours: no larger than the largest step between interior neighbours.
fn seamless(t: &Texture) -> Result<(), String> {
    let (w, h) = (t.width, t.height);
    let max_col = (0..w - 1)
        .map(|c| column_gap(t, c, c + 1))
        .fold(0.0, f32::max);
    let max_row = (0..h - 1).map(|r| row_gap(t, r, r + 1)).fold(0.0, f32::max);
    let (seam_x, seam_y) = (column_gap(t, w - 1, 0), row_gap(t, h - 1, 0));
    if seam_x > max_col * 1.05 + 1e-4 || seam_y > max_row * 1.05 + 1e-4 {
        return Err(format!(
            "{}: seams {seam_x:.4}/{seam_y:.4} vs largest interior steps {max_col:.4}/{max_row:.4}",
            t.name
        ));
    }
    Ok(())
}

/// The texture without its last `k` columns and rows: the same content, no longer tiling.
fn cropped(t: &Texture, k: u32) -> Texture {
    let (w, h) = (t.width - k, t.height - k);
    let mut v = Vec::new();
    for r in 0..h {
        for c in 0..w {
            v.extend(
                t.texel_raw(c, r)
                    .to_array()
                    .map(|x| (x * 65535.0).round() as u16),
            );
        }
    }
    Texture::from_rgba16(format!("{} cropped", t.name), w, h, v, ColorSpace::Linear).unwrap()
}

#[test]
fn same_seed_same_bytes_other_seed_other_bytes() {
    for kind in ProceduralKind::ALL {
        let a = generate(kind, 96, 42);
        let b = generate(kind, 96, 42);
        assert_eq!(a, b, "{kind}");
        let c = generate(kind, 96, 43);
        assert_ne!(
            a.albedo.texels, c.albedo.texels,
            "{kind}: seed changes nothing in albedo"
        );
        assert_ne!(
            a.height.texels, c.height.texels,
            "{kind}: seed changes nothing in height"
        );
    }
}

#[test]
fn every_map_tiles_and_the_check_catches_a_seam() {
    for kind in ProceduralKind::ALL {
        let m = generate(kind, 160, 5);
        for t in [&m.height, &m.albedo, &m.normal] {
            seamless(t).unwrap_or_else(|e| panic!("{kind}: {e}"));
        }
        // The control: the same map cropped no longer tiles, and the check says so. (Rivet
        // plates are left out: flat steel meets flat steel across almost any cut.)
        if kind != ProceduralKind::Rivets {
            assert!(
                seamless(&cropped(&m.height, 23)).is_err(),
                "{kind}: a cropped map passed as seamless"
            );
        }
    }
}

#[test]
fn maps_have_the_right_spaces_precision_and_relief() {
    for kind in ProceduralKind::ALL {
        let m = generate(kind, 128, 1);
        assert_eq!(m.albedo.color_space, ColorSpace::Srgb);
        assert_eq!(m.height.color_space, ColorSpace::Linear);
        assert_eq!(m.normal.color_space, ColorSpace::Linear);
        assert!(
            matches!(m.height.texels, Texels::Rgba16(_)),
            "{kind}: height not 16-bit"
        );
        let heights: Vec<f32> = (0..128 * 128).map(|i| m.height.texels.raw(i).x).collect();
        let (lo, hi) = heights
            .iter()
            .fold((1.0f32, 0.0f32), |(a, b), &h| (a.min(h), b.max(h)));
        assert!(
            lo < 0.2 && hi > 0.6,
            "{kind}: heights {lo}..{hi} are not recessed and raised"
        );
        // Mortar, grout, gaps and seams are low; most of the surface is not.
        let low = heights.iter().filter(|&&h| h < 0.25).count() as f32 / heights.len() as f32;
        assert!(
            (0.005..0.4).contains(&low),
            "{kind}: {low} of the surface is recessed"
        );
        let n = m.normal.texel_value(17, 33).truncate() * 2.0 - 1.0;
        assert!(
            (n.length() - 1.0).abs() < 0.01,
            "{kind}: normal length {}",
            n.length()
        );
        assert!(m.strength > 0.0);
    }
}

#[test]
fn bricks_vary_in_colour() {
    let m = generate(ProceduralKind::Bricks, 256, 9);
    // Sample the middle of every brick of the first rows: the reds must not all be alike.
    let reds: Vec<u8> = (0..4).map(|b| m.albedo.texel(b * 64 + 32, 13)[0]).collect();
    let spread = reds.iter().max().unwrap() - reds.iter().min().unwrap();
    assert!(spread > 8, "brick reds {reds:?}");
}

#[test]
fn any_size_works() {
    for size in [0, 1, 2, 3, 17] {
        let m = generate(ProceduralKind::Cobblestones, size, 3);
        assert_eq!(m.normal.width, size.max(1));
        assert_eq!(m.albedo.height, size.max(1));
    }
}
