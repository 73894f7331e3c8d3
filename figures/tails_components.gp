# The tails' components: psi_xx (flow), psi_yy (gradient), psi_zz (vorticity) of the sheared
# spheres against the strain on log axes, one panel per component, every N of one packing fraction
# (bands of one error; the theories give the flow plane and the vorticity direction different
# exponents: Kumaran t^-15/4 and t^-7/2).
#   gnuplot -c tails_components.gp STEM TAILS_TSV VACF...   (as tails_psi.gp)
stem = ARG1
load 'figures/common.gp'
tails = ARG2
n = ARGC - 2
components = "psi_xx psi_yy psi_zz"
names = "flow gradient vorticity"
array c_x[n]; array c_m[3 * n]; array c_e[3 * n]; array label[n]
do for [k = 1:n] {
  f = ARGV[k + 2]
  c_x[k] = col(f, 'shear_strain'); label[k] = sprintf('N = %d', row_value(tails, run_of(f), 'N'))
  do for [c = 1:3] { c_m[3 * (k - 1) + c] = col(f, word(components, c)); c_e[3 * (k - 1) + c] = col(f, word(components, c) . '_err') }
}
title_phi = phi(ARGV[3])
m(k, c) = column(c_m[3 * (k - 1) + c])
e(k, c) = column(c_e[3 * (k - 1) + c])
do for [pass = 1:2] {
  if (pass == 1) { set terminal pdfcairo enhanced color font 'Helvetica,9' size 7.5in,2.9in linewidth 1.5; set output stem . '.pdf' }
  if (pass == 2) { set terminal pngcairo enhanced color font 'Helvetica,9' size 1500,580 linewidth 1.5; set output stem . '.png' }
  set multiplot layout 1, 3 title sprintf('Sheared, e = 0.9, {/Symbol f} = %s: the components', title_phi)
  set logscale xy; set format x '10^{%L}'; set format y '10^{%L}'; set xrange [0.05:20]; set yrange [1e-5:1]
  set xlabel 'γ̇t  (strain)'; set key bottom left
  do for [c = 1:3] {
    set title sprintf('{/Symbol y}_{%s} (%s)', word(components, c)[5:6], word(names, c))
    plot for [k = 1:n] ARGV[k + 2] using (column(c_x[k])):(m(k, c) - e(k, c) > 0 ? m(k, c) - e(k, c) : NaN):(m(k, c) + e(k, c)) \
           with filledcurves ls k fs transparent solid 0.25 noborder notitle, \
         for [k = 1:n] ARGV[k + 2] using (column(c_x[k])):(m(k, c) > 0 ? m(k, c) : NaN) with lines ls k title label[k], \
         (x >= 1 ? 0.01 * x ** -3.5 : NaN) with lines lc rgb 'black' dt 3 lw 1 title 'slope -7/2', \
         (x >= 1 ? 0.01 * x ** -3.75 : NaN) with lines lc rgb 'black' dt 2 lw 1 title 'slope -15/4'
  }
  unset multiplot
  unset output
}
