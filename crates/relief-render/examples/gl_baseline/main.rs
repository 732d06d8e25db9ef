//! A yardstick for `relief bench`: LearnOpenGL's Advanced Lighting scenes drawn by a minimal
//! raw OpenGL 3.3 program with the tutorial's own shading (one uniform-free shader per scene,
//! `texture()` in the march, no abstraction), timed as `relief bench` times a frame: clear,
//! draw, wait for the GPU (`glFinish`), wall clock, median after warm-up.
//!
//! Frame times from another machine say little about this one, so the ratio that matters
//! (relief against the code it reproduces) is only meaningful when both run here, now:
//!
//! ```sh
//! RELIEF_SHARED=../shared cargo run --release -p relief-render --example gl_baseline -- pom 1920x1080
//! relief bench --preset learnopengl-pom --size 1920x1080 --backend gl
//! ```
//!
//! Arguments: `SCENE [WxH] [FRAMES] [--png OUT] [--march FORM] [--r8-heights]` with SCENE one
//! of phong, blinn, normal, parallax, steep, pom. `--png` writes the last frame, to check it
//! against relief's render of the same preset (`relief diff`). `--march implicit|lod|whole-lod|
//! grad` changes how the march fetches (the tutorial's `texture()` by default) and
//! `--r8-heights` uploads the depth map as one channel, to measure what each costs. Runs
//! headless on EGL (Mesa's surfaceless platform).

// Raw OpenGL through glow is unsafe by nature; that directness is the point of a yardstick.
#![allow(unsafe_code)]

use std::time::Instant;

use anyhow::{Context as _, bail};
use glow::HasContext;
use khronos_egl as egl;
use relief_core::glam::{self as glam, Mat4, Vec3};

mod shaders;

use shaders::{March, SceneKind, VERTEX_FLOOR, VERTEX_WALL};

struct Args {
    scene: SceneKind,
    width: i32,
    height: i32,
    frames: usize,
    png: Option<String>,
    march: March,
    r8_heights: bool,
}

fn parse_args() -> anyhow::Result<Args> {
    let mut args = std::env::args().skip(1);
    let mut positional = Vec::new();
    let (mut png, mut march, mut r8_heights) = (None, March::Implicit, false);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--png" => png = Some(args.next().context("--png needs a file name")?),
            "--march" => march = March::parse(&args.next().context("--march needs a form")?)?,
            "--r8-heights" => r8_heights = true,
            _ => positional.push(a),
        }
    }
    let scene = SceneKind::parse(positional.first().map_or("blinn", String::as_str))?;
    let (width, height) = match positional.get(1) {
        Some(s) => {
            let (w, h) = s.split_once('x').context("size is WxH")?;
            (w.parse()?, h.parse()?)
        }
        None => (800, 600),
    };
    let frames = positional.get(2).map_or(Ok(200), |s| s.parse())?;
    Ok(Args {
        scene,
        width,
        height,
        frames,
        png,
        march,
        r8_heights,
    })
}

/// A headless OpenGL 3.3 core context on EGL's surfaceless platform.
fn context() -> anyhow::Result<(glow::Context, egl::DynamicInstance<egl::EGL1_5>)> {
    const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;
    // SAFETY: loads the system's libEGL, whose entry points have the signatures khronos-egl declares.
    let egl = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required() }
        .context("cannot load libEGL (install libegl1 and libegl-mesa0)")?;
    // SAFETY: the surfaceless platform takes no native display.
    let display = unsafe {
        egl.get_platform_display(
            PLATFORM_SURFACELESS_MESA,
            egl::DEFAULT_DISPLAY,
            &[egl::ATTRIB_NONE],
        )
    }?;
    egl.initialize(display)?;
    egl.bind_api(egl::OPENGL_API)?;
    let config = egl
        .choose_first_config(
            display,
            &[
                egl::SURFACE_TYPE,
                egl::PBUFFER_BIT,
                egl::RENDERABLE_TYPE,
                egl::OPENGL_BIT,
                egl::NONE,
            ],
        )?
        .context("no OpenGL-capable EGL config")?;
    let ctx = egl.create_context(
        display,
        config,
        None,
        &[
            egl::CONTEXT_MAJOR_VERSION,
            3,
            egl::CONTEXT_MINOR_VERSION,
            3,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
            egl::NONE,
        ],
    )?;
    egl.make_current(display, None, None, Some(ctx))?;
    // SAFETY: the context is current on this thread for the rest of the program.
    let gl = unsafe {
        glow::Context::from_loader_function(|name| {
            egl.get_proc_address(name)
                .map_or(std::ptr::null(), |f| f as *const _)
        })
    };
    Ok((gl, egl))
}

