//! Physical-sense checks of a scene together with its scheme.

use crate::{
    Block, BodyForce, ConfigError, EosSpec, InitialPressure, Probe, Scene, SchemeSpec, SoundSpeed,
    Source, Velocity, Wall,
};

struct Checker<'a> {
    src: &'a Source,
    errors: Vec<ConfigError>,
}

impl Checker<'_> {
    fn check(&mut self, ok: bool, path: &str, msg: impl FnOnce() -> String) {
        if !ok {
            self.errors.push(self.src.error_at(path, msg()));
        }
    }
    fn positive(&mut self, v: f64, path: &str, what: &str) {
        self.check(v.is_finite() && v > 0.0, path, || {
            format!("expected a positive {what}, found {v}")
        });
    }
    fn vector(&mut self, v: &[f64], dim: usize, path: &str) -> bool {
        let ok = v.len() == dim && v.iter().all(|x| x.is_finite());
        self.check(ok, path, || {
            format!("expected {dim} finite numbers (the scene's dimension), found {v:?}")
        });
        ok
    }
}

/// Number of wall layers: enough to fill the kernel support.
pub fn wall_layers(scene: &Scene, scheme: &SchemeSpec) -> usize {
    (scheme.kernel.support() * scene.h_over_dx - 1e-9)
        .ceil()
        .max(1.0) as usize
}

