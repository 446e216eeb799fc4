//! The scene and scheme readers on damaged input: random mutations of every file
//! of `validation/` and `schemes/` — characters deleted, slices swapped,
//! characters inserted, numbers replaced by NaN, ±inf, negatives, zero, huge and
//! tiny values — never panic, and either read and validate or give errors that
//! each carry a position (line ≥ 1) and a field.

use proptest::prelude::*;
use sph_scene::{parse_scene, parse_scheme, validate, ConfigError, Scene, SchemeSpec, Source};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// (file name, text) pairs.
type Files = Vec<(String, String)>;

/// Every scene and every scheme preset.
fn files() -> (Files, Files) {
    let read = |dir: PathBuf, want: &dyn Fn(&Path) -> Option<PathBuf>| {
        let mut v: Files = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter_map(|e| want(&e.path()))
            .map(|p| {
                (
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let scenes = read(root().join("validation"), &|p| {
        Some(p.join("scene.ron")).filter(|s| s.is_file())
    });
    let schemes = read(root().join("schemes"), &|p| {
        Some(p.to_path_buf()).filter(|s| s.extension().is_some_and(|e| e == "ron"))
    });
    (scenes, schemes)
}

/// Byte spans of the numeric literals of a text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let s = i;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// A mutation: what it does and where (fractions of the text, so that one
/// strategy serves every file).
#[derive(Clone, Debug)]
enum Mutation {
    Delete(f64, usize),
    Swap(f64, f64, usize),
    Insert(f64, char),
    Number(f64, &'static str),
}

const VALUES: [&str; 12] = [
    "NaN",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "1e9",
    "99999999999999999999",
    "0.5",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0.0..1.0, 1usize..6).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (0.0..1.0, 0.0..1.0, 1usize..9).prop_map(|(a, b, n)| Mutation::Swap(a, b, n)),
        (
            0.0..1.0,
            prop::sample::select(vec![
                '(', ')', '[', ']', ',', ':', '"', '-', '.', 'x', '0', ' '
            ])
        )
            .prop_map(|(a, c)| Mutation::Insert(a, c)),
        (0.0..1.0, prop::sample::select(VALUES.to_vec())).prop_map(|(a, v)| Mutation::Number(a, v)),
    ]
}

/// The byte offset at fraction `a` of `t`, moved back to a character boundary.
fn at(t: &str, a: f64) -> usize {
    let mut k = ((t.len() as f64) * a) as usize;
    k = k.min(t.len());
    while !t.is_char_boundary(k) {
        k -= 1;
    }
    k
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut t = text.to_string();
    match *m {
        Mutation::Delete(a, n) => {
            let s = at(&t, a);
            let e = at(&t, ((s + n) as f64 / t.len() as f64).min(1.0)).max(s);
            t.replace_range(s..e, "");
        }
        Mutation::Swap(a, b, n) => {
            let (x, y) = (at(&t, a.min(b)), at(&t, a.max(b)));
            let xe = at(&t, ((x + n) as f64 / t.len() as f64).min(1.0)).min(y);
            let ye = at(&t, ((y + n) as f64 / t.len() as f64).min(1.0));
            if x < xe && y < ye {
                let (first, second) = (t[x..xe].to_string(), t[y..ye].to_string());
                t = format!("{}{second}{}{first}{}", &t[..x], &t[xe..y], &t[ye..]);
            }
        }
        Mutation::Insert(a, c) => {
            let s = at(&t, a);
            t.insert(s, c);
        }
        Mutation::Number(a, v) => {
            let spans = numbers(&t);
            if !spans.is_empty() {
                let (s, e) = spans[((spans.len() as f64 * a) as usize).min(spans.len() - 1)];
                t.replace_range(s..e, v);
            }
        }
    }
    t
}

fn positioned(errs: &[ConfigError], text: &str) -> Result<(), TestCaseError> {
    prop_assert!(!errs.is_empty());
    for e in errs {
        prop_assert!(
            e.line >= 1 && !e.field.is_empty() && !e.message.is_empty(),
            "an error without its position: {e}\n--- input ---\n{text}"
        );
    }
    Ok(())
}

fn scheme0() -> (SchemeSpec, Source) {
    let text = std::fs::read_to_string(root().join("schemes/molteni.ron")).unwrap();
    parse_scheme("molteni.ron", &text, &[]).unwrap()
}

fn scene0() -> (Scene, Source) {
    let text = std::fs::read_to_string(root().join("validation/dambreak/scene.ron")).unwrap();
    parse_scene("scene.ron", &text, &[]).unwrap()
}

/// Damages a scene file (`scene`) or a scheme file, picked by `k`, with `ms`, and
/// requires that it reads and validates (beside the dam break or `molteni`) or
/// gives errors with positions.
fn damaged(scene: bool, k: prop::sample::Index, ms: &[Mutation]) -> Result<(), TestCaseError> {
    let (scenes, schemes) = files();
    let list = if scene { &scenes } else { &schemes };
    let (name, text) = &list[k.index(list.len())];
    let t = ms.iter().fold(text.clone(), |t, m| apply(&t, m));
    let parsed = if scene {
        parse_scene(name, &t, &[]).map(|(s, ss)| ((s, ss), scheme0()))
    } else {
        parse_scheme(name, &t, &[]).map(|k| (scene0(), k))
    };
    match parsed {
        Err(e) => positioned(&[e], &t),
        Ok(((s, ss), (k, ks))) => match validate(&s, &ss, &k, &ks) {
            Err(errs) => positioned(&errs, &t),
            Ok(()) => Ok(()),
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 768, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_damaged_scene_reads_or_gives_positioned_errors(
        k in any::<prop::sample::Index>(),
        ms in prop::collection::vec(mutation(), 1..4),
    ) {
        damaged(true, k, &ms)?;
    }

    #[test]
    fn a_damaged_scheme_reads_or_gives_positioned_errors(
        k in any::<prop::sample::Index>(),
        ms in prop::collection::vec(mutation(), 1..4),
    ) {
        damaged(false, k, &ms)?;
    }
}
