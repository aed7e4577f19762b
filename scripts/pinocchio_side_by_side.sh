#!/usr/bin/env bash
# Times the generated dynamics (criterion, tests/benches/dynamics.rs) and Pinocchio's C++
# algorithms (scripts/pinocchio_bench.cpp) on the same arms and the same 64 states, interleaved
# per arm (Pinocchio, then ours and the numeric baseline, then Pinocchio again), and prints the
# tables of docs/performance.md with the ratios measured in this run.
#
#   scripts/pinocchio_side_by_side.sh [ARM...]      (default: two_link puma560 panda)
#
# Needs g++ and PyPI (for `pin`, which ships Pinocchio's C++ library and headers, and
# `cmeel-eigen`). Everything goes under target/pinocchio/; about 12 min on a loaded 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
arms=("$@")
[ ${#arms[@]} -gt 0 ] || arms=(two_link puma560 panda)
target=${CARGO_TARGET_DIR:-target}
out="$target/pinocchio"
mkdir -p "$out"

venv="$out/venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q "pin==4.1.0" cmeel-eigen
fi
prefix=$(echo "$venv"/lib/python3*/site-packages/cmeel.prefix)
if [ ! -x "$out/bench" ] || [ scripts/pinocchio_bench.cpp -nt "$out/bench" ]; then
    echo "compiling scripts/pinocchio_bench.cpp (g++ -O3, about 2 min)" >&2
    # The BOOST_* definitions are the ones Pinocchio's CMake package exports to its users.
    g++ -std=c++17 -O3 -DNDEBUG \
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
        -I"$prefix/include" -I"$prefix/include/eigen3" scripts/pinocchio_bench.cpp \
        -L"$prefix/lib" -lpinocchio_default -Wl,-rpath,"$prefix/lib" -o "$out/bench"
fi
cargo build --release -p armgen-tests --example pinocchio_export --bench dynamics

{ uptime; nproc; } > "$out/machine.txt"
for arm in "${arms[@]}"; do
    "$target/release/examples/pinocchio_export" "$arm" "$out/$arm.model"
    "$out/bench" "$out/$arm.model" > "$out/$arm.1.jsonl"
    cargo bench -p armgen-tests --bench dynamics -- --warm-up-time 1 --measurement-time 3 "^$arm/" \
        > "$out/$arm.criterion.log"
    "$out/bench" "$out/$arm.model" > "$out/$arm.2.jsonl"
done
uptime >> "$out/machine.txt"
python3 scripts/bench_table.py "$target/criterion" "$out"
