# The experiment, simulated: Fig. 2, psi averaged over x and z in the layers 1..4 d from the rough
# wall: (a) by the experiment's method (displacements over the time the layer's mean flow moves
# 0.1 d, centroid noise d/20; symbols) and the true instantaneous psi of the same particles (lines),
# against the strain; (b) the same, |psi| on a log scale; (c) the unsheared channel (smooth walls,
# at rest) against time.
#   gnuplot -c exp_fig2.gp STEM then, for each layer 1..4: PSI-NOISY PSI-UNSHEARED
stem = ARG1
load 'figures/common.gp'
set terminal pdfcairo size 7.5in,2.7in
set output stem . '.pdf'
array noisy[4]; array still[4]
do for [k = 1:4] { noisy[k] = ARGV[2 * k]; still[k] = ARGV[2 * k + 1] }
c_s = col(noisy[1], 'strain'); c_t = col(still[1], 't')
c_m = col(noisy[1], 'psi_xz'); c_me = col(noisy[1], 'psi_xz_err'); c_true = col(noisy[1], 'true_psi_xz')
u_m = col(still[1], 'true_psi_xz'); u_d = col(still[1], 'psi_xz')
layers = "1.5 2.5 3.5 4.5"
do for [pass = 1:2] {
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,540; set output stem . '.png' }
  set multiplot layout 1,3
  set xlabel 'γ̇t (the layer'."'".'s strain)'
  set title '(a) sheared: method (symbols), true (lines)'
  set ylabel '{/Symbol y}'
  set xrange [0:0.5]
  set key top right
  plot for [k = 1:4] noisy[k] using (column(c_s)):(column(c_m)):(column(c_me)) with yerrorbars ls k title sprintf('s ≈ %s d', word(layers, k)), \
       for [k = 1:4] noisy[k] using (column(c_s)):(column(c_true)) with lines ls k notitle, 0 with lines lc rgb 'black' notitle
  set title '(b) sheared, |{/Symbol y}|'
  set logscale y
  set format y '10^{%L}'
  set yrange [1e-3:1.2]
  plot for [k = 1:4] noisy[k] using (column(c_s)):(abs(column(c_m))) with points ls k title sprintf('s ≈ %s d', word(layers, k)), \
       for [k = 1:4] noisy[k] using (column(c_s)):(abs(column(c_true))) with lines ls k notitle
  unset logscale y; set format y '%g'; unset yrange
  set title '(c) unsheared (smooth walls): true (lines), method (symbols)'
  set xlabel 't / (d/g)^{1/2}'
  set xrange [0:0.5]
  plot for [k = 1:4] still[k] using (column(c_t)):(column(u_m)) with lines ls k title sprintf('s ≈ %s d', word(layers, k)), \
       for [k = 1:4] still[k] using (column(c_t)):(column(u_d)) with points ls k notitle, 0 with lines lc rgb 'black' notitle
  unset xrange
  unset multiplot
  unset output
}
