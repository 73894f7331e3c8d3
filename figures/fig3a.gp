# Fig. 3a (and the methods' FCC against compressed starts): psi(t) of elastic spheres at equilibrium, |psi| on log axes (open symbols where psi < 0),
# the fitted tail and the t^(-3/2) line.  gnuplot -c fig3a.gp STEM VACF... FIT_TAIL...
# (the vacf tables first, then the tail fits of the same runs in the same order).
stem = ARG1
load 'figures/common.gp'
n = (ARGC - 1) / 2
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 't / {/Symbol t}    ({/Symbol t} = d (m/k_BT)^{1/2})'
set ylabel '|{/Symbol y}(t)|'
set yrange [1e-5:1.5]
set xrange [0.004:30]
set key bottom left
set title 'Elastic spheres at rest: filled {/Symbol y} > 0, open {/Symbol y} < 0 (points > 2 errors from 0)'
# A t^(-3/2) guide through the first run's tail fit at the window's start.
fit1 = ARGV[n + 2]
t0 = field(fit1, 't_min')
a0 = field(fit1, 'A') * t0 ** (-field(fit1, 'alpha'))
guide(t) = a0 * (t / t0) ** (-1.5)
# Column numbers and fit parameters are looked up once here, not per data row.
array c_psi[n]; array c_err[n]; array label[n]; array t1[n]; array t2[n]; array amplitude[n]; array alpha[n]
do for [k = 1:n] {
  c_psi[k] = col(ARGV[k + 1], 'psi'); c_err[k] = col(ARGV[k + 1], 'psi_err')
  label[k] = phi(ARGV[k + 1]) . '  (' . run_of(ARGV[k + 1]) . ')'
  f = ARGV[n + k + 1]
  t1[k] = field(f, 't_min'); t2[k] = field(f, 't_max'); amplitude[k] = field(f, 'A'); alpha[k] = field(f, 'alpha')
}
psi(k) = column(c_psi[k])
err(k) = column(c_err[k])
plot for [k = 1:n] ARGV[k + 1] using 1:(psi(k) > 2 * err(k) ? psi(k) : NaN):(err(k)) \
       with yerrorbars ls k title sprintf('{/Symbol f} = %s', label[k]), \
     for [k = 1:n] ARGV[k + 1] using 1:(-psi(k) > 2 * err(k) ? -psi(k) : NaN):(err(k)) with yerrorbars ls 10 + k notitle, \
     for [k = 1:n] (x >= t1[k] && x <= t2[k] ? amplitude[k] * x ** (-alpha[k]) : NaN) \
       with lines ls k dt 2 title sprintf('fit |{/Symbol y}| ∝ t^{-%.2f}', alpha[k]), \
     guide(x) with lines lc rgb 'black' dt 1 lw 1 title 't^{-3/2}'
eval png_copy
