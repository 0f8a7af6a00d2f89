#!/usr/bin/env bash
# The linear Maxwell rod's cost per cell update now and before the materials change (issue 12,
# commit b163696, or $BEFORE): the same probe (bench/probe_maxwell.rs) built from both trees and
# run in alternation, ROUNDS (default 8) rounds of one run of each (which one first alternates),
# because the speed of a shared machine drifts between processes more than the difference
# measured. Prints each round, the medians and the median of the rounds' ratios; exits non-zero
# when a probe fails. Builds of one tree at two commits can also differ by where the linker puts
# the hot loops (some 15 % seen here for one tree in two binaries): a caveat on any such ratio.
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
probe() {
    local out
    out=$("$1")
    if [[ ! "$out" =~ ^[0-9.]+\ [0-9.]+$ ]]; then
        echo "the probe $1 failed: '$out'" >&2
        exit 1
    fi
    echo "$out"
}
rows=""
for round in $(seq "$rounds"); do
    if (( round % 2 )); then
        b=$(probe "$old_bin"); n=$(probe "$new_bin")
    else
        n=$(probe "$new_bin"); b=$(probe "$old_bin")
    fi
    echo "before (N = 100, 1000): $b   now: $n"
    rows+="$b $n"$'\n'
done
printf '%s' "$rows" | python3 -c '
import sys, statistics as st
rows = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
b100, b1000, n100, n1000 = (st.median(c) for c in zip(*rows))
r100 = st.median(r[2] / r[0] for r in rows)
r1000 = st.median(r[3] / r[1] for r in rows)
print(f"medians, ns per cell update: before {b100:.3f} / {b1000:.3f}, now {n100:.3f} / {n1000:.3f}; "
      f"now / before, the median of the rounds: {r100:.2f} (N = 100), {r1000:.2f} (N = 1000)")
'
