# The experiment, simulated: Fig. 1b, the mean flow v_x(s) and the local strain rate across the
# channel (s: distance from the rough wall's plate), and Fig. 1c, the number density across it,
# sheared (rough wall) and unsheared (both walls smooth).
#   gnuplot -c exp_fig1.gp STEM PROFILE-SHEARED PROFILE-UNSHEARED DENSITY-SHEARED DENSITY-UNSHEARED
stem = ARG1
load 'figures/common.gp'
set terminal pdfcairo size 7.5in,2.9in
set output stem . '.pdf'
profile = ARG2; density_sheared = ARG4; density_unsheared = ARG5
c_s = col(profile, 's'); c_v = col(profile, 'vx'); c_ve = col(profile, 'vx_err'); c_g = col(profile, 'strain_rate')
d_s = col(density_sheared, 's'); d_n = col(density_sheared, 'density'); u_s = col(density_unsheared, 's'); u_n = col(density_unsheared, 'density')
do for [pass = 1:2] {
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,580; set output stem . '.png' }
  set multiplot layout 1,2
  set title '(b) mean flow and strain rate'
  set xlabel 's / d (from the rough wall)'
  set ylabel 'v_x / (g d)^{1/2}'
  set y2label 'd v_x / ds'
  set ytics nomirror
  set y2tics
  set key top left
  plot profile using (column(c_s)):(column(c_v)):(column(c_ve)) with yerrorlines ls 1 title 'v_x', \
       profile using (column(c_s)):(column(c_g)) axes x1y2 with linespoints ls 2 title 'strain rate'
  unset y2tics; unset y2label; set ytics mirror
  set title '(c) number density'
  set ylabel 'spheres per frame and per d of s'
  set xrange [0:8]
  set key top right
  do for [p in "1.57 2.54 3.49 4.48"] { set arrow from real(p), graph 0 to real(p), graph 1 nohead lc rgb '#999999' dt 2 }
  plot density_sheared using (column(d_s)):(column(d_n)) with lines ls 1 title 'rough wall, driven', \
       density_unsheared using (column(u_s)):(column(u_n)) with lines ls 2 title 'smooth walls, at rest'
  unset arrow
  unset xrange
  unset multiplot
  unset output
}
