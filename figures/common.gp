# Shared by every figure script, which sets `stem = ARG1` (the output path without extension) and
# then loads this file (a loaded file does not see the caller's arguments).
# Columns are found by name in the table's header row (the first line after the '#' notes), never
# by position; `set datafile columnheaders` makes every plot skip that row.
set datafile columnheaders

# col(file, name): the 1-based column number of `name`; field(file, name): its value in the first row.
awk_find = "!/^#/ && !rows++ { for (i = 1; i <= NF; i++) if ($i == n) k = i; next }"
col(f, name) = int(system(sprintf("awk -F'\t' -v n='%s' '%s END { print k + 0 }' '%s'", name, awk_find, f)))
field(f, name) = real(system(sprintf("awk -F'\t' -v n='%s' '%s !/^#/ && k { print $k; exit }' '%s'", name, awk_find, f)))
# row_value(file, set, name): column `name` of the row whose first column is `set` (tails.tsv).
row_value(f, set, name) = real(system(sprintf("awk -F'\t' -v n='%s' -v s='%s' '%s !/^#/ && $1 == s { print $k; exit }' '%s'", \
                                              name, set, awk_find, f)))
# phi(file): the packing fraction from the table's "# state point:" line, as the legend shows it.
phi(f) = system(sprintf("awk -F'phi = ' '/^# state point:/ { split($2, a, \",\"); printf \"%%.2f\", a[1]; exit }' '%s'", f))
# The run name from the file name: tables/vacf-sheared-050.tsv -> sheared-050.
run_of(f) = system(sprintf("basename '%s' .tsv | sed 's/^[a-z]*-//'", f))

# One look for every figure: PDF for the report, PNG for a quick look, the same plot in both.
pdf_terminal = "set terminal pdfcairo enhanced color font 'Helvetica,10' size 5.2in,3.6in linewidth 1.5"
png_terminal = "set terminal pngcairo enhanced color font 'Helvetica,10' size 1040,720 linewidth 1.5"

# After the plot: `eval png_copy` redraws it as PNG.
png_copy = png_terminal . "; set output stem . '.png'; replot; unset output"
eval pdf_terminal
set output stem . '.pdf'
set encoding utf8
set key box opaque samplen 2.5 spacing 1.15
set grid back lc rgb '#dddddd'
set style line 1 lc rgb '#1b63a5' pt 7 ps 0.6
set style line 2 lc rgb '#c2410c' pt 5 ps 0.6
set style line 3 lc rgb '#15803d' pt 9 ps 0.7
set style line 4 lc rgb '#7e22ce' pt 11 ps 0.7
set style line 5 lc rgb '#525252' pt 13 ps 0.7
# Open symbols of the same colours, for negative values shown by their magnitude.
do for [k = 1:5] { set style line 10 + k lc rgb word("#1b63a5 #c2410c #15803d #7e22ce #525252", k) pt (k == 1 ? 6 : k == 2 ? 4 : k == 3 ? 8 : k == 4 ? 10 : 12) ps 0.6 }