fn program(gl: &glow::Context, vertex: &str, fragment: &str) -> anyhow::Result<glow::Program> {
    // SAFETY: plain GL calls on the current context.
    unsafe {
        let program = gl.create_program().map_err(anyhow::Error::msg)?;
        for (kind, source) in [
            (glow::VERTEX_SHADER, vertex),
            (glow::FRAGMENT_SHADER, fragment),
        ] {
            let shader = gl.create_shader(kind).map_err(anyhow::Error::msg)?;
            gl.shader_source(shader, source);
            gl.compile_shader(shader);
            if !gl.get_shader_compile_status(shader) {
                bail!("shader: {}", gl.get_shader_info_log(shader));
            }
            gl.attach_shader(program, shader);
        }
        gl.link_program(program);
        if !gl.get_program_link_status(program) {
            bail!("link: {}", gl.get_program_info_log(program));
        }
        Ok(program)
    }
}

/// Loads a texture as the tutorial does: unflipped (file row 0 at v = 0), linear, mipmapped,
/// trilinear, repeating.
fn texture(gl: &glow::Context, file: &str, r8_heights: bool) -> anyhow::Result<glow::Texture> {
    let root = std::env::var("RELIEF_SHARED").unwrap_or_else(|_| "../shared".into());
    let path = std::path::Path::new(&root)
        .join("assets/learnopengl")
        .join(file);
    let image = image::open(&path)
        .with_context(|| format!("cannot read {} (set RELIEF_SHARED)", path.display()))?
        .to_rgba8();
    let (width, height) = (image.width() as i32, image.height() as i32);
    // One channel, as relief uploads heights to GPUs, or RGBA8 as the tutorial does.
    let (internal, format, texels) = if r8_heights {
        let red = image.pixels().map(|p| p[0]).collect::<Vec<u8>>();
        (glow::R8, glow::RED, red)
    } else {
        (glow::RGBA8, glow::RGBA, image.into_raw())
    };
    // SAFETY: plain GL calls on the current context; the texels outlive the upload.
    unsafe {
        let t = gl.create_texture().map_err(anyhow::Error::msg)?;
        gl.bind_texture(glow::TEXTURE_2D, Some(t));
        // Rows of one-byte texels need not be 4-byte aligned.
        gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
        gl.tex_image_2d(
            glow::TEXTURE_2D,
            0,
            internal as i32,
            width,
            height,
            0,
            format,
            glow::UNSIGNED_BYTE,
            glow::PixelUnpackData::Slice(Some(&texels)),
        );
        gl.generate_mipmap(glow::TEXTURE_2D);
        for (p, v) in [
            (glow::TEXTURE_WRAP_S, glow::REPEAT),
            (glow::TEXTURE_WRAP_T, glow::REPEAT),
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
        ] {
            gl.tex_parameter_i32(glow::TEXTURE_2D, p, v as i32);
        }
        Ok(t)
    }
}

/// A vertex array of interleaved floats with the given attribute widths.
fn mesh(gl: &glow::Context, data: &[f32], widths: &[i32]) -> anyhow::Result<glow::VertexArray> {
    let stride = widths.iter().sum::<i32>() * 4;
    // SAFETY: plain GL calls on the current context; the data is copied by buffer_data.
    unsafe {
        let vao = gl.create_vertex_array().map_err(anyhow::Error::msg)?;
        let vbo = gl.create_buffer().map_err(anyhow::Error::msg)?;
        gl.bind_vertex_array(Some(vao));
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
        gl.buffer_data_u8_slice(
            glow::ARRAY_BUFFER,
            bytemuck::cast_slice(data),
            glow::STATIC_DRAW,
        );
        let mut offset = 0;
        for (i, &w) in widths.iter().enumerate() {
            gl.enable_vertex_attrib_array(i as u32);
            gl.vertex_attrib_pointer_f32(i as u32, w, glow::FLOAT, false, stride, offset);
            offset += w * 4;
        }
        Ok(vao)
    }
}

#[rustfmt::skip]
const FLOOR: [f32; 48] = [
     10.0, -0.5,  10.0, 0.0, 1.0, 0.0, 10.0,  0.0,
    -10.0, -0.5,  10.0, 0.0, 1.0, 0.0,  0.0,  0.0,
    -10.0, -0.5, -10.0, 0.0, 1.0, 0.0,  0.0, 10.0,
     10.0, -0.5,  10.0, 0.0, 1.0, 0.0, 10.0,  0.0,
    -10.0, -0.5, -10.0, 0.0, 1.0, 0.0,  0.0, 10.0,
     10.0, -0.5, -10.0, 0.0, 1.0, 0.0, 10.0, 10.0,
];

