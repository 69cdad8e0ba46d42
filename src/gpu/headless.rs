//! A quiet GPU probe on a headless machine. When wgpu creates its Vulkan instance it enables
//! every window-system extension the loader offers; Mesa's device-selection layer
//! (`VK_LAYER_MESA_device_select`, present wherever Mesa's Vulkan drivers are installed)
//! then tries to connect to a Wayland display to find the default GPU, and libwayland
//! prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment." to stderr —
//! twice per probe — when there is no session. The layer only orders the devices (we pick
//! the adapter ourselves, see `context::select`) and cannot find a Wayland display there
//! anyway, so on such a machine we switch it off with its own variable, `NODEVICE_SELECT=1`.
//! Every device is still listed: the layer adds none.

/// Whether libwayland would print its XDG_RUNTIME_DIR error on a connection attempt, and
/// the user has not chosen a device through the layer (`MESA_VK_DEVICE_SELECT`,
/// `DRI_PRIME`) or switched it on or off (`NODEVICE_SELECT`) themselves. `var` reads one
/// environment variable (`None` when unset).
pub fn should_disable_device_select(var: impl Fn(&str) -> Option<String>) -> bool {
    let chosen_by_user = ["NODEVICE_SELECT", "MESA_VK_DEVICE_SELECT", "DRI_PRIME"];
    if chosen_by_user.iter().any(|name| var(name).is_some()) {
        return false;
    }
    // libwayland: a passed socket, or an absolute display path, needs no runtime dir.
    let absolute = |name: &str| var(name).is_some_and(|v| v.starts_with('/'));
    if var("WAYLAND_SOCKET").is_some() || absolute("WAYLAND_DISPLAY") {
        return false;
    }
    !absolute("XDG_RUNTIME_DIR")
}

/// Sets `NODEVICE_SELECT=1` where [`should_disable_device_select`] says so. Call it first
/// thing in `main`, before any thread exists (changing the environment while another
/// thread reads it is undefined behaviour in C libraries); the binary does.
pub fn quiet_gpu_probe_on_headless_machines() {
    if should_disable_device_select(|name| std::env::var(name).ok()) {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

#[cfg(test)]
mod tests {
    use super::should_disable_device_select;

    fn with(vars: &[(&str, &str)]) -> bool {
        should_disable_device_select(|name| {
            vars.iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.to_string())
        })
    }

    #[test]
    fn only_a_machine_without_a_wayland_runtime_dir_disables_the_layer() {
        assert!(with(&[]), "headless: no session at all");
        assert!(with(&[("XDG_RUNTIME_DIR", "relative")]), "invalid dir");
        assert!(with(&[("WAYLAND_DISPLAY", "wayland-0")]), "display, no dir");
        assert!(!with(&[("XDG_RUNTIME_DIR", "/run/user/1000")]), "desktop");
        assert!(!with(&[("WAYLAND_DISPLAY", "/tmp/wayland-0")]));
        assert!(!with(&[("WAYLAND_SOCKET", "3")]));
        for user in ["NODEVICE_SELECT", "MESA_VK_DEVICE_SELECT", "DRI_PRIME"] {
            assert!(!with(&[(user, "1")]), "{user} is the user's choice");
        }
    }
}
