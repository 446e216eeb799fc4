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
    cargo test --workspace --release

# Formatting and lints, as CI checks them
lint:
    cargo fmt --all --check
    cargo clippy --workspace --all-targets --release -- -D warnings

# Particle-steps per second on the dam break (dx = 0.01), 1 and 2 threads
bench *ARGS:
    cargo run --release -p sph-cli -- bench {{ARGS}}

# List the scheme presets
schemes:
    cargo run --release -p sph-cli -- schemes

# Every preset on a validation case (hydrostatic | dambreak), table written to validation/CASE/results.md
study CASE:
    cargo run --release -p sph-solver --example diffusion_study -- {{CASE}} --write
