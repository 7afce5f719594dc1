//! Denoises an OFF mesh: `cargo run --example denoise -- in.off out.off [method]`.
//! Faces with more than 3 corners are fanned into triangles; the default method is gradient-nlm.
use meshdenoise::{Mesh, Method, Params};
use std::process::ExitCode;

type Triangles = Vec<[u32; 3]>;

fn read_off(path: &str) -> Result<(Vec<[f64; 3]>, Triangles), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    // Lines without comments and blanks, as token lists.
    let mut lines = text
        .lines()
        .map(|line| line.split('#').next().unwrap().split_whitespace().collect::<Vec<_>>())
        .filter(|tokens| !tokens.is_empty());
    let bad = |what: &str| format!("{path}: {what}");
    let mut header = lines.next().ok_or_else(|| bad("empty file"))?;
    if header[0] != "OFF" {
        return Err(bad("not an OFF file (the first word is not OFF)"));
    }
    header.remove(0);
    if header.is_empty() {
        header = lines.next().ok_or_else(|| bad("missing the counts line"))?;
    }
    let count = |i: usize| -> Result<usize, String> {
        header.get(i).and_then(|t| t.parse().ok()).ok_or_else(|| bad("bad counts line"))
    };
    let (vertex_count, face_count) = (count(0)?, count(1)?);

    let mut vertices = Vec::with_capacity(vertex_count);
    for v in 0..vertex_count {
        let tokens = lines.next().ok_or_else(|| bad(&format!("missing vertex {v}")))?;
        let mut xyz = [0.0; 3];
        for (axis, value) in xyz.iter_mut().enumerate() {
            *value = tokens
                .get(axis)
                .and_then(|t| t.parse().ok())
                .ok_or_else(|| bad(&format!("vertex {v}: expected 3 numbers")))?;
        }
        vertices.push(xyz);
    }
    let mut triangles = Vec::with_capacity(face_count);
    for f in 0..face_count {
        let tokens = lines.next().ok_or_else(|| bad(&format!("missing face {f}")))?;
        let corners: usize = tokens.first().and_then(|t| t.parse().ok()).unwrap_or(0);
        let indices: Vec<u32> = tokens
            .iter()
            .skip(1)
            .take(corners)
            .map(|t| t.parse())
            .collect::<Result<_, _>>()
            .map_err(|_| bad(&format!("face {f}: bad vertex index")))?;
        if corners < 3 || indices.len() != corners {
            return Err(bad(&format!("face {f}: expected at least 3 vertex indices")));
        }
        for k in 1..corners - 1 {
            triangles.push([indices[0], indices[k], indices[k + 1]]); // fan
        }
    }
    Ok((vertices, triangles))
}

fn write_off(path: &str, vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<(), String> {
    use std::fmt::Write;
    let mut text = format!("OFF\n{} {} 0\n", vertices.len(), triangles.len());
    for [x, y, z] in vertices {
        writeln!(text, "{x:?} {y:?} {z:?}").unwrap(); // shortest text that reads back exactly
    }
    for [a, b, c] in triangles {
        writeln!(text, "3 {a} {b} {c}").unwrap();
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}"))
}

fn run(input: &str, output: &str, method: Method) -> Result<(), String> {
    let (vertices, triangles) = read_off(input)?;
    let mut mesh = Mesh::new(&vertices, &triangles).map_err(|e| format!("{input}: {e}"))?;
    let params = Params::new(method).map_err(|e| e.to_string())?;
    mesh.denoise(&params, None).map_err(|e| format!("{method}: {e}"))?;
    write_off(output, &mesh.vertices(), &triangles)?;
    eprintln!(
        "denoised {} vertices, {} triangles with {method} into {output}",
        mesh.vertex_count(),
        mesh.triangle_count()
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 || args.len() > 4 {
        eprintln!("usage: {} in.off out.off [method]", args[0]);
        return ExitCode::from(2);
    }
    let method = match args.get(3).map(|name| name.parse::<Method>()) {
        None => Method::default(),
        Some(Ok(method)) => method,
        Some(Err(error)) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    match run(&args[1], &args[2], method) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
