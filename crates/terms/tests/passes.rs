//! Pre-passes: renormalised gradients are exact for linear fields; the wall
//! extrapolation reproduces a hydrostatic pressure.

use glam::DVec2;
use proptest::prelude::*;
use sph_core::{
    Aux, Context, Derived, Eos, EquationOfState, Fields, Kind, LinearEos, Matrix, Needs, D2,
};
use sph_kernels::{Kernel, WendlandC2};
use sph_neighbours::{CellList, Grid};
use sph_terms::{AdamiWall, Renormalisation, RenormalisationOut, WallSlip, WallState};

struct Set {
    x: Vec<DVec2>,
    u: Vec<DVec2>,
    rho: Vec<f64>,
    p: Vec<f64>,
    m: Vec<f64>,
    kind: Vec<Kind>,
}

/// The fields of `s` for the kernel `k` (spacing `dx`).
fn fields<'a>(
    s: &'a Set,
    aux: &'a Aux<D2>,
    derived: &'a mut Derived,
    k: &WendlandC2,
    dx: f64,
) -> Fields<'a, D2> {
    let eos = Eos::Linear(LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        background: 0.0,
    });
    derived.update(&s.rho, &s.p, &s.m, &eos);
    Fields {
        x: &s.x,
        u: &s.u,
        u_visc: &s.u,
        rho: &s.rho,
        p: &s.p,
        m: &s.m,
        kind: &s.kind,
        derived,
        aux,
        near_fluid: &[],
        t: 0.0,
        dt: 0.0,
        ctx: Context::new(k.h(), k.radius(), eos, dx),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn renormalised_gradient_is_exact_for_linear_fields(
        jit in prop::collection::vec((-0.3f64..0.3, -0.3f64..0.3), 400),
        a in -5.0f64..5.0, b in -5.0f64..5.0,
    ) {
        let n = 20;
        let dx = 1.0 / n as f64;
        let mut s = Set { x: vec![], u: vec![], rho: vec![], p: vec![], m: vec![], kind: vec![] };
        for (k, (ja, jb)) in jit.iter().enumerate() {
            let x = DVec2::new((k % n) as f64 + 0.5 + ja, (k / n) as f64 + 0.5 + jb) * dx;
            let rho = 1000.0 + a * x.x + b * x.y;
            s.x.push(x);
            s.u.push(DVec2::new(2.0 * x.x - x.y, 0.5 * x.y));
            s.rho.push(rho);
            s.p.push(3.0 * x.x);
            s.m.push(rho * dx * dx);
            s.kind.push(Kind::Fluid);
        }
        let h = 1.5 * dx;
        let k = WendlandC2::new(h, 2);
        let g = Grid::new(2, [0.0; 3], [1.0, 1.0, 0.0], [false; 3], k.radius()).unwrap();
        let mut cl = CellList::<D2>::new(g, k.radius(), 0.0);
        cl.build(&s.x);
        let aux = Aux::default();
        let pass = Renormalisation { needs: Needs::GRAD_RHO.union(Needs::GRAD_P).union(Needs::GRAD_U) };
        let mut out = vec![RenormalisationOut::<D2>::default(); s.x.len()];
        cl.run_pass(&k, &fields(&s, &aux, &mut Derived::default(), &k, dx), &pass, &mut out);
        let mut checked = 0;
        for (i, o) in out.iter().enumerate() {
            let inner = s.x[i].min_element() > 2.0 * h && s.x[i].max_element() < 1.0 - 2.0 * h;
            if inner {
                prop_assert!((o.grad_rho - DVec2::new(a, b)).length() < 1e-9 * (1.0 + a.abs() + b.abs()), "{:?} vs {a} {b}, lambda {}", o.grad_rho, o.lambda);
                prop_assert!((o.grad_p - DVec2::new(3.0, 0.0)).length() < 1e-9);
                prop_assert!((o.grad_u.entry(0, 0) - 2.0).abs() < 1e-9 && (o.grad_u.entry(0, 1) + 1.0).abs() < 1e-9);
                prop_assert!((o.grad_u.entry(1, 1) - 0.5).abs() < 1e-9 && o.grad_u.entry(1, 0).abs() < 1e-9);
                prop_assert!(o.lambda > 0.5 && o.lambda < 1.5);
                checked += 1;
            }
        }
        prop_assert!(checked > 50);
    }
}

