//! relief's TOML scene files: camera, lights, materials, objects (primitives or models) and
//! render settings. `examples/scenes/showcase.toml` documents every key.
//!
//! Relative paths resolve from the scene file's folder and may not leave it (unless outside
//! paths are allowed); models referenced by the scene share that folder as their root.
//! Colours are linear RGB. `rotate_deg = [x, y, z]` rotates about the fixed X, then Y, then Z
//! axes (`R = Rz · Ry · Rx`), as Blender's "XYZ Euler"; an object's transform is `T · R · S`.

use std::collections::HashMap;
use std::path::Path;

use glam::{Mat4, Quat, UVec2, Vec3, Vec4};

use super::images::FileImages;
use super::paths::AssetRoot;
use super::scene_ctx::{Ctx, finite, positive};
use super::scene_material::material;
use super::scene_object_material::{override_model_materials, position, primitive_material};
use super::scene_pose::{model_options, no_pose};
use super::scene_schema::*;
use super::{LoadError, LoadOptions, framing_camera, load_model_in, read_file, unmirror};
use crate::camera::{Camera, Projection};
use crate::choice::Toggle;
use crate::light::{Attenuation, Light, LightKind, ShadowSettings};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::primitives;
use crate::scene::{Object, Scene};

/// Largest segment count of a built-in primitive, which bounds its vertex count.
const MAX_SEGMENTS: u32 = 2048;

/// Reads a scene file into a [`Scene`], loading the models and textures it names.
pub fn load_scene_file(path: &Path, opts: &LoadOptions) -> Result<Scene, LoadError> {
    let file = path.display().to_string();
    let text = String::from_utf8(read_file(path)?).map_err(|_| LoadError::Format {
        file: file.clone(),
        message: "not UTF-8 text".to_owned(),
    })?;
    let spec: SceneFile = toml::from_str(&text).map_err(|e| toml_error(&file, &text, &e))?;
    let root = AssetRoot::for_file(path, opts.allow_outside_paths)?;
    let mut ctx = Ctx {
        path,
        file,
        text: &text,
        root,
        opts,
        images: FileImages::default(),
        procedural: HashMap::new(),
    };
    build(&mut ctx, spec)
}

fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> LoadError {
    let message = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => LoadError::Invalid {
            file: file.to_owned(),
            element: position(text, span.start),
            message,
        },
        None => LoadError::Format {
            file: file.to_owned(),
            message,
        },
    }
}

fn build(ctx: &mut Ctx, spec: SceneFile) -> Result<Scene, LoadError> {
    let mut uses = Vec::new();
    for m in spec.materials.values() {
        super::scene_material::procedural_uses(m, &mut uses);
    }
    for o in &spec.objects {
        // An inline material (a primitive's table); errors in it are reported when it is built.
        let inline = o.material.as_ref().filter(|_| o.model.is_none());
        if let Some(Ok(m)) = inline
            .filter(|m| m.get_ref().is_table())
            .map(|m| m.get_ref().clone().try_into::<MaterialSpec>())
        {
            super::scene_material::procedural_uses(&m, &mut uses);
        }
    }
    super::admit::procedural(uses, &ctx.file)?;
    let mut materials = HashMap::new();
    for (name, m) in &spec.materials {
        let built = material(ctx, m, &format!("material {}", crate::text::quoted(name)))?;
        materials.insert(name.clone(), built);
    }
    let mut scene = Scene::new(Camera::learnopengl());
    for (index, l) in spec.lights.iter().enumerate() {
        scene.lights.push(light(ctx, index, l)?);
    }
    // Models add their own lights after the scene's, and may bring a camera.
    let mut model_camera = None;
    for (index, o) in spec.objects.iter().enumerate() {
        object(ctx, index, o, &materials, &mut scene, &mut model_camera)?;
    }
    scene.camera = match &spec.camera {
        Some(c) => camera(ctx, c)?,
        None => model_camera.unwrap_or_else(|| framing_camera(&scene)),
    };
    if let Some(r) = &spec.render {
        render(ctx, r, &mut scene)?;
    }
    scene.validate().map_err(|e| LoadError::Format {
        file: ctx.file.clone(),
        message: e.to_string(),
    })?;
    if scene.lights.is_empty() {
        let file = &ctx.file; // a scene, unlike a model opened alone, gets no light of relief's
        log::warn!("{file}: no lights: only ambient and emitted light show");
    }
    Ok(scene)
}

