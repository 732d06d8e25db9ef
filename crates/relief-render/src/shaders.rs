//! WGSL sources. WGSL has no `#include`, so each shader module is the concatenation of the
//! files it needs, in order: shared declarations first, entry points last.

/// The files of the surface shader, in the order they are concatenated.
pub const MESH_FILES: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("shaders/common.wgsl")),
    ("lighting.wgsl", include_str!("shaders/lighting.wgsl")),
    ("normal_map.wgsl", include_str!("shaders/normal_map.wgsl")),
    ("parallax.wgsl", include_str!("shaders/parallax.wgsl")),
    ("mesh.wgsl", include_str!("shaders/mesh.wgsl")),
];

/// The whole surface shader as one WGSL module.
pub fn mesh_source() -> String {
    MESH_FILES
        .iter()
        .map(|(name, src)| format!("// ---- {name}\n{src}\n"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses and validates the composed module and checks each entry point exists, without a
    /// GPU: a shader error fails here, on any machine, before a device ever sees it.
    #[test]
    fn every_entry_point_validates() {
        let src = mesh_source();
        let module = naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        let mut names: Vec<_> = module
            .entry_points
            .iter()
            .map(|e| e.name.as_str())
            .collect();
        names.sort();
        assert_eq!(names, ["fs_depth_offset", "fs_main", "vs_main"]);
    }
}
