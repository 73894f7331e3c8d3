# The local exponent -d ln|psi| / d ln t with its jackknife error bars: on the left the runs at
# rest against t, on the right the sheared runs against the strain. A power law t^-alpha is a flat
# stretch at alpha. Lines mark 3/2 (the elastic fluid's tail), 5/2, 7/2 and 15/4.
#   gnuplot -c exponents.gp STEM VACF...   (each table sheared or not, any order)
stem = ARG1
load 'figures/common.gp'
n = ARGC - 1
array c_x[n]; array c_psi[n]; array c_err[n]; array c_e[n]; array c_ee[n]; array label[n]; array is_sheared[n]
array style[n]  # the line style: the table's place among the tables of its panel
at_rest = 0; sheared = 0
do for [k = 1:n] {
  f = ARGV[k + 1]
  is_sheared[k] = col(f, 'shear_strain') > 0
  if (is_sheared[k]) { sheared = sheared + 1; style[k] = sheared } else { at_rest = at_rest + 1; style[k] = at_rest }
  c_x[k] = col(f, is_sheared[k] ? 'shear_strain' : 't'); c_psi[k] = col(f, 'psi'); c_err[k] = col(f, 'psi_err')
  c_e[k] = col(f, 'psi_exponent'); c_ee[k] = col(f, 'psi_exponent_err'); label[k] = phi(f)
}
shown(k) = abs(column(c_psi[k])) > 2 * column(c_err[k]) && column(c_ee[k]) < 1.0 ? column(c_e[k]) : NaN
set terminal pdfcairo enhanced color font 'Helvetica,9' size 6.4in,3.0in linewidth 1.5
set output stem . '.pdf'
draw = "set multiplot layout 1, 2; \
  set logscale x; set format x '10^{%L}'; set yrange [-2:8]; set key top left; \
  set ylabel '-d ln|{/Symbol y}| / d ln t'; \
  set xlabel 't / τ'; set title 'At rest (elastic)'; set xrange [0.01:30]; \
  plot for [k = 1:n] ARGV[k + 1] using (is_sheared[k] ? NaN : column(c_x[k])):(shown(k)):(column(c_ee[k])) \
         with yerrorbars ls style[k] title (is_sheared[k] ? '' : sprintf('{/Symbol f} = %s', label[k])), \
       1.5 with lines lc rgb 'black' dt 1 lw 1 title '3/2'; \
  set xlabel 'γ̇t  (strain)'; set title 'Sheared, e = 0.9'; set xrange [0.004:30]; \
  plot for [k = 1:n] ARGV[k + 1] using (is_sheared[k] ? column(c_x[k]) : NaN):(shown(k)):(column(c_ee[k])) \
         with yerrorbars ls style[k] title (is_sheared[k] ? sprintf('{/Symbol f} = %s', label[k]) : ''), \
       1.5 with lines lc rgb 'black' dt 1 lw 1 title '3/2', 2.5 with lines lc rgb 'black' dt 4 lw 1 title '5/2', \
       3.5 with lines lc rgb 'black' dt 3 lw 1 title '7/2', 3.75 with lines lc rgb 'black' dt 2 lw 1 title '15/4'; \
  unset multiplot"
eval draw
unset output
set terminal pngcairo enhanced color font 'Helvetica,9' size 1280,600 linewidth 1.5
set output stem . '.png'
eval draw
unset output
