# Cost against error: for each quantity a figure rests on, its statistical error (filled) and its
# distance to the reference (open) against the CPU seconds of the run, one colour per N.
#   gnuplot -c cost_error.gp STEM COST_ERROR_TABLE
stem = ARG1
load 'figures/common.gp'
table = ARGV[2]
# The plots read awk's output, which has no header row (the table's own is skipped by `rows++`).
set datafile nocolumnheaders
# the size and length ladders only (the correlator comparison is a table in the report)
quantities = system(sprintf("awk -F'\\t' '!/^#/ && rows++ && $2 !~ /^correlators/ { print $6 }' '%s' | awk '!seen[$0]++' | tr '\\n' ' '", table))
sizes = system(sprintf("awk -F'\\t' '!/^#/ && rows++ { print $3 }' '%s' | sort -n -u | tr '\\n' ' '", table))
nq = words(quantities)
# rows of one quantity and one N: cpu_s, error, distance
rows(q, n) = sprintf("< awk -F'\\t' '!/^#/ && rows++ && $2 !~ /^correlators/ && $6 == \"%s\" && $3 == \"%s\" { print $5, $8, $9 }' '%s'", q, n, table)
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'CPU seconds'
set ylabel 'error'
set key top right font ',8'
do for [pass = 1:2] {
  if (pass == 1) { set terminal pdfcairo size 7.5in,5in; set output stem . '.pdf' }
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,1000; set output stem . '.png' }
  set multiplot layout 2,(nq + 1) / 2
  do for [k = 1:nq] {
    q = word(quantities, k)
    set title q noenhanced
    plot for [j = 1:words(sizes)] rows(q, word(sizes, j)) using 1:2 with linespoints ls j title 'N = ' . word(sizes, j) . ' error', \
         for [j = 1:words(sizes)] rows(q, word(sizes, j)) using 1:3 with points ls 10 + j title 'distance'
  }
  unset multiplot
  unset output
}
