//! A simulation's state into the columns of a [`crate::Checkpoint`], and back.
//!
//! The neighbour list is rebuilt on resume from the positions of its last build
//! (`x_ref`): the particles were sorted by those positions then, so the build
//! leaves them in place and lists the same neighbours in the same order. When
//! the last step rebuilt the list in its middle, the next step rebuilds it in
//! full anyway, from the current positions, in both runs.

use super::Simulation;
use crate::checkpoint::{Column, StepFlags};
use sph_core::{Aux, Dim, Evolved, Kind, Matrix, RateArray, Rates, Shaped, Vector};
use sph_kernels::Kernel;
use sph_neighbours::Motion;

fn vectors<D: Dim>(v: &[D::V]) -> Column {
    Column::F64(v.iter().flat_map(|x| (0..D::N).map(|k| x.get(k))).collect())
}

fn matrices<D: Dim>(m: &[D::M]) -> Column {
    let n = D::N;
    Column::F64(
        m.iter()
            .flat_map(|a| (0..n * n).map(move |k| a.entry(k / n, k % n)))
            .collect(),
    )
}

fn flags(v: &[bool]) -> Column {
    Column::U8(v.iter().map(|b| *b as u8).collect())
}

/// The rates of `a` as columns `{prefix}.dx`, `.du`, `.drho` and, when stored,
/// `.dp` and `.dm`.
fn rate_columns<D: Dim>(prefix: &str, a: &RateArray<D>, out: &mut Vec<(String, Column)>) {
    let all: Vec<Rates<D>> = (0..a.len()).map(|i| a.get(i)).collect();
    let s = a.stored();
    let mut col = |name: &str, c: Column| out.push((format!("{prefix}.{name}"), c));
    col(
        "dx",
        vectors::<D>(&all.iter().map(|r| r.dx).collect::<Vec<_>>()),
    );
    col(
        "du",
        vectors::<D>(&all.iter().map(|r| r.du).collect::<Vec<_>>()),
    );
    col("drho", Column::F64(all.iter().map(|r| r.drho).collect()));
    if s.p {
        col("dp", Column::F64(all.iter().map(|r| r.dp).collect()));
    }
    if s.m {
        col("dm", Column::F64(all.iter().map(|r| r.dm).collect()));
    }
}

fn aux_columns<D: Dim>(a: &Aux<D>, out: &mut Vec<(String, Column)>) {
    let mut col = |name: &str, c: Column| {
        if !c.is_empty() {
            out.push((format!("aux.{name}"), c));
        }
    };
    col("l_matrix", matrices::<D>(&a.l_matrix));
    col("lambda", Column::F64(a.lambda.clone()));
    col("grad_rho", vectors::<D>(&a.grad_rho));
    col("grad_p", vectors::<D>(&a.grad_p));
    col("grad_u", matrices::<D>(&a.grad_u));
    col("normal", vectors::<D>(&a.normal));
    col("div_u", Column::F64(a.div_u.clone()));
    col("delta_u", vectors::<D>(&a.delta_u));
    col("free_surface", flags(&a.free_surface));
    col("surface_region", flags(&a.surface_region));
    col("strain", Column::F64(a.strain.clone()));
}

/// Reads the columns of a checkpoint of `n` particles, each checked for its
/// type and length.
struct Columns<'a> {
    cols: &'a [(String, Column)],
    n: usize,
}

