#!/usr/bin/env bash
# The emulated-microcontroller benchmark of microshade.
#
#   run.sh            build the firmware for the three targets and the host renderer, run every
#                     scene and configuration variant under QEMU (-icount shift=6), print the
#                     tables
#   run.sh --check    the same, and exit non-zero if any target's pixel count or checksum
#                     differs from the host's, a counter does not calibrate, a run fails, or S1
#                     falls below its agreement with Mesa's image (report.py; its self-test
#                     runs first)
#   run.sh --profile [S1|S2|S3|S1-bands|S1-band8|S1-band8-nodepth]
#                     instruction profile of one scene per target from a QEMU execution trace
#                     (firmware built with --features profile; see profile.py; a banded
#                     scene's clear and raster summed over its bands)
#
# Every run also writes the results as tab-separated values (one line per scene and target,
# host included) to target/results.tsv, or to BENCH_RESULTS, everything the tables show as JSON
# to target/results.json (BENCH_JSON; .ci/readme-figures reads it), and the raw outputs of the
# host and the firmware to target/raw/ (BENCH_RAW).
#
# With thumbv6m among the targets, the 16 KiB firmware (bench-fw-microbit, --features microbit)
# also runs on QEMU's microbit machine, as the target "microbit".
#
# Environment: BENCH_TIMEOUT (seconds per QEMU run, default 120), PROFILE_TOP (rows per profile
# table, default 10), BENCH_TARGETS (a subset of
# the targets, space-separated), BENCH_VARIANTS=0 (skip the configuration variants: only the
# normative scenes S1-S3 and S1-bands), BENCH_MICROBIT=0 (skip the microbit run),
# BENCH_RESULTS (where to write the results).
set -euo pipefail
# Built from one fixed path whatever the checkout's (see .ci/stable-path for why).
if [ "${MICROSHADE_STABLE:-}" != 1 ]; then
  exec bash "$(dirname "$0")/../.ci/stable-path" bench-fw/run.sh "$@"
fi
cd "$(dirname "$0")"
here=$(pwd)

# RUSTFLAGS in the environment would replace every configured flag (and cross builds do not
# want the host's). The link arguments come from build.rs, which RUSTFLAGS cannot drop.
unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS CARGO_BUILD_RUSTFLAGS CARGO_BUILD_TARGET CARGO_TARGET_DIR

mode=run
scene=S1
case "${1:-}" in
  "") ;;
  --check) mode=check ;;
  --profile) mode=profile; scene=${2:-S1} ;;
  -h|--help) sed -n '2,29p' "$0"; exit 0 ;;
  *) echo "usage: $0 [--check | --profile [S1|S2|S3|S1-bands|S1-band8|S1-band8-nodepth]]" >&2; exit 2 ;;
esac
# Bands of a prepared-frame scene (bench-fw/src/lib.rs: 240 rows in 60 or 8), for profile.py.
case "$scene" in
  S1|S2|S3) bands=0 ;;
  S1-bands) bands=4 ;;
  S1-band8|S1-band8-nodepth) bands=30 ;;
  *) echo "profile: S1, S2, S3, S1-bands, S1-band8 or S1-band8-nodepth" >&2; exit 2 ;;
esac

timeout_s=${BENCH_TIMEOUT:-120}
variants=${BENCH_VARIANTS:-1}
microbit=${BENCH_MICROBIT:-1}
results=${BENCH_RESULTS:-$here/target/results.tsv}
json=${BENCH_JSON:-$here/target/results.json}
read -r -a targets <<< "${BENCH_TARGETS:-thumbv6m-none-eabi thumbv7em-none-eabihf riscv32imc-unknown-none-elf}"

