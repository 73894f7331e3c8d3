# The elastic baseline of the tails: psi of elastic spheres at rest against t on log axes for every
# N (bands of one error), each with the mode-coupling tail (2 / (3 n)) [4 pi (D + nu) t]^-3/2 (D
# measured, nu Enskog's; dashed) and its fit window marked (ticks at the bottom).
#   gnuplot -c tails_elastic.gp STEM TAILS_ELASTIC_TSV VACF...   (tails-elastic.tsv from study/tails.py)
stem = ARG1
load 'figures/common.gp'
tails = ARG2
n = ARGC - 2
array c_x[n]; array c_psi[n]; array c_err[n]; array label[n]; array from[n]; array to[n]; array mc[n]
do for [k = 1:n] {
  f = ARGV[k + 2]
  s = run_of(f)
  c_x[k] = col(f, 't'); c_psi[k] = col(f, 'psi'); c_err[k] = col(f, 'psi_err')
  label[k] = sprintf('N = %d', row_value(tails, s, 'N'))
  from[k] = row_value(tails, s, 'window_from'); to[k] = row_value(tails, s, 'window_to')
  # The mode-coupling amplitude: psi_MC = mc[k] t^-3/2.
  phi_k = row_value(tails, s, 'phi')
  mc[k] = 2 / (3 * 6 * phi_k / pi) * (4 * pi * (row_value(tails, s, 'D') + row_value(tails, s, 'nu_enskog'))) ** -1.5
}
title_phi = phi(ARGV[3])
psi(k) = column(c_psi[k])
err(k) = column(c_err[k])
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xrange [0.1:50]
set yrange [1e-5:1]
set xlabel 't / τ'
set ylabel '{/Symbol y}(t)'
set key bottom left
set title sprintf('Elastic at rest, {/Symbol f} = %s: the t^{-3/2} baseline (dashed: mode coupling)', title_phi)
do for [k = 1:n] {
  set arrow from from[k], graph 0 to from[k], graph 0.1 nohead ls k lw 3
  set arrow from to[k], graph 0 to to[k], graph 0.1 nohead ls k lw 3
}
plot for [k = 1:n] ARGV[k + 2] using (column(c_x[k])):(psi(k) - err(k) > 0 ? psi(k) - err(k) : NaN):(psi(k) + err(k)) \
       with filledcurves ls k fs transparent solid 0.25 noborder notitle, \
     for [k = 1:n] ARGV[k + 2] using (column(c_x[k])):(psi(k) > 0 ? psi(k) : NaN) with lines ls k title label[k], \
     for [k = 1:n] mc[k] * x ** -1.5 with lines ls k dt 2 lw 1 notitle
eval png_copy
