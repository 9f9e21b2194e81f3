#!/usr/bin/env bash
# Mutation testing of the modules where a wrong number would be silent, with cargo-mutants
# (`cargo install cargo-mutants`; tested with 27.1.0). Not run in CI: it rebuilds and retests
# the crate once per mutant, hours for the whole list on two cores.
#
#   tests/mutants.sh                 every module of the list below, in that order
#   tests/mutants.sh stats nipc      only the named modules
#   tests/mutants.sh --list          the modules, their files and test selections
#
# Each module is mutated in place (`--in-place`: the worktree's own target folder is reused,
# so a mutant costs an incremental rebuild of one crate, not a fresh build of the
# dependencies; cargo-mutants puts the source back after each mutant, and `git status` should
# be clean afterwards; in place there is one job, as `-j 1`), and tested by the fastest
# test selection that exercises it: the crate's unit tests plus the integration tests named
# in the table. The integration tests of each crate are one binary (`--test integration`,
# issue 25), which a cargo argument cannot narrow to some of its modules without also
# filtering the unit tests of `--lib`; the table's last column names the modules of it that
# exercise the file (what `--test <module>` ran before), and the whole binary runs (slower
# per mutant, the same mutants caught or more).
# The master tests need the fixtures packaged (`cargo xtask package
# --fixtures`). The build uses the dev profile at opt-level 1 without debug info, a
# compromise between the rebuild per mutant and the speed of the physics tests (chosen,
# not timed against the alternatives). Results go to
# target/mutants/<module>/mutants.out (caught.txt, missed.txt, timeout.txt, unviable.txt).
# docs/design.md section 9 records the scores and the triage of the missed mutants.
#
# Environment: NICE (default 19), MUTANTS_TIMEOUT (seconds per test run; default: chosen
# by cargo-mutants from the baseline run), MUTANTS_ARGS (extra cargo-mutants arguments), e.g.
#   MUTANTS_ARGS=--iterate tests/mutants.sh nipc        only the mutants not caught last time
#   MUTANTS_ARGS="-- -- --skip mutated_archives_never_panic_or_escape" tests/mutants.sh archive
#                                                       a first pass without the 2000-case
#                                                       fuzz loop (38 s a run); then --iterate
# The fmu-struct modal.rs and loadmap.rs are not in the list (rewritten at the time of
# writing); docs/design.md section 9.1 has the scores of the modules run so far.
set -euo pipefail
cd "$(dirname "$0")/.."

# module | file(s) (comma-separated globs) | package of the file | test package(s) | test targets
# | the integration-test modules that exercise it (documentation; `--list` shows them)
MODULES=(
    "stats|uq/src/stats.rs|gust-uq|gust-uq|--lib --test integration|analytic_references"
    "design|uq/src/design.rs|gust-uq|gust-uq|--lib --test integration|analytic_references"
    "nipc|uq/src/nipc.rs|gust-uq|gust-uq|--lib --test integration|analytic_references,sobol_indices"
    "kriging|uq/src/kriging.rs|gust-uq|gust-uq|--lib --test integration|analytic_references"
    "truth|uq/src/truth.rs|gust-uq|gust-uq|--lib --test integration|exceedance_copula"
    "sensitivity|uq/src/sensitivity.rs|gust-uq|gust-uq|--lib --test integration|sobol_indices"
    "exchange|master/src/cosim/exchange.rs|master|master|--lib --test integration|gauss_seidel,library,end_of_run,exchange_all_types,checkpoint_resume"
    "archive|master/src/archive.rs|master|master|--lib --test integration|fuzz_zip,bad_inputs,limits,archive_boundaries"
    "gust|fmu-aero/src/gust.rs|fmu-aero|fmu-aero|--lib --test integration|consistency,conventions"
    "loads|fmu-aero/src/loads.rs|fmu-aero|fmu-aero|--lib --test integration|consistency,steady_lift_slope,conventions"
    "influence|fmu-aero/src/influence.rs|fmu-aero|fmu-aero|--lib --test integration|consistency,steady_lift_slope"
    "wake|fmu-aero/src/wake.rs|fmu-aero|fmu-aero|--lib --test integration|consistency,steady_lift_slope"
    "assembly|fmu-struct/src/assembly.rs|fmu-struct|fmu-struct|--lib --test integration|benchmarks_patch,benchmarks_plates"
    "element|fmu-struct/src/element.rs|fmu-struct|fmu-struct|--lib --test integration|benchmarks_patch,benchmarks_plates"
    "newmark|struct-interface/src/newmark.rs|struct-interface|fmu-struct|--lib --test integration|benchmarks_newmark"
)

if [ "${1:-}" = "--list" ]; then
    printf '%s\n' "${MODULES[@]}" | column -t -s '|'
    exit 0
fi

export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-1}"
export CARGO_PROFILE_DEV_OPT_LEVEL=1
export CARGO_PROFILE_DEV_DEBUG=false
NICE="${NICE:-19}"

wanted=("$@")
for row in "${MODULES[@]}"; do
    IFS='|' read -r name files package test_packages targets _modules <<<"$row"
    if [ ${#wanted[@]} -gt 0 ] && [[ ! " ${wanted[*]} " =~ " ${name} " ]]; then
        continue
    fi
    mkdir -p "target/mutants/$name"
    args=(--in-place --package "$package" --output "target/mutants/$name")
    IFS=',' read -r -a globs <<<"$files"
    for g in "${globs[@]}"; do args+=(--file "$g"); done
    for p in $test_packages; do args+=(--test-package "$p"); done
    # The test targets go to every cargo invocation (-C), so the build compiles only them.
    for t in $targets; do args+=("--cargo-arg=$t"); done
    if [ -n "${MUTANTS_TIMEOUT:-}" ]; then args+=(--timeout "$MUTANTS_TIMEOUT"); fi
    # shellcheck disable=SC2086
    echo "== $name: cargo mutants ${args[*]} ${MUTANTS_ARGS:-}"
    # shellcheck disable=SC2086
    nice -n "$NICE" cargo mutants "${args[@]}" ${MUTANTS_ARGS:-} || true
done