/// The tutorial's quad, its tangent (1, 0, 0) and bitangent (0, 1, 0) as it computes them.
fn quad() -> Vec<f32> {
    let corners = [
        ([-1.0, 1.0], [0.0, 1.0]),
        ([-1.0, -1.0], [0.0, 0.0]),
        ([1.0, -1.0], [1.0, 0.0]),
        ([1.0, 1.0], [1.0, 1.0]),
    ];
    [0, 1, 2, 0, 2, 3]
        .iter()
        .flat_map(|&i| {
            let ([x, y], [u, v]) = corners[i];
            [x, y, 0.0, 0.0, 0.0, 1.0, u, v, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        })
        .collect()
}

fn main() -> anyhow::Result<()> {
    let args = parse_args()?;
    let (gl, _egl) = context()?;
    let light_wall = Vec3::new(0.5, 1.0, 0.3);
    let eye = Vec3::new(0.0, 0.0, 3.0);
    let projection = glam::camera::rh::proj::opengl::perspective(
        45f32.to_radians(),
        args.width as f32 / args.height as f32,
        0.1,
        100.0,
    );
    let view = glam::camera::rh::view::look_at_mat4(eye, Vec3::ZERO, Vec3::Y);
    let floor = matches!(args.scene, SceneKind::Phong | SceneKind::Blinn);
    let vertex = if floor { VERTEX_FLOOR } else { VERTEX_WALL };
    let program = program(&gl, vertex, &args.scene.fragment_source(args.march))?;
    let (vao, textures) = if floor {
        (
            mesh(&gl, &FLOOR, &[3, 3, 2])?,
            vec![("floorTexture", texture(&gl, "wood.png", false)?)],
        )
    } else {
        let (diffuse, normal) = if args.scene == SceneKind::Normal {
            ("brickwall.jpg", "brickwall_normal.jpg")
        } else {
            ("bricks2.jpg", "bricks2_normal.jpg")
        };
        let mut t = vec![
            ("diffuseMap", texture(&gl, diffuse, false)?),
            ("normalMap", texture(&gl, normal, false)?),
        ];
        if args.scene != SceneKind::Normal {
            t.push((
                "depthMap",
                texture(&gl, "bricks2_disp.jpg", args.r8_heights)?,
            ));
        }
        (mesh(&gl, &quad(), &[3, 3, 2, 3, 3])?, t)
    };
    // SAFETY: plain GL calls on the current context, objects created above.
    let times = unsafe {
        let fbo = gl.create_framebuffer().map_err(anyhow::Error::msg)?;
        gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
        for (format, attachment) in [
            (glow::RGBA8, glow::COLOR_ATTACHMENT0),
            (glow::DEPTH_COMPONENT24, glow::DEPTH_ATTACHMENT),
        ] {
            let rb = gl.create_renderbuffer().map_err(anyhow::Error::msg)?;
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(rb));
            gl.renderbuffer_storage(glow::RENDERBUFFER, format, args.width, args.height);
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                attachment,
                glow::RENDERBUFFER,
                Some(rb),
            );
        }
        gl.viewport(0, 0, args.width, args.height);
        gl.enable(glow::DEPTH_TEST);
        gl.use_program(Some(program));
        let loc = |name: &str| gl.get_uniform_location(program, name);
        gl.uniform_matrix_4_f32_slice(
            loc("projection").as_ref(),
            false,
            &projection.to_cols_array(),
        );
        gl.uniform_matrix_4_f32_slice(loc("view").as_ref(), false, &view.to_cols_array());
        gl.uniform_3_f32_slice(loc("viewPos").as_ref(), &eye.to_array());
        gl.uniform_3_f32_slice(
            loc("lightPos").as_ref(),
            &if floor { Vec3::ZERO } else { light_wall }.to_array(),
        );
        gl.uniform_1_i32(
            loc("blinn").as_ref(),
            i32::from(args.scene == SceneKind::Blinn),
        );
        gl.uniform_1_i32(
            loc("gramSchmidt").as_ref(),
            i32::from(args.scene == SceneKind::Normal),
        );
        gl.uniform_1_f32(loc("heightScale").as_ref(), 0.1);
        for (unit, (name, t)) in textures.iter().enumerate() {
            gl.active_texture(glow::TEXTURE0 + unit as u32);
            gl.bind_texture(glow::TEXTURE_2D, Some(*t));
            gl.uniform_1_i32(loc(name).as_ref(), unit as i32);
        }
        gl.bind_vertex_array(Some(vao));
        let models = if floor {
            vec![Mat4::IDENTITY]
        } else {
            vec![
                Mat4::IDENTITY,
                Mat4::from_translation(light_wall) * Mat4::from_scale(Vec3::splat(0.1)),
            ]
        };
        let mut times = Vec::with_capacity(args.frames);
        for frame in 0..args.frames + 10 {
            let start = Instant::now();
            gl.clear_color(0.1, 0.1, 0.1, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            for m in &models {
                gl.uniform_matrix_4_f32_slice(loc("model").as_ref(), false, &m.to_cols_array());
                gl.draw_arrays(glow::TRIANGLES, 0, 6);
            }
            gl.finish();
            if frame >= 10 {
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
        }
        if let Some(out) = &args.png {
            let mut pixels = vec![0u8; (args.width * args.height * 4) as usize];
            gl.read_pixels(
                0,
                0,
                args.width,
                args.height,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::Slice(Some(&mut pixels)),
            );
            let image = image::RgbaImage::from_raw(args.width as u32, args.height as u32, pixels)
                .context("readback size")?;
            // GL's rows run bottom to top.
            image::imageops::flip_vertical(&image).save(out)?;
        }
        times
    };
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "gl_baseline {} {}x{}: median {:.2} ms, min {:.2} ms over {} frames",
        ["phong", "blinn", "normal", "parallax", "steep", "pom"][args.scene as usize],
        args.width,
        args.height,
        sorted[sorted.len() / 2],
        sorted[0],
        sorted.len()
    );
    Ok(())
}
