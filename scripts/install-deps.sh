#!/usr/bin/env bash
# Idempotent dependency installer for Debian 12 (bookworm).
# Installs only the packages that are missing; safe to run again and again.
#   scripts/install-deps.sh            build + test + demo dependencies
#   scripts/install-deps.sh --demo     only what the demo needs (build, run, plots)
#   scripts/install-deps.sh --check    only report what is missing (exit 1 if anything is)
set -euo pipefail

DEMO=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # DDS
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # math, CLI, config, logging
  libeigen3-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # DDS-Security: the PKI (scripts/security-init.sh) and the start-up checks of the files
  openssl libssl-dev
  # plots of the demo
  python3 python3-matplotlib
)
PKGS=("${DEMO[@]}"
  # formatting check
  clang-format
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (scripts/fuzz.sh): clang, libFuzzer's runtime (only recommended by clang, so named),
  # llvm-symbolizer for the reports' stacks
  clang libclang-rt-14-dev llvm
  # reference tools used by tests
  python3-numpy python3-pywt
  # second DDS vendor for interop tests
  cyclonedds-dev cyclonedds-tools
  # process helpers used by tests; nftables: the faults of the namespace lab (scripts/lab.sh)
  procps iproute2 time nftables
)
if [[ "${1:-}" == "--demo" ]]; then
  PKGS=("${DEMO[@]}")
  shift
fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi

if [[ "${1:-}" == "--check" ]]; then
  echo "install-deps: missing: ${missing[*]}"
  exit 1
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null 2>&1 || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
