# Fig. 4: mean squared displacement of the sheared runs against the strain, (a) flow direction x
# with the affine part removed, (b) vorticity z, (c) gradient y; dashed: slope 1.
#   gnuplot -c fig4.gp STEM MSD...
stem = ARG1
load 'figures/common.gp'
n = ARGC - 1
set terminal pdfcairo size 7.5in,2.9in
set output stem . '.pdf'
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'γ̇t'
set key top left
set xrange [0.004:*]
directions = "msd_x msd_z msd_y"
# Column numbers looked up once here, not per data row: [run, direction] -> value, error.
array c_x[n]; array c_m[3 * n]; array c_e[3 * n]; array label[n]
do for [k = 1:n] {
  c_x[k] = col(ARGV[k + 1], 'shear_strain'); label[k] = phi(ARGV[k + 1])
  do for [d = 1:3] { c_m[3 * (k - 1) + d] = col(ARGV[k + 1], word(directions, d)); c_e[3 * (k - 1) + d] = col(ARGV[k + 1], word(directions, d) . '_err') }
}
names = "'(a) flow, x (affine part removed)' '(b) vorticity, z' '(c) gradient, y'"
do for [pass = 1:2] {
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,580; set output stem . '.png' }
  set multiplot layout 1,3
  do for [d = 1:3] {
    m = word(directions, d)
    set title word(names, d)
    set ylabel sprintf('<{/Symbol D}%s^2> / d^2', m[5:5])
    # the slope-1 line through the last point of the first run
    plot for [k = 1:n] ARGV[k + 1] using (column(c_x[k])):(column(c_m[3 * (k - 1) + d])):(column(c_e[3 * (k - 1) + d])) \
           with yerrorlines ls k pt 0 title sprintf('{/Symbol f} = %s', label[k]), \
         0.05 * x with lines lc rgb 'black' dt 2 title 'slope 1'
  }
  unset multiplot
  unset output
}
