#!/bin/sh
# tools/plot-fig2, end to end: usage errors (exit 2, one line naming the problem), a missing
# gnuplot (exit 1, naming the package), and with gnuplot a PNG of the size the script sets
# (1500 x 1100, read from the PNG's IHDR chunk) made from `quadsim fig2 --out`.
#   test_plot_fig2.sh QUADSIM PLOT_FIG2 usage|png
set -u
quadsim=$1
plot=$2
mode=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/plot_fig2_XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # description, then the command's exit status, wanted status, stderr file, substring
    if [ "$2" -ne "$3" ] || [ "$(wc -l <"$4")" -ne 1 ] || ! grep -q -- "$5" "$4"; then
        echo "FAILED: $1: status $2 (want $3), stderr: $(cat "$4")" >&2
        fail=1
    fi
}

if [ "$mode" = usage ]; then
    sh "$plot" >"$tmp/out" 2>"$tmp/err"; check "no arguments" $? 2 "$tmp/err" "usage"
    sh "$plot" "$tmp/none" >"$tmp/out" 2>"$tmp/err"
    check "missing directory" $? 2 "$tmp/err" "fig2_a_linear.csv: not found"
    "$quadsim" fig2 --out "$tmp/figs" >/dev/null || { echo "FAILED: quadsim fig2 --out" >&2; exit 1; }
    sh "$plot" "$tmp/figs" "$tmp/no/such/x.png" >"$tmp/out" 2>"$tmp/err"
    check "unwritable output" $? 2 "$tmp/err" "cannot write there"
    [ -s "$tmp/out" ] && { echo "FAILED: output on stdout for an error" >&2; fail=1; }
    # no gnuplot on PATH: the script needs nothing else before it looks for it
    PATH=/nonexistent "$(command -v sh)" "$plot" "$tmp/figs" >"$tmp/out" 2>"$tmp/err"
    check "gnuplot missing" $? 1 "$tmp/err" "apt-get install gnuplot-nox"
    [ ! -e "$tmp/figs/fig2.png" ] || { echo "FAILED: a PNG without gnuplot" >&2; fail=1; }
    [ -s "$tmp/out" ] && { echo "FAILED: output on stdout for an error" >&2; fail=1; }
    [ $fail -eq 0 ] && echo "test_plot_fig2 usage: passed"
    exit $fail
fi

if ! command -v gnuplot >/dev/null 2>&1; then
    echo "gnuplot not installed (apt-get install gnuplot-nox): skipped"
    exit 77
fi
"$quadsim" fig2 --out "$tmp/figs" >/dev/null || { echo "FAILED: quadsim fig2 --out" >&2; exit 1; }
sh "$plot" "$tmp/figs" "$tmp/f.png" >"$tmp/out" 2>"$tmp/err" || {
    echo "FAILED: plot-fig2: $(cat "$tmp/err")" >&2
    exit 1
}
grep -q "wrote $tmp/f.png" "$tmp/out" || { echo "FAILED: no 'wrote' line" >&2; fail=1; }
# PNG signature, then the IHDR chunk: width and height as big-endian 32-bit at bytes 16..23
sig=$(od -An -tx1 -N8 "$tmp/f.png" | tr -d ' \n')
[ "$sig" = 89504e470d0a1a0a ] || { echo "FAILED: not a PNG ($sig)" >&2; fail=1; }
wh=$(od -An -tx1 -j16 -N8 "$tmp/f.png" | tr -d ' \n')
[ "$wh" = 000005dc0000044c ] || { echo "FAILED: size bytes $wh, want 1500 x 1100" >&2; fail=1; }
[ $fail -eq 0 ] && echo "test_plot_fig2 png: passed ($(wc -c <"$tmp/f.png") bytes)"
exit $fail
