//! The `foxglove.PointCloud` message in its JSON encoding.

use base64::Engine;
use serde::{Deserialize, Serialize};
use sph_core::{Dim, Kind};
use sph_solver::Snapshot;

/// Per-point fields, in order: all 4-byte values (`type` 7 = FLOAT32, 5 = UINT32).
/// `free_surface` is 1 for particles the free-surface detection flags (0 when it is
/// off), `lambda` is NaN when no term computes it.
pub const POINT_FIELDS: [(&str, u32); 12] = [
    ("x", 7),
    ("y", 7),
    ("z", 7),
    ("vx", 7),
    ("vy", 7),
    ("vz", 7),
    ("pressure", 7),
    ("density", 7),
    ("lambda", 7),
    ("kind", 5),
    ("id", 5),
    ("free_surface", 5),
];

/// JSON schema of `foxglove.PointCloud` (bytes are base64 strings in JSON).
pub const SCHEMA: &str = r#"{
  "title": "foxglove.PointCloud",
  "description": "A collection of N-dimensional points",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "frame_id": {"type": "string"},
    "pose": {"type": "object", "properties": {
      "position": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
      "orientation": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}}},
    "point_stride": {"type": "integer", "minimum": 0},
    "fields": {"type": "array", "items": {"type": "object", "properties": {
      "name": {"type": "string"}, "offset": {"type": "integer", "minimum": 0}, "type": {"type": "integer"}}}},
    "data": {"type": "string", "contentEncoding": "base64"}
  }
}"#;

/// Time stamp.
#[derive(Serialize, Deserialize, Debug, Clone, Copy)]
pub struct Stamp {
    /// Seconds.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

/// A field descriptor.
#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct Field {
    /// Name.
    pub name: String,
    /// Byte offset in a point.
    pub offset: u32,
    /// Numeric type (foxglove enum).
    #[serde(rename = "type")]
    pub ty: u32,
}

/// `foxglove.PointCloud`.
#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct PointCloud {
    /// Time stamp (simulated time).
    pub timestamp: Stamp,
    /// Frame.
    pub frame_id: String,
    /// Pose of the cloud (identity).
    pub pose: serde_json::Value,
    /// Bytes per point.
    pub point_stride: u32,
    /// Fields.
    pub fields: Vec<Field>,
    /// base64 point data.
    pub data: String,
}

/// Splits a simulated time into a stamp.
pub fn stamp(t: f64) -> Stamp {
    stamp_ns((t.max(0.0) * 1e9).round() as u64)
}

/// Splits a time in nanoseconds into a stamp.
pub fn stamp_ns(ns: u64) -> Stamp {
    Stamp {
        sec: (ns / 1_000_000_000) as u32,
        nsec: (ns % 1_000_000_000) as u32,
    }
}

impl PointCloud {
    /// Encodes a snapshot.
    pub fn from_snapshot<D: Dim>(t: f64, s: &Snapshot<'_, D>) -> Self {
        let n = s.state.len();
        let stride = 4 * POINT_FIELDS.len();
        let mut bytes = Vec::with_capacity(n * stride);
        for i in 0..n {
            let x = D::to_xyz(s.state.x[i]);
            let u = D::to_xyz(s.state.u[i]);
            let lambda = s.lambda.get(i).copied().unwrap_or(f64::NAN);
            for v in [
                x[0],
                x[1],
                x[2],
                u[0],
                u[1],
                u[2],
                s.state.p[i],
                s.state.rho[i],
                lambda,
            ] {
                bytes.extend_from_slice(&(v as f32).to_le_bytes());
            }
            let kind = match s.kind[i] {
                Kind::Fluid => 0u32,
                Kind::Wall => 1u32,
            };
            bytes.extend_from_slice(&kind.to_le_bytes());
            bytes.extend_from_slice(&s.id[i].to_le_bytes());
            let fs = s.free_surface.get(i).copied().unwrap_or(false) as u32;
            bytes.extend_from_slice(&fs.to_le_bytes());
        }
        PointCloud {
            timestamp: stamp(t),
            frame_id: "world".into(),
            pose: serde_json::json!({
                "position": {"x": 0.0, "y": 0.0, "z": 0.0},
                "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
            }),
            point_stride: stride as u32,
            fields: POINT_FIELDS
                .iter()
                .enumerate()
                .map(|(k, (name, ty))| Field {
                    name: name.to_string(),
                    offset: 4 * k as u32,
                    ty: *ty,
                })
                .collect(),
            data: base64::engine::general_purpose::STANDARD.encode(bytes),
        }
    }

    /// Decodes the point data into columns by field name (every field as f64).
    pub fn columns(&self) -> Result<Vec<(String, Vec<f64>)>, String> {
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(&self.data)
            .map_err(|e| format!("bad base64 point data: {e}"))?;
        let stride = self.point_stride as usize;
        if stride == 0 || bytes.len() % stride != 0 {
            return Err(format!(
                "point data of {} bytes is not a multiple of the stride {stride}",
                bytes.len()
            ));
        }
        let n = bytes.len() / stride;
        let mut out = Vec::new();
        for f in &self.fields {
            let o = f.offset as usize;
            if o + 4 > stride {
                return Err(format!("field {} lies outside the point", f.name));
            }
            let col = (0..n)
                .map(|i| {
                    let b: [u8; 4] = bytes[i * stride + o..i * stride + o + 4]
                        .try_into()
                        .unwrap_or([0; 4]);
                    match f.ty {
                        7 => f32::from_le_bytes(b) as f64,
                        5 => u32::from_le_bytes(b) as f64,
                        6 => i32::from_le_bytes(b) as f64,
                        _ => f64::NAN,
                    }
                })
                .collect();
            out.push((f.name.clone(), col));
        }
        Ok(out)
    }
}
