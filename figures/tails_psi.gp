# The tails figure: psi of sheared inelastic spheres against the strain for every N at one packing
# fraction (left, log axes, bands of one error), with the t^-3/2 continuation from strain 1 of the
# largest N and each N's box times marked (t_nu, the slowest transverse mode's decay: ticks at the
# bottom; L/c, the sound crossing time: ticks at the top); right, the local exponent -d ln psi / d ln(strain) with its
# jackknife band.
#   gnuplot -c tails_psi.gp STEM TAILS_TSV VACF...   (tails.tsv from study/tails.py, then the sets'
#   vacf tables, smallest N first)
stem = ARG1
load 'figures/common.gp'
tails = ARG2
n = ARGC - 2
array c_x[n]; array c_psi[n]; array c_err[n]; array c_e[n]; array c_ee[n]; array label[n]; array t_nu[n]; array l_c[n]
do for [k = 1:n] {
  f = ARGV[k + 2]
  set_name = run_of(f)
  c_x[k] = col(f, 'shear_strain'); c_psi[k] = col(f, 'psi'); c_err[k] = col(f, 'psi_err')
  c_e[k] = col(f, 'psi_exponent'); c_ee[k] = col(f, 'psi_exponent_err')
  label[k] = sprintf('N = %d', row_value(tails, set_name, 'N'))
  t_nu[k] = row_value(tails, set_name, 't_nu'); l_c[k] = row_value(tails, set_name, 'L_over_c')
}
largest = run_of(ARGV[n + 2])
psi_1 = row_value(tails, largest, 'psi_1')
title_phi = phi(ARGV[3])
x(k) = column(c_x[k])
band(k, sign) = column(c_psi[k]) + sign * column(c_err[k])
shown(k) = column(c_psi[k]) > 2 * column(c_err[k]) && column(c_ee[k]) < 1.0 ? column(c_e[k]) : NaN
set terminal pdfcairo enhanced color font 'Helvetica,9' size 6.4in,3.0in linewidth 1.5
set output stem . '.pdf'
draw = "set multiplot layout 1, 2 title sprintf('Sheared, e = 0.9, {/Symbol f} = %s: the box against the tail', title_phi); \
  set logscale xy; set format x '10^{%L}'; set format y '10^{%L}'; set xrange [0.05:20]; set yrange [1e-5:0.5]; \
  set xlabel 'γ̇t  (strain)'; set ylabel '{/Symbol y}'; set key bottom left; \
  unset arrow; \
  do for [k = 1:n] { \
    set arrow from t_nu[k], graph 0 to t_nu[k], graph 0.1 nohead ls k lw 3; \
    set arrow from l_c[k], graph 1 to l_c[k], graph 0.9 nohead ls k lw 3 }; \
  plot for [k = 1:n] ARGV[k + 2] using (x(k)):(band(k, -1) > 0 ? band(k, -1) : NaN):(band(k, 1)) \
         with filledcurves ls k fs transparent solid 0.25 noborder notitle, \
       for [k = 1:n] ARGV[k + 2] using (x(k)):(column(c_psi[k]) > 0 ? column(c_psi[k]) : NaN) with lines ls k title label[k], \
       (x >= 1 ? psi_1 * x ** -1.5 : NaN) with lines lc rgb 'black' dt 2 lw 1 title 't^{-3/2} from γ̇t = 1'; \
  unset arrow; unset logscale y; set format y '%g'; set yrange [-1:6]; set key top left; \
  set ylabel '-d ln {/Symbol y} / d ln(γ̇t)'; \
  plot for [k = 1:n] ARGV[k + 2] using (x(k)):(shown(k) - column(c_ee[k])):(shown(k) + column(c_ee[k])) \
         with filledcurves ls k fs transparent solid 0.25 noborder notitle, \
       for [k = 1:n] ARGV[k + 2] using (x(k)):(shown(k)) with lines ls k title label[k], \
       1.5 with lines lc rgb 'black' dt 1 lw 1 title '3/2', 2.5 with lines lc rgb 'black' dt 4 lw 1 title '5/2', \
       3.5 with lines lc rgb 'black' dt 3 lw 1 title '7/2'; \
  unset multiplot"
eval draw
unset output
set terminal pngcairo enhanced color font 'Helvetica,9' size 1280,600 linewidth 1.5
set output stem . '.png'
eval draw
unset output
