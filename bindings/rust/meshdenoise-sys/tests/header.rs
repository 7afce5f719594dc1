//! The declarations in src/lib.rs match include/meshdenoise/meshdenoise.h: every `MDN_API`
//! function is declared with the same parameter and return types, every enum constant and
//! version macro has the same value, and nothing extra is declared. Plus a call of mdn_version.
use std::collections::BTreeMap;
use std::ffi::CStr;
use std::path::PathBuf;

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn header() -> String {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    strip_c_comments(&read(dir.join("../../../include/meshdenoise/meshdenoise.h")))
}

fn rust_source() -> String {
    let text = read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs"));
    text.lines().map(|line| line.split("//").next().unwrap()).collect::<Vec<_>>().join("\n")
}

fn strip_c_comments(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("/*") {
        out.push_str(&rest[..start]);
        let end = rest[start..].find("*/").expect("unterminated comment") + start + 2;
        rest = &rest[end..];
    }
    out.push_str(rest);
    out.lines().map(|l| l.split("//").next().unwrap()).collect::<Vec<_>>().join("\n")
}

fn squash(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Splits at commas outside (), <> and [].
fn split_top(text: &str) -> Vec<String> {
    let (mut depth, mut parts, mut current) = (0i32, Vec::new(), String::new());
    for ch in text.chars() {
        match ch {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(squash(&current));
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(ch);
    }
    if !squash(&current).is_empty() {
        parts.push(squash(&current));
    }
    parts
}

/// The Rust spelling of a C type such as "const double *" or "mdn_mesh **".
fn rust_type(c_type: &str) -> String {
    let spaced = c_type.replace('*', " * ");
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    let stars = tokens.iter().filter(|t| **t == "*").count();
    let first_star = tokens.iter().position(|t| *t == "*").unwrap_or(tokens.len());
    assert!(!tokens[first_star..].contains(&"const"), "const pointer in {c_type}");
    let base_const = tokens[..first_star].contains(&"const");
    let base: Vec<&str> = tokens[..first_star].iter().copied().filter(|t| *t != "const").collect();
    let base = match base.join(" ").as_str() {
        "double" => "c_double".to_string(),
        "char" => "c_char".to_string(),
        "void" => "c_void".to_string(),
        "int" => "c_int".to_string(),
        "unsigned" | "unsigned int" => "c_uint".to_string(),
        "long long" => "c_longlong".to_string(),
        "size_t" => "usize".to_string(),
        "uint32_t" => "u32".to_string(),
        other if other.starts_with("mdn_") => other.to_string(),
        other => panic!("no Rust spelling for C type '{other}' (in '{c_type}')"),
    };
    let mut result = base;
    for level in 0..stars {
        let pointer = if level == 0 && base_const { "*const " } else { "*mut " };
        result = format!("{pointer}{result}");
    }
    result
}

#[derive(Debug, PartialEq)]
struct Signature {
    params: Vec<String>,
    result: String,
}

fn c_functions() -> BTreeMap<String, Signature> {
    let text = header();
    let mut functions = BTreeMap::new();
    // Declarations start a line with MDN_API (the #define lines of MDN_API itself do not).
    for (at, _) in text.match_indices("\nMDN_API ") {
        let chunk = &text[at + "\nMDN_API ".len()..];
        let declaration = &chunk[..chunk.find(';').expect("declaration without ';'")];
        let open = declaration.find('(').unwrap();
        let close = declaration.rfind(')').unwrap();
        let head = squash(&declaration[..open]);
        let name_at = head.rfind(|c: char| !(c.is_alphanumeric() || c == '_')).map_or(0, |i| i + 1);
        let (result, name) = (head[..name_at].trim(), &head[name_at..]);
        let params: Vec<String> = split_top(&declaration[open + 1..close])
            .into_iter()
            .filter(|p| p != "void")
            .map(|p| {
                let name_at = p.rfind(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap();
                rust_type(&p[..=name_at])
            })
            .collect();
        let result = if result == "void" { String::new() } else { rust_type(result) };
        functions.insert(name.to_string(), Signature { params, result });
    }
    functions
}

fn rust_functions() -> BTreeMap<String, Signature> {
    let text = rust_source();
    let mut functions = BTreeMap::new();
    for chunk in text.split("pub fn ").skip(1) {
        let open = chunk.find('(').unwrap();
        let name = chunk[..open].trim().to_string();
        let (mut depth, mut close) = (0, 0);
        for (i, ch) in chunk.char_indices().skip(open) {
            match ch {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        close = i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let params = split_top(&chunk[open + 1..close])
            .into_iter()
            .map(|p| squash(p.split_once(':').expect("parameter without type").1))
            .collect();
        let tail = &chunk[close + 1..chunk[close..].find(';').unwrap() + close];
        let result = tail.trim().strip_prefix("->").map_or(String::new(), squash);
        functions.insert(name, Signature { params, result });
    }
    functions
}

#[test]
fn every_header_function_is_declared_with_the_same_signature() {
    let c = c_functions();
    let rust = rust_functions();
    assert!(c.len() >= 30, "parsed only {} functions from the header: {:?}", c.len(), c.keys());
    for (name, signature) in &c {
        let declared =
            rust.get(name).unwrap_or_else(|| panic!("{name} is not declared in src/lib.rs"));
        assert_eq!(declared, signature, "signature of {name}");
    }
    for name in rust.keys() {
        assert!(c.contains_key(name), "src/lib.rs declares {name}, which the header lacks");
    }
}

#[test]
fn enum_constants_and_version_macros_match() {
    let text = header();
    let source = squash(&rust_source());
    let mut constants = Vec::new();
    for chunk in text.split("typedef enum").skip(1) {
        let body = &chunk[chunk.find('{').unwrap() + 1..chunk.find('}').unwrap()];
        for entry in split_top(body) {
            let (name, value) =
                entry.split_once('=').expect("enum constant without explicit value");
            constants.push((name.trim().to_string(), value.trim().to_string()));
        }
    }
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() == 3 && words[0] == "#define" && words[1].starts_with("MDN_VERSION_") {
            constants.push((words[1].to_string(), words[2].to_string()));
        }
    }
    assert!(constants.len() >= 20, "parsed only {constants:?}");
    for (name, value) in constants {
        let declaration = format!("pub const {name}: ");
        let at = source.find(&declaration).unwrap_or_else(|| panic!("{name} is not declared"));
        let rest = &source[at + declaration.len()..];
        let declared = rest[..rest.find(';').unwrap()].split('=').nth(1).unwrap().trim();
        assert_eq!(declared, value, "value of {name}");
    }
}

#[test]
fn mdn_version_matches_these_declarations() {
    let version = unsafe { meshdenoise_sys::mdn_version() };
    assert_eq!(version >> 16, meshdenoise_sys::MDN_VERSION_MAJOR);
    assert!(version >= meshdenoise_sys::MDN_VERSION, "library {version:#x} older than the header");
    let text = unsafe { CStr::from_ptr(meshdenoise_sys::mdn_version_string()) };
    let expected = format!("{}.{}.{}", version >> 16, (version >> 8) & 0xff, version & 0xff);
    assert_eq!(text.to_str().unwrap(), expected);
}

#[test]
fn a_raw_round_trip() {
    use meshdenoise_sys::*;
    let xyz = [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let triangles = [0u32, 1, 2];
    let mut mesh = std::ptr::null_mut();
    unsafe {
        assert_eq!(mdn_mesh_create(xyz.as_ptr(), 3, triangles.as_ptr(), 1, &mut mesh), MDN_OK);
        assert_eq!(mdn_mesh_vertex_count(mesh), 3);
        let mut out = [7.0f64; 9];
        assert_eq!(mdn_mesh_get_vertices(mesh, out.as_mut_ptr(), 3), MDN_OK);
        assert_eq!(out, xyz);
        assert_eq!(mdn_mesh_get_vertices(mesh, out.as_mut_ptr(), 2), MDN_ERROR_INVALID_ARGUMENT);
        let message = CStr::from_ptr(mdn_last_error()).to_str().unwrap();
        assert!(message.contains("holds 2 vertices"), "{message}");
        mdn_mesh_destroy(mesh);
        mdn_mesh_destroy(std::ptr::null_mut());
    }
}