apt_install() {
  # $@: Debian packages. Debian 12 images may carry qemu-utils from bookworm-backports, which
  # Breaks bookworm's own qemu-system-common: then QEMU comes from backports too.
  apt-get update -q
  if DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$@"; then
    return
  fi
  # shellcheck disable=SC1091
  . /etc/os-release
  local list=/etc/apt/sources.list.d/bench-fw-backports.list
  local uri
  uri=$(awk '/^URIs:/ { print $2; exit }' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  if [ -z "$uri" ] || [ -z "${VERSION_CODENAME:-}" ]; then
    echo "cannot install $*: no Debian mirror or release name found" >&2
    exit 1
  fi
  echo "deb $uri ${VERSION_CODENAME}-backports main" > "$list"
  apt-get update -q
  local rc=0
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    -t "${VERSION_CODENAME}-backports" "$@" || rc=$?
  rm -f "$list"
  apt-get update -q >/dev/null || true
  return "$rc"
}

setup() {
  local need=()
  command -v qemu-system-arm >/dev/null 2>&1 || need+=(qemu-system-arm)
  command -v qemu-system-riscv32 >/dev/null 2>&1 || need+=(qemu-system-misc)
  command -v llvm-nm >/dev/null 2>&1 || need+=(llvm)
  if [ "$mode" = profile ] && ! command -v llvm-symbolizer >/dev/null 2>&1; then need+=(llvm); fi
  if [ ${#need[@]} -gt 0 ]; then
    echo "== installing ${need[*]}"
    apt_install "${need[@]}"
  fi
  # Newer QEMU packages split the RISC-V emulators out of qemu-system-misc.
  if ! command -v qemu-system-riscv32 >/dev/null 2>&1; then
    echo "== installing qemu-system-riscv"
    apt_install qemu-system-riscv
  fi
  local installed
  installed=$(rustup target list --installed 2>/dev/null || true)
  for t in "${targets[@]}"; do
    grep -qx "$t" <<< "$installed" || rustup target add "$t"
  done
}

machine_args() {
  case "$1" in
    thumbv6m-none-eabi) echo "qemu-system-arm -M mps2-an385" ;;      # Cortex-M3 runs v6-M code
    thumbv7em-none-eabihf) echo "qemu-system-arm -M mps2-an386" ;;   # Cortex-M4F
    riscv32imc-unknown-none-elf) echo "qemu-system-riscv32 -M virt -bios none" ;;
    microbit) echo "qemu-system-arm -M microbit" ;;                   # nRF51: M0, 16 KiB RAM
    *) echo "unknown target $1" >&2; exit 2 ;;
  esac
}

# run_qemu TARGET ELF EXTRA_ARGS... : semihosting output on stdout.
run_qemu() {
  local t=$1 elf=$2
  shift 2
  local m
  read -r -a m <<< "$(machine_args "$t")"
  timeout "$timeout_s" "${m[@]}" -nographic -monitor none -serial none \
    -semihosting-config "enable=on,target=native,arg=bench-fw${sel:+,arg=$sel}" \
    -kernel "$elf" "$@"
}

# The ELF must hold real code: a link that silently lost its linker script is nearly empty.
check_elf() {
  local text
  text=$(llvm-size -A "$1" | awk '$1 == ".text" { print $2 }')
  if [ -z "$text" ] || [ "$text" -lt 4096 ]; then
    echo "$1: .text is ${text:-missing}: the firmware did not link properly" >&2
    exit 1
  fi
}

setup
start=$(date +%s)
target_flags=()
for t in "${targets[@]}"; do target_flags+=(--target "$t"); done

if [ "$mode" = profile ]; then
  echo "== build (profile feature)"
  cargo build --manifest-path "$here/Cargo.toml" --release -p microshade-bench-fw --bin bench-fw --features profile \
    --target-dir "$here/target/profile" "${target_flags[@]}"
  sel=$scene
  for t in "${targets[@]}"; do
    elf=target/profile/$t/release/bench-fw
    check_elf "$elf"
    trace=$(mktemp /tmp/bench-fw-trace.XXXXXX)
    echo
    echo "=== $scene on $t"
    run_qemu "$t" "$elf" -icount shift=6 -d in_asm,exec,nochain -D "$trace" | grep -v '^#' || true
    # By the fixed path (`$here`, not resolved): profile.py finds the library's sources by its
    # own location, and the line tables name them by that path.
    python3 "$here/profile.py" "$elf" "$trace" "${PROFILE_TOP:-10}" --bands "$bands"
    rm -f "$trace"
  done
  exit 0
