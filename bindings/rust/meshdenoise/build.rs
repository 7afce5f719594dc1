//! Puts the library directories that meshdenoise-sys found (its `links` metadata) into an rpath
//! of this crate's tests and examples, so they run without LD_LIBRARY_PATH (with the `static`
//! feature there is none and no need).
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_MESHDENOISE_LIB_DIRS");
    if let Ok(dirs) = std::env::var("DEP_MESHDENOISE_LIB_DIRS") {
        for dir in dirs.split(':').filter(|d| !d.is_empty()) {
            println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
        }
    }
}
