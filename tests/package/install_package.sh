#!/usr/bin/env bash
# The installed package: `cmake --install` the build tree to a temporary
# prefix, then configure and build examples/quality_report and
# examples/step_api against it with find_package(remesh) and run them.
#   install_package.sh BUILD_DIR SOURCE_DIR DATA_DIR
# The consumer builds use the build tree's generator, compiler, flags and
# build type (read from its CMakeCache.txt).
set -u
BUILD="$1"; SRC="$2"; DATA="$3"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail=0

cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
gen="$(cache CMAKE_GENERATOR)"; cxx="$(cache CMAKE_CXX_COMPILER)"
flags="$(cache CMAKE_CXX_FLAGS)"; btype="$(cache CMAKE_BUILD_TYPE)"
consumer() {  # consumer NAME: configure + build examples/NAME in $tmp/NAME
    cmake -S "$SRC/examples/$1" -B "$tmp/$1" -G "$gen" -DCMAKE_BUILD_TYPE="${btype:-Release}" \
        -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$tmp/$1.configure.log" 2>&1 \
        || { echo "FAIL configure $1:"; cat "$tmp/$1.configure.log"; return 1; }
    local dir; dir="$(sed -n 's/^remesh_DIR:[A-Z]*=//p' "$tmp/$1/CMakeCache.txt")"
    [ "$dir" -ef "$prefix/$(cd "$prefix" && ls -d lib*/cmake/remesh | head -1)" ] \
        || { echo "FAIL $1 found remesh in '$dir', not in the temporary prefix"; return 1; }
    cmake --build "$tmp/$1" -j 2 >"$tmp/$1.build.log" 2>&1 \
        || { echo "FAIL build $1:"; tail -40 "$tmp/$1.build.log"; return 1; }
    echo "ok   $1 configured and built against the installed package"
}

# 1. Install.
cmake --install "$BUILD" --prefix "$prefix" >"$tmp/install.log" 2>&1 \
    || { echo "FAIL cmake --install:"; cat "$tmp/install.log"; exit 1; }
lib="$(find "$prefix" \( -name 'libremesh.so' -o -name 'libremesh.a' \) | head -1)"
for f in include/remesh/tet_mesh.hpp include/remesh/dynamic.hpp "${lib#"$prefix"/}" \
         "$(cd "$prefix" && ls lib*/cmake/remesh/remeshConfig.cmake 2>/dev/null)" \
         "$(cd "$prefix" && ls lib*/cmake/remesh/remeshConfigVersion.cmake 2>/dev/null)" \
         "$(cd "$prefix" && ls lib*/cmake/remesh/remeshTargets.cmake 2>/dev/null)"; do
    if [ -z "$f" ] || [ ! -e "$prefix/$f" ]; then echo "FAIL not installed: ${f:-a package file}"; fail=1; fi
done
[ $fail -eq 0 ] && echo "ok   installed: $(cd "$prefix" && find . -type f | wc -l) files, library ${lib#"$prefix"/}"
# Installed programs run from the prefix (RPATH to the installed library).
if [ -x "$prefix/bin/remesh" ]; then
    "$prefix/bin/remesh" quality "$DATA/cube1k.node" >/dev/null 2>"$tmp/err" \
        && echo "ok   installed bin/remesh runs" || { echo "FAIL installed bin/remesh: $(cat "$tmp/err")"; fail=1; }
fi
# The Python package (REMESH_PYTHON): installed where the interpreter's own
# platlib is relative to its prefix (Debian, /usr/local:
# lib/python3.11/dist-packages), and importable from there with the
# installed library (RPATH), the build tree out of the way.
py="$(cache Python_EXECUTABLE)"
if [ "$(cache REMESH_PYTHON)" = ON ]; then
    rel="$("$py" -c "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))")"
    if [ ! -f "$prefix/$rel/remesh/__init__.py" ]; then
        echo "FAIL the Python package is not in $rel under the prefix"; fail=1
    elif (cd "$tmp" && env -u PYTHONPATH PYTHONDONTWRITEBYTECODE=1 PYTHONPATH="$prefix/$rel" "$py" -c \
            "import remesh, sys; assert remesh.__file__.startswith('$prefix'); m = remesh.read(sys.argv[1]); assert remesh.quality(m.points, m.tets)['inverted'] == 0" \
            "$DATA/cube1k.node") 2>"$tmp/err"; then
        echo "ok   installed Python package imports from $rel"
    else
        echo "FAIL installed Python package: $(cat "$tmp/err")"; fail=1
    fi
fi
if [ -x "$prefix/bin/elastic-sim" ]; then
    "$prefix/bin/elastic-sim" --help >/dev/null 2>"$tmp/err" \
        && echo "ok   installed bin/elastic-sim runs" || { echo "FAIL installed bin/elastic-sim: $(cat "$tmp/err")"; fail=1; }
fi

# 2. quality_report: the current API, must always work.
if consumer quality_report; then
    # A shared libremesh keeps CGAL/GMP/VTK private: the consumer links remesh only.
    if [ "${lib##*.}" = so ] && grep -Eiq -- '-l(gmp|mpfr)|vtk' "$tmp/quality_report/build.ninja" \
        "$(find "$tmp/quality_report" -name link.txt | head -1)" 2>/dev/null; then
        echo "FAIL the consumer's link line names a private dependency of libremesh (CGAL/GMP/VTK)"; fail=1
    fi
    out="$("$tmp/quality_report/quality_report" "$DATA/cube1k" 2>&1)"; rc=$?
    want="$(head -1 "$DATA/cube1k.ele" | awk '{print $1}')"
    if [ $rc -ne 0 ] || ! grep -q "^tets: $want " <<<"$out"; then
        echo "FAIL quality_report cube1k: exit $rc, expected 'tets: $want':"; echo "$out"; fail=1
    else
        echo "ok   quality_report cube1k: $(grep '^tets:' <<<"$out")"
    fi
    "$tmp/quality_report/quality_report" "$DATA/does_not_exist.node" >/dev/null 2>&1; rc=$?
    [ $rc -eq 2 ] && echo "ok   quality_report on a missing file: exit 2" \
        || { echo "FAIL quality_report on a missing file: exit $rc (expected 2)"; fail=1; }
else
    fail=1
fi


# 3. step_api: the dynamic step API on a twisted box.
if consumer step_api; then
    "$tmp/step_api/step_api" >"$tmp/step_api.out" 2>&1; rc=$?
    if [ $rc -ne 0 ]; then echo "FAIL step_api: exit $rc:"; cat "$tmp/step_api.out"; fail=1
    else echo "ok   step_api: $(tail -2 "$tmp/step_api.out" | head -1)"; fi
else
    fail=1
fi
exit $fail
