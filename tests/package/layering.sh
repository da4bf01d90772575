#!/usr/bin/env bash
# The library's folders form a stack: each may include (as "folder/...") only
# itself and the folders before it in this order (docs/architecture.md).
#   layering.sh LIBREMESH_SRC_DIR
set -euo pipefail
src=$1
order=(core geometry io quality size ops passes schedule dynamic distributed)
bad=0
for ((i = 0; i < ${#order[@]}; i++)); do
    folder=${order[$i]}
    [ -d "$src/$folder" ] || { echo "missing folder $src/$folder"; bad=1; continue; }
    allowed=" ${order[*]:0:$((i + 1))} "
    while IFS= read -r line; do
        file=${line%%:*}
        dep=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$line")
        if [[ $allowed != *" $dep "* ]]; then
            echo "$file includes $dep/ (above $folder/ in the stack)"
            bad=1
        fi
    done < <(grep -H '#include "[a-z_]*/' "$src/$folder"/*.cpp "$src/$folder"/*.hpp "$src/$folder"/*/*.cpp \
                 "$src/$folder"/*/*.hpp 2>/dev/null || true)
done
for d in "$src"/*/; do
    name=$(basename "$d")
    [[ " ${order[*]} " == *" $name "* ]] || { echo "folder $name/ is not in the stack"; bad=1; }
done
[ $bad = 0 ] && echo "OK: ${order[*]}"
exit $bad
