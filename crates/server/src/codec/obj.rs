//! Wavefront OBJ meshes: positions and faces.
//!
//! A small reader of our own rather than tobj: tobj re-indexes vertices per
//! model (in order of first use by a face), while a space needs the file's
//! vertex order, which is the correspondence between bases.

use super::DecodeError;

/// Reads `v x y z` and `f a b c ...` lines (indices may be `a/b/c`, negative
/// means relative); polygons are fanned into triangles. Other lines are ignored.
/// More than `max_values` coordinates, or more triangles than that, is
/// `TooLarge`, found before they are kept.
pub fn parse(text: &str, max_values: usize) -> Result<(Vec<f64>, Vec<[u32; 3]>), DecodeError> {
    let mut coords = Vec::new();
    let mut faces = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let xyz: Vec<f64> = it
                    .take(3)
                    .map(|s| {
                        s.parse::<f64>()
                            .map_err(|_| format!("line {}: bad coordinate `{s}`", ln + 1))
                    })
                    .collect::<Result<_, _>>()?;
                if xyz.len() != 3 {
                    return Err(format!("line {}: a vertex needs 3 coordinates", ln + 1).into());
                }
                if coords.len() + 3 > max_values {
                    return Err(DecodeError::TooLarge(coords.len() + 3));
                }
                coords.extend(xyz);
            }
            Some("f") => {
                let n = coords.len() / 3;
                let idx: Vec<u32> = it
                    .map(|tok| {
                        let first = tok.split('/').next().unwrap_or("");
                        let i: i64 = first
                            .parse()
                            .map_err(|_| format!("line {}: bad face index `{tok}`", ln + 1))?;
                        let i = if i < 0 { n as i64 + i } else { i - 1 };
                        if i < 0 || i as usize >= n {
                            return Err(format!(
                                "line {}: face index {tok} refers to no vertex defined before it",
                                ln + 1
                            ));
                        }
                        Ok(i as u32)
                    })
                    .collect::<Result<_, _>>()?;
                if idx.len() < 3 {
                    return Err(format!("line {}: a face needs at least 3 vertices", ln + 1).into());
                }
                if faces.len() + idx.len() > max_values {
                    return Err(DecodeError::TooLarge(faces.len() + idx.len()));
                }
                for k in 1..idx.len() - 1 {
                    faces.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    if coords.is_empty() {
        return Err("no vertices (`v` lines) found".into());
    }
    Ok((coords, faces))
}

/// Writes a mesh as OBJ; 2-D vertices get z = 0.
pub fn write(dim: usize, values: &[f64], faces: &[[u32; 3]]) -> String {
    let mut s = String::with_capacity(values.len() * 12 + faces.len() * 16);
    for v in values.chunks(dim) {
        let z = if dim == 3 { v[2] } else { 0.0 };
        s.push_str(&format!("v {} {} {}\n", v[0], v[1], z));
    }
    for f in faces {
        s.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_order_and_fans_quads() {
        let text = "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nf 1/1/1 2/2/2 3/3/3 -1\n";
        let (c, f) = parse(text, usize::MAX).unwrap();
        assert_eq!(
            c,
            vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.5, 0.0, 1.0, 0.0]
        );
        assert_eq!(f, vec![[0, 1, 2], [0, 2, 3]]);
        let again = parse(&write(3, &c, &f), usize::MAX).unwrap();
        assert_eq!(again, (c, f));
        assert!(matches!(
            parse("v 0 0 0\nf 1 2 3\n", usize::MAX),
            Err(DecodeError::Invalid(r)) if r.contains("refers to no vertex")
        ));
        // 4 vertices are 12 values: one fewer allowed refuses the fourth.
        assert_eq!(parse(text, 11), Err(DecodeError::TooLarge(12)));
    }
}
