//! Every named choice reaches every place a user meets it: each value of each enum's `ALL`,
//! under its name and every alias, parses on the command line (through the real `Cli`) and
//! in a scene file (through the real loader), is listed by the subcommand's `--help`, and,
//! where they show the choice, appears in `compare --parallax-all` and the viewer's panel.
//! A variant added to an enum therefore reaches them all, or this fails.

use clap::{CommandFactory, Parser};
use relief_core::bake::{Kernel, Wrap};
use relief_core::doctor::MapKind;
use relief_core::material::{
    Channel, EdgeMode, HeightKind, NormalConvention, NormalEncoding, ParallaxMethod,
};
use relief_core::procedural::ProceduralKind;
use relief_core::texture::{ColorSpace, VOrigin};
use relief_core::{
    Backend, Choice, DebugView, LightingModel, OutputEncoding, Scene, ShaderCompile, ShadowFilter,
    Silhouette, SpecularAa, TbnStrategy, Toggle,
};

use crate::cmd::choice::or_list;
use crate::{Cli, Command};

fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
    Cli::try_parse_from(std::iter::once("relief").chain(args.iter().copied()))
}

/// Every spelling that must parse to `v`: its name, its aliases, and its name in capitals.
fn spellings<T: Choice>(v: T) -> Vec<String> {
    let mut all = vec![v.name().to_owned(), v.name().to_ascii_uppercase()];
    all.extend(v.aliases().iter().map(|a| (*a).to_owned()));
    all
}

/// `relief SUB ARGS… FLAG VALUE` gives `get(cli) == Some(value)` for every value and spelling
/// of `T` (`flag` empty for a positional value); an unknown value is refused with the list of
/// names; `relief SUB --help` lists every name.
fn check_cli<T: Choice>(sub: &str, extra: &[&str], flag: &str, get: impl Fn(&Cli) -> Option<T>) {
    let args_for = |value: &str| {
        let mut args = vec![sub.to_owned()];
        args.extend(extra.iter().map(|a| (*a).to_owned()));
        if !flag.is_empty() {
            args.push(flag.to_owned());
        }
        args.push(value.to_owned());
        args
    };
    let run = |args: &[String]| parse(&args.iter().map(String::as_str).collect::<Vec<_>>());
    for &v in T::ALL {
        for s in spellings(v) {
            let args = args_for(&s);
            let cli = run(&args).unwrap_or_else(|e| panic!("{args:?}: {e}"));
            assert_eq!(get(&cli), Some(v), "{args:?}");
        }
    }
    let args = args_for("no-such-value");
    let e = run(&args).map(|_| ()).unwrap_err().to_string();
    let expected = format!("invalid value 'no-such-value': use {}", or_list(T::NAMES));
    assert!(e.contains(&expected), "{args:?}: {e}");

    let mut cmd = Cli::command();
    // Global flags (`--backend`) reach subcommands when the command is built.
    cmd.build();
    let help = cmd
        .find_subcommand_mut(sub)
        .unwrap_or_else(|| panic!("no subcommand {sub}"))
        .render_long_help()
        .to_string();
    let listed = format!("[possible values: {}]", T::NAMES.join(", "));
    assert!(
        help.contains(&listed),
        "`relief {sub} --help` does not list every {}: {listed}\n{help}",
        T::WHAT
    );
}

