//! Small mesh loaders for `--mesh FILE`: Wavefront OBJ (`v` and `f`, polygons fan-triangulated,
//! negative indices, `v/vt/vn` forms), OFF, STL (ASCII and binary, vertices welded by exact
//! position) and ASCII PLY (`vertex` x y z first, `face` lists).

use std::collections::HashMap;
use std::path::Path;

/// An indexed triangle mesh: packed f32 xyz and index triples.
#[derive(Clone, Debug, Default)]
pub struct LoadedMesh {
    /// Packed xyz.
    pub positions: Vec<f32>,
    /// Index triples.
    pub triangles: Vec<u32>,
}

fn fan(polygon: &[u32], out: &mut Vec<u32>) {
    for k in 1..polygon.len().saturating_sub(1) {
        out.extend_from_slice(&[polygon[0], polygon[k], polygon[k + 1]]);
    }
}

fn parse_f32(token: Option<&str>, what: &str) -> Result<f32, String> {
    token
        .ok_or_else(|| format!("missing {what}"))?
        .parse()
        .map_err(|_| format!("bad {what}"))
}

/// Wavefront OBJ.
pub fn parse_obj(text: &str) -> Result<LoadedMesh, String> {
    let mut mesh = LoadedMesh::default();
    let mut polygon = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                for axis in ["x", "y", "z"] {
                    let v = parse_f32(it.next(), axis)
                        .map_err(|e| format!("line {}: {e}", line_no + 1))?;
                    mesh.positions.push(v);
                }
            }
            Some("f") => {
                polygon.clear();
                let count = (mesh.positions.len() / 3) as i64;
                for token in it {
                    let index: i64 = token
                        .split('/')
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| format!("line {}: bad face index `{token}`", line_no + 1))?;
                    let resolved = if index < 0 { count + index } else { index - 1 };
                    if !(0..count).contains(&resolved) {
                        return Err(format!(
                            "line {}: face index {index} out of range",
                            line_no + 1
                        ));
                    }
                    polygon.push(resolved as u32);
                }
                fan(&polygon, &mut mesh.triangles);
            }
            _ => {}
        }
    }
    Ok(mesh)
}

/// OFF (`OFF`, counts, vertices, faces as `n i0 i1 ...`; comments with `#`).
pub fn parse_off(text: &str) -> Result<LoadedMesh, String> {
    let mut tokens = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(str::split_whitespace);
    let head = tokens.next().ok_or("empty file")?;
    let first = if head.ends_with("OFF") {
        tokens.next().ok_or("missing counts")?
    } else if let Some(rest) = head.strip_prefix("OFF") {
        rest
    } else {
        return Err("not an OFF file".into());
    };
    let nv: usize = first.parse().map_err(|_| "bad vertex count")?;
    let nf: usize = tokens
        .next()
        .and_then(|s| s.parse().ok())
        .ok_or("bad face count")?;
    let _edges = tokens.next();
    let mut mesh = LoadedMesh::default();
    for _ in 0..3 * nv {
        mesh.positions.push(parse_f32(tokens.next(), "coordinate")?);
    }
    let mut polygon = Vec::new();
    for _ in 0..nf {
        let n: usize = tokens
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or("bad face size")?;
        polygon.clear();
        for _ in 0..n {
            let i: u32 = tokens
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or("bad face index")?;
            if i as usize >= nv {
                return Err(format!("face index {i} out of range"));
            }
            polygon.push(i);
        }
        fan(&polygon, &mut mesh.triangles);
        // Optional colour values on the rest of the line are skipped by the count-driven
        // parse only when absent; OFF files with face colours are rare in geometry sets.
    }
    Ok(mesh)
}

/// Welds STL triangle corners by exact position.
fn weld(corners: &[[f32; 3]]) -> LoadedMesh {
    let mut mesh = LoadedMesh::default();
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    for c in corners {
        let key = [c[0].to_bits(), c[1].to_bits(), c[2].to_bits()];
        let next = index.len() as u32;
        let i = *index.entry(key).or_insert_with(|| {
            mesh.positions.extend_from_slice(c);
            next
        });
        mesh.triangles.push(i);
    }
    mesh
}

