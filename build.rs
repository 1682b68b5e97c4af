//! Build script: gives the shared library an SONAME (`libhoule.so.<major>`), so that
//! programs linked against it record that name rather than the path they were linked from.
//! Needs nothing from the network and no tool beyond cargo.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let elf = !matches!(os.as_str(), "macos" | "ios" | "windows");
    if elf {
        let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_else(|_| "0".into());
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libhoule.so.{major}");
    }
}
