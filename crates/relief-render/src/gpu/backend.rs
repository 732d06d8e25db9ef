//! From relief's [`Backend`] choice to wgpu's backend set.

use relief_core::Backend;

/// The wgpu backends `backend` opens.
pub fn wgpu_backends(backend: Backend) -> wgpu::Backends {
    match backend {
        Backend::Vulkan => wgpu::Backends::VULKAN,
        Backend::Gl => wgpu::Backends::GL,
    }
}

/// The backends an instance is made for: the one asked for (`--backend`), else those of the
/// environment (`WGPU_BACKEND`, already read into `from_env`).
pub fn instance_backends(backend: Option<Backend>, from_env: wgpu::Backends) -> wgpu::Backends {
    backend.map_or(from_env, wgpu_backends)
}

/// "Vulkan and GL", for messages about a set of backends.
pub(crate) fn backend_names(b: wgpu::Backends) -> String {
    let mut names = Vec::new();
    if b.contains(wgpu::Backends::VULKAN) {
        names.push("Vulkan");
    }
    if b.contains(wgpu::Backends::GL) {
        names.push("GL");
    }
    if names.is_empty() {
        "the requested backends".to_owned()
    } else {
        names.join(" and ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use relief_core::Choice;

    #[test]
    fn every_backend_maps_to_one_wgpu_backend() {
        for &b in <Backend as Choice>::ALL {
            let set = wgpu_backends(b);
            assert_eq!(set.bits().count_ones(), 1, "{b}");
            assert_eq!(instance_backends(Some(b), wgpu::Backends::all()), set);
        }
        let env = wgpu::Backends::GL;
        assert_eq!(instance_backends(None, env), env);
    }
}