fn camera(ctx: &Ctx, c: &CameraSpec) -> Result<Camera, LoadError> {
    let el = "camera";
    let position = Vec3::from(finite(ctx, el, "position", c.position)?);
    let target = Vec3::from(finite(ctx, el, "target", c.target)?);
    let up = Vec3::from(finite(ctx, el, "up", c.up.unwrap_or([0.0, 1.0, 0.0]))?);
    if (target - position).length() < 1e-6 {
        return Err(ctx.invalid(el, "position and target coincide"));
    }
    if up.length() < 1e-6 {
        return Err(ctx.invalid(el, "up must not be the zero vector"));
    }
    if up.cross(target - position).length() < 1e-6 {
        return Err(ctx.invalid(el, "up is parallel to the view direction"));
    }
    let near = positive(ctx, el, "near", c.near.unwrap_or(0.1))?;
    let far = positive(ctx, el, "far", c.far.unwrap_or(100.0))?;
    if far <= near {
        return Err(ctx.invalid(el, format!("far ({far}) must be beyond near ({near})")));
    }
    let projection = match (c.fov_deg, c.ortho_height) {
        (Some(_), Some(_)) => return Err(ctx.invalid(el, "give fov_deg or ortho_height, not both")),
        (None, Some(h)) => Projection::Orthographic {
            height: positive(ctx, el, "ortho_height", h)?,
            near,
            far,
        },
        (fov, None) => {
            let fov = fov.unwrap_or(45.0);
            if !(fov > 0.0 && fov < 180.0) {
                return Err(
                    ctx.invalid(el, format!("fov_deg must be between 0 and 180, not {fov}"))
                );
            }
            Projection::Perspective {
                fov_y: fov.to_radians(),
                near,
                far,
            }
        }
    };
    Ok(Camera {
        position,
        target,
        up: up.normalize(),
        projection,
    })
}

fn render(ctx: &Ctx, r: &RenderSpec, scene: &mut Scene) -> Result<(), LoadError> {
    let s = &mut scene.settings;
    if let Some([w, h]) = r.size {
        if w == 0 || h == 0 || w > 16384 || h > 16384 {
            return Err(ctx.invalid("render", format!("size {w}×{h} must be within 1..=16384")));
        }
        s.size = UVec2::new(w, h);
    }
    if let Some(m) = r.msaa {
        s.msaa = m;
    }
    s.output = r.output.unwrap_or(s.output);
    if let Some(c) = &r.clear_color {
        s.clear_color = match c.as_slice() {
            [r, g, b] => Vec4::new(*r, *g, *b, 1.0),
            [r, g, b, a] => Vec4::new(*r, *g, *b, *a),
            _ => return Err(ctx.invalid("render", "clear_color needs 3 or 4 numbers")),
        };
        finite(ctx, "render", "clear_color", s.clear_color.to_array())?;
    }
    s.lighting_override = r.lighting;
    s.tbn = r.tbn.unwrap_or(s.tbn);
    s.gram_schmidt = r.gram_schmidt.unwrap_or(s.gram_schmidt);
    s.debug = r.debug.unwrap_or(s.debug);
    s.shadow_filter = r.shadow_filter.unwrap_or(s.shadow_filter);
    if let Some(n) = r.shadow_map_size {
        if !crate::scene::SHADOW_MAP_SIZES.contains(&n) {
            return Err(ctx.invalid(
                "render",
                format!("shadow_map_size {n} must be within 16..=8192"),
            ));
        }
        s.shadow_map_size = n;
    }
    Ok(())
}

/// A light's `shadows` switch, `shadow` offsets and size, each finite and not negative.
fn shadow(
    ctx: &Ctx,
    el: &str,
    on: Option<Toggle>,
    spec: &Option<ShadowSpec>,
) -> Result<ShadowSettings, LoadError> {
    let mut s = ShadowSettings::DEFAULT;
    s.enabled = on.is_some_and(bool::from);
    if let Some(spec) = spec {
        for (name, value, field) in [
            ("bias", spec.bias, &mut s.bias),
            ("slope_bias", spec.slope_bias, &mut s.slope_bias),
            ("normal_offset", spec.normal_offset, &mut s.normal_offset),
        ] {
            if let Some(v) = value {
                if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                    return Err(ctx.invalid(
                        el,
                        format!("shadow.{name} {v} must be within 0..=100 (texels)"),
                    ));
                }
                *field = v;
            }
        }
        if let Some(v) = spec.size {
            if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                return Err(ctx.invalid(
                    el,
                    format!("shadow.size {v} must be within 0..=100 (world units)"),
                ));
            }
            s.size = v;
        }
    }
    Ok(s)
}

