# Collisions per second (top) and memory per sphere (bottom) against N (log axis) from
# bench/engine.sh's table, whose columns are read by name from its header row: one column of
# panels per packing fraction, lines for elastic/sheared and observers off/on/on2, error bars the
# min-max of the repeats.
#   gnuplot -c bench/engine.gp TABLE STEM
table = ARG1
stem = ARG2
# awk over the table's rows, c["name"] the index of each column: ACTION on the header row, then PROGRAM
rows(action, program) = sprintf("awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; %s next } %s' '%s'", action, program, table)
phis = system(rows('', '{ print $c["phi"] }') . " | sort -u | tr '\\n' ' '")
cpu = system(sprintf("sed -n '1s/.*cpu: //p' '%s'", table))
n = words(phis)
# the header row and the rows of one (phi, restitution, observers), for plots by column name
select(p, e, o) = '< ' . rows('print;', sprintf('$c["phi"] == "%s" && $c["restitution"] == "%s" && $c["observers"] == "%s"', p, e, o))
set logscale x
set xlabel 'N'
set grid back lc rgb '#dddddd'
set key bottom left box opaque
do for [pass = 1:2] {
  if (pass == 1) { set terminal pdfcairo enhanced color font 'Helvetica,9' size 8in,5.5in linewidth 1.5; set output stem . '.pdf' }
  if (pass == 2) { set terminal pngcairo enhanced color font 'Helvetica,10' size 1500,1000 linewidth 1.5; set output stem . '.png' }
  set multiplot layout 2, n title 'edsim throughput, one run at a time: ' . cpu
  set ylabel 'collisions per second'
  set format y '%.1t{/Symbol \264}10^{%T}'
  unset logscale y
  set yrange [0:*]
  do for [k = 1:n] {
    p = word(phis, k)
    set title sprintf('{/Symbol f} = %s', p)
    plot select(p, '1.0', 'off') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#1b63a5' pt 7 title 'elastic, engine alone', \
         select(p, '0.9', 'off') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#c2410c' pt 5 title 'sheared e = 0.9, engine alone', \
         select(p, '1.0', 'on') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#1b63a5' pt 6 dt 2 title 'elastic, observers on', \
         select(p, '0.9', 'on') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#c2410c' pt 4 dt 2 title 'sheared, observers on', \
         select(p, '1.0', 'on2') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#1b63a5' pt 8 dt 3 title 'elastic, observers on, sums on a 2nd thread', \
         select(p, '0.9', 'on2') using 'N':'collisions_per_s_median':'collisions_per_s_min':'collisions_per_s_max' with yerrorlines lc rgb '#c2410c' pt 10 dt 3 title 'sheared, observers on, sums on a 2nd thread'
  }
  set ylabel 'bytes per sphere (peak RSS increment)'
  set logscale y
  set format y '10^{%L}'
  set yrange [*:*]
  do for [k = 1:n] {
    p = word(phis, k)
    set title sprintf('{/Symbol f} = %s: memory', p)
    plot select(p, '1.0', 'off') using 'N':'bytes_per_particle' with linespoints lc rgb '#1b63a5' pt 7 title 'elastic, engine alone', \
         select(p, '0.9', 'off') using 'N':'bytes_per_particle' with linespoints lc rgb '#c2410c' pt 5 title 'sheared, engine alone', \
         select(p, '1.0', 'on') using 'N':'bytes_per_particle' with linespoints lc rgb '#1b63a5' pt 6 dt 2 title 'elastic, observers on', \
         select(p, '0.9', 'on') using 'N':'bytes_per_particle' with linespoints lc rgb '#c2410c' pt 4 dt 2 title 'sheared, observers on', \
         select(p, '1.0', 'on2') using 'N':'bytes_per_particle' with linespoints lc rgb '#1b63a5' pt 8 dt 3 title 'elastic, observers on, 2 threads', \
         select(p, '0.9', 'on2') using 'N':'bytes_per_particle' with linespoints lc rgb '#c2410c' pt 10 dt 3 title 'sheared, observers on, 2 threads'
  }
  unset multiplot
  unset output
}
