#!/bin/sh
# tools/plot-run, end to end: usage errors (exit 2, one line naming the problem), a missing
# gnuplot (exit 1, naming the package), and with gnuplot a PNG of the size the script sets
# (1400 x 1000, read from the PNG's IHDR chunk) from a rigid and a paper-model run.
#   test_plot_run.sh QUADSIM PLOT_RUN usage|png
set -u
quadsim=$1
plot=$2
mode=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/plot_run_XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # description, then the command's exit status, wanted status, stderr file, substring
    if [ "$2" -ne "$3" ] || [ "$(wc -l <"$4")" -ne 1 ] || ! grep -q -- "$5" "$4"; then
        echo "FAILED: $1: status $2 (want $3), stderr: $(cat "$4")" >&2
        fail=1
    fi
}
"$quadsim" run --scenario takeoff-hover-land --preset crazyflie --every 20 --out "$tmp/cf.csv" \
    2>/dev/null || { echo "FAILED: quadsim run --scenario" >&2; exit 1; }
"$quadsim" run --omega 800,800,800,800 --duration 0.2 --every 10 --out "$tmp/paper.csv" \
    2>/dev/null || { echo "FAILED: quadsim run (paper)" >&2; exit 1; }

if [ "$mode" = usage ]; then
    sh "$plot" >"$tmp/out" 2>"$tmp/err"; check "no arguments" $? 2 "$tmp/err" "usage"
    sh "$plot" "$tmp/none.csv" >"$tmp/out" 2>"$tmp/err"
    check "missing file" $? 2 "$tmp/err" "none.csv: not found"
    printf 'a,b\n1,2\n' >"$tmp/other.csv"
    sh "$plot" "$tmp/other.csv" >"$tmp/out" 2>"$tmp/err"
    check "not a run CSV" $? 2 "$tmp/err" "not a quadsim run CSV"
    head -n 2 "$tmp/cf.csv" >"$tmp/short.csv"
    sh "$plot" "$tmp/short.csv" >"$tmp/out" 2>"$tmp/err"
    check "one row" $? 2 "$tmp/err" "at least two rows"
    sh "$plot" "$tmp/cf.csv" "$tmp/no/such/x.png" >"$tmp/out" 2>"$tmp/err"
    check "unwritable output" $? 2 "$tmp/err" "cannot write there"
    sh "$plot" "$tmp/cf.csv" "$tmp/x.png" "it's" >"$tmp/out" 2>"$tmp/err"
    check "quote in the title" $? 2 "$tmp/err" "quotes"
    sh "$plot" --effects "$tmp/paper.csv" >"$tmp/out" 2>"$tmp/err"
    check "--effects on a paper-model run" $? 2 "$tmp/err" "needs a rigid-model run CSV"
    sh "$plot" --effects >"$tmp/out" 2>"$tmp/err"; check "--effects alone" $? 2 "$tmp/err" "usage"
    [ -s "$tmp/out" ] && { echo "FAILED: output on stdout for an error" >&2; fail=1; }
    # a PATH with the tools the script uses but no gnuplot
    mkdir "$tmp/bin"
    for tool in head awk tr mktemp mv rm; do
        ln -s "$(command -v "$tool")" "$tmp/bin/$tool"
    done
    PATH="$tmp/bin" "$(command -v sh)" "$plot" "$tmp/cf.csv" "$tmp/cf.png" >"$tmp/out" 2>"$tmp/err"
    check "gnuplot missing" $? 1 "$tmp/err" "apt-get install gnuplot-nox"
    [ ! -e "$tmp/cf.png" ] || { echo "FAILED: a PNG without gnuplot" >&2; fail=1; }
    [ $fail -eq 0 ] && echo "test_plot_run usage: passed"
    exit $fail
fi

if ! command -v gnuplot >/dev/null 2>&1; then
    echo "gnuplot not installed (apt-get install gnuplot-nox): skipped"
    exit 77
fi
for run in cf paper; do
    sh "$plot" "$tmp/$run.csv" >"$tmp/out" 2>"$tmp/err" || {
        echo "FAILED: plot-run $run: $(cat "$tmp/err")" >&2
        exit 1
    }
    grep -q "wrote $tmp/$run.png" "$tmp/out" || { echo "FAILED: no 'wrote' line ($run)" >&2; fail=1; }
    # PNG signature, then the IHDR chunk: width and height as big-endian 32-bit at bytes 16..23
    sig=$(od -An -tx1 -N8 "$tmp/$run.png" | tr -d ' \n')
    [ "$sig" = 89504e470d0a1a0a ] || { echo "FAILED: not a PNG ($run: $sig)" >&2; fail=1; }
    wh=$(od -An -tx1 -j16 -N8 "$tmp/$run.png" | tr -d ' \n')
    [ "$wh" = 00000578000003e8 ] || { echo "FAILED: size bytes $wh, want 1400 x 1000" >&2; fail=1; }
done
# --effects: six panels, 1400 x 1400 (0x578 x 0x578).
sh "$plot" --effects "$tmp/cf.csv" "$tmp/fx.png" >"$tmp/out" 2>"$tmp/err" || {
    echo "FAILED: plot-run --effects: $(cat "$tmp/err")" >&2
    exit 1
}
wh=$(od -An -tx1 -j16 -N8 "$tmp/fx.png" | tr -d ' \n')
[ "$wh" = 0000057800000578 ] || { echo "FAILED: --effects size bytes $wh, want 1400 x 1400" >&2; fail=1; }
[ $fail -eq 0 ] && echo "test_plot_run png: passed"
exit $fail
