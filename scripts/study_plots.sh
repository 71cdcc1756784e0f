# study_plots.sh - the plots of a study (pipelines/study.mk), PNG (SVG with PLOTS=svg) with gnuplot,
# each comparing the cases on shared axes:
#   pressure_P.png     pressure at the probe P against time
#   wave_W.png         wave height at W against time
#   deflection_B.png   deflection at B against time (the elastic cases)
#   deflection_AF.png  the largest |deflection| at A..F against the sensor's height (elastic cases)
#   deflection_AF_t.png the deflection at A..F against time, a panel each (elastic cases)
#   wall_<case>_<label>.png  each elastic wall at its largest deflection (CASE/wall/*.csv,
#                      mpsfem-post wall): w along the beam, or a map over the plate
#   impacts_P.png      the enlargements: every impact's window at P (CASE/impacts/impact_NN.csv,
#                      mpsfem-post impacts) against the time from its peak, one colour a case
# Usage: [PLOTS=svg] study_plots.sh STUDY_DIR PERIOD CASE...   (reads STUDY_DIR/CASE/probes.csv;
# PLOTS=svg writes SVG instead of PNG, same names with .svg)
set -eu
fmt=${PLOTS:-png}
case $fmt in png) term="pngcairo" ;; svg) term="svg" ;; *) echo "study_plots: PLOTS=$fmt: png or svg" >&2; exit 2 ;; esac
dir=$1 period=$2
shift 2
out=$dir/plots
rm -rf "$out" && mkdir -p "$out" # one format at a time: the report shows what is there
# col FILE NAME: the column number of NAME in FILE's header (0 when absent)
col() { head -1 "$1" | tr ',' '\n' | awk -v n="$2" '$0 == n { print NR; f = 1; exit } END { if (!f) print 0 }'; }
# series NAME SCALE: the gnuplot plot arguments of column NAME (times SCALE) of every case that has it
series() {
    out_s="" sep=""
    for c in $CASES; do
        f=$dir/$c/probes.csv
        k=$(col "$f" "$1")
        [ "$k" -gt 0 ] || continue
        out_s="$out_s$sep'$f' every ::1 using 1:(\$$k*$2) with lines lw 1 title '$c'"
        sep=", "
    done
    echo "$out_s"
}
plot() { # file title ylabel column-name scale
    png=$1 title=$2 ylab=$3 name=$4 scale=$5
    cmd=$(series "$name" "$scale")
    [ -n "$cmd" ] || return 0
    gnuplot <<GP
set terminal $term size 1100,500 font ",10"
set output '$out/$png'
set datafile separator ','
set title '$title'
set xlabel 't (s)'
set ylabel '$ylab'
set grid
set key outside right
set termoption noenhanced
plot $cmd
GP
}
CASES="$*"
plot pressure_P.$fmt "pressure at P (still-water line, left wall)" "P (Pa)" P_Pa 1
plot wave_W.$fmt "wave height at W (x = 0.005 m)" "h (m)" W_m 1
plot deflection_B.$fmt "deflection at B (y = 0.08 m, left wall; outward positive)" "w (mm)" B_m 1000
# deflection at A..F against time, one panel a sensor, the elastic cases on shared axes
panels=""
for sname in A B C D E F; do
    cmd=$(series "${sname}_m" 1000)
    [ -n "$cmd" ] && panels="$panels
set title 'deflection at $sname'
plot $cmd"
done
if [ -n "$panels" ]; then
    gnuplot <<GP
set terminal $term size 1100,1300 font ",9"
set termoption noenhanced
set output '$out/deflection_AF_t.$fmt'
set datafile separator ','
set multiplot layout 6,1
set xlabel 't (s)'
set ylabel 'w (mm)'
set grid
set key outside right
$panels
unset multiplot
GP
fi
# the enlargements of the impacts at P, overlaid
imp="" lt=0
for c in $CASES; do
    lt=$((lt + 1)) first=1
    for f in "$dir/$c"/impacts/impact_*.csv; do
        [ -f "$f" ] || continue
        t=notitle
        [ $first = 1 ] && t="title '$c'" first=0
        imp="$imp${imp:+, }'$f' every ::1 using (1000*\$2):3 with lines lt $lt lw 1 $t"
    done
done
if [ -n "$imp" ]; then
    gnuplot <<GP
set terminal $term size 900,550 font ",10"
set termoption noenhanced
set output '$out/impacts_P.$fmt'
set datafile separator ','
set title 'impacts at P: every window, aligned on its peak'
set xlabel 't - t_peak (ms)'
set ylabel 'P (Pa)'
set grid
plot $imp
GP
fi
# each elastic wall at its largest deflection
for c in $CASES; do
    for f in "$dir/$c"/wall/wall_*.csv; do
        [ -f "$f" ] || continue
        w=$(basename "$f" .csv)
        w=${w#wall_}
        if head -1 "$f" | grep -q v_m; then
            gnuplot <<GP
set terminal $term size 900,400 font ",10"
set termoption noenhanced
set output '$out/wall_${c}_$w.$fmt'
set datafile separator ','
set title '$c, wall $w at its largest deflection (mm, outward positive)'
set xlabel 'u (m)'
set ylabel 'v (m)'
set view map
set size ratio -1
set palette rgb 33,13,10
splot '$f' every ::1 using 1:2:(1000*\$3) with pm3d notitle
GP
        else
            gnuplot <<GP
set terminal $term size 700,500 font ",10"
set termoption noenhanced
set output '$out/wall_${c}_$w.$fmt'
set datafile separator ','
set title '$c, wall $w at its largest deflection'
set xlabel 'w (mm, outward positive)'
set ylabel 'height along the wall (m)'
set grid
plot '$f' every ::1 using (1000*\$2):1 with linespoints notitle
GP
        fi
    done
done
# the profile of the largest deflection over A..F
prof=""
for c in $CASES; do
    f=$dir/$c/probes.csv
    [ "$(col "$f" A_m)" -gt 0 ] || continue
    awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) h[k] = $k; next }
        { for (k = 2; k <= NF; k++) { v = $k < 0 ? -$k : $k; if (v > m[k]) m[k] = v } }
        END { split("A B C D E F", s, " "); split("0.05 0.08 0.10 0.15 0.20 0.25", y, " ")
              for (i = 1; i <= 6; i++) for (k = 2; k in h; k++) if (h[k] == s[i] "_m") print y[i], 1000 * m[k] }' "$f" > "$out/$c.af"
    prof="$prof${prof:+, }'$out/$c.af' using 2:1 with linespoints title '$c'"
done
if [ -n "$prof" ]; then
    gnuplot <<GP
set terminal $term size 700,600 font ",10"
set output '$out/deflection_AF.$fmt'
set termoption noenhanced
set title 'largest deflection at the sensors A..F (left wall)'
set xlabel 'max |w| (mm)'
set ylabel 'height y (m)'
set grid
plot $prof
GP
fi
