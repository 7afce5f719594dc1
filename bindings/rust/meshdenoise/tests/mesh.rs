use meshdenoise::{
    denoise, deviation, Error, Mesh, Method, ParamType, Params, Status, Tiling, Value,
};
use std::collections::HashMap;
use std::ops::ControlFlow;
use std::panic::{self, AssertUnwindSafe};

/// A unit icosphere, consistently oriented outwards.
fn icosphere(level: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let unit = |v: [f64; 3]| {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    #[rustfmt::skip]
    let mut vertices: Vec<[f64; 3]> = [
        [-1.0, t, 0.0], [1.0, t, 0.0], [-1.0, -t, 0.0], [1.0, -t, 0.0],
        [0.0, -1.0, t], [0.0, 1.0, t], [0.0, -1.0, -t], [0.0, 1.0, -t],
        [t, 0.0, -1.0], [t, 0.0, 1.0], [-t, 0.0, -1.0], [-t, 0.0, 1.0],
    ].into_iter().map(unit).collect();
    #[rustfmt::skip]
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
        [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
        [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..level {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut middle = |a: u32, b: u32, vertices: &mut Vec<[f64; 3]>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (vertices[a as usize], vertices[b as usize]);
                vertices.push(unit([
                    (p[0] + q[0]) / 2.0,
                    (p[1] + q[1]) / 2.0,
                    (p[2] + q[2]) / 2.0,
                ]));
                (vertices.len() - 1) as u32
            })
        };
        let mut refined = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = middle(a, b, &mut vertices);
            let bc = middle(b, c, &mut vertices);
            let ca = middle(c, a, &mut vertices);
            refined.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = refined;
    }
    (vertices, faces)
}

/// Gaussian noise from a fixed xorshift generator (Box-Muller).
fn add_noise(vertices: &[[f64; 3]], sigma: f64, seed: u64) -> Vec<[f64; 3]> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss = move || {
        let (u, v) = (uniform(), uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    vertices
        .iter()
        .map(|p| [p[0] + sigma * gauss(), p[1] + sigma * gauss(), p[2] + sigma * gauss()])
        .collect()
}

/// Mean deviation of the vertex norms from their mean (shrinking does not count).
fn sphere_error(vertices: &[[f64; 3]]) -> f64 {
    let norms: Vec<f64> =
        vertices.iter().map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()).collect();
    let mean = norms.iter().sum::<f64>() / norms.len() as f64;
    norms.iter().map(|n| (n - mean).abs()).sum::<f64>() / norms.len() as f64
}

fn bits(vertices: &[[f64; 3]]) -> Vec<u64> {
    vertices.iter().flatten().map(|c| c.to_bits()).collect()
}

fn noisy_sphere() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (sphere, triangles) = icosphere(3);
    (add_noise(&sphere, 0.02, 1), triangles)
}

#[test]
fn noise_estimate_of_a_noisy_sphere() {
    let (noisy, triangles) = noisy_sphere();
    let sigma = Mesh::new(&noisy, &triangles).unwrap().estimate_noise().unwrap();
    assert!((sigma / 0.02 - 1.0).abs() < 0.2, "estimate {sigma} for sigma 0.02");
    let (clean, _) = icosphere(3);
    assert!(Mesh::new(&clean, &triangles).unwrap().estimate_noise().unwrap() < 0.002);
}

#[test]
fn version_and_methods() {
    let (major, minor, _) = meshdenoise::version();
    assert_eq!(major, meshdenoise::sys::MDN_VERSION_MAJOR);
    assert!(minor >= meshdenoise::sys::MDN_VERSION_MINOR);
    assert!(meshdenoise::version_string().starts_with("0."));
    assert!(["baseline", "avx2", "avx512"].contains(&meshdenoise::isa()));
    let names: Vec<&str> = Method::all().iter().map(|m| m.name()).collect();
    assert_eq!(names, ["gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian"]);
    for method in Method::ALL {
        assert_eq!(Method::from_name(method.name()).unwrap(), method);
        assert_eq!(method.name().parse::<Method>().unwrap(), method);
        assert_eq!(method.to_string(), method.name());
    }
    // SAFETY: never fails.
    let raw = unsafe { meshdenoise::sys::mdn_default_method() };
    assert_eq!(Method::default().raw(), raw);
    let error = Method::from_name("gaussian").unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
    assert!(error.message.contains("taubin"), "{error}");
}