fn light(ctx: &Ctx, index: usize, l: &LightSpec) -> Result<Light, LoadError> {
    let el = format!("light {index}");
    let colour = |c: [f32; 3], i: f32| -> Result<Vec3, LoadError> {
        let c = Vec3::from(finite(ctx, &el, "color", c)?) * i;
        if c.is_finite() && c.min_element() >= 0.0 {
            Ok(c)
        } else {
            Err(ctx.invalid(&el, "color and intensity must be finite and not negative"))
        }
    };
    let atten = |a: &Option<AttenuationSpec>| -> Result<Attenuation, LoadError> {
        let a = a.map_or(Attenuation::NONE, |a| Attenuation {
            constant: a.constant,
            linear: a.linear,
            quadratic: a.quadratic,
        });
        let ok = [a.constant, a.linear, a.quadratic]
            .iter()
            .all(|x| x.is_finite() && *x >= 0.0)
            && a.constant + a.linear + a.quadratic > 0.0;
        if ok {
            Ok(a)
        } else {
            Err(ctx.invalid(
                &el,
                "attenuation terms must be non-negative and not all zero",
            ))
        }
    };
    let direction = |d: [f32; 3]| -> Result<Vec3, LoadError> {
        Vec3::from(finite(ctx, &el, "direction", d)?)
            .try_normalize()
            .ok_or_else(|| ctx.invalid(&el, "direction is zero"))
    };
    let mut light = match l {
        LightSpec::Point {
            position,
            color,
            intensity,
            attenuation,
            ..
        } => Light::point(
            finite(ctx, &el, "position", *position)?.into(),
            colour(*color, *intensity)?,
        )
        .with_attenuation(atten(attenuation)?),
        LightSpec::Directional {
            direction: d,
            color,
            intensity,
            ..
        } => Light::directional(direction(*d)?, colour(*color, *intensity)?),
        LightSpec::Spot {
            position,
            direction: d,
            target,
            inner_deg,
            outer_deg,
            color,
            intensity,
            attenuation,
            ..
        } => {
            let p = Vec3::from(finite(ctx, &el, "position", *position)?);
            let dir = match (d, target) {
                (Some(d), None) => direction(*d)?,
                (None, Some(t)) => direction((Vec3::from(*t) - p).to_array())?,
                _ => {
                    return Err(
                        ctx.invalid(&el, "a spot light needs direction or target (one of them)")
                    );
                }
            };
            if !(0.0 <= *inner_deg && inner_deg <= outer_deg && *outer_deg < 90.0) {
                return Err(ctx.invalid(&el, format!("cone angles need 0 ≤ inner_deg ({inner_deg}) ≤ outer_deg ({outer_deg}) < 90")));
            }
            Light::spot(
                p,
                dir,
                inner_deg.to_radians(),
                outer_deg.to_radians(),
                colour(*color, *intensity)?,
            )
            .with_attenuation(atten(attenuation)?)
        }
    };
    let (LightSpec::Point {
        shadows, shadow: s, ..
    }
    | LightSpec::Directional {
        shadows, shadow: s, ..
    }
    | LightSpec::Spot {
        shadows, shadow: s, ..
    }) = l;
    light.shadow = shadow(ctx, &el, *shadows, s)?;
    Ok(light)
}

fn transform(ctx: &Ctx, el: &str, o: &ObjectSpec) -> Result<Mat4, LoadError> {
    let t = Vec3::from(finite(
        ctx,
        el,
        "translate",
        o.translate.unwrap_or_default(),
    )?);
    let [rx, ry, rz] =
        finite(ctx, el, "rotate_deg", o.rotate_deg.unwrap_or_default())?.map(f32::to_radians);
    let s = match o.scale.unwrap_or(ScaleSpec::Uniform(1.0)) {
        ScaleSpec::Uniform(s) => Vec3::splat(s),
        ScaleSpec::Axes(a) => Vec3::from(a),
    };
    if !s.is_finite() || s.abs().min_element() < crate::scene::MIN_AXIS_SCALE {
        return Err(ctx.invalid(el, "scale must be finite and not zero"));
    }
    let r = Quat::from_rotation_z(rz) * Quat::from_rotation_y(ry) * Quat::from_rotation_x(rx);
    Ok(Mat4::from_scale_rotation_translation(s, r, t))
}

