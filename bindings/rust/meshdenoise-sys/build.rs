//! Finds libmeshdenoise and links it.
//!
//! Where: the directory in MESHDENOISE_LIB_DIR if set, else the `-L` directories
//! `pkg-config --libs-only-L meshdenoise` prints (PKG_CONFIG names another pkg-config program),
//! else the linker's default paths (pkg-config prints no `-L` for a system directory).
//!
//! How: with the `static` feature, `libmeshdenoise.a` and the C++ runtime it needs, so the
//! program does not depend on libmeshdenoise at run time. Otherwise `libmeshdenoise.so`, and the
//! program needs the loader to find `libmeshdenoise.so.0` when it starts:
//! - this crate's tests get an rpath to the directory, and the `meshdenoise` crate's tests and
//!   examples too, through the `links` metadata (DEP_MESHDENOISE_LIB_DIRS). An rpath cannot
//!   reach further: Cargo passes `rustc-link-arg` only to the targets of the package whose build
//!   script prints it, never to dependents (rust-lang/cargo#9554);
//! - for dependents, the library is linked through symlinks in OUT_DIR/lib: Cargo adds link
//!   search directories inside its target directory to the loader path (LD_LIBRARY_PATH) of the
//!   programs `cargo run` and `cargo test` start, so those find the library with nothing set.
//!   The same binary started by hand needs the library on the loader path (a system directory,
//!   ldconfig, LD_LIBRARY_PATH) or the `static` feature.
use std::env;
use std::fs;
use std::io;
#[cfg(unix)]
use std::os::unix::fs::symlink;
#[cfg(windows)]
use std::os::windows::fs::symlink_file as symlink;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What `libmeshdenoise.a` needs besides itself: meshdenoise.pc's `Libs.private`.
const STATIC_DEPENDENCIES: [&str; 3] = ["stdc++", "pthread", "m"];
/// The names the linker (`-lmeshdenoise`) and the loader (the SONAME) look for.
const SHARED_NAMES: [&str; 2] = ["libmeshdenoise.so", "libmeshdenoise.so.0"];

fn pkg_config_dirs() -> Vec<String> {
    let program = env::var("PKG_CONFIG").unwrap_or_else(|_| "pkg-config".to_string());
    match Command::new(&program).args(["--libs-only-L", "meshdenoise"]).output() {
        Ok(out) if out.status.success() => String::from_utf8_lossy(&out.stdout)
            .split_whitespace()
            .filter_map(|flag| flag.strip_prefix("-L"))
            .filter(|dir| !dir.is_empty())
            .map(str::to_string)
            .collect(),
        Ok(out) => {
            println!(
                "cargo:warning=`{program} --libs-only-L meshdenoise` failed ({}): {}; set \
                 MESHDENOISE_LIB_DIR to the directory of libmeshdenoise",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            );
            Vec::new()
        }
        Err(error) => {
            println!(
                "cargo:warning=cannot run {program} ({error}); set MESHDENOISE_LIB_DIR to the \
                 directory of libmeshdenoise"
            );
            Vec::new()
        }
    }
}

/// OUT_DIR/lib with symlinks to the shared library in the first of `dirs` that has it (the one
/// the linker would take), or None when none has it.
fn link_through_out_dir(dirs: &[String]) -> io::Result<Option<PathBuf>> {
    let Some(found) = dirs.iter().map(Path::new).find(|dir| dir.join(SHARED_NAMES[0]).exists())
    else {
        return Ok(None);
    };
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("Cargo sets OUT_DIR")).join("lib");
    fs::create_dir_all(&out)?;
    for name in SHARED_NAMES {
        let (target, link) = (found.join(name), out.join(name));
        match fs::remove_file(&link) {
            Err(error) if error.kind() != io::ErrorKind::NotFound => return Err(error),
            _ => {}
        }
        if target.exists() {
            symlink(&target, &link)?;
        }
    }
    Ok(Some(out))
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    for var in ["MESHDENOISE_LIB_DIR", "PKG_CONFIG", "PKG_CONFIG_PATH", "PKG_CONFIG_LIBDIR"] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    let dirs: Vec<String> = match env::var("MESHDENOISE_LIB_DIR") {
        Ok(dir) if !dir.is_empty() => vec![dir],
        _ => pkg_config_dirs(),
    }
    .into_iter()
    // pkg-config's relocatable prefix gives .../lib/pkgconfig/../../lib: tidy it for the rpath.
    .map(|dir| fs::canonicalize(&dir).map_or(dir, |p| p.display().to_string()))
    .collect();

    if env::var_os("CARGO_FEATURE_STATIC").is_some() {
        for dir in &dirs {
            println!("cargo:rustc-link-search=native={dir}");
        }
        println!("cargo:rustc-link-lib=static=meshdenoise");
        for library in STATIC_DEPENDENCIES {
            println!("cargo:rustc-link-lib=dylib={library}");
        }
        return;
    }
    match link_through_out_dir(&dirs) {
        Ok(Some(out)) => println!("cargo:rustc-link-search=native={}", out.display()),
        Ok(None) => {}
        Err(error) => panic!("cannot link libmeshdenoise into OUT_DIR/lib: {error}"),
    }
    for dir in &dirs {
        println!("cargo:rustc-link-search=native={dir}");
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
    println!("cargo:rustc-link-lib=dylib=meshdenoise");
    // Metadata for dependents: DEP_MESHDENOISE_LIB_DIRS (':'-separated).
    println!("cargo:lib_dirs={}", dirs.join(":"));
}