impl Columns<'_> {
    fn find(&self, name: &str) -> Option<&Column> {
        self.cols.iter().find(|(c, _)| c == name).map(|(_, c)| c)
    }

    fn floats(&self, name: &str, per: usize) -> Result<Option<&[f64]>, String> {
        match self.find(name) {
            None => Ok(None),
            Some(Column::F64(v)) if v.len() == self.n * per => Ok(Some(v)),
            Some(c) => Err(format!(
                "column `{name}`: {} {} entries, expected {} f64 ({} particles × {per})",
                c.len(),
                c.type_name(),
                self.n * per,
                self.n
            )),
        }
    }

    fn need<T>(name: &str, v: Result<Option<T>, String>) -> Result<T, String> {
        v?.ok_or_else(|| format!("column `{name}` is missing"))
    }

    fn scalars(&self, name: &str) -> Result<Vec<f64>, String> {
        Ok(Self::need(name, self.floats(name, 1))?.to_vec())
    }

    fn vectors<D: Dim>(&self, name: &str) -> Result<Option<Vec<D::V>>, String> {
        Ok(self
            .floats(name, D::N)?
            .map(|v| v.chunks_exact(D::N).map(D::from_slice).collect()))
    }

    fn matrices<D: Dim>(&self, name: &str) -> Result<Option<Vec<D::M>>, String> {
        let n = D::N;
        Ok(self.floats(name, n * n)?.map(|v| {
            v.chunks_exact(n * n)
                .map(|e| {
                    // Σ_rc e_rc (e_r ⊗ e_c): every entry exactly as stored.
                    let mut m = D::M::ZERO;
                    for (k, &x) in e.iter().enumerate() {
                        let (mut a, mut b) = (D::V::ZERO, D::V::ZERO);
                        a.set(k / n, x);
                        b.set(k % n, 1.0);
                        m = m + D::M::outer(a, b);
                    }
                    m
                })
                .collect()
        }))
    }

    fn bytes(&self, name: &str) -> Result<Option<&[u8]>, String> {
        match self.find(name) {
            None => Ok(None),
            Some(Column::U8(v)) if v.len() == self.n => Ok(Some(v)),
            Some(c) => Err(format!(
                "column `{name}`: {} {} entries, expected {} u8",
                c.len(),
                c.type_name(),
                self.n
            )),
        }
    }

    fn flags(&self, name: &str) -> Result<Option<Vec<bool>>, String> {
        Ok(self
            .bytes(name)?
            .map(|v| v.iter().map(|b| *b != 0).collect()))
    }

    fn rates<D: Dim>(&self, prefix: &str, stored: Evolved) -> Result<RateArray<D>, String> {
        let mut a = RateArray::new(stored);
        let name = |f: &str| format!("{prefix}.{f}");
        let Some(dx) = self.vectors::<D>(&name("dx"))? else {
            return Ok(a);
        };
        let du = Self::need(&name("du"), self.vectors::<D>(&name("du")))?;
        let drho = self.scalars(&name("drho"))?;
        let opt = |f: &str, on: bool| -> Result<Vec<f64>, String> {
            if on {
                self.scalars(&name(f))
            } else {
                Ok(vec![0.0; self.n])
            }
        };
        let (dp, dm) = (opt("dp", stored.p)?, opt("dm", stored.m)?);
        a.resize(self.n);
        for i in 0..self.n {
            a.set(
                i,
                Rates {
                    dx: dx[i],
                    du: du[i],
                    drho: drho[i],
                    dp: dp[i],
                    dm: dm[i],
                },
            );
        }
        Ok(a)
    }

    fn aux<D: Dim>(&self) -> Result<Aux<D>, String> {
        let f = |name: &str| format!("aux.{name}");
        let scalars = |name: &str| -> Result<Vec<f64>, String> {
            Ok(self
                .floats(&f(name), 1)?
                .map(<[f64]>::to_vec)
                .unwrap_or_default())
        };
        Ok(Aux {
            l_matrix: self.matrices::<D>(&f("l_matrix"))?.unwrap_or_default(),
            lambda: scalars("lambda")?,
            grad_rho: self.vectors::<D>(&f("grad_rho"))?.unwrap_or_default(),
            grad_p: self.vectors::<D>(&f("grad_p"))?.unwrap_or_default(),
            grad_u: self.matrices::<D>(&f("grad_u"))?.unwrap_or_default(),
            normal: self.vectors::<D>(&f("normal"))?.unwrap_or_default(),
            div_u: scalars("div_u")?,
            delta_u: self.vectors::<D>(&f("delta_u"))?.unwrap_or_default(),
            free_surface: self.flags(&f("free_surface"))?.unwrap_or_default(),
            surface_region: self.flags(&f("surface_region"))?.unwrap_or_default(),
            strain: scalars("strain")?,
        })
    }
}