#[test]
fn wall_extrapolation_reproduces_hydrostatic_pressure() {
    let dx = 0.02;
    let eos = Eos::Linear(LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        background: 0.0,
    });
    let g = 9.81;
    let depth = 0.4;
    let mut s = Set {
        x: vec![],
        u: vec![],
        rho: vec![],
        p: vec![],
        m: vec![],
        kind: vec![],
    };
    for j in -3..20 {
        for i in 0..30 {
            let x = DVec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            let fluid = j >= 0;
            let p = if fluid {
                1000.0 * g * (depth - x.y)
            } else {
                0.0
            };
            let rho = eos.density(p);
            s.x.push(x);
            s.u.push(DVec2::ZERO);
            s.rho.push(rho);
            s.p.push(p);
            s.m.push(rho * dx * dx);
            s.kind.push(if fluid { Kind::Fluid } else { Kind::Wall });
        }
    }
    let k = WendlandC2::new(1.5 * dx, 2);
    let grid = Grid::new(
        2,
        [0.0, -0.1, 0.0],
        [0.6, 0.5, 0.0],
        [true, false, false],
        k.radius(),
    )
    .unwrap();
    let mut cl = CellList::<D2>::new(grid, k.radius(), 0.0);
    cl.build(&s.x);
    let aux = Aux::default();
    let pass = AdamiWall::<D2> {
        slip: WallSlip::NoSlip,
        eos,
        gravity: DVec2::new(0.0, -g),
        central: None,
    };
    let mut out = vec![WallState::<D2>::default(); s.x.len()];
    let mut derived = Derived::default();
    let f = fields(&s, &aux, &mut derived, &k, dx);
    cl.run_pass(&k, &f, &pass, &mut out);
    // Skipping the wall particles with no fluid particle within reach (as the
    // solver marks them from its Verlet list) changes no output bit.
    let r2 = k.radius() * k.radius();
    let near: Vec<bool> = (0..s.x.len())
        .map(|i| {
            s.kind[i] != Kind::Wall
                || (0..s.x.len()).any(|j| {
                    let mut d = s.x[i] - s.x[j];
                    d.x -= 0.6 * (d.x / 0.6).round(); // periodic in x
                    s.kind[j] == Kind::Fluid && d.length_squared() < r2
                })
        })
        .collect();
    assert!(
        near.iter().any(|n| !n),
        "some wall particles are out of reach"
    );
    let mut skipped = vec![WallState::<D2>::default(); s.x.len()];
    let f_near = Fields {
        near_fluid: &near,
        ..f
    };
    cl.run_pass(&k, &f_near, &pass, &mut skipped);
    for (a, b) in out.iter().zip(&skipped) {
        assert_eq!(
            (a.p.to_bits(), a.rho.to_bits(), a.u_ghost),
            (b.p.to_bits(), b.rho.to_bits(), b.u_ghost)
        );
    }
    for i in 0..s.x.len() {
        if s.kind[i] == Kind::Wall && s.x[i].y > -2.0 * dx {
            let exact = 1000.0 * g * (depth - s.x[i].y);
            // Exact up to the density variation ρ_f ≠ ρ0 in the hydrostatic term (Ma² level).
            assert!(
                (out[i].p - exact).abs() < 2e-3 * exact,
                "wall p {} vs {exact}",
                out[i].p
            );
            assert!((out[i].rho - eos.density(out[i].p)).abs() < 1e-12);
        }
    }
}

#[test]
fn ghost_velocity_is_no_slip_or_free_slip() {
    let dx = 0.02;
    let eos = Eos::Linear(LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        background: 0.0,
    });
    let mut s = Set {
        x: vec![],
        u: vec![],
        rho: vec![],
        p: vec![],
        m: vec![],
        kind: vec![],
    };
    for j in -3..10 {
        for i in 0..30 {
            let fluid = j >= 0;
            s.x.push(DVec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx));
            s.u.push(if fluid {
                DVec2::new(1.5, 0.0)
            } else {
                DVec2::ZERO
            });
            s.rho.push(1000.0);
            s.p.push(0.0);
            s.m.push(1000.0 * dx * dx);
            s.kind.push(if fluid { Kind::Fluid } else { Kind::Wall });
        }
    }
    let k = WendlandC2::new(1.5 * dx, 2);
    let grid = Grid::new(
        2,
        [0.0, -0.1, 0.0],
        [0.6, 0.3, 0.0],
        [true, false, false],
        k.radius(),
    )
    .unwrap();
    let mut cl = CellList::<D2>::new(grid, k.radius(), 0.0);
    cl.build(&s.x);
    let aux = Aux::default();
    for (slip, expect) in [(WallSlip::NoSlip, -1.5), (WallSlip::FreeSlip, 1.5)] {
        let pass = AdamiWall::<D2> {
            slip,
            eos,
            gravity: DVec2::ZERO,
            central: None,
        };
        let mut out = vec![WallState::<D2>::default(); s.x.len()];
        cl.run_pass(
            &k,
            &fields(&s, &aux, &mut Derived::default(), &k, dx),
            &pass,
            &mut out,
        );
        for i in 0..s.x.len() {
            if s.kind[i] == Kind::Wall && s.x[i].y > -2.0 * dx {
                assert!(
                    (out[i].u_ghost - DVec2::new(expect, 0.0)).length() < 1e-12,
                    "{slip:?}: {:?}",
                    out[i].u_ghost
                );
            }
        }
    }
}
