//! One moment of a glTF animation: each channel's sampler evaluated at a time, as glTF defines
//! its `STEP`, `LINEAR` (rotations by spherical interpolation) and `CUBICSPLINE`
//! interpolations, giving the animated nodes' translation, rotation, scale and morph weights
//! there. Before its first key a channel holds its first value, after its last its last.

use glam::{Quat, Vec3};
use gltf::animation::{Interpolation, Property};
use gltf::json::validation::Checked;

use super::gltf_ctx::{Ctx, Poses};
use super::gltf_data::read_floats;
use super::{AnimationTime, LoadError};

/// The poses `at` picks: its animation (by name, else by index; the first when it names none)
/// at its time.
pub(crate) fn sample(ctx: &mut Ctx, at: &AnimationTime) -> Result<Poses, LoadError> {
    let doc = ctx.doc;
    let Some(first) = doc.animations().next() else {
        ctx.warnings.push(format!(
            "{}: no animations; shown in the nodes' own pose",
            ctx.file
        ));
        return Ok(Poses::new());
    };
    let animation = match &at.animation {
        None => first,
        Some(key) => doc
            .animations()
            .find(|a| a.name() == Some(key.as_str()))
            .or_else(|| doc.animations().nth(key.parse::<usize>().ok()?))
            .ok_or_else(|| {
                let names: Vec<String> = doc
                    .animations()
                    .map(|a| match a.name() {
                        Some(n) => format!("{} ({})", a.index(), crate::text::quoted(n)),
                        None => a.index().to_string(),
                    })
                    .collect();
                // "there are 0" would read as a count: say what the numbers are.
                let has = match names.len() {
                    0 => "no animations".to_owned(),
                    1 => format!("animation {}", names[0]),
                    _ => format!("animations {}", names.join(", ")),
                };
                ctx.invalid(
                    "animations",
                    format!(
                        "none is named or numbered {}; the file has {has}",
                        crate::text::quoted(key),
                    ),
                )
            })?,
    };
    // The gltf crate does not validate a channel's target, and unwraps it: check it here.
    let root = doc.as_json();
    for (c, channel) in root.animations[animation.index()]
        .channels
        .iter()
        .enumerate()
    {
        let element = format!("animation {} channel {c}", animation.index());
        let node = channel.target.node.value();
        if node >= root.nodes.len() {
            return Err(ctx.invalid(
                element,
                format!("targets node {node}, of {} nodes", root.nodes.len()),
            ));
        }
        if !matches!(channel.target.path, Checked::Valid(_)) {
            return Err(ctx.invalid(element, "targets a property glTF does not define"));
        }
    }
    let mut poses = Poses::new();
    for (c, channel) in animation.channels().enumerate() {
        let element = format!("animation {} channel {c}", animation.index());
        let err = |message: String| ctx.invalid(&element, message);
        let sampler = channel.sampler();
        let times: Vec<f32> = read_floats::<1>(&sampler.input(), &ctx.buffers)
            .map_err(|e| err(format!("input: {e}")))?
            .into_iter()
            .map(|[t]| t)
            .collect();
        if times.is_empty() {
            return Err(err("has no keys".to_owned()));
        }
        if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] < w[0]) {
            return Err(err("its key times are not finite and increasing".to_owned()));
        }
        let target = channel.target();
        let node = target.node();
        let property = target.property();
        let width = match property {
            Property::Translation | Property::Scale => 3,
            Property::Rotation => 4,
            Property::MorphTargetWeights => node
                .mesh()
                .and_then(|m| m.primitives().map(|p| p.morph_targets().len()).max())
                .unwrap_or(0),
        };
        let output = sampler.output();
        let values: Vec<f32> = match width {
            3 => read_floats::<3>(&output, &ctx.buffers).map(|v| v.concat()),
            4 => read_floats::<4>(&output, &ctx.buffers).map(|v| v.concat()),
            _ => read_floats::<1>(&output, &ctx.buffers).map(|v| v.concat()),
        }
        .map_err(|e| err(format!("output: {e}")))?;
        let interpolation = sampler.interpolation();
        let per_key = width
            * if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
        if width == 0 || values.len() != times.len() * per_key {
            return Err(err(format!(
                "{} output values for {} keys of {width} {}",
                values.len(),
                times.len(),
                if interpolation == Interpolation::CubicSpline {
                    "(three each, cubic)"
                } else {
                    "each"
                }
            )));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(err("an output value is not finite".to_owned()));
        }
        let rotation = property == Property::Rotation;
        let v = evaluate(&times, &values, width, interpolation, rotation, at.seconds);
        let pose = poses.entry(node.index()).or_default();
        match property {
            Property::Translation => pose.translation = Some(Vec3::from_slice(&v)),
            Property::Scale => pose.scale = Some(Vec3::from_slice(&v)),
            Property::Rotation => {
                let q = Quat::from_slice(&v);
                if q.length_squared() == 0.0 {
                    return Err(err(format!("a zero rotation at {} s", at.seconds)));
                }
                pose.rotation = Some(q.normalize());
            }
            Property::MorphTargetWeights => pose.weights = Some(v),
        }
    }
    Ok(poses)
}

/// A channel's value at `t`: `width` components a key, as a cubic spline's in-tangent, value
/// and out-tangent where `interpolation` says so. Rotations (`rotation`, xyzw) interpolate
/// spherically and come out normalised.
pub(crate) fn evaluate(
    times: &[f32],
    values: &[f32],
    width: usize,
    interpolation: Interpolation,
    rotation: bool,
    t: f32,
) -> Vec<f32> {
    let cubic = interpolation == Interpolation::CubicSpline;
    let stride = if cubic { 3 * width } else { width };
    let value_of = |k: usize| {
        let at = k * stride + if cubic { width } else { 0 };
        &values[at..at + width]
    };
    let last = times.len() - 1;
    if t <= times[0] || last == 0 {
        return value_of(0).to_vec();
    }
    if t >= times[last] {
        return value_of(last).to_vec();
    }
    // times[k] <= t < times[k + 1].
    let k = times.partition_point(|&x| x <= t) - 1;
    let dt = times[k + 1] - times[k];
    let s = if dt > 0.0 { (t - times[k]) / dt } else { 0.0 };
    let (a, b) = (value_of(k), value_of(k + 1));
    match interpolation {
        Interpolation::Step => a.to_vec(),
        Interpolation::Linear if rotation => {
            let q = Quat::from_slice(a)
                .normalize()
                .slerp(Quat::from_slice(b).normalize(), s);
            q.to_array().to_vec()
        }
        Interpolation::Linear => a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect(),
        Interpolation::CubicSpline => {
            // glTF's Hermite form: the out-tangent of key k and the in-tangent of key k + 1,
            // both scaled by the interval.
            let out_tangent = &values[k * stride + 2 * width..k * stride + 3 * width];
            let in_tangent = &values[(k + 1) * stride..(k + 1) * stride + width];
            let (s2, s3) = (s * s, s * s * s);
            let h = [
                2.0 * s3 - 3.0 * s2 + 1.0,
                s3 - 2.0 * s2 + s,
                -2.0 * s3 + 3.0 * s2,
                s3 - s2,
            ];
            let v: Vec<f32> = (0..width)
                .map(|i| {
                    h[0] * a[i]
                        + h[1] * dt * out_tangent[i]
                        + h[2] * b[i]
                        + h[3] * dt * in_tangent[i]
                })
                .collect();
            if rotation {
                Quat::from_slice(&v).normalize().to_array().to_vec()
            } else {
                v
            }
        }
    }
}
