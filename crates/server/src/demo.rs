//! Example spaces drawn by code, registered by `serve --demo` so that a new
//! user sees working spaces at once: polygon shapes with `arap`, procedural
//! images, landmarked cartoon faces with `warp`, a mesh family (a height
//! field) that exports to glTF, and a twisted and bent bar with `intrinsic`.

use std::f64::consts::PI;
use std::sync::Arc;

use serde_json::{json, Value};

use crate::error::ApiResult;
use crate::state::AppState;
use crate::tenant::Tenant;

/// Vertices of each demo polygon.
const POLYGON_POINTS: usize = 40;

/// A closed polygon of `POLYGON_POINTS` points, counter-clockwise, on the
/// radius function `r(angle)`.
fn radial(r: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    (0..POLYGON_POINTS)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / POLYGON_POINTS as f64;
            [r(a) * a.cos(), r(a) * a.sin()]
        })
        .collect()
}

/// A disc, a five-pointed star and a rounded square: three shapes whose
/// in-betweens `arap` keeps free of the shrinking that linear blends show.
pub fn polygon_space() -> Value {
    let circle = radial(|_| 1.0);
    let star = radial(|a| 0.65 + 0.45 * (5.0 * a).cos());
    let square = radial(|a| {
        let (c, s) = (a.cos().abs(), a.sin().abs());
        1.0 / (c.powi(6) + s.powi(6)).powf(1.0 / 6.0)
    });
    let bases: Vec<Value> = [circle, star, square]
        .iter()
        .map(|p| json!({ "points": p }))
        .collect();
    json!({ "name": "demo: polygon shapes (arap)", "kind": "polygon", "morph": "arap", "bases": bases })
}

/// Side of the demo images.
pub const IMAGE_SIDE: usize = 48;

/// An RGB image drawn by `pixel(x, y) -> [r, g, b]` on the unit square.
fn draw(pixel: impl Fn(f64, f64) -> [f64; 3]) -> Vec<f64> {
    let n = IMAGE_SIDE;
    let mut out = Vec::with_capacity(n * n * 3);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            out.extend_from_slice(&pixel(x, y));
        }
    }
    out
}

/// A red disc, a green diagonal band and a blue ring on white.
pub fn image_space() -> Value {
    let white = [1.0, 1.0, 1.0];
    let disc = draw(|x, y| {
        if (x - 0.5).powi(2) + (y - 0.5).powi(2) < 0.1 {
            [0.85, 0.1, 0.1]
        } else {
            white
        }
    });
    let band = draw(|x, y| {
        if (x - y).abs() < 0.2 {
            [0.1, 0.7, 0.2]
        } else {
            white
        }
    });
    let ring = draw(|x, y| {
        let r = ((x - 0.5).powi(2) + (y - 0.5).powi(2)).sqrt();
        if (r - 0.3).abs() < 0.08 {
            [0.1, 0.2, 0.85]
        } else {
            white
        }
    });
    let base = |p: Vec<f64>| json!({ "width": IMAGE_SIDE, "height": IMAGE_SIDE, "channels": 3, "pixels": p });
    json!({ "name": "demo: images (linear)", "kind": "image", "bases": [base(disc), base(band), base(ring)] })
}

/// Side of the demo faces.
pub const FACE_SIDE: usize = 64;

/// What tells the demo faces apart, in pixel units of a `FACE_SIDE` image.
struct Face {
    centre: [f64; 2],
    radii: [f64; 2],
    eye_gap: f64,
    eye_y: f64,
    eye_r: f64,
    mouth_y: f64,
    mouth_half: f64,
    smile: f64,
    skin: [f64; 3],
}

