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
    points_in(1..n)
}

fn points_in(count: std::ops::Range<usize>) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec(
        (0.0f64..1.0, 0.0f64..0.8, 0.0f64..0.6).prop_map(|(a, b, c)| [a, b, c]),
        count,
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

/// The Verlet list (radius + skin, then filtered to the radius) gives the same
/// pairs and separations as the cells, in both of its storages.
fn check_list<D: Dim>(pts: Vec<[f64; 3]>, periodic: [bool; 3], compact: bool) {
    let (radius, skin) = (0.13, 0.03);
    let g = Grid::new(D::N, [0.0; 3], [1.0, 0.8, 0.6], periodic, radius + skin).unwrap();
    let x: Vec<D::V> = pts.iter().map(|p| D::from_slice(p)).collect();
    let mut cl = CellList::<D>::new(g.clone(), radius, skin);
    cl.set_compact_list(compact);
    cl.build(&x);
    let from_cells: Vec<Vec<(usize, D::V)>> = (0..x.len())
        .map(|i| {
            let mut v = Vec::new();
            cl.for_each_neighbour(&x, i, |j, r, _| v.push((j, r)));
            v
        })
        .collect();
    cl.build_list(&x);
    assert_eq!(
        cl.list_is_compact(),
        compact,
        "small sets fit 16-bit offsets"
    );
    for (i, expect) in from_cells.iter().enumerate() {
        let mut found = Vec::new();
        cl.for_each_neighbour(&x, i, |j, r, r2| {
            assert!((r.norm2() - r2).abs() < 1e-15);
            found.push((j, r));
        });
        let key = |v: &mut Vec<(usize, D::V)>| v.sort_by_key(|p| p.0);
        let mut expect = expect.clone();
        key(&mut found);
        key(&mut expect);
        assert_eq!(found.len(), expect.len(), "particle {i}");
        for ((j, r), (k, s)) in found.iter().zip(&expect) {
            assert_eq!(j, k, "particle {i}");
            assert!((*r - *s).norm2() < 1e-24, "particle {i}, neighbour {j}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn verlet_list_equals_cells_2d(pts in points(300), px in any::<bool>(), py in any::<bool>(), compact in any::<bool>()) {
        check_list::<D2>(pts, [px, py, false], compact);
    }
    #[test]
    fn verlet_list_equals_cells_3d(pts in points(300), px in any::<bool>(), pz in any::<bool>(), compact in any::<bool>()) {
        check_list::<D3>(pts, [px, false, pz], compact);
    }
}

/// A set whose neighbour indices lie more than 32 767 apart falls back to
/// absolute indices by itself, and still finds every pair.
#[test]
fn far_indices_fall_back_to_the_wide_list() {
    // 40 000 particles on a line; particle 0 and the last are neighbours
    // across the periodic boundary.
    let n = 40_000;
    let dx = 1.0 / n as f64;
    let g = Grid::new(
        2,
        [0.0; 3],
        [1.0, 40.0 * dx, 0.0],
        [true, false, false],
        4.0 * dx,
    )
    .unwrap();
    let x: Vec<DVec2> = (0..n)
        .map(|k| DVec2::new((k as f64 + 0.5) * dx, 20.0 * dx))
        .collect();
    let mut cl = CellList::<D2>::new(g, 2.5 * dx, 1.5 * dx);
    cl.build(&x);
    cl.build_list(&x);
    assert!(!cl.list_is_compact());
    let mut found = Vec::new();
    cl.for_each_neighbour(&x, 0, |j, r, _| found.push((j, r.x)));
    found.sort_by_key(|p| p.0);
    let expect = [(1, -dx), (2, -2.0 * dx), (n - 2, 2.0 * dx), (n - 1, dx)];
    assert_eq!(found.len(), expect.len());
    for ((j, r), (k, s)) in found.iter().zip(expect) {
        assert_eq!(*j, k);
        assert!((r - s).abs() < 1e-12);
    }
}

/// The neighbours of every particle through the current list, sorted.
fn list_pairs<D: Dim>(cl: &CellList<D>, x: &[D::V]) -> Vec<Vec<(usize, D::V)>> {
    (0..x.len())
        .map(|i| {
            let mut v = Vec::new();
            cl.for_each_neighbour(x, i, |j, r, _| v.push((j, r)));
            v.sort_by_key(|p| p.0);
            v
        })
        .collect()
}

/// Rebuilds of the list in one sweep (into the layout of the build before) give
/// the pairs of the cells, and the list falls back to counting first when a
/// part outgrows its region, the entry kind changes or the particle count does.
fn check_rebuilds<D: Dim>(mut pts: Vec<[f64; 3]>, periodic: [bool; 3]) {
    let (radius, skin) = (0.05, 0.01);
    let g = Grid::new(D::N, [0.0; 3], [1.0, 0.8, 0.6], periodic, radius + skin).unwrap();
    let mut cl = CellList::<D>::new(g, radius, skin);
    let compare = |cl: &mut CellList<D>, pts: &[[f64; 3]], sweeps: u32, what: &str| {
        let x: Vec<D::V> = pts.iter().map(|p| D::from_slice(p)).collect();
        cl.build(&x);
        let from_cells = list_pairs(cl, &x);
        cl.build_list(&x);
        assert_eq!(cl.list_build_sweeps(), sweeps, "{what}");
        let from_list = list_pairs(cl, &x);
        for (i, (a, b)) in from_list.iter().zip(&from_cells).enumerate() {
            assert_eq!(a.len(), b.len(), "{what}: particle {i}");
            for ((j, r), (k, s)) in a.iter().zip(b) {
                assert_eq!(j, k, "{what}: particle {i}");
                assert!((*r - *s).norm2() < 1e-24, "{what}: particle {i}, {j}");
            }
        }
    };
    compare(&mut cl, &pts, 2, "first build");
    // Small motions: the counts stay within the regions' headroom.
    for (k, p) in pts.iter_mut().enumerate() {
        p[0] = (p[0] + 1e-4 * ((k % 7) as f64 - 3.0)).clamp(0.0, 0.999);
    }
    compare(&mut cl, &pts, 1, "small motion");
    compare(&mut cl, &pts, 1, "same positions");
    // Every particle into the left half: the counts double.
    for p in pts.iter_mut() {
        p[0] *= 0.5;
    }
    compare(&mut cl, &pts, 2, "compressed");
    compare(&mut cl, &pts, 1, "compressed again");
    cl.set_compact_list(false);
    // Compact to wide entries: the single sweep writes the wide kind at once.
    compare(&mut cl, &pts, 1, "wide entries");
    compare(&mut cl, &pts, 1, "wide entries again");
    assert!(!cl.list_is_compact());
    // Wide to compact: the sweep wrote wide entries, so the fill is redone.
    cl.set_compact_list(true);
    compare(&mut cl, &pts, 2, "compact entries");
    assert!(cl.list_is_compact());
    pts.truncate(pts.len() - 10);
    compare(&mut cl, &pts, 2, "fewer particles");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]
    #[test]
    fn one_sweep_rebuilds_equal_cells_2d(pts in points_in(3000..5000), px in any::<bool>(), py in any::<bool>()) {
        check_rebuilds::<D2>(pts, [px, py, false]);
    }
    #[test]
    fn one_sweep_rebuilds_equal_cells_3d(pts in points_in(3000..5000), pz in any::<bool>()) {
        check_rebuilds::<D3>(pts, [false, false, pz]);
    }
}

/// A half list stores, for each swept particle, only the pairs it keeps (and
/// every neighbour of the others): its length is the brute-force count within
/// support plus skin, filtered so; and every particle still gets all its
/// neighbours, the swept ones through the cells.
fn check_half_list<D: Dim>(pts: Vec<[f64; 3]>, periodic: [bool; 3], swept: Vec<bool>) {
    let (radius, skin) = (0.13, 0.03);
    let g = Grid::new(D::N, [0.0; 3], [1.0, 0.8, 0.6], periodic, radius + skin).unwrap();
    let x0: Vec<D::V> = pts.iter().map(|p| D::from_slice(p)).collect();
    let mut cl = CellList::<D>::new(g.clone(), radius, skin);
    cl.build(&x0);
    // The list refers to the cell order: permute as a solver does.
    let order = cl.order().to_vec();
    let x: Vec<D::V> = order.iter().map(|&o| x0[o as usize]).collect();
    let sw: Vec<bool> = order
        .iter()
        .map(|&o| swept[o as usize % swept.len()])
        .collect();
    cl.reordered(&x);
    let keep = |i: usize, j: usize| j > i || !sw[j];
    cl.build_half_list(&x, |i| sw[i], keep);
    assert!(cl.is_half());
    let expect: usize = (0..x.len())
        .map(|i| {
            brute::<D>(&x, &g, radius + skin, i)
                .iter()
                .filter(|(j, _)| !sw[i] || keep(i, *j))
                .count()
        })
        .sum();
    assert_eq!(cl.list_len(), expect, "entries of the half list");
    for i in 0..x.len() {
        assert_eq!(cl.partial(i), sw[i], "particle {i}");
        assert_eq!(cl.list_any(i, |_| true).is_none(), sw[i], "particle {i}");
        let mut found = Vec::new();
        cl.for_each_neighbour(&x, i, |j, _, _| found.push(j));
        found.sort();
        let all: Vec<usize> = brute::<D>(&x, &g, radius, i)
            .into_iter()
            .map(|(j, _)| j)
            .collect();
        assert_eq!(found, all, "particle {i}");
    }
    // A full list again holds every pair.
    cl.build_list_swept(&x, |i| sw[i]);
    assert!(!cl.is_half() && (0..x.len()).all(|i| !cl.partial(i)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn half_list_keeps_the_visited_pairs_2d(
        pts in points(300),
        px in any::<bool>(),
        swept in prop::collection::vec(any::<bool>(), 1..8),
    ) {
        check_half_list::<D2>(pts, [px, false, false], swept);
    }
    #[test]
    fn half_list_keeps_the_visited_pairs_3d(
        pts in points(300),
        pz in any::<bool>(),
        swept in prop::collection::vec(any::<bool>(), 1..8),
    ) {
        check_half_list::<D3>(pts, [false, false, pz], swept);
    }
}

proptest! {
    /// Particles moving at constant velocities: every check decides as
    /// `needs_rebuild`, and the look-ahead turns on at the check just before the
    /// one that finds the list expired (the largest displacement grows by the
    /// same amount between checks), never earlier than two checks before. A step
    /// moves a particle by at most 0.0042, under half the 0.01 the list allows.
    #[test]
    fn the_look_ahead_announces_the_check_before_the_list_expires(
        speeds in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 20..60),
        dt in 1e-4f64..3e-3,
    ) {
        let (radius, skin) = (0.1, 0.02);
        let g = Grid::new(2, [0.0; 3], [1.0, 1.0, 0.0], [false; 3], radius + skin).unwrap();
        let mut cl = CellList::<D2>::new(g, radius, skin);
        let n = speeds.len();
        let x0: Vec<DVec2> = (0..n).map(|k| DVec2::new(0.2 + 0.6 * k as f64 / n as f64, 0.5)).collect();
        let u: Vec<DVec2> = speeds.iter().map(|&(a, b)| DVec2::new(a, b)).collect();
        cl.build(&x0);
        let mut ahead_at = None;
        for step in 1..10_000usize {
            let x: Vec<DVec2> = x0.iter().zip(&u).map(|(a, v)| *a + *v * (dt * step as f64)).collect();
            let expected = cl.needs_rebuild(&x);
            prop_assert_eq!(cl.check_rebuild(&x), expected, "step {}", step);
            if expected {
                let a = ahead_at.expect("announced before the list expired");
                prop_assert!(step - a <= 2, "announced at {}, expired at {}", a, step);
                break;
            }
            if cl.rebuild_ahead() && ahead_at.is_none() {
                ahead_at = Some(step);
            }
        }
    }
}
