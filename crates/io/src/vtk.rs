//! `sph export vtk`: one `.vtp` (VTK XML PolyData) file per snapshot and a `.pvd`
//! series for ParaView.
//!
//! By default each array is little-endian binary, zlib-compressed as one block
//! (`compressor="vtkZLibDataCompressor"`), in the file's raw appended-data section
//! (`format="appended"`, `encoding="raw"`, 64-bit headers: the block count, the
//! block's size, the last block's size, the compressed size); the ASCII form is
//! `--ascii` (`format="ascii"`). Positions
//! and the float fields are Float32 (as recorded), `kind`, `id` and
//! `free_surface` UInt32; a field no term of the run computes (`lambda` without
//! renormalisation: NaN everywhere) is left out.

use crate::point_cloud::POINT_FIELDS;
use crate::read::{read_run, SnapshotData};
use std::fmt::Write as _;
use std::path::Path;

/// How the arrays are written.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum VtkFormat {
    /// zlib-compressed binary in the appended-data section.
    Binary,
    /// Text.
    Ascii,
}

/// The VTK type of an array's values.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Ty {
    Float32,
    UInt32,
    Int32,
}

impl Ty {
    fn name(self) -> &'static str {
        match self {
            Ty::Float32 => "Float32",
            Ty::UInt32 => "UInt32",
            Ty::Int32 => "Int32",
        }
    }
}

/// One array of a piece: its name, VTK type, components and values.
struct Array {
    name: &'static str,
    ty: Ty,
    components: usize,
    /// Values as f64 (the writer converts to `ty`).
    values: Vec<f64>,
}

/// The arrays of a snapshot: points, velocity, the other recorded fields, the
/// vertex connectivity and offsets.
fn arrays(s: &SnapshotData) -> (Array, Vec<Array>, [Array; 2]) {
    let n = s.len();
    let col = |c: &str| s.column(c).unwrap_or(&[]).to_vec();
    let interleave = |a: &str, b: &str, c: &str| {
        let (a, b, c) = (col(a), col(b), col(c));
        (0..n)
            .flat_map(|i| [a[i], b[i], c[i]])
            .collect::<Vec<f64>>()
    };
    let points = Array {
        name: "Points",
        ty: Ty::Float32,
        components: 3,
        values: interleave("x", "y", "z"),
    };
    let mut data = vec![Array {
        name: "velocity",
        ty: Ty::Float32,
        components: 3,
        values: interleave("vx", "vy", "vz"),
    }];
    for (name, datatype) in POINT_FIELDS {
        if ["x", "y", "z", "vx", "vy", "vz"].contains(&name) {
            continue;
        }
        let values = col(name);
        if values.is_empty() || values.iter().all(|v| v.is_nan()) {
            continue;
        }
        let ty = if datatype == 7 {
            Ty::Float32
        } else {
            Ty::UInt32
        };
        data.push(Array {
            name,
            ty,
            components: 1,
            values,
        });
    }
    let verts = [
        Array {
            name: "connectivity",
            ty: Ty::Int32,
            components: 1,
            values: (0..n).map(|i| i as f64).collect(),
        },
        Array {
            name: "offsets",
            ty: Ty::Int32,
            components: 1,
            values: (1..=n).map(|i| i as f64).collect(),
        },
    ];
    (points, data, verts)
}

/// The little-endian bytes of an array's values in its type.
fn bytes(a: &Array) -> Vec<u8> {
    let mut out = Vec::with_capacity(4 * a.values.len());
    for &v in &a.values {
        match a.ty {
            Ty::Float32 => out.extend_from_slice(&(v as f32).to_le_bytes()),
            Ty::UInt32 => out.extend_from_slice(&(v as u32).to_le_bytes()),
            Ty::Int32 => out.extend_from_slice(&(v as i32).to_le_bytes()),
        }
    }
    out
}

/// zlib (RFC 1950) of `b`, at the default level.
fn zlib(b: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    let _ = z.write_all(b);
    z.finish().unwrap_or_default()
}

/// One `.vtp` file of a snapshot.
fn piece(s: &SnapshotData, format: VtkFormat) -> Vec<u8> {
    let n = s.len();
    let (points, data, verts) = arrays(s);
    let mut xml = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{}>\n<PolyData>\n<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
        if format == VtkFormat::Binary {
            " compressor=\"vtkZLibDataCompressor\""
        } else {
            ""
        }
    );
    let mut appended: Vec<u8> = Vec::new();
    let mut array = |xml: &mut String, a: &Array| {
        let head = format!(
            "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
            a.ty.name(),
            a.name,
            a.components
        );
        match format {
            VtkFormat::Binary => {
                let _ = writeln!(
                    xml,
                    "{head} format=\"appended\" offset=\"{}\"/>",
                    appended.len()
                );
                let b = bytes(a);
                let z = zlib(&b);
                for h in [1, b.len() as u64, b.len() as u64, z.len() as u64] {
                    appended.extend_from_slice(&h.to_le_bytes());
                }
                appended.extend_from_slice(&z);
            }
            VtkFormat::Ascii => {
                let _ = writeln!(xml, "{head} format=\"ascii\">");
                for row in a.values.chunks(a.components) {
                    let line: Vec<String> = row
                        .iter()
                        .map(|v| match a.ty {
                            Ty::Float32 => format!("{}", *v as f32),
                            Ty::UInt32 | Ty::Int32 => format!("{}", *v as i64),
                        })
                        .collect();
                    let _ = writeln!(xml, "{}", line.join(" "));
                }
                xml.push_str("</DataArray>\n");
            }
        }
    };
    xml.push_str("<Points>\n");
    array(&mut xml, &points);
    xml.push_str("</Points>\n<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    for a in &data {
        array(&mut xml, a);
    }
    xml.push_str("</PointData>\n<Verts>\n");
    for a in &verts {
        array(&mut xml, a);
    }
    xml.push_str("</Verts>\n</Piece>\n</PolyData>\n");
    let mut out = xml.into_bytes();
    if format == VtkFormat::Binary {
        out.extend_from_slice(b"<AppendedData encoding=\"raw\">\n_");
        out.extend_from_slice(&appended);
        out.extend_from_slice(b"\n</AppendedData>\n");
    }
    out.extend_from_slice(b"</VTKFile>\n");
    out
}

/// Writes `DIR/particles_NNNNN.vtp` and `DIR/particles.pvd` (times in their
/// shortest round-trip form); returns the number of snapshots.
pub fn export_vtk(mcap: &Path, dir: &Path, format: VtkFormat) -> Result<usize, String> {
    let rec = read_run(mcap)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut pvd = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
    for (k, s) in rec.snapshots.iter().enumerate() {
        let name = format!("particles_{k:05}.vtp");
        std::fs::write(dir.join(&name), piece(s, format)).map_err(|e| format!("{name}: {e}"))?;
        let _ = writeln!(
            pvd,
            "<DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{name}\"/>",
            s.t
        );
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    std::fs::write(dir.join("particles.pvd"), pvd).map_err(|e| format!("particles.pvd: {e}"))?;
    Ok(rec.snapshots.len())
}