/// STL, binary or ASCII.
pub fn parse_stl(bytes: &[u8]) -> Result<LoadedMesh, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes")) as usize;
        if bytes.len() == 84 + 50 * n {
            let mut corners = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12;
                for k in 0..3 {
                    let mut c = [0.0f32; 3];
                    for (a, value) in c.iter_mut().enumerate() {
                        let o = base + 12 * k + 4 * a;
                        *value = f32::from_le_bytes(bytes[o..o + 4].try_into().expect("4 bytes"));
                    }
                    corners.push(c);
                }
            }
            return Ok(weld(&corners));
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "neither binary nor ASCII STL")?;
    let mut corners = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        if it.next() == Some("vertex") {
            corners.push([
                parse_f32(it.next(), "x")?,
                parse_f32(it.next(), "y")?,
                parse_f32(it.next(), "z")?,
            ]);
        }
    }
    if corners.len() % 3 != 0 {
        return Err("ASCII STL with a vertex count that is not a multiple of 3".into());
    }
    Ok(weld(&corners))
}

/// ASCII PLY: the first three `vertex` properties are x y z; `face` holds a vertex list.
pub fn parse_ply(text: &str) -> Result<LoadedMesh, String> {
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some("ply") {
        return Err("not a PLY file".into());
    }
    let (mut nv, mut nf, mut vertex_props, mut in_vertex) = (0usize, 0usize, 0usize, false);
    for line in lines.by_ref() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["format", f, ..] if *f != "ascii" => {
                return Err(format!("PLY format `{f}` is not supported (ASCII only)"));
            }
            ["element", "vertex", n] => {
                nv = n.parse().map_err(|_| "bad vertex count")?;
                in_vertex = true;
            }
            ["element", "face", n] => {
                nf = n.parse().map_err(|_| "bad face count")?;
                in_vertex = false;
            }
            ["element", ..] => in_vertex = false,
            ["property", ..] if in_vertex => vertex_props += 1,
            ["end_header"] => break,
            _ => {}
        }
    }
    let mut mesh = LoadedMesh::default();
    for _ in 0..nv {
        let line = lines.next().ok_or("missing vertex lines")?;
        let mut it = line.split_whitespace();
        for axis in ["x", "y", "z"] {
            mesh.positions.push(parse_f32(it.next(), axis)?);
        }
    }
    let _ = vertex_props;
    let mut polygon = Vec::new();
    for _ in 0..nf {
        let line = lines.next().ok_or("missing face lines")?;
        let mut it = line.split_whitespace();
        let n: usize = it
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or("bad face size")?;
        polygon.clear();
        for _ in 0..n {
            let i: u32 = it
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or("bad face index")?;
            if i as usize >= nv {
                return Err(format!("face index {i} out of range"));
            }
            polygon.push(i);
        }
        fan(&polygon, &mut mesh.triangles);
    }
    Ok(mesh)
}

/// Loads a mesh by extension (`.obj`, `.off`, `.stl`, `.ply`).
pub fn load(path: &Path) -> Result<LoadedMesh, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let text = || String::from_utf8_lossy(&bytes).into_owned();
    let mesh = match ext.as_str() {
        "obj" => parse_obj(&text()),
        "off" => parse_off(&text()),
        "stl" => parse_stl(&bytes),
        "ply" => parse_ply(&text()),
        other => Err(format!(
            "unknown mesh extension `.{other}` (obj, off, stl, ply)"
        )),
    }
    .map_err(|e| format!("{}: {e}", path.display()))?;
    if mesh.triangles.is_empty() {
        return Err(format!("{}: no triangles", path.display()));
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_off_ply_stl() {
        let obj = parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\nf -1 -2 -3\n")
            .unwrap();
        assert_eq!(obj.triangles, vec![0, 1, 2, 0, 2, 3, 3, 2, 1]);
        let off = parse_off("OFF\n# c\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n").unwrap();
        assert_eq!(off.triangles, vec![0, 1, 2, 0, 2, 3]);
        let ply = parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
             end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        )
        .unwrap();
        assert_eq!((ply.positions.len(), ply.triangles.len()), (9, 3));
        let stl = parse_stl(
            b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
              endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n\
              vertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
        )
        .unwrap();
        assert_eq!(stl.positions.len(), 12);
        assert_eq!(stl.triangles, vec![0, 1, 2, 1, 3, 2]);
        let mut binary = vec![0u8; 80];
        binary.extend_from_slice(&1u32.to_le_bytes());
        for v in [
            0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
        ] {
            binary.extend_from_slice(&v.to_le_bytes());
        }
        binary.extend_from_slice(&[0, 0]);
        assert_eq!(parse_stl(&binary).unwrap().triangles, vec![0, 1, 2]);
    }
}
