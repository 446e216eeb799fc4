//! `series.csv`: `time,dt,kinetic_energy,potential_energy,mass,<probes...>,lost_particles,lost_mass,lost_energy`.

use sph_solver::Diagnostics;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Row-by-row CSV writer (flushed after each row).
pub struct SeriesWriter {
    w: BufWriter<File>,
}

impl SeriesWriter {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, probes: &[String]) -> io::Result<Self> {
        let mut w = BufWriter::new(File::create(path)?);
        write!(w, "time,dt,kinetic_energy,potential_energy,mass")?;
        for p in probes {
            write!(w, ",{p}")?;
        }
        writeln!(w, ",lost_particles,lost_mass,lost_energy")?;
        w.flush()?;
        Ok(SeriesWriter { w })
    }

    /// Appends a row.
    pub fn row(&mut self, d: &Diagnostics) -> io::Result<()> {
        write!(
            self.w,
            "{:.9e},{:.6e},{:.9e},{:.9e},{:.12e}",
            d.time, d.dt, d.kinetic_energy, d.potential_energy, d.mass
        )?;
        for (_, v) in &d.probes {
            write!(self.w, ",{v:.9e}")?;
        }
        let l = &d.lost;
        writeln!(self.w, ",{},{:.12e},{:.9e}", l.particles, l.mass, l.energy)?;
        self.w.flush()
    }

    /// Flushes.
    pub fn flush(&mut self) -> io::Result<()> {
        self.w.flush()
    }
}
