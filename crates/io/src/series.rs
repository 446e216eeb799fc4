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

    /// Bytes written so far (flushed).
    pub fn bytes(&mut self) -> io::Result<u64> {
        self.w.flush()?;
        Ok(self.w.get_ref().metadata()?.len())
    }

    /// Opens `path` to go on after its first `bytes` bytes (what a checkpoint
    /// counted), cutting off any rows written after it.
    pub fn resume(path: &Path, bytes: u64) -> io::Result<Self> {
        let f = std::fs::OpenOptions::new().write(true).open(path)?;
        let len = f.metadata()?.len();
        if len < bytes {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "{}: {len} bytes, the checkpoint counts {bytes}",
                    path.display()
                ),
            ));
        }
        f.set_len(bytes)?;
        drop(f);
        let f = std::fs::OpenOptions::new().append(true).open(path)?;
        Ok(SeriesWriter {
            w: BufWriter::new(f),
        })
    }
}

/// The rows of a `series.csv` as (time, values of the `probes` probe columns).
pub fn read_rows(path: &Path, probes: usize) -> io::Result<Vec<(f64, Vec<f64>)>> {
    let text = std::fs::read_to_string(path)?;
    let bad = |k: usize| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}:{}: not a row of numbers", path.display(), k + 1),
        )
    };
    let mut rows = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse::<f64>().map_err(|_| bad(k)))
            .collect::<Result<_, _>>()?;
        if v.len() < 5 + probes {
            return Err(bad(k));
        }
        rows.push((v[0], v[5..5 + probes].to_vec()));
    }
    Ok(rows)
}
