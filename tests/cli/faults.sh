#!/usr/bin/env bash
# Resource and fault behaviour of the remesh command: a missing or
# unwritable output directory, a full disk (a file-size limit, ulimit -f)
# and SIGINT/SIGTERM during improve and deform. Each must end with one clear
# message, a non-zero exit code and no partial output file (no truncated
# target, no temporary file left next to it).
set -u
REMESH="$1"
DATA="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
pass() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }

# No file in $1 other than those named in $2.. (default none); no temporary.
only_files() {
    local dir="$1"; shift
    local left
    left="$(cd "$dir" && ls -A)"
    for keep in "$@"; do left="$(grep -vxF -- "$keep" <<<"$left")"; done
    [ -z "$left" ]
}

expect_fail() {  # name, want exit code, message substring, command...
    local name="$1" want="$2" pattern="$3"
    shift 3
    local err rc
    err="$("$@" 2>&1 >/dev/null)"
    rc=$?
    if [ $rc -ne "$want" ]; then bad "$name: exit $rc (want $want): $err"; return 1; fi
    if ! grep -qF -- "$pattern" <<<"$err"; then bad "$name: message '$err' lacks '$pattern'"; return 1; fi
    return 0
}

# Missing output directory.
mkdir "$tmp/out"
if expect_fail missing-dir 2 "cannot create a file in" "$REMESH" convert "$DATA/cube1k.node" "$tmp/out/nodir/x.vtu"; then
    only_files "$tmp/out" && pass missing-dir || bad "missing-dir: left $(ls -A "$tmp/out")"
fi
# Output "directory" that is a file.
touch "$tmp/out/file"
if expect_fail dir-is-a-file 2 "cannot create a file in" "$REMESH" improve "$DATA/rand1.node" -o "$tmp/out/file/x.vtu" -q; then
    only_files "$tmp/out" file && pass dir-is-a-file || bad "dir-is-a-file: left $(ls -A "$tmp/out")"
fi
rm "$tmp/out/file"
# Unwritable directory: permissions do not bind root, /proc does.
if [ "$(id -u)" -ne 0 ]; then
    mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
    expect_fail unwritable-dir 2 "cannot create a file in" "$REMESH" convert "$DATA/cube1k.node" "$tmp/ro/x.vtu" &&
        { only_files "$tmp/ro" && pass unwritable-dir || bad "unwritable-dir: left files"; }
    chmod 755 "$tmp/ro"
else
    expect_fail unwritable-dir 2 "cannot create a file in" "$REMESH" convert "$DATA/cube1k.node" /proc/remesh-x.vtu &&
        pass "unwritable-dir (/proc, running as root)"
fi

# Full disk: a 4 KiB file-size limit; every format's writer must fail
# cleanly (the outputs of cube1k are larger) and keep an existing target.
for ext in vtu vtk mesh node; do
    echo "old" > "$tmp/out/x.$ext"
    if (ulimit -f 4; expect_fail "file-size-limit-$ext" 2 "x.$ext" "$REMESH" convert "$DATA/cube1k.node" "$tmp/out/x.$ext"); then
        if [ "$(cat "$tmp/out/x.$ext")" = old ] && only_files "$tmp/out" "x.$ext"; then pass "file-size-limit-$ext"
        else bad "file-size-limit-$ext: target changed or files left: $(ls -A "$tmp/out")"; fi
    else
        fail=1
    fi
    rm -f "$tmp/out"/*
done
if (ulimit -f 4; expect_fail file-size-limit-deform 2 "step_0000.vtu" "$REMESH" deform "$DATA/cube1k.node" -o "$tmp/out/d" --steps 2 --prepare none --quiet); then
    only_files "$tmp/out/d" steps.csv && pass file-size-limit-deform || bad "file-size-limit-deform: left $(ls -A "$tmp/out/d")"
else
    fail=1
fi
rm -rf "$tmp/out"/*

# Signals: started in the background, signalled once it has run for a
# while (the runs take far longer than the wait when not interrupted).
signal_run() {  # name, signal, want exit, wait seconds, command...
    local name="$1" sig="$2" want="$3" wait="$4"
    shift 4
    "$@" >/dev/null 2>"$tmp/err" &
    local pid=$!
    sleep "$wait"
    if ! kill -0 $pid 2>/dev/null; then wait $pid; bad "$name: finished before the signal (exit $?)"; return 1; fi
    kill "-$sig" $pid
    wait $pid
    local rc=$?
    if [ $rc -ne "$want" ]; then bad "$name: exit $rc (want $want): $(cat "$tmp/err")"; return 1; fi
    if ! grep -q "interrupted by $sig" "$tmp/err"; then bad "$name: message '$(cat "$tmp/err")'"; return 1; fi
    return 0
}
mkdir -p "$tmp/out"
signal_run improve-sigint SIGINT 130 2 "$REMESH" improve "$DATA/bar_delaunay.node" -o "$tmp/out/x.vtu" --min-angle 60 --time-limit 300 &&
    { only_files "$tmp/out" && pass improve-sigint || bad "improve-sigint: left $(ls -A "$tmp/out")"; }
signal_run improve-sigterm SIGTERM 143 2 "$REMESH" improve "$DATA/bar_delaunay.node" -o "$tmp/out/x.node" --min-angle 60 --time-limit 300 &&
    { only_files "$tmp/out" && pass improve-sigterm || bad "improve-sigterm: left $(ls -A "$tmp/out")"; }
# deform keeps the frames of the finished steps (each complete; one every 50
# steps) and their steps.csv rows, and writes no collection file.
signal_run deform-sigterm SIGTERM 143 4 "$REMESH" deform "$DATA/cube1k.node" -o "$tmp/out/d" --steps 2000 --every 50 --prepare none --quiet &&
    {
        ok=1
        [ -e "$tmp/out/d/deform.pvd" ] && { bad "deform-sigterm: wrote deform.pvd"; ok=0; }
        ls "$tmp/out/d" | grep -q 'tmp' && { bad "deform-sigterm: left a temporary: $(ls "$tmp/out/d")"; ok=0; }
        for f in "$tmp/out/d"/step_*.vtu; do
            "$REMESH" quality "$f" >/dev/null 2>&1 || { bad "deform-sigterm: frame $f unreadable"; ok=0; }
        done
        frames=$(ls "$tmp/out/d"/step_*.vtu | wc -l)
        rows=$(($(wc -l <"$tmp/out/d/steps.csv") - 1))
        [ $((rows / 50 + 1)) -eq "$frames" ] || { bad "deform-sigterm: $rows csv rows for $frames frames"; ok=0; }
        [ $ok = 1 ] && pass "deform-sigterm ($frames frames kept)"
    }
signal_run deform-sigint-prepare SIGINT 130 2 "$REMESH" deform "$DATA/bar_delaunay.node" -o "$tmp/out/p" --steps 5 --quiet &&
    { [ ! -e "$tmp/out/p" ] && pass deform-sigint-prepare || bad "deform-sigint-prepare: created $tmp/out/p"; }

exit $fail
