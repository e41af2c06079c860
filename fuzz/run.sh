#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 30), seeding the corpora from the real
# photometric files in ../shared/photometry and the test fixtures.
#   fuzz/run.sh [SECONDS]
# Needs the nightly toolchain and cargo-fuzz (installed if missing).
set -euo pipefail
cd "$(dirname "$0")"
secs="${1:-30}"
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
shared="../../shared/photometry"
seed() {
  local t="$1"; shift
  mkdir -p "corpus/$t"
  for f in "$@"; do [ -f "$f" ] && cp -n "$f" "corpus/$t/" 2>/dev/null || true; done
}
seed ies "$shared"/*.ies "$shared"/*.IES "$shared"/malformed/* ../crates/illum/tests/fixtures/*.ies
seed ldt "$shared"/*.ldt ../crates/illum/tests/fixtures/*.ldt
mkdir -p corpus/unit_expr corpus/spectrum_file corpus/scene corpus/obj
seed obj ../examples/*.obj
seed scene ../examples/*.toml ../bench/scenes/*.toml
# Every example of docs/scene.md as a seed of its own.
awk '/^```toml$/{n++; f=sprintf("corpus/scene/doc%02d.toml", n); next} /^```$/{f=""} f{print > f}' ../docs/scene.md
printf 'lm/(m^2*sr)' > corpus/unit_expr/a; printf 'W m⁻² sr⁻¹' > corpus/unit_expr/b; printf '1.5 klx' > corpus/unit_expr/c
printf '400,1\n500,2\n600,1\n' > corpus/spectrum_file/a
printf '{"wavelengths_nm": [400, 500], "values": [1, 2]}' > corpus/spectrum_file/b
status=0
for t in ies ldt unit_expr spectrum_file scene obj; do
  echo "== fuzz $t for ${secs}s"
  if ! cargo +nightly fuzz run "$t" "corpus/$t" -- -max_total_time="$secs" -rss_limit_mb=2048 -max_len=1048576 2>&1 | tail -n 3; then
    status=1
  fi
done
exit $status
