//! The `painterly` binary: see [`painterly::app::cli`].

fn main() -> std::process::ExitCode {
    // Mesa's Vulkan device-select layer connects to Wayland while listing devices, and where
    // XDG_RUNTIME_DIR is unset (no Wayland session: CI, containers, ssh) libwayland prints
    // "error: XDG_RUNTIME_DIR is invalid or not set in the environment." twice on a run that
    // then succeeds. Without a session that layer has nothing to select by, and wgpu chooses
    // the adapter itself, so it is switched off there (the loader's own switch for it).
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        // SAFETY: the first statement of the process, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    // A closed output pipe ends the program as it ends `cat`, instead of a panic in println!.
    #[cfg(unix)]
    // SAFETY: restores the default disposition of one signal, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    painterly::app::cli::main()
}
