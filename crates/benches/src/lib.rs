//! The workspace's criterion micro-benchmarks live in `benches/` of this
//! package (`cargo bench -p sph-benches`, or `just micro-bench`); the library
//! itself is empty.