#[test]
fn every_choice_parses_on_the_command_line_and_is_listed_by_help() {
    let r = |c: &Cli| match &c.command {
        Some(Command::Render(a)) => a.scene.clone(),
        other => panic!("not a render command: {other:?}"),
    };
    check_cli::<LightingModel>("render", &[], "--lighting", |c| r(c).lighting);
    check_cli::<TbnStrategy>("render", &[], "--tbn", |c| r(c).tbn);
    check_cli::<DebugView>("render", &[], "--debug", |c| r(c).debug);
    check_cli::<OutputEncoding>("render", &[], "--encoding", |c| r(c).encoding);
    check_cli::<ParallaxMethod>("render", &[], "--parallax", |c| r(c).parallax);
    check_cli::<Toggle>("render", &[], "--self-shadows", |c| r(c).self_shadows);
    check_cli::<relief_core::NamedView>("render", &[], "--view", |c| r(c).views.view);
    check_cli::<Toggle>("render", &[], "--shadows", |c| r(c).shadows);
    check_cli::<ShadowFilter>("render", &[], "--shadow-filter", |c| r(c).shadow_filter);
    check_cli::<SpecularAa>("render", &[], "--specular-aa", |c| r(c).specular_aa);
    check_cli::<SpecularAa>("bench", &[], "--specular-aa", |c| match &c.command {
        Some(Command::Bench(a)) => a.scene.specular_aa,
        other => panic!("not a bench command: {other:?}"),
    });
    check_cli::<Silhouette>("render", &[], "--silhouette", |c| r(c).silhouette);
    check_cli::<Silhouette>("bench", &[], "--silhouette", |c| match &c.command {
        Some(Command::Bench(a)) => a.scene.silhouette,
        other => panic!("not a bench command: {other:?}"),
    });
    check_cli::<Backend>("render", &[], "--backend", |c| c.backend);
    check_cli::<ShaderCompile>("render", &[], "--compile", |c| c.compile);
    let files = ["in.png", "-o", "out.png"];
    let bake = |c: &Cli| match &c.command {
        Some(Command::Bake(a)) => (a.convention, a.kernel, a.wrap),
        other => panic!("not a bake command: {other:?}"),
    };
    check_cli::<NormalConvention>("bake", &files, "--convention", |c| bake(c).0);
    check_cli::<Kernel>("bake", &files, "--kernel", |c| Some(bake(c).1));
    check_cli::<Wrap>("bake", &files, "--wrap", |c| Some(bake(c).2));
    check_cli::<ProceduralKind>("procedural", &[], "", |c| match &c.command {
        Some(Command::Procedural(a)) => a.kinds.first().copied(),
        _ => None,
    });
    check_cli::<MapKind>("doctor", &["map.png"], "--role", |c| match &c.command {
        Some(Command::Doctor(a)) => a.role,
        _ => None,
    });
}

/// Loads `toml` as a scene file from a fresh folder holding a 1×1 `a.png` beside it.
fn try_load_scene(toml: &str) -> Result<Scene, relief_core::load::LoadError> {
    let dir = tempfile::tempdir().unwrap();
    image::RgbaImage::new(1, 1)
        .save(dir.path().join("a.png"))
        .unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, toml).unwrap();
    relief_core::load::open(&path, &Default::default())
}

fn load_scene(toml: &str) -> Scene {
    try_load_scene(toml).unwrap_or_else(|e| panic!("{e}:\n{toml}"))
}

/// A one-quad scene whose material and render table take `material` and `render` lines.
fn scene_with(material: &str, render: &str) -> String {
    format!(
        "[render]\n{render}\n\n\
         [materials.m]\n\
         height_map = {{ procedural = {{ kind = \"tiles\", size = 4 }} }}\n{material}\n\n\
         [[objects]]\nprimitive = \"quad\"\nmaterial = \"m\"\n"
    )
}

/// Every value and spelling of `T`, written as `"{value}"` into `template` by `write`, loads
/// to a scene where `get` reads it back; an unknown value is refused naming the right list.
fn check_scene<T: Choice>(write: impl Fn(&str) -> String, get: impl Fn(&Scene) -> T) {
    for &v in T::ALL {
        for s in spellings(v) {
            let toml = write(&format!("\"{s}\""));
            assert_eq!(get(&load_scene(&toml)), v, "{toml}");
        }
    }
    let e = try_load_scene(&write("\"no-such-value\""))
        .map(|_| ())
        .unwrap_err();
    let chain = anyhow::Error::from(e);
    let text = format!("{chain:#}");
    // Serde's words where the value is a scene key's, the choice's own where it is parsed
    // from a string (procedural kinds): both name every accepted value.
    let own = format!(
        "unknown {} \"no-such-value\": expected one of {}",
        T::WHAT,
        T::NAMES.join(", ")
    );
    if !text.contains(&own) {
        let (_, expected) = text
            .split_once("unknown variant `no-such-value`, expected ")
            .unwrap_or_else(|| panic!("{}: {text}", T::WHAT));
        for name in T::NAMES {
            assert!(
                expected.contains(&format!("`{name}`")),
                "{}: {text}",
                T::WHAT
            );
        }
    }
}

