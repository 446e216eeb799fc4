//! Diffusion terms: conservation of the fluid volume (Σ_i V_i D_i = 0) and of
//! momentum for every model, periodic and with walls; consistency on linear and
//! hydrostatic fields (the consistent models vanish, Molteni–Colagrossi does not).

use crate::common;
use glam::DVec2;
use proptest::prelude::*;

use common::*;
use sph_core::{EvalMode, Kind, Shaped, System, D2};
use sph_diffusion::{
    Antuono, EdacDamping, FatehiManzari, Ferrari, Fourtakas, Green, Limiter, MolteniColagrossi,
    Xsph,
};
use sph_kernels::WendlandC2;
use sph_solver::{ParticleSet, Simulation};

/// (Σ V_i D_i, Σ |V_i D_i|, max |du|) over fluid particles.
fn budget<T: Shaped<D2>>(s: &Simulation<D2, WendlandC2, T>) -> (f64, f64, f64) {
    let (mut sum, mut abs, mut du) = (0.0, 0.0, 0.0f64);
    for (i, r) in s.rates().iter().enumerate() {
        if s.kind[i] == Kind::Fluid {
            // Density diffusion changes ρ, EDAC's damping p: one of the two is zero.
            let v = s.state.m[i] / s.state.rho[i] * (r.q.drho + r.q.dp);
            sum += v;
            abs += v.abs();
            du = du.max(r.q.du.length());
        }
    }
    (sum, abs, du)
}

fn fourtakas(full: bool) -> Fourtakas {
    Fourtakas { delta: 0.1, full }
}

fn green() -> Green {
    Green {
        limiter: Limiter::VanAlbada,
    }
}

