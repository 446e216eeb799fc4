# Tasks of the SPH workspace. Install just with `cargo install just` (or `pip install rust-just`).

# Run a validation case with a scheme preset: `just run dambreak delta-sph`
run CASE SCHEME="plain-wcsph" *ARGS:
    cargo run --release -p sph-cli -- run validation/{{CASE}}/scene.ron --scheme {{SCHEME}} {{ARGS}}

# Every preset side by side on a validation case: `just compare dambreak [--quick]`;
# writes out/compare/CASE/{report.md, metrics.json, *.png}
compare CASE *ARGS:
    cargo run --release -p sph-cli -- compare {{CASE}} {{ARGS}}

# The test suite (what CI runs)
test:
    cargo test --workspace --profile ci

# Formatting and lints, as CI checks them
lint:
    cargo fmt --all --check
    cargo clippy --workspace --all-targets --profile ci -- -D warnings

# Particle-steps per second on the dam break (dx = 0.01), 1 and 2 threads
bench *ARGS:
    cargo run --release -p sph-cli -- bench {{ARGS}}

# List the scheme presets
schemes:
    cargo run --release -p sph-cli -- schemes

# Every preset on a validation case (hydrostatic | dambreak), table written to validation/CASE/results.md
study CASE:
    cargo run --release -p sph-compare --example diffusion_study -- {{CASE}} --write

# Cost per particle-step from 10⁴ to 10⁶ particles (2D dam break) and 10⁵ in 3D,
# 1 and 2 threads, timed from rest, the host's reference loop beside each round
# (JSON lines in out/bench/scaling.jsonl)
bench-scaling:
    cargo build --release -p sph-cli
    mkdir -p out/bench
    rm -f out/bench/scaling.jsonl
    ./target/release/sph bench --set dx=0.0155 --warmup 0 --steps 400 --rounds 4 --reference --json >> out/bench/scaling.jsonl
    ./target/release/sph bench --set dx=0.0047 --warmup 0 --steps 60 --rounds 4 --reference --json >> out/bench/scaling.jsonl
    ./target/release/sph bench --set dx=0.00143 --warmup 0 --steps 8 --rounds 4 --reference --json >> out/bench/scaling.jsonl
    ./target/release/sph bench validation/dambreak-3d/scene.ron --set dx=0.013 --warmup 0 --steps 30 --rounds 4 --reference --json >> out/bench/scaling.jsonl

# criterion micro-benchmarks: kernel, neighbour search, fused pair pass
micro-bench:
    cargo bench -p sph-benches --bench kernel
    cargo bench -p sph-benches --bench neighbour_search
    cargo bench -p sph-benches --bench pair_pass

# PySPH's dam_break_2d and ours side by side, 1 thread (installs PySPH in out/peers/venv)
peers *ARGS:
    python3 validation/peers/pysph_dambreak.py {{ARGS}}

# PySPH's taylor_green at nx = 50 on its lattice and on the lattice moved by Δx/4
# (installs PySPH in out/peers/venv; figures as validation/taylor-green computes them)
peers-taylor-green *ARGS:
    python3 validation/peers/pysph_taylor_green.py {{ARGS}}
