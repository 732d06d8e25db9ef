//! Height-to-normal baking of a 4096² map: the kernel alone, and file to file (PNG decode,
//! bake, PNG encode). Prints the median of several runs in megapixels per second.
//!
//! `cargo bench -p relief-core --bench bake` (set `RAYON_NUM_THREADS` to pin the core count).

use std::time::{Duration, Instant};

use relief_core::bake::io::{encode_normals, load_height};
use relief_core::bake::{
    BakeOptions, BitDepth, HeightField, Kernel, height_to_normal, height_to_normal_into,
};
use relief_core::texture::PngLayout;

const SIZE: u32 = 4096;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    median(
        (0..runs)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(f());
                t.elapsed()
            })
            .collect(),
    )
}

fn mpx_per_s(d: Duration) -> f64 {
    (SIZE as f64 * SIZE as f64) / 1e6 / d.as_secs_f64()
}

fn main() {
    let threads = rayon::current_num_threads();
    let height = HeightField::from_fn(SIZE, SIZE, |c, r| {
        let (x, y) = (c as f32 * 0.013, r as f32 * 0.021);
        0.5 + 0.25 * (x.sin() * y.cos()) + 0.25 * ((x * 7.3 + y * 3.1).sin() * 0.5)
    });
    println!("bake {SIZE}×{SIZE}, {threads} threads, median of runs");
    for kernel in [Kernel::Central, Kernel::Sobel, Kernel::Scharr] {
        let opts = BakeOptions {
            strength: 4.0,
            kernel,
            ..Default::default()
        };
        let mut out = height_to_normal(&height, &opts);
        let d = time(9, || height_to_normal_into(&height, &opts, &mut out));
        let fresh = time(5, || height_to_normal(&height, &opts));
        println!(
            "  kernel {:<8} {:>7.1} ms {:>7.1} Mpx/s   (with fresh output planes: {:>7.1} ms {:>7.1} Mpx/s)",
            kernel.name(),
            d.as_secs_f64() * 1e3,
            mpx_per_s(d),
            fresh.as_secs_f64() * 1e3,
            mpx_per_s(fresh)
        );
    }

    let dir = std::env::temp_dir().join(format!("relief-bench-bake-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let input = dir.join("height.png");
    height
        .to_texture("height", BitDepth::Sixteen)
        .save_png(&input, PngLayout::Grey)
        .expect("write input");
    let opts = BakeOptions {
        strength: 4.0,
        kernel: Kernel::Sobel,
        ..Default::default()
    };
    let (mut dec, mut bake, mut enc) = (Vec::new(), Vec::new(), Vec::new());
    let total = time(3, || {
        let t = Instant::now();
        let h = load_height(&input).expect("decode");
        dec.push(t.elapsed());
        let t = Instant::now();
        let n = height_to_normal(&h, &opts);
        bake.push(t.elapsed());
        let t = Instant::now();
        let png = encode_normals(&n, BitDepth::Eight, "bench").expect("encode");
        enc.push(t.elapsed());
        png.len()
    });
    println!(
        "  file to file (16-bit grey PNG → sobel → 8-bit RGB PNG) {:>8.1} ms  {:>7.1} Mpx/s",
        total.as_secs_f64() * 1e3,
        mpx_per_s(total)
    );
    for (name, v) in [("decode", dec), ("bake", bake), ("encode", enc)] {
        println!("    {name:<7} {:>8.1} ms", median(v).as_secs_f64() * 1e3);
    }
    std::fs::remove_dir_all(&dir).ok();
}