impl<D: Dim, K: Kernel, T: Shaped<D>> Simulation<D, K, T> {
    /// The state between two steps: flags and per-particle columns (see
    /// [`crate::checkpoint`]).
    pub fn checkpoint(&self) -> (StepFlags, Vec<(String, Column)>) {
        let motion = self.cells.motion();
        let flags_of = StepFlags {
            t: self.step.t,
            dt: self.step.dt,
            rebuilt_mid_step: self.step.rebuilt_mid_step,
            x_checked: self.step.x_checked,
            list_disp_last: motion.disp_last,
            list_ahead: motion.ahead,
            list_builds: motion.builds,
            far_walls_due: self.passes.walls.far_due,
            rates_valid: self.rates.valid,
            frozen_current: self.rates.frozen_current,
            max_acc2: self.rates.max_acc2,
            evaluations: self.evaluations,
        };
        let s = &self.state;
        let mut cols = vec![
            ("x".to_string(), vectors::<D>(&s.x)),
            ("u".to_string(), vectors::<D>(&s.u)),
            ("rho".to_string(), Column::F64(s.rho.clone())),
            ("p".to_string(), Column::F64(s.p.clone())),
            ("m".to_string(), Column::F64(s.m.clone())),
            (
                "kind".to_string(),
                Column::U8(self.kind.iter().map(|k| *k as u8).collect()),
            ),
            ("id".to_string(), Column::U32(self.id.clone())),
            ("advance".to_string(), flags(&self.step.advance)),
            ("x_ref".to_string(), vectors::<D>(&motion.x_ref)),
        ];
        rate_columns("rate", &self.rates.latest, &mut cols);
        if !self.rates.frozen.is_empty() {
            rate_columns("frozen", &self.rates.frozen, &mut cols);
        }
        aux_columns(&self.passes.aux, &mut cols);
        (flags_of, cols)
    }

    /// Puts back the state of [`Simulation::checkpoint`], taken from a
    /// simulation of the same scene and scheme; the next step is then the one
    /// the checkpointed simulation would have taken.
    pub fn resume(&mut self, fl: &StepFlags, cols: &[(String, Column)]) -> Result<(), String> {
        let n = match cols.iter().find(|(c, _)| c == "id") {
            Some((_, Column::U32(v))) => v.len(),
            _ => return Err("column `id` (u32) is missing".into()),
        };
        let r = Columns { cols, n };
        let need_v = |name: &str| Columns::need(name, r.vectors::<D>(name));
        self.state.x = need_v("x")?;
        self.state.u = need_v("u")?;
        self.state.rho = r.scalars("rho")?;
        self.state.p = r.scalars("p")?;
        self.state.m = r.scalars("m")?;
        self.kind = Columns::need("kind", r.bytes("kind"))?
            .iter()
            .map(|k| match k {
                0 => Ok(Kind::Fluid),
                1 => Ok(Kind::Wall),
                k => Err(format!("column `kind`: unknown kind {k}")),
            })
            .collect::<Result<_, _>>()?;
        self.id = match r.find("id") {
            Some(Column::U32(v)) => v.clone(),
            _ => unreachable!("checked above"),
        };
        self.step.advance = Columns::need("advance", r.flags("advance"))?;
        let evolved = self.rates.evolved;
        self.rates.latest = r.rates("rate", evolved)?;
        if self.rates.latest.len() != n {
            return Err("column `rate.dx` is missing".into());
        }
        self.rates.frozen = r.rates("frozen", evolved)?;
        self.rates.frozen_current = fl.frozen_current;
        self.rates.max_acc2 = fl.max_acc2;
        self.rates.valid = fl.rates_valid;
        self.passes.aux = r.aux()?;
        self.passes.u_visc = self.state.u.clone();
        let eos = self.config.eos;
        self.passes
            .derived
            .update(&self.state.rho, &self.state.p, &self.state.m, &eos);
        self.step.t = fl.t;
        self.step.dt = fl.dt;
        self.evaluations = fl.evaluations;
        let motion = Motion {
            x_ref: need_v("x_ref")?,
            builds: fl.list_builds,
            disp_last: fl.list_disp_last,
            ahead: fl.list_ahead,
        };
        if !fl.rebuilt_mid_step {
            // The list of the last build, from the positions it was built from.
            let x_now = std::mem::replace(&mut self.state.x, motion.x_ref.clone());
            self.cells.build(&self.state.x);
            let sorted = self.cells.order_is_identity();
            if sorted {
                self.cells.reordered(&self.state.x);
                self.build_list();
            }
            self.state.x = x_now;
            if !sorted {
                return Err(
                    "the particles are not in the order of their neighbour list's last build"
                        .into(),
                );
            }
            self.passes.walls.far_due = fl.far_walls_due;
        }
        self.step.rebuilt_mid_step = fl.rebuilt_mid_step;
        self.step.x_checked = fl.x_checked;
        self.cells.restore_motion(motion);
        Ok(())
    }
}
