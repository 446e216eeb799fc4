//! Equations of state p = f(ρ) closing the weakly-compressible system.

mod linear;
mod tait;

pub use linear::LinearEos;
pub use tait::TaitEos;

/// A barotropic equation of state.
pub trait EquationOfState: Send + Sync {
    /// Pressure from density.
    fn pressure(&self, rho: f64) -> f64;
    /// Density from pressure (the inverse law, used for wall particles).
    fn density(&self, p: f64) -> f64;
    /// Local sound speed.
    fn sound_speed(&self, rho: f64) -> f64;
    /// Reference sound speed c0.
    fn c0(&self) -> f64;
    /// Reference density ρ0.
    fn rho0(&self) -> f64;
    /// The sound speed when it does not depend on ρ (the linear law), so that it
    /// need not be stored per particle.
    fn uniform_sound_speed(&self) -> Option<f64> {
        None
    }
}

/// The equations of state a scene can select.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "name", rename_all = "kebab-case")]
pub enum Eos {
    /// p = c0²(ρ − ρ0) + p_b.
    Linear(LinearEos),
    /// Tait (Cole 1948; Monaghan 1994).
    Tait(TaitEos),
}

impl EquationOfState for Eos {
    #[inline(always)]
    fn pressure(&self, rho: f64) -> f64 {
        match self {
            Eos::Linear(e) => e.pressure(rho),
            Eos::Tait(e) => e.pressure(rho),
        }
    }
    #[inline(always)]
    fn density(&self, p: f64) -> f64 {
        match self {
            Eos::Linear(e) => e.density(p),
            Eos::Tait(e) => e.density(p),
        }
    }
    #[inline(always)]
    fn sound_speed(&self, rho: f64) -> f64 {
        match self {
            Eos::Linear(e) => e.sound_speed(rho),
            Eos::Tait(e) => e.sound_speed(rho),
        }
    }
    fn c0(&self) -> f64 {
        match self {
            Eos::Linear(e) => e.c0,
            Eos::Tait(e) => e.c0,
        }
    }
    fn rho0(&self) -> f64 {
        match self {
            Eos::Linear(e) => e.rho0,
            Eos::Tait(e) => e.rho0,
        }
    }
    fn uniform_sound_speed(&self) -> Option<f64> {
        match self {
            Eos::Linear(e) => e.uniform_sound_speed(),
            Eos::Tait(e) => e.uniform_sound_speed(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn inverse_laws_round_trip(rho in 900.0f64..1100.0, gamma in 1.0f64..7.5) {
            let lin = Eos::Linear(LinearEos { rho0: 1000.0, c0: 20.0, background: 3.0 });
            let tait = Eos::Tait(TaitEos { rho0: 1000.0, c0: 20.0, gamma, background: 0.0 });
            for e in [lin, tait] {
                assert_relative_eq!(e.density(e.pressure(rho)), rho, max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn tait_sound_speed_is_dp_drho() {
        let e = TaitEos {
            rho0: 1000.0,
            c0: 30.0,
            gamma: 7.0,
            background: 0.0,
        };
        let rho = 1010.0;
        let fd = (e.pressure(rho + 1e-4) - e.pressure(rho - 1e-4)) / 2e-4;
        assert_relative_eq!(e.sound_speed(rho).powi(2), fd, max_relative = 1e-7);
        assert_relative_eq!(e.sound_speed(1000.0), 30.0);
    }
}
