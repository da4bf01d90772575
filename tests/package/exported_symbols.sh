#!/usr/bin/env bash
# The shared library exports its public API and nothing else: every exported
# remesh:: symbol must be named in a public header (include/remesh/), and the
# internals a test names must not be exported.
#   exported_symbols.sh LIBREMESH_SO INCLUDE_DIR
set -euo pipefail
lib=$1; include=$2
command -v nm >/dev/null || { echo "nm not found"; exit 77; }
# Strong definitions only (code, data, ifuncs): weak ones are template and
# inline instantiations, which unoptimized builds emit for std:: containers
# of exported classes' members.
names=$(nm -D --defined-only -C "$lib" | sed -n 's/^[0-9a-f]* [TDBRi] //p' |
        grep -E '^(typeinfo (name )?for |vtable for )?remesh::' |
        sed -E 's/^(typeinfo (name )?for |vtable for )//; s/\(.*//; s/\[abi:cxx11\]//' | sort -u)
[ -n "$names" ] || { echo "no remesh:: symbol exported by $lib"; exit 1; }
bad=0
while IFS= read -r n; do
    # remesh::TetMesh::from_data → the class TetMesh and the member from_data;
    # a free function remesh::improve_mesh → improve_mesh. Private members of
    # exported classes are exported with them: the class's name suffices.
    short=${n#remesh::}
    top=${short%%::*}
    if ! grep -rqw -- "$top" "$include"/remesh/*.hpp; then
        echo "exported but not public: $n"
        bad=1
    fi
done <<<"$names"
for internal in SpeculativeRounds smooth_vertex replace_tets_checked topological_pass pass_settings star_sine_trial; do
    if grep -qw -- "$internal" <<<"$names"; then
        echo "internal symbol exported: $internal"
        bad=1
    fi
done
count=$(wc -l <<<"$names")
[ $bad = 0 ] && echo "OK: $count exported remesh:: names, all declared in $include/remesh"
exit $bad
