//! `sph export vtk`: one `.vtp` (VTK XML PolyData) file per snapshot and a `.pvd` series.

use crate::read::read_run;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `DIR/particles_NNNNN.vtp` and `DIR/particles.pvd`; returns the number of snapshots.
pub fn export_vtk(mcap: &Path, dir: &Path) -> Result<usize, String> {
    let rec = read_run(mcap)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut pvd = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
    for (k, s) in rec.snapshots.iter().enumerate() {
        let name = format!("particles_{k:05}.vtp");
        let n = s.len();
        let col = |c: &str| s.column(c).unwrap_or(&[]);
        let (x, y, z) = (col("x"), col("y"), col("z"));
        let mut v = String::new();
        let _ = writeln!(v, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">");
        v.push_str(
            "<Points>\n<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n",
        );
        for i in 0..n {
            let _ = writeln!(v, "{} {} {}", x[i], y[i], z[i]);
        }
        v.push_str(
            "</DataArray>\n</Points>\n<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n",
        );
        v.push_str("<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
        let (vx, vy, vz) = (col("vx"), col("vy"), col("vz"));
        for i in 0..n {
            let _ = writeln!(v, "{} {} {}", vx[i], vy[i], vz[i]);
        }
        v.push_str("</DataArray>\n");
        for (name, c) in &s.columns {
            if ["x", "y", "z", "vx", "vy", "vz"].contains(&name.as_str()) {
                continue;
            }
            let _ = writeln!(
                v,
                "<DataArray type=\"Float32\" Name=\"{name}\" format=\"ascii\">"
            );
            for val in c {
                let _ = writeln!(v, "{val}");
            }
            v.push_str("</DataArray>\n");
        }
        v.push_str("</PointData>\n<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
        for i in 0..n {
            let _ = writeln!(v, "{i}");
        }
        v.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
        for i in 0..n {
            let _ = writeln!(v, "{}", i + 1);
        }
        v.push_str("</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
        std::fs::write(dir.join(&name), v).map_err(|e| format!("{name}: {e}"))?;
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