/// Checks `scene` (read from `ssrc`) with `scheme` (read from `ksrc`); returns every error found.
pub fn validate(
    scene: &Scene,
    ssrc: &Source,
    scheme: &SchemeSpec,
    ksrc: &Source,
) -> Result<(), Vec<ConfigError>> {
    let mut c = Checker {
        src: ssrc,
        errors: Vec::new(),
    };
    let dim = scene.dimension;
    c.check(dim == 2 || dim == 3, "dimension", || {
        format!("expected 2 or 3, found {dim}")
    });
    if !(dim == 2 || dim == 3) {
        return Err(c.errors);
    }
    let d = &scene.domain;
    let dom_ok = c.vector(&d.min, dim, "domain.min") & c.vector(&d.max, dim, "domain.max");
    if dom_ok {
        for a in 0..dim {
            c.check(d.min[a] < d.max[a], "domain.max", || {
                format!(
                    "expected max > min on axis {a}, found min {} and max {}",
                    d.min[a], d.max[a]
                )
            });
        }
    }
    c.check(
        d.periodic.is_empty() || d.periodic.len() == dim,
        "domain.periodic",
        || format!("expected {dim} flags or none, found {}", d.periodic.len()),
    );
    let periodic = |a: usize| d.periodic.get(a).copied().unwrap_or(false);
    c.positive(scene.dx, "dx", "particle spacing");
    let (lo, hi) = scheme.kernel.h_over_dx_range();
    c.check(
        scene.h_over_dx >= lo && scene.h_over_dx <= hi,
        "h_over_dx",
        || {
            format!(
                "expected h/dx in [{lo}, {hi}] for the {} kernel, found {}",
                scheme.kernel.name(),
                scene.h_over_dx
            )
        },
    );
    c.positive(scene.fluid.rho0, "fluid.rho0", "reference density");
    match &scene.fluid.sound_speed {
        SoundSpeed::Value(v) => c.positive(*v, "fluid.sound_speed", "sound speed"),
        SoundSpeed::Mach { mach, velocity } => {
            c.check(*mach > 0.0 && *mach < 1.0, "fluid.sound_speed.mach", || {
                format!("expected a Mach number in (0, 1), found {mach}")
            });
            c.positive(
                *velocity,
                "fluid.sound_speed.velocity",
                "reference velocity",
            );
        }
    }
    c.check(
        scene.fluid.viscosity >= 0.0 && scene.fluid.viscosity.is_finite(),
        "fluid.viscosity",
        || {
            format!(
                "expected a kinematic viscosity ≥ 0, found {}",
                scene.fluid.viscosity
            )
        },
    );
    if let EosSpec::Tait { gamma } = scene.fluid.eos {
        c.check(gamma >= 1.0, "fluid.eos.gamma", || {
            format!("expected γ ≥ 1, found {gamma}")
        });
    }
    let mut has_gravity = false;
    for (k, b) in scene.body_forces.iter().enumerate() {
        match b {
            BodyForce::Gravity(g) => {
                has_gravity = true;
                c.vector(g, dim, &format!("body_forces[{k}]"));
            }
            BodyForce::Central { centre, omega } => {
                c.vector(centre, dim, &format!("body_forces[{k}].centre"));
                c.check(
                    omega.is_finite(),
                    &format!("body_forces[{k}].omega"),
                    || "expected a finite number".into(),
                );
            }
            BodyForce::Relaxation {
                min,
                max,
                velocity,
                time,
            } => {
                let p = format!("body_forces[{k}]");
                if c.vector(min, dim, &format!("{p}.min")) & c.vector(max, dim, &format!("{p}.max"))
                {
                    for a in 0..dim {
                        c.check(min[a] < max[a], &format!("{p}.max"), || {
                            format!("expected max > min on axis {a}")
                        });
                    }
                }
                c.vector(velocity, dim, &format!("{p}.velocity"));
                c.positive(*time, &format!("{p}.time"), "relaxation time τ");
            }
        }
    }
    c.check(!scene.blocks.is_empty(), "blocks", || {
        "expected at least one fluid block: the scene has no fluid".into()
    });
    let inside = |v: f64, a: usize| periodic(a) || (v >= d.min[a] - 1e-12 && v <= d.max[a] + 1e-12);
    for (k, b) in scene.blocks.iter().enumerate() {
        let p = format!("blocks[{k}]");
        let (lo, hi, vel, pres) = match b {
            Block::Box {
                min,
                max,
                velocity,
                pressure,
            } => {
                if !(c.vector(min, dim, &format!("{p}.min"))
                    & c.vector(max, dim, &format!("{p}.max")))
                {
                    continue;
                }
                for a in 0..dim {
                    c.check(max[a] - min[a] >= scene.dx, &format!("{p}.max"), || {
                        format!("expected the block to be at least dx = {} wide on axis {a}: it would hold no particle", scene.dx)
                    });
                }
                (min.clone(), max.clone(), velocity, pressure)
            }
            Block::Ellipse {
                centre,
                semi_axes,
                velocity,
                pressure,
            } => {
                if !(c.vector(centre, dim, &format!("{p}.centre"))
                    & c.vector(semi_axes, dim, &format!("{p}.semi_axes")))
                {
                    continue;
                }
                for (a, s) in semi_axes.iter().enumerate() {
                    c.check(*s >= 0.5 * scene.dx, &format!("{p}.semi_axes"), || {
                        format!(
                            "expected semi-axis {a} ≥ dx/2 = {}, found {s}",
                            0.5 * scene.dx
                        )
                    });
                }
                let lo = (0..dim).map(|a| centre[a] - semi_axes[a]).collect();
                let hi = (0..dim).map(|a| centre[a] + semi_axes[a]).collect();
                (lo, hi, velocity, pressure)
            }
        };
        if dom_ok {
            for a in 0..dim {
                c.check(inside(lo[a], a) && inside(hi[a], a), &p, || {
                    format!("particles outside the domain: the block spans [{}, {}] on axis {a}, the domain [{}, {}]", lo[a], hi[a], d.min[a], d.max[a])
                });
            }
        }
        match vel {
            Velocity::Uniform(v) => {
                c.vector(v, dim, &format!("{p}.velocity"));
            }
            Velocity::Linear { gradient, centre } => {
                c.vector(centre, dim, &format!("{p}.velocity.centre"));
                c.check(
                    gradient.len() == dim && gradient.iter().all(|r| r.len() == dim),
                    &format!("{p}.velocity.gradient"),
                    || format!("expected {dim} rows of {dim} numbers"),
                );
            }
            Velocity::TaylorGreen { .. } => c.check(dim == 2, &format!("{p}.velocity"), || {
                "the Taylor–Green field is two-dimensional".into()
            }),
            Velocity::StandingWave {
                amplitude,
                wavenumber,
                depth,
                ..
            } => {
                c.check(dim == 2 && has_gravity, &format!("{p}.velocity"), || {
                    "the standing wave is two-dimensional and needs a Gravity body force".into()
                });
                c.positive(
                    *wavenumber,
                    &format!("{p}.velocity.wavenumber"),
                    "wavenumber",
                );
                c.positive(*depth, &format!("{p}.velocity.depth"), "depth");
                c.check(
                    amplitude.is_finite(),
                    &format!("{p}.velocity.amplitude"),
                    || "expected a finite amplitude".into(),
                );
            }
            Velocity::Zero => {}
        }
        if let InitialPressure::Hydrostatic = pres {
            c.check(has_gravity, &format!("{p}.pressure"), || {
                "a hydrostatic pressure needs a Gravity body force".into()
            });
        }
    }
    let layers = wall_layers(scene, scheme) as f64 * scene.dx;
    for (k, w) in scene.walls.iter().enumerate() {
        let p = format!("walls[{k}]");
        let (min, max, thick) = match w {
            Wall::Tank { min, max, .. } => (min, max, layers),
            Wall::Block { min, max, velocity } => {
                if let Some(v) = velocity {
                    c.vector(v, dim, &format!("{p}.velocity"));
                }
                (min, max, 0.0)
            }
            Wall::Disc { centre, radius } => {
                c.check(dim == 2, &p, || {
                    "a Disc wall is two-dimensional; this scene has dimension 3".into()
                });
                c.positive(*radius, &format!("{p}.radius"), "radius");
                if c.vector(centre, dim, &format!("{p}.centre")) && dom_ok {
                    for a in 0..dim {
                        let (lo, hi) = (centre[a] - radius, centre[a] + radius);
                        c.check(inside(lo, a) && inside(hi, a), &p, || {
                            format!(
                                "particles outside the domain: the disc spans [{lo}, {hi}] on axis {a}, the domain [{}, {}]",
                                d.min[a], d.max[a]
                            )
                        });
                    }
                }
                continue;
            }
        };
        if !(c.vector(min, dim, &format!("{p}.min")) & c.vector(max, dim, &format!("{p}.max")))
            || !dom_ok
        {
            continue;
        }
        for a in 0..dim {
            c.check(min[a] < max[a], &format!("{p}.max"), || {
                format!("expected max > min on axis {a}")
            });
            c.check(inside(min[a] - thick, a) && inside(max[a] + thick, a), &p, || {
                format!(
                    "particles outside the domain: with {} wall layers the wall spans [{}, {}] on axis {a}, the domain [{}, {}]",
                    (thick / scene.dx).round(),
                    min[a] - thick,
                    max[a] + thick,
                    d.min[a],
                    d.max[a]
                )
            });
        }
    }
    c.positive(scene.t_end, "t_end", "end time");
    c.positive(scene.output_interval, "output_interval", "output interval");
    if let Some(s) = scene.snapshot_interval {
        c.positive(s, "snapshot_interval", "snapshot interval");
    }
    let reserved = [
        "time",
        "dt",
        "kinetic_energy",
        "potential_energy",
        "mass",
        "lost_particles",
        "lost_mass",
        "lost_energy",
    ];
    for (k, pr) in scene.probes.iter().enumerate() {
        let p = format!("probes[{k}]");
        let name = pr.name();
        c.check(
            !name.is_empty() && !name.contains(','),
            &format!("{p}.name"),
            || "expected a non-empty name without commas".into(),
        );
        c.check(!reserved.contains(&name), &format!("{p}.name"), || {
            format!("`{name}` is a built-in column of series.csv; choose another name")
        });
        c.check(
            scene.probes[..k].iter().all(|q| q.name() != name),
            &format!("{p}.name"),
            || format!("duplicate probe name `{name}`"),
        );
        match pr {
            Probe::Pressure { at, .. } => {
                c.vector(at, dim, &format!("{p}.at"));
            }
            Probe::Front { axis, .. } => c.check(*axis < dim, &format!("{p}.axis"), || {
                format!("expected an axis below {dim}")
            }),
            Probe::Force { min, max, axis, .. } => {
                c.vector(min, dim, &format!("{p}.min"));
                c.vector(max, dim, &format!("{p}.max"));
                c.check(*axis < dim, &format!("{p}.axis"), || {
                    format!("expected an axis below {dim}")
                });
                c.check(!scene.walls.is_empty(), &p, || {
                    "a Force probe measures the force on wall particles; the scene has no walls"
                        .into()
                });
            }
            _ => {}
        }
    }
    let band = scene.stability.density_band;
    c.check(band > 0.0 && band < 1.0, "stability.density_band", || {
        format!("expected a fraction in (0, 1), found {band}")
    });
    let spray = scene.stability.spray_fraction;
    c.check(
        (0.0..1.0).contains(&spray),
        "stability.spray_fraction",
        || format!("expected a fraction in [0, 1), found {spray}"),
    );
    // The scheme: each model checks its own parameters (`sph_core::Model`).
    for e in scheme.check() {
        c.errors.push(ksrc.error_at(&e.field, e.message));
    }
    if c.errors.is_empty() {
        Ok(())
    } else {
        Err(c.errors)
    }
}
