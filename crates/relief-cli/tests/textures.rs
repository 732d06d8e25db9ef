//! `relief procedural`, `relief bake` and `relief doctor` as a user runs them.

mod common;

use common::{relief, text};

#[test]
fn procedural_then_bake_then_doctor() {
    let dir = tempfile::tempdir().unwrap();
    let o = relief(
        dir.path(),
        &[
            "procedural",
            "cobblestones",
            "--size",
            "128",
            "--seed",
            "7",
            "-o",
            "mat",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    for map in ["albedo", "height", "normal"] {
        let img = image::open(dir.path().join(format!("mat/cobblestones_{map}.png"))).unwrap();
        assert_eq!((img.width(), img.height()), (128, 128), "{map}");
    }
    let height = image::open(dir.path().join("mat/cobblestones_height.png")).unwrap();
    assert!(
        matches!(height, image::DynamicImage::ImageLuma16(_)),
        "height must be 16-bit grey"
    );

    let o = relief(
        dir.path(),
        &[
            "bake",
            "mat/cobblestones_height.png",
            "-o",
            "n.png",
            "--strength",
            "5",
            "--kernel",
            "sobel",
            "--convention",
            "dx",
            "--bits",
            "16",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.starts_with("wrote n.png (128×128, sobel kernel, strength 5, DirectX, 16-bit)"),
        "{out}"
    );
    assert!(matches!(
        image::open(dir.path().join("n.png")).unwrap(),
        image::DynamicImage::ImageRgb16(_)
    ));

    let o = relief(dir.path(), &["doctor", "n.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.starts_with("n.png (as a normal map):\n"), "{out}");
    assert!(out.contains("ok: convention DirectX (green down)"), "{out}");

    let o = relief(
        dir.path(),
        &[
            "bake",
            "n.png",
            "-o",
            "h.png",
            "--to-height",
            "--convention",
            "dx",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("bake it back with --depth "),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn doctor_succeeds_on_bad_maps_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let narrow = image::GrayImage::from_fn(32, 32, |x, _| image::Luma([100 + (x as u8)]));
    narrow.save(dir.path().join("narrow.png")).unwrap();
    let o = relief(dir.path(), &["doctor", "narrow.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("(as a height map)"), "{out}");
    assert!(out.contains("warning: heights span only"), "{out}");
    let o = relief(dir.path(), &["doctor", "narrow.png", "--role", "normal"]);
    assert!(o.status.success());
    assert!(
        text(&o.stdout).contains("warning: red, green and blue are equal"),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn errors_are_one_line_and_fail() {
    let dir = tempfile::tempdir().unwrap();
    image::GrayImage::new(4, 4)
        .save(dir.path().join("h.png"))
        .unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &["bake", "h.png", "-o", "./h.png"],
            "refusing to overwrite the input ./h.png with the output",
        ),
        (
            &["bake", "missing.png", "-o", "n.png"],
            "cannot read texture missing.png: No such file",
        ),
        (
            &["doctor", "nothing.png"],
            "cannot read texture nothing.png",
        ),
    ];
    for (args, want) in cases {
        let o = relief(dir.path(), args);
        assert!(!o.status.success(), "{args:?} succeeded");
        let err = text(&o.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{args:?}: {err}"
        );
    }
    assert!(!dir.path().join("n.png").exists());
}

/// `bake --cone` writes level 0 of the cone map the renderer builds: R the height as read,
/// G and B the stored cone and local bound of `relief_core::texture::cone`.
#[test]
fn bake_cone_writes_the_renderer_s_cone_map() {
    use relief_core::texture::cone::ConeMap;
    use relief_core::texture::{Texture, TextureRole};
    let dir = tempfile::tempdir().unwrap();
    // A raised square on a floor: wide cones on top, narrow ones at its foot.
    let img = image::GrayImage::from_fn(32, 32, |x, y| {
        let inside = (10..20).contains(&x) && (12..18).contains(&y);
        image::Luma([if inside { 230 } else { 40 }])
    });
    img.save(dir.path().join("h.png")).unwrap();
    let o = relief(dir.path(), &["bake", "--cone", "h.png", "-o", "c.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).starts_with("wrote c.png (32×32 cone map, 8-bit"),
        "{}",
        text(&o.stdout)
    );
    let baked = image::open(dir.path().join("c.png")).unwrap().to_rgb8();
    let tex = Texture::load_for(&dir.path().join("h.png"), TextureRole::Height).unwrap();
    let want = ConeMap::build(&tex, 0, false).texture(0, "want", &tex);
    for (x, y, p) in baked.enumerate_pixels() {
        let w = want.texel(x, y);
        assert_eq!(p.0, [w[0], w[1], w[2]], "texel ({x}, {y})");
    }
    // The top sees nothing above it; the floor beside the square sees its wall.
    assert!(baked.get_pixel(15, 15)[1] > 200 && baked.get_pixel(8, 15)[1] < 60);

    let o = relief(dir.path(), &["bake", "--cone", "h.png", "-o", "c.tga"]);
    assert!(!o.status.success());
    assert!(
        text(&o.stderr).contains("a cone map is written as PNG: c.tga does not end in .png"),
        "{}",
        text(&o.stderr)
    );
    assert!(!dir.path().join("c.tga").exists());
}
