//! PLY meshes (ASCII or binary) through ply-rs-bw: vertex x, y, z and faces.

use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};

fn scalar(p: &Property) -> Option<f64> {
    Some(match p {
        Property::Char(x) => *x as f64,
        Property::UChar(x) => *x as f64,
        Property::Short(x) => *x as f64,
        Property::UShort(x) => *x as f64,
        Property::Int(x) => *x as f64,
        Property::UInt(x) => *x as f64,
        Property::Float(x) => *x as f64,
        Property::Double(x) => *x,
        _ => return None,
    })
}

fn indices(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

/// Reads positions (3-D) and triangles (polygons fanned) from PLY bytes,
/// keeping the file's vertex order.
pub fn parse(bytes: &[u8]) -> Result<(Vec<f64>, Vec<[u32; 3]>), String> {
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable PLY file: {e}"))?;
    let verts = ply.payload.get("vertex").ok_or("no `vertex` element")?;
    let mut coords = Vec::with_capacity(verts.len() * 3);
    for (i, v) in verts.iter().enumerate() {
        for k in ["x", "y", "z"] {
            let x = v
                .get(k)
                .and_then(scalar)
                .ok_or_else(|| format!("vertex {i} has no numeric `{k}`"))?;
            coords.push(x);
        }
    }
    let n = verts.len() as i64;
    let mut faces = Vec::new();
    for (i, f) in ply
        .payload
        .get("face")
        .map(Vec::as_slice)
        .unwrap_or(&[])
        .iter()
        .enumerate()
    {
        let idx = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(indices)
            .ok_or_else(|| format!("face {i} has no `vertex_indices` list"))?;
        if idx.len() < 3 || idx.iter().any(|&x| x < 0 || x >= n) {
            return Err(format!("face {i} needs at least 3 indices below {n}"));
        }
        for k in 1..idx.len() - 1 {
            faces.push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
        }
    }
    Ok((coords, faces))
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_ascii_with_a_quad() {
        let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0.25\n0 1 0\n4 0 1 2 3\n";
        let (c, f) = super::parse(text.as_bytes()).unwrap();
        assert_eq!(c.len(), 12);
        assert_eq!(c[8], 0.25);
        assert_eq!(f, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(super::parse(b"ply\nformat ascii 1.0\nend_header\n").is_err());
    }
}