#[test]
fn round_trip() {
    let (vertices, triangles) = noisy_sphere();
    let mesh = Mesh::new(&vertices, &triangles).unwrap();
    assert_eq!(mesh.vertex_count(), vertices.len());
    assert_eq!(mesh.triangle_count(), triangles.len());
    assert_eq!(bits(&mesh.vertices()), bits(&vertices));
    let mut small = vec![[0.0; 3]; vertices.len() - 1];
    let error = mesh.copy_vertices_to(&mut small).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
    assert!(format!("{mesh:?}").contains("vertex_count"));
}

#[test]
fn round_trip_f32_and_u64() {
    let (vertices, triangles) = noisy_sphere();
    let narrow: Vec<[f32; 3]> = vertices.iter().map(|p| p.map(|c| c as f32)).collect();
    let wide: Vec<[u64; 3]> = triangles.iter().map(|t| t.map(u64::from)).collect();
    let mesh = Mesh::from_buffers(&narrow, &wide).unwrap();
    assert_eq!(mesh.vertices_f32(), narrow);
    let widened: Vec<[f64; 3]> = narrow.iter().map(|p| p.map(f64::from)).collect();
    assert_eq!(bits(&mesh.vertices()), bits(&widened));
}

#[test]
fn denoising_brings_a_noisy_sphere_closer() {
    let (noisy, triangles) = noisy_sphere();
    let before = sphere_error(&noisy);
    for method in [Method::Taubin, Method::GradientNlm, Method::Laplacian] {
        let result = denoise(&noisy, &triangles, method).unwrap();
        assert_eq!(result.len(), noisy.len());
        assert!(
            sphere_error(&result) < 0.6 * before,
            "{method}: {} vs {before}",
            sphere_error(&result)
        );
    }
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    mesh.denoise_default().unwrap();
    assert_eq!(
        bits(&mesh.vertices()),
        bits(&denoise(&noisy, &triangles, Method::GradientNlm).unwrap())
    );
}

#[test]
fn methods_not_built_yet_work_or_say_so() {
    let (noisy, triangles) = noisy_sphere();
    for method in [Method::Bilateral, Method::VertexNlm] {
        match denoise(&noisy, &triangles, method) {
            Ok(result) => assert!(sphere_error(&result) < sphere_error(&noisy), "{method}"),
            Err(error) => {
                assert_eq!(error.status, Status::InvalidArgument, "{error}");
                assert!(error.message.contains("not built yet"), "{error}");
            }
        }
    }
}

#[test]
fn parameters() {
    let mut params = Params::new(Method::Taubin).unwrap();
    assert_eq!(params.method(), Method::Taubin);
    let names = params.names();
    for name in ["iterations", "lambda", "mu", "weights"] {
        assert!(names.contains(&name), "{names:?}");
    }
    params.set_int("iterations", 4).unwrap();
    params.set_double("lambda", 0.25).unwrap();
    params.set_int("lambda", 1).unwrap(); // an integer value for a double parameter
    assert_eq!(params.get_double("lambda").unwrap(), 1.0);
    params.set_choice("weights", "cotangent").unwrap();
    assert_eq!(params.get_int("iterations").unwrap(), 4);
    assert_eq!(params.get_choice("weights").unwrap(), "cotangent");
    assert_eq!(params.get("weights").unwrap(), Value::Choice("cotangent"));
    assert_eq!(params.kind("mu").unwrap(), ParamType::Double);
    let copy = params.clone();
    assert_eq!(copy.get("iterations").unwrap(), Value::Int(4));
    assert_eq!(copy.get("weights").unwrap(), Value::Choice("cotangent"));
    assert!(format!("{copy:?}").contains("cotangent"));

    let weights = params.info("weights").unwrap();
    assert_eq!(weights.kind, ParamType::Choice);
    assert_eq!(weights.choices, ["uniform", "cotangent"]);
    assert_eq!(weights.bounds, (0.0, 1.0));
    let iterations = params.info("iterations").unwrap();
    assert!(iterations.bounds.0 <= iterations.default && iterations.default <= iterations.bounds.1);
    assert!(!iterations.description.is_empty());
    assert_eq!(params.infos().len(), names.len());

    let mut gradient = Params::new(Method::GradientNlm).unwrap();
    assert!(gradient.presets().contains(&"paper"));
    gradient.preset("paper").unwrap();
    let error = gradient.preset("nope").unwrap_err();
    assert!(error.message.contains("paper"), "{error}");
}

