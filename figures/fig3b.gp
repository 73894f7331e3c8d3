# Fig. 3b: psi of sheared inelastic spheres against the strain (shear rate x t) on log axes, with
# guide lines of slope -5/2, -7/2, -15/4 and the exponential fits.
#   gnuplot -c fig3b.gp STEM VACF... FIT_EXP...  (vacf tables, then their exponential fits, same order)
stem = ARG1
load 'figures/common.gp'
n = (ARGC - 1) / 2
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'γ̇t  (strain; γ̇ = shear rate)'
set ylabel '{/Symbol y}(t)'
set yrange [1e-4:1.5]
set xrange [0.004:30]
set key bottom left
set title 'Sheared inelastic spheres, e = 0.9 (open symbols: {/Symbol y} < 0; points > 2 errors from 0)'
# Guide lines through the first run's psi where it first falls below 0.1 (the start of its tail).
first = ARGV[2]
anchor = system(sprintf("awk -F'\t' -v x=%d -v p=%d '!/^#/ && rows++ && $p < 0.1 { print $x, $p; exit }' '%s'", col(first, 'shear_strain'), col(first, 'psi'), first))
g0 = real(word(anchor, 1))
a0 = real(word(anchor, 2))
guide(g, slope) = g >= g0 && g <= g0 * 30 ? a0 * (g / g0) ** (-slope) : NaN
# Column numbers and fit parameters are looked up once here, not per data row.
array c_x[n]; array c_psi[n]; array c_err[n]; array label[n]; array t2[n]; array amplitude[n]; array tau[n]
do for [k = 1:n] {
  c_x[k] = col(ARGV[k + 1], 'shear_strain'); c_psi[k] = col(ARGV[k + 1], 'psi'); c_err[k] = col(ARGV[k + 1], 'psi_err')
  label[k] = phi(ARGV[k + 1])
  f = ARGV[n + k + 1]
  t2[k] = field(f, 't_max'); amplitude[k] = field(f, 'A'); tau[k] = field(f, 'tau')
}
psi(k) = column(c_psi[k])
err(k) = column(c_err[k])
plot for [k = 1:n] ARGV[k + 1] using (column(c_x[k])):(psi(k) > 2 * err(k) ? psi(k) : NaN):(err(k)) \
       with yerrorbars ls k title sprintf('{/Symbol f} = %s', label[k]), \
     for [k = 1:n] ARGV[k + 1] using (column(c_x[k])):(-psi(k) > 2 * err(k) ? -psi(k) : NaN):(err(k)) with yerrorbars ls 10 + k notitle, \
     for [k = 1:n] (x <= 1.5 * t2[k] ? amplitude[k] * exp(-x / tau[k]) : NaN) \
       with lines ls k dt 1 title sprintf('exp(-γ̇t / %.3f)', tau[k]), \
     guide(x, 2.5) with lines lc rgb 'black' dt 4 lw 1 title 'slope -5/2', \
     guide(x, 3.5) with lines lc rgb 'black' dt 3 lw 1 title 'slope -7/2', \
     guide(x, 3.75) with lines lc rgb 'black' dt 2 lw 1 title 'slope -15/4'
eval png_copy
