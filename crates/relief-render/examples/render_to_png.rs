//! A scene built in code, rendered offscreen and written to a PNG.
//!
//! `cargo run -p relief-render --example render_to_png -- ball.png`

use relief_core::glam::{Mat4, Vec3};
use relief_core::{Camera, Light, Material, Object, Projection, Scene, primitives};
use relief_render::{GpuContext, Renderer, render_to_image};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let lens = Projection::Perspective {
        fov_y: 45f32.to_radians(),
        near: 0.1,
        far: 20.0,
    };
    let mut scene = Scene::new(Camera::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, lens));
    let red = Material::colored(Vec3::new(0.8, 0.25, 0.2));
    let ball = primitives::uv_sphere(0.8, 64, 32);
    scene
        .objects
        .push(Object::new("ball", ball, Mat4::IDENTITY, red));
    scene
        .lights
        .push(Light::point(Vec3::new(2.0, 2.0, 2.0), Vec3::ONE));
    let ctx = GpuContext::headless(None)?;
    let image = render_to_image(&mut Renderer::for_context(&ctx), &scene, 640, 480)?;
    let path = std::env::args().nth(1).unwrap_or_else(|| "ball.png".into());
    image.save(&path)?;
    println!("wrote {path} ({})", ctx.describe());
    Ok(())
}
