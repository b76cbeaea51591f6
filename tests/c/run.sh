#!/usr/bin/env bash
# Builds kinoplan's C libraries (feature `capi`) and compiles and runs the C and C++ tests
# against them: the C test against the static and the shared library, the C++ test against
# the static one. Needs only cargo, gcc and g++. Usage: bash tests/c/run.sh [--release]
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
profile_flag=""
profile_dir="debug"
if [[ "${1:-}" == "--release" ]]; then
  profile_flag="--release"
  profile_dir="release"
fi
target_dir="${CARGO_TARGET_DIR:-$root/target}"
lib_dir="$target_dir/$profile_dir"
out="$target_dir/capi-tests"
mkdir -p "$out"

echo "== build libkinoplan.a and libkinoplan.so (feature capi)"
cargo rustc --lib --features capi $profile_flag --crate-type staticlib,cdylib

# The system libraries a Rust staticlib needs on Linux (rustc --print native-static-libs).
native_libs=(-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc)

echo "== C test, static library"
gcc -std=c11 -Wall -Wextra -Werror -pedantic -I"$root/include" \
  "$root/tests/c/plan_scenario.c" "$lib_dir/libkinoplan.a" "${native_libs[@]}" \
  -o "$out/plan_scenario_static"
"$out/plan_scenario_static" "$root"

echo "== C test, shared library"
gcc -std=c11 -Wall -Wextra -Werror -pedantic -I"$root/include" \
  "$root/tests/c/plan_scenario.c" -L"$lib_dir" -lkinoplan -lm -Wl,-rpath,"$lib_dir" \
  -o "$out/plan_scenario_shared"
"$out/plan_scenario_shared" "$root"

echo "== C++ test, static library"
g++ -std=c++17 -Wall -Wextra -Werror -pedantic -I"$root/include" \
  "$root/tests/c/costmap_plugin.cpp" "$lib_dir/libkinoplan.a" "${native_libs[@]}" \
  -o "$out/costmap_plugin"
"$out/costmap_plugin"

echo "== C/C++ API tests passed"
