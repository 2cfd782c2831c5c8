#!/usr/bin/env bash
# The cold release build of `chassis-sim`, two commits side by side: each cloned fresh into a
# folder of its own and built with an empty target folder (the dependencies' sources already
# fetched: `cargo fetch` first), one after the other on an otherwise idle machine. Prints the wall
# time and the CPU time (user + system) of each build and their ratio, and keeps cargo's timing
# report of each (`cargo build --timings`: where the time went, crate by crate).
#
#   docs/build-times.sh BEFORE_REV AFTER_REV [OUT]
#
# OUT (default: a new temporary folder) receives the clones, their target folders, the logs and
# the timing reports. A commit whose default build needs libclang (the FMU loader's bindings,
# before it became the `fmu` feature) needs it installed: Debian's libclang1-14 and
# libclang-common-14-dev. Each build takes minutes to tens of minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 2 ]; then
  sed -n '2,13p' "$0"
  exit 2
fi
repo=$(pwd)
before=$(git rev-parse --verify "$1^{commit}")
after=$(git rev-parse --verify "$2^{commit}")
out=${3:-$(mktemp -d -t chassis-build-times-XXXXXX)}
mkdir -p "$out"
echo "outputs in $out"
cargo fetch --locked >/dev/null

# One cold build: prints "wall_s cpu_s" on its last line.
cold_build() {
  local name=$1 rev=$2 dir="$out/$1"
  rm -rf "$dir"
  git clone --quiet --no-hardlinks "$repo" "$dir/src"
  git -C "$dir/src" checkout --quiet "$rev"
  (
    cd "$dir/src"
    export CARGO_TARGET_DIR="$dir/target"
    /usr/bin/time -f '%e %U %S' -o "$dir/time.txt" \
      cargo build --release --locked --bin chassis-sim --timings >"$dir/build.log" 2>&1
  )
  cp "$dir/target/cargo-timings/cargo-timing.html" "$dir/cargo-timing.html"
  awk '{ printf "%.0f %.0f\n", $1, $2 + $3 }' "$dir/time.txt"
}

read -r before_wall before_cpu < <(cold_build before "$before" | tail -1)
read -r after_wall after_cpu < <(cold_build after "$after" | tail -1)

echo
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
printf '%-8s %-12s %10s %10s\n' build commit wall_s cpu_s
printf '%-8s %-12s %10s %10s\n' before "${before:0:12}" "$before_wall" "$before_cpu"
printf '%-8s %-12s %10s %10s\n' after "${after:0:12}" "$after_wall" "$after_cpu"
python3 -c "import sys; b, a = map(float, sys.argv[1:]); print(f'wall time ratio before/after: {b / a:.2f}')" \
  "$before_wall" "$after_wall"
echo "timing reports: $out/before/cargo-timing.html, $out/after/cargo-timing.html"