impl Face {
    /// The landmarks, in a fixed order: 8 points round the outline from
    /// the right, the eyes' centres, the nose's tip, the mouth's corners and
    /// its middle.
    fn landmarks(&self) -> Vec<[f64; 2]> {
        let [cx, cy] = self.centre;
        let mut v: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / 8.0;
                [cx + self.radii[0] * a.cos(), cy + self.radii[1] * a.sin()]
            })
            .collect();
        v.push([cx - self.eye_gap / 2.0, self.eye_y]);
        v.push([cx + self.eye_gap / 2.0, self.eye_y]);
        v.push([cx, 0.5 * (self.eye_y + self.mouth_y)]);
        v.push([cx - self.mouth_half, self.mouth_y]);
        v.push([cx + self.mouth_half, self.mouth_y]);
        v.push([cx, self.mouth_y + self.smile]);
        v
    }

    /// The colour at pixel position (x, y).
    fn colour(&self, x: f64, y: f64) -> [f64; 3] {
        let [cx, cy] = self.centre;
        let eye = |ex: f64| (x - ex).hypot(y - self.eye_y) < self.eye_r;
        if eye(cx - self.eye_gap / 2.0) || eye(cx + self.eye_gap / 2.0) {
            return [0.12, 0.1, 0.1];
        }
        let nose = [cx, 0.5 * (self.eye_y + self.mouth_y)];
        if (x - nose[0]).hypot(y - nose[1]) < 1.6 {
            return [0.55, 0.3, 0.25];
        }
        // The mouth: a parabola through the corners and the middle, 2 px thick.
        let u = (x - cx) / self.mouth_half;
        if u.abs() <= 1.0 && (y - (self.mouth_y + self.smile * (1.0 - u * u))).abs() < 1.2 {
            return [0.75, 0.15, 0.2];
        }
        let (dx, dy) = ((x - cx) / self.radii[0], (y - cy) / self.radii[1]);
        if dx * dx + dy * dy < 1.0 {
            return self.skin;
        }
        [0.82, 0.86, 0.9]
    }

    fn object(&self) -> Value {
        let n = FACE_SIDE;
        let mut pixels = Vec::with_capacity(n * n * 3);
        for j in 0..n {
            for i in 0..n {
                pixels.extend_from_slice(&self.colour(i as f64 + 0.5, j as f64 + 0.5));
            }
        }
        json!({ "width": n, "height": n, "channels": 3, "pixels": pixels, "landmarks": self.landmarks() })
    }
}

/// Three cartoon faces with 14 landmarks each, for `warp`: the average face
/// is their equal-weight point, and weights past the simplex caricature them.
pub fn face_space() -> Value {
    let faces = [
        Face {
            centre: [32.0, 33.0],
            radii: [20.0, 25.0],
            eye_gap: 16.0,
            eye_y: 26.0,
            eye_r: 2.6,
            mouth_y: 44.0,
            mouth_half: 8.0,
            smile: 4.0,
            skin: [0.96, 0.8, 0.66],
        },
        Face {
            centre: [32.0, 32.0],
            radii: [25.0, 22.0],
            eye_gap: 22.0,
            eye_y: 27.0,
            eye_r: 3.2,
            mouth_y: 42.0,
            mouth_half: 11.0,
            smile: 1.0,
            skin: [0.72, 0.52, 0.38],
        },
        Face {
            centre: [31.0, 34.0],
            radii: [17.0, 26.0],
            eye_gap: 12.0,
            eye_y: 24.0,
            eye_r: 2.2,
            mouth_y: 47.0,
            mouth_half: 5.0,
            smile: 2.5,
            skin: [0.9, 0.72, 0.62],
        },
    ];
    let bases: Vec<Value> = faces.iter().map(Face::object).collect();
    json!({ "name": "demo: faces (warp)", "kind": "image", "morph": "warp", "bases": bases })
}

/// Vertices per side of the demo height fields.
pub const MESH_SIDE: usize = 16;

/// Triangles of a `side` x `side` vertex grid, row-major.
pub fn grid_faces(side: usize) -> Vec<[usize; 3]> {
    let mut faces = Vec::with_capacity(2 * (side - 1) * (side - 1));
    for j in 0..side - 1 {
        for i in 0..side - 1 {
            let v = j * side + i;
            faces.push([v, v + 1, v + side + 1]);
            faces.push([v, v + side + 1, v + side]);
        }
    }
    faces
}

/// A 3-D height field over [-1, 1]^2 with the height on y, glTF's and
/// OBJ's up axis, so that exports stand upright in Blender and three.js.
fn height_field(h: impl Fn(f64, f64) -> f64) -> Vec<[f64; 3]> {
    let n = MESH_SIDE;
    (0..n * n)
        .map(|k| {
            let x = 2.0 * (k % n) as f64 / (n - 1) as f64 - 1.0;
            let z = 2.0 * (k / n) as f64 / (n - 1) as f64 - 1.0;
            [x, h(x, z), z]
        })
        .collect()
}

