# sectan benchmark figures, PNG and SVG, from the data bench/analyze.py writes.
#   gnuplot -e "dir='bench/results'" bench/plots.gp
# reads dir/plot/*.dat and writes dir/figures/*.png and *.svg.
if (!exists("dir")) dir = "bench/results"
data(name) = dir . "/plot/" . name . ".dat"
have(name) = system("test -s '" . data(name) . "' && echo 1 || echo 0") + 0
system("mkdir -p '" . dir . "/figures'")

set logscale xy
set grid
set key outside right top box
set format x "10^{%L}"
set format y "10^{%L}"

# One figure in both formats: out(name) is called with the plot command in `cmd`.
do for [fmtn = 1:2] {
    term = fmtn == 1 ? "pngcairo size 900,560 font 'Sans,10'" : "svg size 900,560 dynamic font 'Sans,10'"
    ext = fmtn == 1 ? ".png" : ".svg"
    eval("set terminal " . term)

    do for [g in "example1 ship tanker22 sampled"] {
        set output dir . "/figures/cost_" . g . ext
        set title "Time per solve against accuracy: " . g noenhanced
        set xlabel "eps: sectan certified half-width / CVODE actual max error (sectan: also achieved error)"
        set ylabel "CPU time per solve (us)"
        cmd = "plot "
        if (have(g . "_sectan")) { cmd = cmd . "'" . data(g . "_sectan") . "' u 1:2 w lp lw 2 pt 7 lc rgb '#1f77b4' t 'sectan (certified half-width)', '" . data(g . "_sectan") . "' u 3:2 w lp dt 2 pt 6 lc rgb '#1f77b4' t 'sectan (achieved error of mid)', " }
        if (have(g . "_sectan_lambda")) { cmd = cmd . "'" . data(g . "_sectan_lambda") . "' u 1:2 w lp lw 2 pt 5 lc rgb '#2ca02c' t 'sectan, forcing as lambda (certified)', " }
        if (have(g . "_sectan_lambda_corrected")) { cmd = cmd . "'" . data(g . "_sectan_lambda_corrected") . "' u 1:2 w lp lw 2 pt 13 lc rgb '#17becf' t 'sectan, lambda, corrected', " }
        if (have(g . "_sectan_evenly_riccati")) { cmd = cmd . "'" . data(g . "_sectan_evenly_riccati") . "' u 1:2 w lp lw 2 pt 13 lc rgb '#9467bd' t 'sectan, Riccati, evenly', " }
        if (have(g . "_cvode_bdf")) { cmd = cmd . "'" . data(g . "_cvode_bdf") . "' u 1:2 w lp lw 2 pt 9 lc rgb '#d62728' t 'CVODE BDF (actual error)', " }
        if (have(g . "_cvode_adams")) { cmd = cmd . "'" . data(g . "_cvode_adams") . "' u 1:2 w lp lw 2 pt 11 lc rgb '#ff7f0e' t 'CVODE Adams (actual error)', " }
        if (strlen(cmd) > 5) { eval(cmd[1:strlen(cmd) - 2]) }
    }

    set output dir . "/figures/cost_vs_segments" . ext
    set title "Cost against the number of segments (both bounds)"
    set xlabel "segments"
    set ylabel "CPU time per solve (us)"
    cmd = "plot "
    do for [s in "example1_sectan example1_sectan_lambda ship_sectan tanker22_sectan sampled_sectan scaling_segments_sectan_edges"] {
        if (have("segments_" . s)) { cmd = cmd . "'" . data("segments_" . s) . "' u 1:2 w lp lw 2 t '" . s . "' noenhanced, " }
    }
    cmd = cmd . "x * 1.0 w l dt 3 lc rgb 'gray' t 'slope 1 (1 us per segment)', "
    eval(cmd[1:strlen(cmd) - 2])

    do for [g in "scaling_horizon scaling_outputs"] {
        set output dir . "/figures/" . g . ext
        set title g eq "scaling_horizon" ? "Cost against horizon (ship run, outputs at 1 Hz)" : "Cost against number of outputs (ship run, one hour)"
        set xlabel g eq "scaling_horizon" ? "hours simulated" : "outputs"
        set ylabel "CPU time per solve (us)"
        cmd = "plot "
        do for [v in "sectan cvode_bdf cvode_adams"] {
            if (have(g . "_" . v)) { cmd = cmd . "'" . data(g . "_" . v) . "' u 1:2 w lp lw 2 t '" . v . "' noenhanced, " }
        }
        if (strlen(cmd) > 5) { eval(cmd[1:strlen(cmd) - 2]) }
    }
    unset output
}