#[test]
fn every_choice_parses_in_a_scene_file() {
    let m = |line: &'static str| move |v: &str| scene_with(&line.replace("{}", v), "");
    let r = |line: &'static str| move |v: &str| scene_with("", &line.replace("{}", v));
    let first = |s: &Scene| s.objects[0].material.clone();
    check_scene::<LightingModel>(m("lighting = {}"), |s| first(s).lighting);
    check_scene::<LightingModel>(r("lighting = {}"), |s| {
        s.settings.lighting_override.unwrap()
    });
    check_scene::<OutputEncoding>(r("output = {}"), |s| s.settings.output);
    check_scene::<TbnStrategy>(r("tbn = {}"), |s| s.settings.tbn);
    check_scene::<DebugView>(r("debug = {}"), |s| s.settings.debug);
    check_scene::<ShadowFilter>(r("shadow_filter = {}"), |s| s.settings.shadow_filter);
    for kind in [
        "kind = \"directional\"\ndirection = [0, -1, 0]",
        "kind = \"point\"\nposition = [0, 2, 0]",
        "kind = \"spot\"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\ninner_deg = 10\nouter_deg = 20",
    ] {
        check_scene::<Toggle>(
            |v| {
                format!(
                    "{}\n[[lights]]\n{kind}\nshadows = {v}\n",
                    scene_with("", "")
                )
            },
            |s| s.lights[0].shadow.enabled.into(),
        );
    }
    check_scene::<ParallaxMethod>(m("parallax = { method = {} }"), |s| {
        first(s).parallax.method
    });
    check_scene::<EdgeMode>(m("parallax = { edge = {} }"), |s| first(s).parallax.edge);
    check_scene::<SpecularAa>(m("specular_aa = {}"), |s| first(s).specular_aa);
    check_scene::<Silhouette>(m("parallax = { silhouette = {} }"), |s| {
        first(s).parallax.silhouette
    });
    check_scene::<Toggle>(m("parallax = { shadows = {} }"), |s| {
        first(s).parallax.shadows.into()
    });
    let normal = |line: &'static str| {
        move |v: &str| {
            scene_with(
                &format!(
                    "normal_map = {{ procedural = {{ kind = \"tiles\", size = 4 }}, {} }}",
                    line.replace("{}", v)
                ),
                "",
            )
        }
    };
    let nm = |s: &Scene| first(s).normal_map.unwrap();
    check_scene::<NormalConvention>(normal("convention = {}"), |s| nm(s).convention);
    check_scene::<NormalEncoding>(normal("encoding = {}"), |s| nm(s).encoding);
    check_scene::<VOrigin>(normal("v_origin = {}"), |s| nm(s).texture.v_origin);
    let height = |line: &'static str| {
        move |v: &str| {
            scene_with("", "").replace(
                "height_map = { procedural = { kind = \"tiles\", size = 4 } }",
                &format!(
                    "height_map = {{ procedural = {{ kind = \"tiles\", size = 4 }}, {} }}",
                    line.replace("{}", v)
                ),
            )
        }
    };
    let hm = |s: &Scene| first(s).height_map.unwrap();
    check_scene::<HeightKind>(height("kind = {}"), |s| hm(s).kind);
    check_scene::<Channel>(height("channel = {}"), |s| hm(s).channel);
    check_scene::<ProceduralKind>(
        |v| {
            scene_with(
                &format!("albedo_map = {{ procedural = {{ kind = {v}, size = 4 }} }}"),
                "",
            )
        },
        |s| {
            let name = first(s).albedo_map.unwrap().name.clone();
            ProceduralKind::ALL
                .into_iter()
                .find(|k| name.contains(k.name()))
                .unwrap_or_else(|| panic!("texture {name} names no procedural kind"))
        },
    );
    check_scene::<ColorSpace>(
        |v| {
            scene_with(
                &format!("albedo_map = {{ file = \"a.png\", color_space = {v} }}"),
                "",
            )
        },
        |s| first(s).albedo_map.unwrap().color_space,
    );
}

#[test]
fn shadows_take_booleans_as_the_same_switch() {
    for (value, on) in [("true", true), ("false", false)] {
        let s = load_scene(&scene_with(
            &format!("parallax = {{ method = \"occlusion\", shadows = {value} }}"),
            "",
        ));
        assert_eq!(
            s.objects[0].material.parallax.shadows, on,
            "shadows = {value}"
        );
    }
}

#[test]
fn compare_shows_every_parallax_method() {
    let methods: Vec<ParallaxMethod> = crate::cmd::compare::parallax_all_methods().collect();
    assert_eq!(methods, ParallaxMethod::ALL.to_vec());
}

#[test]
fn the_viewer_panel_offers_every_value() {
    let offered = relief_viewer::choices::offered();
    let check = |what: &str, names: &[&str]| {
        let (_, listed) = offered
            .iter()
            .find(|(w, _)| *w == what)
            .unwrap_or_else(|| panic!("the panel offers no {what}: {offered:?}"));
        assert_eq!(listed, names, "{what}");
    };
    fn of<T: Choice>() -> (&'static str, &'static [&'static str]) {
        (T::WHAT, T::NAMES)
    }
    for (what, names) in [
        of::<LightingModel>(),
        of::<OutputEncoding>(),
        of::<DebugView>(),
        of::<NormalConvention>(),
        of::<TbnStrategy>(),
        of::<ParallaxMethod>(),
        of::<EdgeMode>(),
        of::<ShadowFilter>(),
        of::<SpecularAa>(),
        of::<Silhouette>(),
    ] {
        check(what, names);
    }
}
