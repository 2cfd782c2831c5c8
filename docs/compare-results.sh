#!/usr/bin/env bash
# Compare the results of two chassis-sim binaries (a change that must not move any result, say):
# the result hash of every shipped scenario, the paper sweep's output folder and the paper
# comparison, each against the other binary's and the sweep's and report's against the committed
# ones in docs/. Exit 0 when everything agrees, 1 when anything differs.
#
#   cargo build --release --bin chassis-sim
#   docs/compare-results.sh /path/to/chassis-sim-before target/release/chassis-sim [OUT]
#
# OUT (default: a new temporary folder) receives both binaries' outputs. BEFORE_TREE (an
# environment variable; default this checkout) is the checkout the first binary runs in: its
# own revision's, where the input formats changed between the two (a new key in the chassis
# files, say, which the older binary refuses). It takes as long as a
# check of the library, a run of each scenario without expectations, the paper sweep (189 cases)
# and the paper report, twice: about a quarter of an hour on two busy cores.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 2 ]; then
  sed -n '2,14p' "$0"
  exit 2
fi
before=$(realpath "$1")
after=$(realpath "$2")
out=${3:-$(mktemp -d -t chassis-compare-XXXXXX)}
mkdir -p "$out"
out=$(realpath "$out")
here=$(pwd)
before_tree=$(realpath "${BEFORE_TREE:-$here}")
echo "outputs in $out"

# Each scenario's result hash, one `file hash` line each, sorted by file.
hashes() {
  local bin=$1 dir=$2
  # Exit 1 (an expectation failed) still leaves a complete check.json.
  "$bin" check scenarios --report "$dir/check" >"$dir/check.log" 2>&1 || [ $? -eq 1 ]
  python3 - "$dir/check/check.json" <<'EOF' >"$dir/hashes.txt"
import json, sys
report = json.load(open(sys.argv[1]))
for s in report["scenarios"]:
    print(s["file"], s["result_hash"])
for f in report["without_expectations"]:
    print(f, "RUN")
EOF
  # Scenarios without expectations are not run by the check: run each.
  while read -r file hash; do
    if [ "$hash" = RUN ]; then
      local run="$dir/runs/$(echo "$file" | tr '/.' '__')"
      # A run that cannot start (the FMU example before its FMU is built) is listed as such.
      if "$bin" run "$file" --out "$run" </dev/null >/dev/null 2>&1 || [ -f "$run/summary.json" ]; then
        python3 -c 'import json,sys; print(sys.argv[2], json.load(open(sys.argv[1]))["result_hash"])' \
          "$run/summary.json" "$file"
      else
        echo "$file not-run"
      fi
    else
      echo "$file $hash"
    fi
  done <"$dir/hashes.txt" | sort >"$dir/all_hashes.txt"
}

status=0
for side in before after; do
  bin=${!side}
  dir="$out/$side"
  mkdir -p "$dir"
  tree=$here
  [ "$side" = before ] && tree=$before_tree
  echo "== $side: $bin (in $tree)"
  (
    cd "$tree"
    hashes "$bin" "$dir"
    "$bin" sweep scenarios/sweeps/paper_speed_articulation.sweep.toml --out "$dir/sweep" -q \
      >"$dir/sweep.log" 2>&1
    "$bin" report paper --out "$dir/paper" >"$dir/report.log" 2>&1
  )
done

echo "== result hashes of $(wc -l <"$out/after/all_hashes.txt") scenarios"
if diff "$out/before/all_hashes.txt" "$out/after/all_hashes.txt"; then
  echo "all equal"
else
  status=1
fi

echo "== the paper sweep"
for f in results.csv summary.md sweep.json map.png; do
  if cmp -s "$out/before/sweep/$f" "$out/after/sweep/$f"; then
    echo "$f: equal between the binaries"
  else
    echo "$f: DIFFERS between the binaries"
    status=1
  fi
  if cmp -s "docs/sweep/paper/$f" "$out/after/sweep/$f"; then
    echo "$f: equal to docs/sweep/paper/$f"
  else
    echo "$f: DIFFERS from docs/sweep/paper/$f"
    status=1
  fi
done

echo "== the paper comparison"
for f in docs/paper/*; do
  name=$(basename "$f")
  if cmp -s "$out/before/paper/$name" "$out/after/paper/$name" && cmp -s "$f" "$out/after/paper/$name"; then
    echo "$name: equal (both binaries and docs/paper)"
  else
    echo "$name: DIFFERS"
    status=1
  fi
done
exit $status
