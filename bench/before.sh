#!/usr/bin/env bash
# The linear Maxwell rod's cost per cell update now and before the materials change (issue 12,
# commit b163696, or $BEFORE): the same probe (bench/probe_maxwell.rs) built from both trees and
# run in alternation, ROUNDS (default 8) times each, because the speed of a shared machine drifts
# between processes more than the difference measured. Prints each round and the medians.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
before=${BEFORE:-b163696}
rounds=${ROUNDS:-8}
old=$root/target/before/$before
if [ ! -d "$old/src" ]; then
    mkdir -p "$old"
    git -C "$root" archive "$before" | tar -x -C "$old"
fi
mkdir -p "$old/examples"
cp "$root/bench/probe_maxwell.rs" "$old/examples/probe_maxwell.rs"
(cd "$old" && CARGO_TARGET_DIR="$root/target/before/build" cargo build -q --release --example probe_maxwell)
(cd "$root" && cargo build -q --release --example probe_maxwell)
old_bin=$root/target/before/build/release/examples/probe_maxwell
new_bin=$root/target/release/examples/probe_maxwell
rows=""
for _ in $(seq "$rounds"); do
    row="$("$old_bin") $("$new_bin")"
    echo "before (N = 100, 1000): ${row% * *}   now: ${row#* * }"
    rows+="$row"$'\n'
done
printf '%s' "$rows" | python3 -c '
import sys, statistics as st
cols = list(zip(*(map(float, l.split()) for l in sys.stdin if l.strip())))
b100, b1000, n100, n1000 = (st.median(c) for c in cols)
print(f"medians, ns per cell update: before {b100:.3f} / {b1000:.3f}, now {n100:.3f} / {n1000:.3f}; "
      f"now / before: {n100 / b100:.2f} (N = 100), {n1000 / b1000:.2f} (N = 1000)")
'