fi

echo "== build"
# Both binaries: bench-fw (the normative scenes) and bench-fw-variants (lib.rs VARIANTS).
bins=(--bin bench-fw)
host_args=(--no-variants)
if [ "$variants" != 0 ]; then
  bins+=(--bin bench-fw-variants)
  host_args=()
fi
cargo build --manifest-path "$here/Cargo.toml" --release -p microshade-bench-fw "${bins[@]}" "${target_flags[@]}"
if [ "$microbit" != 0 ] && [[ " ${targets[*]} " == *" thumbv6m-none-eabi "* ]]; then
  # Its own target folder: the feature changes the memory map of every binary it links.
  cargo build --manifest-path "$here/Cargo.toml" --release -p microshade-bench-fw --bin bench-fw-microbit --features microbit \
    --target thumbv6m-none-eabi --target-dir "$here/target/microbit"
else
  microbit=0
fi
cargo build --manifest-path "$here/Cargo.toml" --release -p microshade-bench-host
built=$(date +%s)

out=$(mktemp -d /tmp/bench-fw.XXXXXX)
trap 'rm -rf "$out"' EXIT
sel=
echo "== run"
./target/release/microshade-bench-host "${host_args[@]}" > "$out/host.out" ||
  echo "host error=host renderer exit status $?" >> "$out/host.out"
outs=()
for t in "${targets[@]}"; do
  elf=target/$t/release/bench-fw
  check_elf "$elf"
  velf=target/$t/release/bench-fw-variants
  if [ "$variants" != 0 ]; then check_elf "$velf"; fi
  short=${t%%-*}
  {
    echo "elf $short $here/$elf"
    run_qemu "$t" "$elf" -icount shift=6 || echo "$short error=qemu exit status $?"
    if [ "$variants" != 0 ]; then
      echo "variants-elf $short $here/$velf"
      run_qemu "$t" "$velf" -icount shift=6 || echo "$short error=qemu exit status $? (variants)"
    fi
  } > "$out/$short.out" &
  outs+=("$out/$short.out")
done
if [ "$microbit" != 0 ]; then
  elf=target/microbit/thumbv6m-none-eabi/release/bench-fw-microbit
  check_elf "$elf"
  {
    echo "elf microbit $here/$elf"
    run_qemu microbit "$elf" -icount shift=6 || echo "microbit error=qemu exit status $?"
  } > "$out/microbit.out" &
  outs+=("$out/microbit.out")
fi
wait
done_at=$(date +%s)
# The raw outputs too, for tools that read more than the TSV (report.py --json can re-read them).
raw=${BENCH_RAW:-$here/target/raw}
rm -rf "$raw"
mkdir -p "$raw"
cp "$out"/*.out "$raw"/

commit=$(git -C .. rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$( (git -C .. status --porcelain -- src 2>/dev/null || true) | sed -n 1p)
echo "library: microshade ${commit}${dirty:+ (src/ modified)}; $(qemu-system-arm --version | head -1)"
echo
rc=0
if [ "$mode" = check ]; then
  python3 report.py --self-test >/dev/null || { python3 report.py --self-test; exit 1; }
  python3 report.py --check --results "$results" --json "$json" "$out/host.out" "${outs[@]}" || rc=$?
else
  python3 report.py --results "$results" --json "$json" "$out/host.out" "${outs[@]}" || rc=$?
fi
echo
echo "time: build $((built - start)) s, runs $((done_at - built)) s"
exit "$rc"
