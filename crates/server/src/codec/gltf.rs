//! glTF 2.0 binary (.glb) of mesh spaces: one mesh whose morph targets are
//! displacements from a base, and optionally a `weights` animation.
//!
//! glTF's morph-target model, position = base + sum_i w_i * target_i, is
//! exactly a linear space with B0 as origin (eq. 5.17 with x0 = 1 - sum): the
//! targets are B_i - B0 and the weights are the coordinates x1..x(n-1).
//! A non-linear space has no such form, so its animations are baked: every
//! frame is a target and the animation turns them on one after another.
//! glTF stores f32; 2-D meshes get z = 0.

use serde_json::{json, Value};

/// One mesh with morph targets.
pub struct MorphMesh<'a> {
    pub dim: usize,
    pub faces: &'a [[u32; 3]],
    /// Base positions, `dim` values per vertex.
    pub base: &'a [f64],
    /// Absolute positions of each target (displacements are taken here).
    pub targets: Vec<&'a [f64]>,
    pub target_names: Vec<String>,
    /// The mesh's default weights (one per target).
    pub weights: Vec<f64>,
}

/// Key times (seconds) and the weights at each (one per target).
pub struct WeightsAnimation {
    pub name: String,
    pub times: Vec<f64>,
    pub weights: Vec<Vec<f64>>,
    /// `LINEAR` or `STEP`.
    pub interpolation: &'static str,
}

/// Appends little-endian data to the binary chunk, 4-byte aligned.
struct Bin {
    bytes: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    fn align(&mut self) {
        while self.bytes.len() % 4 != 0 {
            self.bytes.push(0);
        }
    }

    fn view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        self.align();
        let mut v =
            json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len() });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A VEC3 float accessor with its bounds (glTF requires them for POSITION).
    fn vec3(&mut self, xyz: &[f32]) -> usize {
        let mut min = [f32::INFINITY; 3];
        let mut max = [f32::NEG_INFINITY; 3];
        for p in xyz.chunks_exact(3) {
            for k in 0..3 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        let data: Vec<u8> = xyz.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&data, Some(34962));
        self.accessors.push(json!({
            "bufferView": view, "componentType": 5126, "count": xyz.len() / 3,
            "type": "VEC3", "min": min, "max": max,
        }));
        self.accessors.len() - 1
    }

    fn scalars(&mut self, xs: &[f32], bounds: bool) -> usize {
        let data: Vec<u8> = xs.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&data, None);
        let mut a = json!({ "bufferView": view, "componentType": 5126, "count": xs.len(), "type": "SCALAR" });
        if bounds {
            let min = xs.iter().copied().fold(f32::INFINITY, f32::min);
            let max = xs.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            a["min"] = json!([min]);
            a["max"] = json!([max]);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn indices(&mut self, faces: &[[u32; 3]]) -> usize {
        let data: Vec<u8> = faces
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let view = self.view(&data, Some(34963));
        self.accessors.push(json!({
            "bufferView": view, "componentType": 5125, "count": faces.len() * 3, "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }
}

/// Positions as f32 xyz.
fn xyz(dim: usize, values: &[f64]) -> Vec<f32> {
    values
        .chunks_exact(dim)
        .flat_map(|p| {
            [
                p[0] as f32,
                p[1] as f32,
                if dim == 3 { p[2] as f32 } else { 0.0 },
            ]
        })
        .collect()
}

/// The .glb bytes.
pub fn write(mesh: &MorphMesh, animation: Option<&WeightsAnimation>) -> Vec<u8> {
    let mut bin = Bin {
        bytes: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
    };
    let base = xyz(mesh.dim, mesh.base);
    let position = bin.vec3(&base);
    let indices = bin.indices(mesh.faces);
    let targets: Vec<Value> = mesh
        .targets
        .iter()
        .map(|t| {
            let d: Vec<f32> = xyz(mesh.dim, t)
                .iter()
                .zip(&base)
                .map(|(a, b)| a - b)
                .collect();
            json!({ "POSITION": bin.vec3(&d) })
        })
        .collect();
    let mut primitive =
        json!({ "attributes": { "POSITION": position }, "indices": indices, "mode": 4 });
    if !targets.is_empty() {
        primitive["targets"] = Value::Array(targets);
    }
    let mut gmesh = json!({ "name": "space", "primitives": [primitive] });
    if !mesh.targets.is_empty() {
        gmesh["weights"] = json!(mesh.weights);
        gmesh["extras"] = json!({ "targetNames": mesh.target_names });
    }
    let mut doc = json!({
        "asset": { "version": "2.0", "generator": concat!("morphspace ", env!("CARGO_PKG_VERSION")) },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "name": "space" }],
        "meshes": [gmesh],
    });
    if let Some(a) = animation {
        let times: Vec<f32> = a.times.iter().map(|&t| t as f32).collect();
        let input = bin.scalars(&times, true);
        let flat: Vec<f32> = a.weights.iter().flatten().map(|&w| w as f32).collect();
        let output = bin.scalars(&flat, false);
        doc["animations"] = json!([{
            "name": a.name,
            "samplers": [{ "input": input, "output": output, "interpolation": a.interpolation }],
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "weights" } }],
        }]);
    }
    bin.align();
    doc["buffers"] = json!([{ "byteLength": bin.bytes.len() }]);
    doc["bufferViews"] = Value::Array(bin.views);
    doc["accessors"] = Value::Array(bin.accessors);
    let mut text = serde_json::to_vec(&doc).expect("JSON of a Value");
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + 8 + bin.bytes.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.bytes.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin.bytes);
    out
}
