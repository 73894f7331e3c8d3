# Collisions per second (top) and memory per sphere (bottom) against N (log axis) from
# bench/engine.sh's table: one column per packing fraction, lines for elastic/sheared and
# observers off/on, error bars the min-max of the repeats.
#   gnuplot -c bench/engine.gp TABLE STEM
table = ARG1
stem = ARG2
phis = system(sprintf("awk '!/^#/ { print $2 }' '%s' | sort -u | tr '\\n' ' '", table))
cpu = system(sprintf("sed -n '1s/.*cpu: //p' '%s'", table))
n = words(phis)
# rows of one (phi, case, observers): N, median, min, max, bytes per particle
select(p, e, o) = sprintf("< awk '!/^#/ && $2 == \"%s\" && $3 == \"%s\" && $5 == \"%s\" { print $1, $6, $7, $8, $10 }' '%s'", p, e, o, table)
set logscale x
set xlabel 'N'
set grid back lc rgb '#dddddd'
set key bottom left box opaque
do for [pass = 1:2] {
  if (pass == 1) { set terminal pdfcairo enhanced color font 'Helvetica,9' size 8in,5.5in linewidth 1.5; set output stem . '.pdf' }
  if (pass == 2) { set terminal pngcairo enhanced color font 'Helvetica,10' size 1500,1000 linewidth 1.5; set output stem . '.png' }
  set multiplot layout 2, n title 'edsim throughput, one core: ' . cpu
  set ylabel 'collisions per second'
  set format y '%.1t{/Symbol \264}10^{%T}'
  unset logscale y
  set yrange [0:*]
  do for [k = 1:n] {
    p = word(phis, k)
    set title sprintf('{/Symbol f} = %s', p)
    plot select(p, '1.0', 'off') using 1:2:3:4 with yerrorlines lc rgb '#1b63a5' pt 7 title 'elastic, engine alone', \
         select(p, '0.9', 'off') using 1:2:3:4 with yerrorlines lc rgb '#c2410c' pt 5 title 'sheared e = 0.9, engine alone', \
         select(p, '1.0', 'on') using 1:2:3:4 with yerrorlines lc rgb '#1b63a5' pt 6 dt 2 title 'elastic, observers on', \
         select(p, '0.9', 'on') using 1:2:3:4 with yerrorlines lc rgb '#c2410c' pt 4 dt 2 title 'sheared, observers on'
  }
  set ylabel 'bytes per sphere (peak RSS increment)'
  set logscale y
  set format y '10^{%L}'
  set yrange [*:*]
  do for [k = 1:n] {
    p = word(phis, k)
    set title sprintf('{/Symbol f} = %s: memory', p)
    plot select(p, '1.0', 'off') using 1:5 with linespoints lc rgb '#1b63a5' pt 7 title 'elastic, engine alone', \
         select(p, '0.9', 'off') using 1:5 with linespoints lc rgb '#c2410c' pt 5 title 'sheared, engine alone', \
         select(p, '1.0', 'on') using 1:5 with linespoints lc rgb '#1b63a5' pt 6 dt 2 title 'elastic, observers on', \
         select(p, '0.9', 'on') using 1:5 with linespoints lc rgb '#c2410c' pt 4 dt 2 title 'sheared, observers on'
  }
  unset multiplot
  unset output
}
