//! `relief tangents` as a user runs it: reports on primitives and OBJ files, one-line errors.

mod common;

use common::{relief, text};

/// Two quads sharing an edge, the right one with mirrored u and no normals.
const MIRRORED_OBJ: &str = "\
v -1 0 0\nv 0 0 0\nv 1 0 0\nv -1 1 0\nv 0 1 0\nv 1 1 0\n\
vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n\
f 1/1 2/2 5/4 4/3\nf 2/2 3/1 6/3 5/4\n";

#[test]
fn a_primitive_reports_counts_and_the_angle_to_its_analytic_tangents() {
    let dir = tempfile::tempdir().unwrap();
    for method in ["mikktspace", "per-triangle"] {
        let o = relief(dir.path(), &["tangents", "torus", "--method", method]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let out = text(&o.stdout);
        for line in [
            "model             torus".to_owned(),
            format!("method            {method}"),
            "vertices          2145".to_owned(),
            "triangles         4096".to_owned(),
            "degenerate faces  0".to_owned(),
            "handedness        +1: 2145  -1: 0".to_owned(),
            "split vertices    0".to_owned(),
            "supplied vs regenerated  median 0.000°".to_owned(),
        ] {
            assert!(out.contains(&line), "{line:?} missing from:\n{out}");
        }
    }
}

#[test]
fn an_obj_with_a_mirrored_seam_is_split() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mirrored.obj"), MIRRORED_OBJ).unwrap();
    let o = relief(dir.path(), &["tangents", "mirrored.obj"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for line in [
        "vertices          8",
        "handedness        +1: 4  -1: 4",
        "split vertices    2",
        "(the mesh supplied no tangents)",
    ] {
        assert!(out.contains(line), "{line:?} missing from:\n{out}");
    }
}

/// Model errors exit with 1 and one line; a bad `--method` is clap's usage error (exit 2).
#[test]
fn bad_models_are_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let teapot = "error: \"teapot\" is neither a primitive (quad, plane, cube, sphere, torus) \
                  nor an .obj file";
    let no_uvs = "error: flat.obj: object \"unnamed_object\" has no texture coordinates; \
                  tangents need UVs";
    for (args, code, start) in [
        (&["tangents", "teapot"][..], 1, teapot),
        (
            &["tangents", "missing.obj"],
            1,
            "error: cannot load model missing.obj: ",
        ),
        (&["tangents", "flat.obj"], 1, no_uvs),
        (
            &["tangents", "cube", "--method", "mikk"],
            2,
            "error: invalid value 'mikk'",
        ),
    ] {
        let o = relief(dir.path(), args);
        assert_eq!(o.status.code(), Some(code), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.starts_with(start), "{args:?}: {e}");
        if code == 1 {
            assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        }
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}
