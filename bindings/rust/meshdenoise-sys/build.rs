//! Finds libmeshdenoise: the directory in MESHDENOISE_LIB_DIR if set, else the `-L` directories
//! `pkg-config --libs-only-L meshdenoise` prints (PKG_CONFIG names another pkg-config program),
//! else the linker's default paths. Each directory also goes into an rpath of this crate's tests
//! and, through the `links` metadata (DEP_MESHDENOISE_LIB_DIRS), of dependents that ask for it.
use std::env;
use std::process::Command;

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
                 MESHDENOISE_LIB_DIR to the directory of libmeshdenoise.so",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            );
            Vec::new()
        }
        Err(error) => {
            println!(
                "cargo:warning=cannot run {program} ({error}); set MESHDENOISE_LIB_DIR to the \
                 directory of libmeshdenoise.so"
            );
            Vec::new()
        }
    }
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
    .map(|dir| std::fs::canonicalize(&dir).map_or(dir, |p| p.display().to_string()))
    .collect();
    for dir in &dirs {
        println!("cargo:rustc-link-search=native={dir}");
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
    println!("cargo:rustc-link-lib=dylib=meshdenoise");
    // Metadata for dependents: DEP_MESHDENOISE_LIB_DIRS (':'-separated).
    println!("cargo:lib_dirs={}", dirs.join(":"));
}