fn object(
    ctx: &mut Ctx,
    index: usize,
    o: &ObjectSpec,
    materials: &HashMap<String, Material>,
    scene: &mut Scene,
    model_camera: &mut Option<Camera>,
) -> Result<(), LoadError> {
    let mut el = format!("object {index}");
    if let Some(name) = &o.name {
        el = format!("{el} ({})", crate::text::quoted(name));
    }
    let m = transform(ctx, &el, o)?;
    match (o.primitive, &o.model) {
        (Some(_), Some(_)) => Err(ctx.invalid(&el, "give primitive or model, not both")),
        (None, None) => Err(ctx.invalid(&el, "needs a primitive or a model")),
        (Some(p), None) => {
            no_pose(ctx, &el, o)?;
            let mesh = primitive(ctx, &el, p, o)?;
            let material = primitive_material(ctx, &el, o.material.as_ref(), materials)?;
            let name = o
                .name
                .as_deref()
                .map(crate::text::quoted)
                .unwrap_or_else(|| format!("{} {index}", p.name()));
            let mut obj = Object::new(name, mesh, m, material);
            unmirror(&mut obj);
            scene.objects.push(obj);
            Ok(())
        }
        (None, Some(model)) => {
            if let Some(p) = o.given_parameters().first() {
                return Err(ctx.invalid(&el, format!("{p} applies to primitives, not to a model")));
            }
            let path = ctx.root.resolve(ctx.path, model, "model")?;
            let mut loaded = load_model_in(&path, &ctx.root, &model_options(ctx, &el, o)?)?;
            override_model_materials(ctx, &el, model, o.material.as_ref(), materials, &mut loaded)?;
            let stem = crate::text::quoted(o.name.as_deref().unwrap_or(model));
            for mut obj in loaded.objects {
                obj.name = format!("{stem}/{}", obj.name);
                obj.transform = m * obj.transform;
                unmirror(&mut obj);
                scene.objects.push(obj);
            }
            scene
                .lights
                .extend(loaded.lights.iter().map(|l| transform_light(l, m)));
            if model_camera.is_none() {
                *model_camera = loaded.camera.map(|c| Camera {
                    position: m.transform_point3(c.position),
                    target: m.transform_point3(c.target),
                    up: m.transform_vector3(c.up).normalize_or(Vec3::Y),
                    projection: c.projection,
                });
            }
            Ok(())
        }
    }
}

fn transform_light(l: &Light, m: Mat4) -> Light {
    let mut l = *l;
    let dir = |d: Vec3| m.transform_vector3(d).normalize_or(d);
    l.kind = match l.kind {
        LightKind::Point {
            position,
            attenuation,
        } => LightKind::Point {
            position: m.transform_point3(position),
            attenuation,
        },
        LightKind::Directional { direction } => LightKind::Directional {
            direction: dir(direction),
        },
        LightKind::Spot {
            position,
            direction,
            inner,
            outer,
            attenuation,
        } => LightKind::Spot {
            position: m.transform_point3(position),
            direction: dir(direction),
            inner,
            outer,
            attenuation,
        },
    };
    l
}

fn primitive(ctx: &Ctx, el: &str, p: PrimitiveSpec, o: &ObjectSpec) -> Result<Mesh, LoadError> {
    let allowed = p.parameters();
    if let Some(bad) = o
        .given_parameters()
        .into_iter()
        .find(|g| !allowed.contains(g))
    {
        return Err(ctx.invalid(
            el,
            format!(
                "{bad} does not apply to a {} (it takes {})",
                p.name(),
                allowed.join(", ")
            ),
        ));
    }
    let len =
        |key: &str, v: Option<f32>, default: f32| positive(ctx, el, key, v.unwrap_or(default));
    let count = |key: &str, v: Option<u32>, default: u32| -> Result<u32, LoadError> {
        let v = v.unwrap_or(default);
        if (3..=MAX_SEGMENTS).contains(&v) {
            Ok(v)
        } else {
            Err(ctx.invalid(
                el,
                format!("{key} must be within 3..={MAX_SEGMENTS}, not {v}"),
            ))
        }
    };
    Ok(match p {
        PrimitiveSpec::Quad => {
            primitives::quad(len("width", o.width, 1.0)?, len("height", o.height, 1.0)?)
        }
        PrimitiveSpec::Plane => {
            primitives::plane(len("size", o.size, 10.0)?, len("repeat", o.repeat, 1.0)?)
        }
        PrimitiveSpec::Cube => primitives::cube(len("size", o.size, 1.0)?),
        PrimitiveSpec::Sphere => primitives::uv_sphere(
            len("radius", o.radius, 1.0)?,
            count("segments", o.segments, 64)?,
            count("rings", o.rings, 32)?,
        ),
        PrimitiveSpec::Torus => primitives::torus(
            len("major_radius", o.major_radius, 1.0)?,
            len("minor_radius", o.minor_radius, 0.25)?,
            count("segments", o.segments, 64)?,
            count("sides", o.sides, 32)?,
        ),
    })
}
