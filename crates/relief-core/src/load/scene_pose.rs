//! The `animation` and `time` keys of a scene object: the moment of a glTF animation its model
//! is posed at, so that one scene can show several characters, or one twice, each in its own
//! pose. `LoadOptions::animation` (the command line's `--time` and `--animation`) wins over
//! them, as the command line's choices win over a scene file's everywhere else.

use super::scene_ctx::{Ctx, finite};
use super::scene_schema::ObjectSpec;
use super::{AnimationTime, LoadError, LoadOptions};

/// Refuses the keys on a primitive, which has nothing to pose.
pub(crate) fn no_pose(ctx: &Ctx, el: &str, o: &ObjectSpec) -> Result<(), LoadError> {
    match (o.animation.is_some(), o.time.is_some()) {
        (true, _) => Err(ctx.invalid(el, "animation applies to models, not to a primitive")),
        (_, true) => Err(ctx.invalid(el, "time applies to models, not to a primitive")),
        _ => Ok(()),
    }
}

/// The load options of an object's model: the scene's, posed by the object's own keys where
/// it gives them (an animation without a time is at 0 s, as `--animation` alone is).
pub(crate) fn model_options(ctx: &Ctx, el: &str, o: &ObjectSpec) -> Result<LoadOptions, LoadError> {
    let mut opts = ctx.opts.clone();
    if o.animation.is_none() && o.time.is_none() {
        return Ok(opts);
    }
    // The keys' form is checked even where the command line's moment wins over them, so a
    // malformed key is never passed over (a name is looked up only where it is used).
    let [seconds] = finite(ctx, el, "time", [o.time.unwrap_or(0.0)])?;
    let animation = match &o.animation {
        None => None,
        Some(toml::Value::String(name)) => Some(name.clone()),
        Some(toml::Value::Integer(i)) if *i >= 0 => Some(i.to_string()),
        Some(v) => {
            return Err(ctx.invalid(
                el,
                format!("animation must be an animation's name or its index (0 or more), not {v}"),
            ));
        }
    };
    if opts.animation.is_none() {
        opts.animation = Some(AnimationTime { animation, seconds });
    }
    Ok(opts)
}
