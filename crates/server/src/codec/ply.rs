//! PLY meshes (ASCII or binary) through ply-rs-bw: vertex x, y, z and faces.

use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult};

use super::DecodeError;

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

fn indices(p: Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.into_iter().map(|x| x as i64).collect(),
        Property::ListUChar(v) => v.into_iter().map(|x| x as i64).collect(),
        Property::ListShort(v) => v.into_iter().map(|x| x as i64).collect(),
        Property::ListUShort(v) => v.into_iter().map(|x| x as i64).collect(),
        Property::ListInt(v) => v.into_iter().map(|x| x as i64).collect(),
        Property::ListUInt(v) => v.into_iter().map(|x| x as i64).collect(),
        _ => return None,
    })
}

/// A vertex as read: x, y, z and which of them were present. Kept compact
/// (32 bytes) rather than ply-rs's map per element, which cost a 64 MB
/// binary PLY 1.5 GB of memory.
#[derive(Default)]
struct Vertex {
    xyz: [f64; 3],
    seen: u8,
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex::default()
    }
    fn set_property(&mut self, name: &str, p: Property) -> PropertyAccessResult {
        let k = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return PropertyAccessResult::Ignored,
        };
        match scalar(&p) {
            Some(x) => {
                self.xyz[k] = x;
                self.seen |= 1 << k;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }
}

/// A face as read: its vertex indices.
#[derive(Default)]
struct Face(Option<Vec<i64>>);

impl PropertyAccess for Face {
    fn new() -> Self {
        Face::default()
    }
    fn set_property(&mut self, name: &str, p: Property) -> PropertyAccessResult {
        if name == "vertex_indices" || name == "vertex_index" {
            self.0 = indices(p);
        }
        PropertyAccessResult::Ignored
    }
}

/// Any other element: read past, kept as nothing.
struct Skip;

impl PropertyAccess for Skip {
    fn new() -> Self {
        Skip
    }
}

/// Reads positions (3-D) and triangles (polygons fanned) from PLY bytes,
/// keeping the file's vertex order. The header's element counts are checked
/// first: more than `max_values` coordinates or triangles is `TooLarge`,
/// and a count the bytes cannot hold (each element takes at least one) is
/// invalid, so a header cannot make us allocate for data that is not there.
pub fn parse(bytes: &[u8], max_values: usize) -> Result<(Vec<f64>, Vec<[u32; 3]>), DecodeError> {
    let bad = |e: ply_rs_bw::parser::ParseError| {
        DecodeError::Invalid(format!("not a readable PLY file: {e}"))
    };
    let mut reader = Reader::new(std::io::Cursor::new(bytes));
    let header = Parser::<Skip>::new()
        .read_header(&mut reader)
        .map_err(bad)?;
    for el in header.elements.values() {
        if el.count > bytes.len() {
            return Err(format!(
                "the header declares {} `{}` elements, more than its {} bytes can hold",
                el.count,
                el.name,
                bytes.len()
            )
            .into());
        }
    }
    let vertex_count = header
        .elements
        .get("vertex")
        .ok_or("no `vertex` element")?
        .count;
    if vertex_count.saturating_mul(3) > max_values {
        return Err(DecodeError::TooLarge(vertex_count.saturating_mul(3)));
    }
    let mut coords = Vec::new();
    let mut faces = Vec::new();
    for el in header.elements.values() {
        match el.name.as_str() {
            "vertex" => {
                let verts = Parser::<Vertex>::new()
                    .read_payload_for_element(&mut reader, el, &header)
                    .map_err(bad)?;
                coords.reserve_exact(verts.len() * 3);
                for (i, v) in verts.iter().enumerate() {
                    if let Some(k) = (0..3).find(|k| v.seen & (1 << k) == 0) {
                        return Err(
                            format!("vertex {i} has no numeric `{}`", ["x", "y", "z"][k]).into(),
                        );
                    }
                    coords.extend_from_slice(&v.xyz);
                }
            }
            "face" => {
                let fs = Parser::<Face>::new()
                    .read_payload_for_element(&mut reader, el, &header)
                    .map_err(bad)?;
                let n = vertex_count as i64;
                for (i, f) in fs.into_iter().enumerate() {
                    let idx =
                        f.0.ok_or_else(|| format!("face {i} has no `vertex_indices` list"))?;
                    if idx.len() < 3 || idx.iter().any(|&x| x < 0 || x >= n) {
                        return Err(format!("face {i} needs at least 3 indices below {n}").into());
                    }
                    if faces.len() + idx.len() > max_values {
                        return Err(DecodeError::TooLarge(faces.len() + idx.len()));
                    }
                    for k in 1..idx.len() - 1 {
                        faces.push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
                    }
                }
            }
            _ => {
                Parser::<Skip>::new()
                    .read_payload_for_element(&mut reader, el, &header)
                    .map_err(bad)?;
            }
        }
    }
    Ok((coords, faces))
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_ascii_with_a_quad() {
        let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0.25\n0 1 0\n4 0 1 2 3\n";
        let (c, f) = super::parse(text.as_bytes(), usize::MAX).unwrap();
        assert_eq!(c.len(), 12);
        assert_eq!(c[8], 0.25);
        assert_eq!(f, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(super::parse(b"ply\nformat ascii 1.0\nend_header\n", usize::MAX).is_err());
        assert_eq!(
            super::parse(text.as_bytes(), 11),
            Err(super::DecodeError::TooLarge(12))
        );
        let lying = text.replace("element vertex 4", "element vertex 4000000000");
        assert!(matches!(
            super::parse(lying.as_bytes(), usize::MAX),
            Err(super::DecodeError::Invalid(_))
        ));
    }
}
