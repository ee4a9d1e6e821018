# turret-repro recipes; each mirrors a `turret` subcommand (see README.md).

# Run every stage (full profile by default): `just reproduce quick` for the quick one.
reproduce profile="full":
    cargo run --locked -p turret-cli --bin turret -- reproduce --profile {{profile}}

# The whole test suite, as CI runs it.
test:
    cargo test --workspace --locked

# Rerun one stage: `just stage one-drone` (add `quick` for the quick profile).
stage name profile="full":
    cargo run --locked -p turret-cli --bin turret -- stage {{name}} --profile {{profile}}

# Open a stage's recording in the rerun viewer (pip install rerun-sdk==0.36.3).
view name:
    cargo run --locked -p turret-cli --bin turret -- view {{name}}

# Print the claim ledger by kind and class; fails on a deviation without a
# class or a cause the run cannot fill (`just check --require-all` also on a
# row that was not run, as CI does; `--wide` prints every column).
check *args:
    cargo run --locked -p turret-cli --bin turret -- check {{args}}

# Re-render results/REPORT.md and the site results/site/ from paper/*.md and the existing results.
report:
    cargo run --locked -p turret-cli --bin turret -- report

# Serve the site and the rerun web viewer on localhost; prints the URL, Ctrl-C stops.
serve:
    cargo run --locked -p turret-cli --bin turret -- serve

# The site in headless Chromium, as files and served (setup: tools/screenshot-setup.sh).
site-test:
    tools/site-test.sh results

# Criterion benchmarks of the math crates.
bench:
    cargo bench --locked -p turret-theory -p turret-shp -p turret-sim
