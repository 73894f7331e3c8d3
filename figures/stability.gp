# The stability map of sheared runs: restitution e against packing fraction, one panel without and
# one with the TC model, one symbol per verdict (study/stability.py says how each is decided).
#   gnuplot -c stability.gp STEM STABILITY_TABLE
stem = ARG1
load 'figures/common.gp'
table = ARGV[2]
verdicts = "steady clustered ordered collapse overlap failed banded"
colours = "#15803d #c2410c #7e22ce #b91c1c #000000 #525252 #0369a1"
points = "7 5 9 11 13 3 15"
tc_max = real(system(sprintf("awk -F'\t' -v k=%d '!/^#/ && rows++ && $k + 0 > m + 0 { m = $k } END { print m + 0 }' '%s'", col(table, 'tc_time'), table)))
c_e = col(table, 'restitution'); c_phi = col(table, 'packing_fraction'); c_tc = col(table, 'tc_time'); c_code = col(table, 'code')
set terminal pdfcairo size 7.5in,3.4in
set output stem . '.pdf'
set xlabel 'restitution e'
set ylabel 'packing fraction {/Symbol f}'
set xrange [0.2:1.05]
set yrange [0.05:0.67]
set key outside right top
# one series per verdict, selected by its code, so that the key lists what each symbol means
pick(code, tc_on) = (column(c_code) == code && (column(c_tc) > 0) == tc_on) ? column(c_phi) : NaN
do for [pass = 1:2] {
  if (pass == 2) { eval png_terminal; set terminal pngcairo size 1500,680; set output stem . '.png' }
  set multiplot layout 1,2
  do for [tc_on = 0:1] {
    set title (tc_on ? sprintf('with the TC model (t_c = %g)', tc_max) : 'without the TC model')
    if (tc_on == 0) { unset key } else { set key outside right top }
    plot for [v = 1:words(verdicts)] table using (column(c_e)):(pick(v - 1, tc_on)) with points \
         pt int(word(points, v)) ps 1.6 lc rgb word(colours, v) title word(verdicts, v)
  }
  unset multiplot
  unset output
}