#[test]
fn errors_carry_status_and_message() {
    let (mut vertices, mut triangles) = noisy_sphere();
    vertices[5][1] = f64::NAN;
    let error = Mesh::new(&vertices, &triangles).unwrap_err();
    assert_eq!(error.status, Status::InvalidMesh);
    assert_eq!(error.status.code(), 2);
    assert!(error.message.contains("vertex 5"), "{error}");
    assert!(error.to_string().starts_with("invalid mesh: "), "{error}");
    let as_dyn: Box<dyn std::error::Error> = Box::new(error.clone());
    assert_eq!(as_dyn.to_string(), error.to_string());

    vertices[5][1] = 0.0;
    triangles[9][2] = vertices.len() as u32;
    let error = Mesh::new(&vertices, &triangles).unwrap_err();
    assert_eq!(error.status, Status::InvalidMesh);
    assert!(error.message.contains("triangle 9"), "{error}");

    assert_eq!(Mesh::new(&vertices, &[]).unwrap_err().status, Status::InvalidMesh);

    let mut params = Params::new(Method::Taubin).unwrap();
    let error = params.set_int("iteration", 3).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
    assert!(error.message.contains("iteration") && error.message.contains("lambda"), "{error}");
    let error = params.set_int("iterations", 0).unwrap_err();
    assert!(error.message.contains("iterations"), "{error}");
    assert_eq!(
        params.get_int("iterations").unwrap(),
        params.info("iterations").unwrap().default as i64
    );
    assert_eq!(params.set_double("iterations", 2.5).unwrap_err().status, Status::InvalidArgument);
    assert_eq!(params.set_double("mu", f64::NAN).unwrap_err().status, Status::InvalidArgument);
    let error = params.set_choice("weights", "cubic").unwrap_err();
    assert!(error.message.contains("cotangent"), "{error}");
    let error = params.set_int("nul\0name", 1).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
}

