#!/usr/bin/env bash
# Installs the Debian packages uvtrack needs to build, test and plot (pybind11, numpy and pytest:
# the Python package and its tests, docs/python.md; chromium: the headless browser the report.html
# test renders the pages in, tests/browser/html_reports.sh).
# With --fuzz, also those of the libFuzzer harnesses (clang and libFuzzer, `make fuzz`,
# docs/fuzzing.md); `make deps` (and so `make test` and CI) does not install them.
# Only packages that are missing are installed; uses sudo when not root.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libnlopt-dev coinor-libipopt-dev
  gnuplot-nox
  libsqlite3-dev
  openmpi-bin libopenmpi-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  chromium
)
FUZZ_PACKAGES=(
  clang-14 libclang-rt-14-dev libfuzzer-14-dev
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) PACKAGES+=("${FUZZ_PACKAGES[@]}") ;;
    *) echo "install_deps: unknown argument '$arg' (expected --fuzz)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
