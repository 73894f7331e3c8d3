# psi_xx, psi_yy, psi_zz of the sheared runs against the strain, one panel per packing fraction
# (the paper: "psi(t) in the three directions are almost equal to each other").
#   gnuplot -c components.gp STEM VACF...
stem = ARG1
load 'figures/common.gp'
n = ARGC - 1
set xlabel 'γ̇t'
set ylabel '{/Symbol y}_{ii}(t)'
set xrange [0:0.6]
set yrange [-0.1:1.05]
set key top right
components = "psi_xx psi_yy psi_zz"
# Column numbers looked up once here, not per data row: [run, component] -> value, error.
array c_x[n]; array c_m[3 * n]; array c_e[3 * n]; array label[n]
do for [k = 1:n] {
  c_x[k] = col(ARGV[k + 1], 'shear_strain'); label[k] = phi(ARGV[k + 1])
  do for [c = 1:3] { c_m[3 * (k - 1) + c] = col(ARGV[k + 1], word(components, c)); c_e[3 * (k - 1) + c] = col(ARGV[k + 1], word(components, c) . '_err') }
}
do for [pass = 1:2] {
  if (pass == 1) { set terminal pdfcairo size 7.5in,2.9in; set output stem . '.pdf' }
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,580; set output stem . '.png' }
  set multiplot layout 1,n
  do for [k = 1:n] {
    f = ARGV[k + 1]
    set title sprintf('{/Symbol f} = %s, e = 0.9', label[k])
    plot for [c = 1:3] f using (column(c_x[k])):(column(c_m[3 * (k - 1) + c])):(column(c_e[3 * (k - 1) + c])) \
           with yerrorlines ls c pt 0 title sprintf('{/Symbol y}_{%s}', word(components, c)[5:6]), \
         0 with lines lc rgb 'black' lw 0.5 notitle
  }
  unset multiplot
  unset output
}
