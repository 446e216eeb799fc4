//! The cell list finds exactly the pairs a brute-force search finds, periodic axes included.

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use sph_core::{Dim, Vector, D2, D3};
use sph_neighbours::{CellList, Grid};

fn brute<D: Dim>(x: &[D::V], g: &Grid, radius: f64, i: usize) -> Vec<(usize, Vec<i64>)> {
    let mut out = Vec::new();
    for (j, xj) in x.iter().enumerate() {
        if j == i {
            continue;
        }
        // All periodic images within reach (at most one, since periodic axes hold ≥ 3 cells).
        let ranges: Vec<Vec<i64>> = (0..D::N)
            .map(|a| {
                if g.periodic[a] {
                    vec![-1, 0, 1]
                } else {
                    vec![0]
                }
            })
            .collect();
        let mut combos = vec![vec![]];
        for r in &ranges {
            combos = combos
                .into_iter()
                .flat_map(|c| r.iter().map(move |k| [c.clone(), vec![*k]].concat()))
                .collect();
        }
        for c in combos {
            let mut d = x[i] - *xj;
            for a in 0..D::N {
                d.set(a, d.get(a) - c[a] as f64 * g.len[a]);
            }
            if d.norm2() < radius * radius {
                out.push((j, c.clone()));
            }
        }
    }
    out.sort();
    out
}

fn check<D: Dim>(pts: Vec<[f64; 3]>, periodic: [bool; 3], skin: f64) {
    let radius = 0.13;
    let min = [0.0; 3];
    let max = [1.0, 0.8, 0.6];
    let g = Grid::new(D::N, min, max, periodic, radius + skin).unwrap();
    let x: Vec<D::V> = pts.iter().map(|p| D::from_slice(p)).collect();
    let mut cl = CellList::<D>::new(g.clone(), radius, skin);
    cl.build(&x);
    for i in 0..x.len() {
        let mut found = Vec::new();
        cl.for_each_neighbour(&x, i, |j, r, r2| {
            assert!((r.norm2() - r2).abs() < 1e-15);
            found.push(j);
        });
        found.sort();
        let expect: Vec<usize> = brute::<D>(&x, &g, radius, i)
            .into_iter()
            .map(|p| p.0)
            .collect();
        assert_eq!(found, expect, "particle {i}");
    }
}

fn points(n: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec(
        (0.0f64..1.0, 0.0f64..0.8, 0.0f64..0.6).prop_map(|(a, b, c)| [a, b, c]),
        1..n,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn equals_brute_force_2d(pts in points(300), px in any::<bool>(), py in any::<bool>(), skin in 0.0f64..0.05) {
        check::<D2>(pts, [px, py, false], skin);
    }
    #[test]
    fn equals_brute_force_3d(pts in points(300), px in any::<bool>(), py in any::<bool>(), pz in any::<bool>()) {
        check::<D3>(pts, [px, py, pz], 0.02);
    }
}

#[test]
fn periodic_image_is_exactly_antisymmetric() {
    let g = Grid::new(2, [0.0; 3], [1.0, 1.0, 0.0], [true, true, false], 0.2).unwrap();
    let x = vec![DVec2::new(0.01, 0.5), DVec2::new(0.97, 0.52)];
    let mut cl = CellList::<D2>::new(g, 0.2, 0.0);
    cl.build(&x);
    let mut r01 = DVec2::ZERO;
    let mut r10 = DVec2::ZERO;
    cl.for_each_neighbour(&x, 0, |_, r, _| r01 = r);
    cl.for_each_neighbour(&x, 1, |_, r, _| r10 = r);
    assert_eq!(r01, -r10);
    assert!((r01.x - 0.04).abs() < 1e-12);
}

#[test]
fn short_periodic_axis_is_rejected() {
    assert!(Grid::new(3, [0.0; 3], [1.0, 1.0, 0.25], [false, false, true], 0.1).is_err());
    let _ = DVec3::ZERO;
}
