//! `series.csv`: `time,dt,kinetic_energy,potential_energy,mass,<probes...>,lost_particles,lost_mass,lost_energy`,
//! and `probes/NAME.csv` of each line probe: `time,<field>_<k>...`; a row per
//! output time, flushed after each.

use sph_scene::Scene;
use sph_solver::Diagnostics;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A CSV file written row by row (flushed after each), that a restart can cut
/// back to a byte count and go on with.
struct CsvFile {
    w: BufWriter<File>,
}

impl CsvFile {
    fn create(path: &Path, header: &str) -> io::Result<Self> {
        let mut w = BufWriter::new(File::create(path)?);
        writeln!(w, "{header}")?;
        w.flush()?;
        Ok(CsvFile { w })
    }

    fn bytes(&mut self) -> io::Result<u64> {
        self.w.flush()?;
        Ok(self.w.get_ref().metadata()?.len())
    }

    fn resume(path: &Path, bytes: u64) -> io::Result<Self> {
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
        Ok(CsvFile {
            w: BufWriter::new(f),
        })
    }
}

/// What a run writes besides its snapshots: the columns of `series.csv` and
/// the line probes' files.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProbeLayout {
    /// The probe columns of `series.csv`, in order.
    pub columns: Vec<String>,
    /// Each line probe: its name (`probes/NAME.csv`) and its columns after `time`.
    pub lines: Vec<(String, Vec<String>)>,
}

impl ProbeLayout {
    /// The layout of a scene's probes.
    pub fn of(scene: &Scene) -> Self {
        ProbeLayout {
            columns: scene
                .series_probes()
                .map(|p| p.name().to_string())
                .collect(),
            lines: scene
                .probes
                .iter()
                .filter(|p| !p.in_series())
                .map(|p| (p.name().to_string(), p.line_columns()))
                .collect(),
        }
    }

    /// The file of a line probe, relative to the run's folder.
    pub fn line_file(name: &str) -> PathBuf {
        Path::new("probes").join(format!("{name}.csv"))
    }
}

/// Row-by-row writer of `series.csv` and the line probes' files.
pub struct SeriesWriter {
    series: CsvFile,
    lines: Vec<CsvFile>,
}

impl SeriesWriter {
    /// Creates `dir/series.csv` (and `dir/probes/NAME.csv` of each line probe)
    /// and writes the headers.
    pub fn create(dir: &Path, layout: &ProbeLayout) -> io::Result<Self> {
        let mut header = String::from("time,dt,kinetic_energy,potential_energy,mass");
        for p in &layout.columns {
            header.push(',');
            header.push_str(p);
        }
        header.push_str(",lost_particles,lost_mass,lost_energy");
        let series = CsvFile::create(&dir.join("series.csv"), &header)?;
        if !layout.lines.is_empty() {
            std::fs::create_dir_all(dir.join("probes"))?;
        }
        let lines = layout
            .lines
            .iter()
            .map(|(name, cols)| {
                let header = std::iter::once("time")
                    .chain(cols.iter().map(String::as_str))
                    .collect::<Vec<_>>()
                    .join(",");
                CsvFile::create(&dir.join(ProbeLayout::line_file(name)), &header)
            })
            .collect::<io::Result<_>>()?;
        Ok(SeriesWriter { series, lines })
    }

    /// Appends a row to every file.
    pub fn row(&mut self, d: &Diagnostics) -> io::Result<()> {
        let w = &mut self.series.w;
        write!(
            w,
            "{:.9e},{:.6e},{:.9e},{:.9e},{:.12e}",
            d.time, d.dt, d.kinetic_energy, d.potential_energy, d.mass
        )?;
        for (_, v) in &d.probes {
            write!(w, ",{v:.9e}")?;
        }
        let l = &d.lost;
        writeln!(w, ",{},{:.12e},{:.9e}", l.particles, l.mass, l.energy)?;
        w.flush()?;
        for (f, (_, values)) in self.lines.iter_mut().zip(&d.lines) {
            write!(f.w, "{:.9e}", d.time)?;
            for v in values {
                write!(f.w, ",{v:.9e}")?;
            }
            writeln!(f.w)?;
            f.w.flush()?;
        }
        Ok(())
    }

    /// Flushes.
    pub fn flush(&mut self) -> io::Result<()> {
        self.series.w.flush()?;
        self.lines.iter_mut().try_for_each(|f| f.w.flush())
    }

    /// Bytes written so far (flushed): `series.csv`, then each line probe's file.
    pub fn bytes(&mut self) -> io::Result<(u64, Vec<u64>)> {
        let lines = self
            .lines
            .iter_mut()
            .map(CsvFile::bytes)
            .collect::<io::Result<_>>()?;
        Ok((self.series.bytes()?, lines))
    }

    /// Opens the files in `dir` to go on after the byte counts a checkpoint
    /// took ([`SeriesWriter::bytes`]), cutting off any rows written after them.
    pub fn resume(
        dir: &Path,
        layout: &ProbeLayout,
        series_bytes: u64,
        line_bytes: &[u64],
    ) -> io::Result<Self> {
        if line_bytes.len() != layout.lines.len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "the checkpoint counts {} line probe files, the scene has {}",
                    line_bytes.len(),
                    layout.lines.len()
                ),
            ));
        }
        let series = CsvFile::resume(&dir.join("series.csv"), series_bytes)?;
        let lines = layout
            .lines
            .iter()
            .zip(line_bytes)
            .map(|((name, _), &b)| CsvFile::resume(&dir.join(ProbeLayout::line_file(name)), b))
            .collect::<io::Result<_>>()?;
        Ok(SeriesWriter { series, lines })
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