#[test]
fn cancellation_leaves_the_vertices_unchanged() {
    let (noisy, triangles) = noisy_sphere();
    for method in [Method::GradientNlm, Method::Taubin, Method::Laplacian] {
        let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
        let params = Params::new(method).unwrap();
        let mut calls = Vec::new();
        let error = mesh
            .denoise(
                &params,
                Some(&mut |fraction: f64, stage: &str| {
                    calls.push((fraction, stage.to_string()));
                    if calls.len() >= 2 {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                }),
            )
            .unwrap_err();
        assert_eq!(error.status, Status::Cancelled, "{error}");
        assert_eq!(calls.len(), 2);
        assert!(calls.iter().all(|(f, s)| (0.0..=1.0).contains(f) && !s.is_empty()));
        assert_eq!(bits(&mesh.vertices()), bits(&noisy), "{method}");
        mesh.denoise(&params, None).unwrap(); // still usable
        assert_ne!(bits(&mesh.vertices()), bits(&noisy));
    }
}

#[test]
fn progress_runs_to_one() {
    let (noisy, triangles) = noisy_sphere();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    let mut fractions = Vec::new();
    let params = Params::new(Method::GradientNlm).unwrap();
    mesh.denoise(
        &params,
        Some(&mut |f: f64, _: &str| {
            fractions.push(f);
            ControlFlow::Continue(())
        }),
    )
    .unwrap();
    assert!(fractions.windows(2).all(|w| w[0] <= w[1]), "{fractions:?}");
    assert_eq!(fractions.last(), Some(&1.0));
}

#[test]
fn a_panicking_callback_is_caught_and_resumed() {
    let (noisy, triangles) = noisy_sphere();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    let params = Params::new(Method::GradientNlm).unwrap();
    let mut calls = 0;
    let caught = panic::catch_unwind(AssertUnwindSafe(|| {
        mesh.denoise(
            &params,
            Some(&mut |_: f64, _: &str| -> ControlFlow<()> {
                calls += 1;
                panic!("from the callback")
            }),
        )
    }));
    let payload = caught.expect_err("the panic was not resumed");
    assert_eq!(payload.downcast_ref::<&str>(), Some(&"from the callback"));
    assert_eq!(calls, 1, "the panic did not cancel the run");
    assert_eq!(bits(&mesh.vertices()), bits(&noisy));
    mesh.denoise(&params, None).unwrap();
}

#[test]
fn meshes_and_params_move_between_threads() {
    let (noisy, triangles) = noisy_sphere();
    let expected = denoise(&noisy, &triangles, Method::GradientNlm).unwrap();
    let other = add_noise(&icosphere(3).0, 0.02, 7);
    let other_expected = denoise(&other, &triangles, Method::Taubin).unwrap();

    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    let params = Params::new(Method::GradientNlm).unwrap();
    let mut second = Mesh::new(&other, &triangles).unwrap();
    let taubin = Params::new(Method::Taubin).unwrap();
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(move || {
            mesh.denoise(&params, None).unwrap();
            mesh
        });
        let b = scope.spawn(move || {
            second.denoise(&taubin, None).unwrap();
            second.vertices()
        });
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(bits(&a.vertices()), bits(&expected));
    assert_eq!(bits(&b), bits(&other_expected));

    fn assert_send<T: Send>() {}
    assert_send::<Mesh>();
    assert_send::<Params>();
    assert_send::<Error>();
}

#[test]
fn set_vertices_matches_a_fresh_mesh() {
    let (noisy, triangles) = noisy_sphere();
    let (sphere, _) = icosphere(3);
    let other = add_noise(&sphere, 0.03, 7);
    let mut fresh = Mesh::new(&other, &triangles).unwrap();
    fresh.denoise_default().unwrap();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    mesh.denoise_default().unwrap();
    mesh.set_vertices(&other).unwrap();
    assert_eq!(mesh.vertices(), other);
    mesh.denoise_default().unwrap();
    assert_eq!(mesh.vertices(), fresh.vertices());
    let before = mesh.vertices();
    let error = mesh.set_vertices(&other[1..]).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
    let mut broken = other.clone();
    broken[5][0] = f64::NAN;
    assert_eq!(mesh.set_vertices(&broken).unwrap_err().status, Status::InvalidMesh);
    assert_eq!(mesh.vertices(), before);
}

#[test]
fn vertex_weights_hold_and_free() {
    let (noisy, triangles) = noisy_sphere();
    let mut free = Mesh::new(&noisy, &triangles).unwrap();
    free.denoise_default().unwrap();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    mesh.set_vertex_weights(Some(&vec![1.0; noisy.len()])).unwrap();
    mesh.denoise_default().unwrap();
    assert_eq!(mesh.vertices(), free.vertices());
    let weights: Vec<f64> = (0..noisy.len()).map(|i| if i % 5 == 0 { 0.0 } else { 1.0 }).collect();
    let mut held = Mesh::new(&noisy, &triangles).unwrap();
    held.set_vertex_weights(Some(&weights)).unwrap();
    held.denoise_default().unwrap();
    let out = held.vertices();
    for i in (0..noisy.len()).step_by(5) {
        assert_eq!(out[i], noisy[i]);
    }
    let error = held.set_vertex_weights(Some(&[0.5, 2.0])).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
    held.set_vertex_weights(None).unwrap();
}

#[test]
fn a_callback_cannot_change_the_mesh_it_denoises() {
    // Safe Rust cannot borrow the mesh inside its own denoise; through the raw handle the
    // library refuses, and the run goes on.
    let (noisy, triangles) = noisy_sphere();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    let raw = mesh.as_ptr() as *mut meshdenoise::sys::mdn_mesh;
    let params = Params::new(Method::GradientNlm).unwrap();
    let mut refused = Vec::new();
    mesh.denoise(
        &params,
        Some(&mut |_: f64, _: &str| {
            // SAFETY: the handle is alive during the run; the library must refuse the write.
            let status = unsafe {
                meshdenoise::sys::mdn_mesh_set_vertices(
                    raw,
                    noisy.as_ptr() as *const f64,
                    noisy.len(),
                )
            };
            refused.push(status == meshdenoise::sys::MDN_ERROR_INVALID_ARGUMENT);
            ControlFlow::Continue(())
        }),
    )
    .unwrap();
    assert!(!refused.is_empty() && refused.iter().all(|&r| r));
    let expected = denoise(&noisy, &triangles, Method::GradientNlm).unwrap();
    assert_eq!(bits(&mesh.vertices()), bits(&expected));
}

#[test]
fn tiles_by_hand_equal_denoise_tiled() {
    let (noisy, triangles) = noisy_sphere();
    let mut params = Params::new(Method::GradientNlm).unwrap();
    params.set_int("iterations", 1).unwrap();
    let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
    let tiling = Tiling::new(&mesh, &params, noisy.len() / 3, 0.0, None).unwrap();
    assert!(tiling.len() >= 3, "{tiling:?}");
    assert!(tiling.halo_width() > 0.0);
    let mut xyz = noisy.clone();
    for k in 0..tiling.len() {
        let tile = tiling.tile(k).unwrap();
        assert!(tile.core_count > 0 && tile.core_count < tile.vertices.len());
        let positions: Vec<[f64; 3]> = tile.vertices.iter().map(|&v| noisy[v as usize]).collect();
        let mut piece = Mesh::new(&positions, &tile.triangles).unwrap();
        piece.set_vertex_weights(Some(&tile.weights)).unwrap();
        piece.denoise(&tile.params, None).unwrap();
        tiling.stitch(k, &piece.vertices(), &mut xyz).unwrap();
    }
    tiling.finish(&mut xyz).unwrap();
    assert_eq!(tiling.tile(tiling.len()).unwrap_err().status, Status::InvalidArgument);
    mesh.denoise_tiled(&params, noisy.len() / 3, None).unwrap();
    assert_eq!(bits(&mesh.vertices()), bits(&xyz));
    let error = mesh.denoise_tiled(&params, 0, None).unwrap_err();
    assert_eq!(error.status, Status::InvalidArgument);
}

#[test]
fn noise_in_mean_edges() {
    let (noisy, triangles) = noisy_sphere();
    let mesh = Mesh::new(&noisy, &triangles).unwrap();
    let edge = mesh.mean_edge_length().unwrap();
    let mut sum = 0.0;
    for t in &triangles {
        for k in 0..3 {
            let (a, b) = (noisy[t[k] as usize], noisy[t[(k + 1) % 3] as usize]);
            sum += ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        }
    }
    // A closed mesh: every edge is in two triangles.
    let expected = sum / (3 * triangles.len()) as f64;
    assert!((edge / expected - 1.0).abs() < 1e-12, "{edge} vs {expected}");
    assert!(mesh.estimate_noise().unwrap() / edge > 0.0);
}

#[test]
fn deviation_of_a_sphere_moved_outwards() {
    let (sphere, triangles) = icosphere(3);
    let out: Vec<[f64; 3]> = sphere.iter().map(|v| v.map(|x| x * 1.01)).collect();
    let values = deviation(&sphere, &out, &triangles).unwrap();
    assert_eq!(values.len(), sphere.len());
    assert!(values.iter().all(|d| (d - 0.01).abs() < 1e-4), "{values:?}");
    let inwards: Vec<[f64; 3]> = sphere.iter().map(|v| v.map(|x| x * 0.99)).collect();
    assert!(deviation(&sphere, &inwards, &triangles)
        .unwrap()
        .iter()
        .all(|d| (d + 0.01).abs() < 1e-4));
    assert_eq!(
        deviation(&sphere, &out[1..], &triangles).unwrap_err().status,
        Status::InvalidArgument
    );
    let bad = [[0, 1, sphere.len() as u32]];
    assert_eq!(deviation(&sphere, &out, &bad).unwrap_err().status, Status::InvalidArgument);
}

#[test]
fn strength_and_deviation_limit_as_a_builder() {
    let (noisy, triangles) = noisy_sphere();
    let moved = |params: &Params| {
        let mut mesh = Mesh::new(&noisy, &triangles).unwrap();
        mesh.denoise(params, None).unwrap();
        mesh.vertices()
    };
    let distance = |a: &[f64; 3], b: &[f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let mean_moved = |out: &[[f64; 3]]| {
        noisy.iter().zip(out).map(|(a, b)| distance(a, b)).sum::<f64>() / noisy.len() as f64
    };
    let gentle = moved(&Params::new(Method::Taubin).unwrap().with_strength(0.2).unwrap());
    let strong = moved(&Params::new(Method::Taubin).unwrap().with_strength(0.8).unwrap());
    assert!(mean_moved(&strong) > mean_moved(&gentle));
    let limited = moved(&Params::new(Method::Taubin).unwrap().with_max_deviation(0.005).unwrap());
    assert!(noisy.iter().zip(&limited).all(|(a, b)| distance(a, b) <= 0.005));
    let refused = Params::new(Method::Taubin).unwrap().with_strength(1.5);
    assert_eq!(refused.err().unwrap().status, Status::InvalidArgument);
}
