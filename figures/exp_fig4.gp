# The experiment, simulated: the symbols of Fig. 4, the mean squared displacement per direction in
# the layers at 1.5 and 4.5 d from the rough wall, by the experiment's tracking (a particle counted
# only while it stays in its layer; x less the layer's mean flow), against the layer's strain.
#   gnuplot -c exp_fig4.gp STEM MSD-LAYER-1 MSD-LAYER-4
stem = ARG1
load 'figures/common.gp'
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'γ̇t (the layer'."'".'s strain)'
set ylabel '<{/Symbol D}r_a^2> / d^2'
set key top left
near = ARG2; far = ARG3
c_s = col(near, 'strain')
names = "msd_x msd_z msd_y"
array c[3]
do for [d = 1:3] { c[d] = col(near, word(names, d)) }
plot for [d = 1:3] near using (column(c_s)):(column(c[d])) with points ls d title sprintf('%s, s ≈ 1.5 d', word(names, d)), \
     for [d = 1:3] far using (column(c_s)):(column(c[d])) with points ls 10 + d title sprintf('%s, s ≈ 4.5 d', word(names, d)), \
     0.05 * x with lines lc rgb 'black' dt 2 title 'slope 1'
unset output
eval png_copy
