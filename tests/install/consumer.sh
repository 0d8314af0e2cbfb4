#!/usr/bin/env bash
# The installed package: `cmake --install` of the build tree into a fresh prefix puts the
# public headers (and no internal one), Buoy::core and Buoy::io, the CMake package, buoy.pc
# and, when the tree has it, the buoy command in place; examples/embed, configured and built
# out of tree against it with find_package(Buoy) and again with pkg-config, runs and gives
# the same figures both ways, and links nothing of GL, EGL, X11, GLFW, epoxy or ImGui; with MPI,
# Buoy::parallel and examples/embed_split (find_package and buoy-parallel.pc) on 1 and 2
# processes.
# Usage: consumer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
for f in include/buoy/buoy.hpp include/buoy/scene.hpp include/buoy/world.hpp \
         include/buoy/output.hpp include/buoy/version.hpp lib/libbuoy_core.a lib/libbuoy_io.a \
         lib/cmake/Buoy/BuoyConfig.cmake lib/cmake/Buoy/BuoyTargets.cmake lib/pkgconfig/buoy.pc; do
    [ -f "$prefix/$f" ] || fail "not installed: $f"
done
internal=$(find "$prefix/include" -type f ! -path "$prefix/include/buoy/*" | head -3)
[ -z "$internal" ] || fail "internal headers installed: $internal"
if [ -x "$build/buoy" ]; then
    [ -x "$prefix/bin/buoy" ] || fail "the buoy command is not installed"
    "$prefix/bin/buoy" --version | grep -q '^buoy ' || fail "the installed buoy does not run"
fi

# The Python module, where the tree builds it: installed, and imported from there.
if ls "$build"/python/buoy*.so > /dev/null 2>&1; then
    module=$(find "$prefix/lib" -name 'buoy*.so' -path '*dist-packages*' | head -1)
    [ -n "$module" ] || fail "the Python module is not installed under dist-packages"
    [ -f "$(dirname "$module")/buoy.pyi" ] || fail "the Python module's stubs are not installed"
    imported=$(cd "$tmp" && PYTHONPATH="$(dirname "$module")" /usr/bin/python3 -c \
        'import buoy; print(buoy.__file__)')
    [ "$imported" = "$module" ] || fail "python3 imported $imported, not the installed $module"
fi

# find_package(Buoy)
cmake -S "$src/examples/embed" -B "$tmp/with-cmake" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release > "$tmp/configure.log" || { cat "$tmp/configure.log"; fail "configure"; }
cmake --build "$tmp/with-cmake" > "$tmp/build.log" || { cat "$tmp/build.log"; fail "build"; }
# pkg-config
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs buoy)
g++ -std=c++20 -O2 "$src/examples/embed/main.cpp" $flags -o "$tmp/with-pkg-config"

for program in "$tmp/with-cmake/embed_buoy" "$tmp/with-pkg-config"; do
    links=$(ldd "$program" | grep -Ei 'lib(GL|GLX|EGL|X11|xcb|glfw|epoxy|imgui)' || true)
    [ -z "$links" ] || fail "$program links: $links"
done
cmake_out=$("$tmp/with-cmake/embed_buoy")
pc_out=$("$tmp/with-pkg-config")
echo "$cmake_out"
echo "$cmake_out" | grep -q '^ball: y = ' || fail "no body in the embedded run's output"
[ "$cmake_out" = "$pc_out" ] || { echo "$pc_out"; fail "the two builds' runs differ"; }
# A scene file and a frame written.
"$tmp/with-cmake/embed_buoy" "$src/tests/scenes/small_dam.json" 0.02 "$tmp/frame.vtu" > /dev/null
grep -q '<VTKFile type="UnstructuredGrid"' "$tmp/frame.vtu" || fail "no VTK frame written"
# Bad input: a message naming the key, exit 2.
echo '{"solver": {"particle_spacing": "x"}}' > "$tmp/bad.json"
set +e
err=$("$tmp/with-cmake/embed_buoy" "$tmp/bad.json" 2>&1)
code=$?
set -e
[ "$code" = 2 ] || fail "bad scene: exit $code, not 2"
echo "$err" | grep -q 'solver.particle_spacing' || fail "bad scene: '$err' names no key"
passed=2

# Buoy::parallel, where the tree is built with MPI: installed with its header, and
# examples/embed_split, built against it, gives on 2 processes what it gives on 1.
if grep -qs '^BUOY_WITH_MPI:BOOL=ON' "$build/CMakeCache.txt"; then
    for f in include/buoy/parallel.hpp lib/libbuoy_parallel.a; do
        [ -f "$prefix/$f" ] || fail "not installed: $f"
    done
    cmake -S "$src/examples/embed_split" -B "$tmp/split" -DCMAKE_PREFIX_PATH="$prefix" \
          -DCMAKE_BUILD_TYPE=Release > "$tmp/split-configure.log" ||
        { cat "$tmp/split-configure.log"; fail "configure embed_split"; }
    cmake --build "$tmp/split" > "$tmp/split-build.log" ||
        { cat "$tmp/split-build.log"; fail "build embed_split"; }
    [ -f "$prefix/lib/pkgconfig/buoy-parallel.pc" ] || fail "not installed: buoy-parallel.pc"
    flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs buoy-parallel)
    g++ -std=c++20 -O2 "$src/examples/embed_split/main.cpp" $flags -o "$tmp/split-pkg-config"
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
    scene="$src/tests/scenes/split_dam.json"
    one=$(mpirun -np 1 "$tmp/split/embed_split" "$scene" 0.1)
    two=$(mpirun --oversubscribe -np 2 "$tmp/split/embed_split" "$scene" 0.1)
    two_pc=$(mpirun --oversubscribe -np 2 "$tmp/split-pkg-config" "$scene" 0.1)
    echo "$one"
    echo "$two"
    echo "$two" | grep -q '^2 processes: .*1800 particles' || fail "embed_split: '$two'"
    [ "$(echo "$one" | tail -n +2)" = "$(echo "$two" | tail -n +2)" ] ||
        fail "embed_split: 2 processes differ from 1"
    [ "$two" = "$two_pc" ] || { echo "$two_pc"; fail "embed_split: the pkg-config build differs"; }
    passed=4
else
    [ ! -f "$prefix/include/buoy/parallel.hpp" ] || fail "buoy/parallel.hpp installed without MPI"
fi
echo "consumer: installed, built with find_package and pkg-config, run: $passed passed, 0 failed"