/// A flat sheet, a bump, a saddle and a ripple: a linear mesh space that is
/// exactly glTF's morph-target model.
pub fn mesh_space() -> Value {
    let faces = grid_faces(MESH_SIDE);
    let shapes = [
        height_field(|_, _| 0.0),
        height_field(|x, y| 0.8 * (-2.5 * (x * x + y * y)).exp()),
        height_field(|x, y| 0.4 * (x * x - y * y)),
        height_field(|x, y| 0.15 * (3.0 * x).sin() * (3.0 * y).cos()),
    ];
    let bases: Vec<Value> = shapes
        .iter()
        .map(|v| json!({ "vertices": v, "faces": faces }))
        .collect();
    json!({ "name": "demo: height fields (linear mesh)", "kind": "mesh", "bases": bases })
}

/// Rings along the demo bar.
const BAR_RINGS: usize = 17;

/// A closed bar of square cross-section (0.5 x 0.5) and length 2 along y,
/// glTF's up axis: `BAR_RINGS` rings of 8 vertices (corners and edge
/// midpoints) and a fan at each end, faces outward; `place` moves each
/// vertex (x, y, z) of the straight bar.
fn bar(place: impl Fn([f64; 3]) -> [f64; 3]) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let h = 0.25;
    let ring = [
        [h, 0.0],
        [h, h],
        [0.0, h],
        [-h, h],
        [-h, 0.0],
        [-h, -h],
        [0.0, -h],
        [h, -h],
    ];
    let mut v = Vec::new();
    for r in 0..BAR_RINGS {
        let y = -1.0 + 2.0 * r as f64 / (BAR_RINGS - 1) as f64;
        v.extend(ring.iter().map(|&[x, z]| [x, y, z]));
    }
    let (bottom, top) = (v.len(), v.len() + 1);
    v.push([0.0, -1.0, 0.0]);
    v.push([0.0, 1.0, 0.0]);
    let mut f = Vec::new();
    for r in 0..BAR_RINGS - 1 {
        for i in 0..8 {
            let (a, b) = (r * 8 + i, r * 8 + (i + 1) % 8);
            f.push([a, b + 8, b]);
            f.push([a, a + 8, b + 8]);
        }
    }
    let last = (BAR_RINGS - 1) * 8;
    for i in 0..8 {
        f.push([bottom, i, (i + 1) % 8]);
        f.push([top, last + (i + 1) % 8, last + i]);
    }
    // Outward: a positive signed volume (flipped if the winding says not).
    let vol: f64 = f
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| v[i]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum();
    if vol < 0.0 {
        for t in &mut f {
            t.swap(1, 2);
        }
    }
    (v.into_iter().map(place).collect(), f)
}

/// A straight bar, the bar twisted a quarter turn end to end, and the bar
/// bent through 60 degrees, with `intrinsic`: in between, a twist keeps the
/// bar's volume, where `arap` swells it.
pub fn bar_space() -> Value {
    let twist = |p: [f64; 3]| {
        let a = 0.25 * PI * (p[1] + 1.0);
        [
            p[0] * a.cos() - p[2] * a.sin(),
            p[1],
            p[0] * a.sin() + p[2] * a.cos(),
        ]
    };
    let bend = |p: [f64; 3]| {
        let beta = PI / 3.0;
        let r = 2.0 / beta;
        let phi = beta * (p[1] + 1.0) / 2.0;
        [
            r - (r - p[0]) * phi.cos(),
            -1.0 + (r - p[0]) * phi.sin(),
            p[2],
        ]
    };
    let bases: Vec<Value> = [bar(|p| p), bar(twist), bar(bend)]
        .iter()
        .map(|(v, f)| json!({ "vertices": v, "faces": f }))
        .collect();
    json!({ "name": "demo: twisted bar (intrinsic)", "kind": "mesh", "morph": "intrinsic", "bases": bases })
}

/// Every demo space.
pub fn spaces() -> Vec<Value> {
    vec![
        polygon_space(),
        image_space(),
        face_space(),
        mesh_space(),
        bar_space(),
    ]
}

/// Registers the demo spaces that are not there yet (by name, in the open
/// tenant, or the first API key's tenant when keys are set).
pub async fn register(state: &Arc<AppState>, tenant: Tenant) -> ApiResult<usize> {
    let (existing, _) = state.store.spaces(&tenant.0, 0, 10_000).await?;
    let mut added = 0;
    for body in spaces() {
        let name = body["name"].as_str().unwrap_or_default();
        if existing.iter().any(|s| s.name.as_deref() == Some(name)) {
            continue;
        }
        let create = serde_json::from_value(body).map_err(|e| {
            crate::error::ApiError::Internal(format!("demo space does not parse: {e}"))
        })?;
        crate::service::spaces::register(state, tenant.clone(), create).await?;
        added += 1;
    }
    Ok(added)
}