/// Σ V D = 0 to round-off, D ≠ 0 and no momentum change, for one model.
/// Also checks that the term is frozen in RK4: in a split evaluation all of it
/// lands in the diffusive part D.
fn conserves<T: Shaped<D2> + 'static>(
    name: &str,
    set: ParticleSet<D2>,
    t: T,
    walls: bool,
) -> Result<(), TestCaseError> {
    let mut s = sim(set, t, walls);
    let (sum, abs, du) = budget(&s);
    prop_assert!(abs > 0.0, "{name}: the term is not zero");
    prop_assert!(
        sum.abs() <= 1e-13 * abs,
        "{name}: Σ V D = {sum} vs Σ |V D| = {abs}"
    );
    prop_assert!(du == 0.0, "{name}: diffusion changed momentum");
    let combined: Vec<_> = s.rates().iter().map(|r| r.q).collect();
    s.evaluate(EvalMode::Split);
    for (r, c) in s.rates().iter().zip(&combined) {
        prop_assert!(r.q.drho == 0.0 && r.q.dp == 0.0, "{name}: not routed to D");
        prop_assert!(
            r.d.drho == c.drho && r.d.dp == c.dp,
            "{name}: D differs from the combined rate"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn diffusion_conserves_volume_and_momentum(j in jitter(16), walls in any::<bool>()) {
        let noisy = |_: DVec2, r: f64| 1000.0 * (1.0 + 0.01 * r);
        let s = || set(&j, 16, walls, noisy);
        conserves("molteni", s(), (MolteniColagrossi { xi: 0.1 },), walls)?;
        conserves("ferrari", s(), (Ferrari,), walls)?;
        conserves("antuono", s(), (Antuono { delta: 0.1 },), walls)?;
        conserves("green", s(), (green(),), walls)?;
        conserves("fatehi", s(), (FatehiManzari { beta: 1.0 },), walls)?;
        conserves("fourtakas", s(), (fourtakas(false),), walls)?;
        // The full Fourtakas variant and EDAC's damping also exchange with the (fixed)
        // walls by design: the fluid sum is zero only without walls.
        if !walls {
            conserves("fourtakas-full", s(), (fourtakas(true),), walls)?;
            conserves("edac", s(), (EdacDamping { alpha: 0.5 },), walls)?;
        }
    }

    #[test]
    fn xsph_conserves_momentum_of_the_advection(j in jitter(16), walls in any::<bool>()) {
        let sim = sim(set(&j, 16, walls, |_, _| 1000.0), (Xsph { epsilon: 0.5 },), walls);
        let (mut sum, mut abs) = (DVec2::ZERO, 0.0);
        for (i, r) in sim.rates().iter().enumerate() {
            if sim.kind[i] == Kind::Fluid {
                let c = (r.q.dx - sim.state.u[i]) * sim.state.m[i];
                sum += c;
                abs += c.length();
            }
        }
        prop_assert!(abs > 0.0);
        prop_assert!(sum.length() <= 1e-13 * abs, "Σ m δu = {sum} vs {abs}");
    }

    #[test]
    fn antuono_vanishes_on_a_linear_field_molteni_does_not(j in jitter(20), a in -50.0f64..50.0, b in 10.0f64..50.0) {
        let linear = |x: DVec2, _: f64| 1000.0 + a * (x.x - 0.5) + b * x.y;
        let terms_a = (Antuono { delta: 0.1 },);
        let terms_m = (MolteniColagrossi { xi: 0.1 },);
        // A free cloud: the field is linear across every pair, and the renormalised
        // gradient is exact wherever L is invertible, edges included.
        let sa = sim_in(set(&j, 20, false, linear), terms_a, false, true);
        let sm = sim_in(set(&j, 20, false, linear), terms_m, false, true);
        let inner = |x: DVec2| x.x > 2.0 * H && x.x < 1.0 - 2.0 * H && x.y > 2.0 * H && x.y < 1.0 - 2.0 * H;
        let scale = 0.1 * H * C0 * (a.abs() + b.abs()) / H;
        let (mut max_a, mut max_m) = (0.0f64, 0.0f64);
        for i in 0..sa.len() {
            // Every particle whose renormalisation matrix is well conditioned.
            if sa.aux().lambda[i] > 0.3 {
                max_a = max_a.max(sa.rates()[i].q.drho.abs());
            }
            if inner(sm.state.x[i]) {
                max_m = max_m.max(sm.rates()[i].q.drho.abs());
            }
        }
        prop_assert!(max_a <= 1e-9 * scale, "Antuono: |D| = {max_a} (scale {scale})");
        // The Green and Fatehi–Manzari terms share the correction (on ρ, on p = c0²(ρ − ρ0)).
        let sg = sim_in(set(&j, 20, false, linear), (green(),), false, true);
        let sf = sim_in(set(&j, 20, false, linear), (FatehiManzari { beta: 1.0 },), false, true);
        let scale_f = DT * C0 * C0 * (a.abs() + b.abs()) / H;
        for i in 0..sg.len() {
            if sg.aux().lambda[i] > 0.3 {
                prop_assert!(sg.rates()[i].q.drho.abs() <= 1e-9 * scale, "Green: |D| = {}", sg.rates()[i].q.drho);
                prop_assert!(sf.rates()[i].q.drho.abs() <= 1e-9 * scale_f, "Fatehi: |D| = {}", sf.rates()[i].q.drho);
            }
        }
        prop_assert!(max_m > 1e-3 * scale, "Molteni: |D| = {max_m} should not vanish (scale {scale})");
    }

    #[test]
    fn fourtakas_vanishes_on_the_hydrostatic_field(j in jitter(20)) {
        // ρ = ρ0 + ρ0 g (H − y)/c0²: the hydrostatic density of the linear law.
        let hydro = |x: DVec2, _: f64| 1000.0 * (1.0 + 9.81 * (1.0 - x.y) / (C0 * C0));
        let sf = sim_in(set(&j, 20, false, hydro), (fourtakas(false),), false, true);
        let sm = sim_in(set(&j, 20, false, hydro), (MolteniColagrossi { xi: 0.1 },), false, true);
        let scale = 0.1 * H * C0 * 1000.0 * 9.81 / (C0 * C0) / H;
        let (mut max_f, mut max_m) = (0.0f64, 0.0f64);
        for i in 0..sf.len() {
            max_f = max_f.max(sf.rates()[i].q.drho.abs());
            max_m = max_m.max(sm.rates()[i].q.drho.abs());
        }
        // Everywhere, the free edges of the cloud included.
        prop_assert!(max_f <= 1e-9 * scale, "Fourtakas: |D| = {max_f} (scale {scale})");
        prop_assert!(max_m > 1e-2 * scale, "Molteni: |D| = {max_m} should not vanish at the edges");
    }
}
