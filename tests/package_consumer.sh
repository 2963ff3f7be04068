#!/usr/bin/env bash
# Installs this build into a private prefix, builds an example project (examples/consumer by
# default) against it with find_package(tadds), and runs it (the embed example on a flight that
# `tadds simulate` writes first, with examples/aircraft/paper_pylon.yaml).
# Usage: package_consumer.sh <source dir> <build dir> [example [executable]]
set -euo pipefail
src=$1
bld=$2
example=${3:-consumer}
exe=${4:-tadds_$example}
prefix=$bld/test-install-$example
work=$bld/test-$example
rm -rf "$prefix" "$work"
cmake --install "$bld" --prefix "$prefix" >/dev/null
cmake -S "$src/examples/$example" -B "$work" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work" -j 2
# Nothing of the source or build tree may leak into the consumer's include path.
if grep -q -- "-I$src/include" "$work/CMakeFiles/$exe.dir/flags.make"; then
  echo "consumer includes the tadds source tree: the package is not self-contained" >&2
  exit 1
fi
if [[ "$example" == embed ]]; then
  # The embedding example aligns a recorded flight with nothing but the installation file.
  "$bld/src/cli/tadds" simulate --scenario "$src/examples/scenarios/c_manoeuvre.yaml" --seed 42 --out "$work/data" \
    >/dev/null
  "$work/$exe" "$src/examples/aircraft/paper_pylon.yaml" "$work/data"
else
  "$work/$exe"
fi
