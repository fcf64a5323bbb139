# tcbench report plot; render with: gnuplot curve_fig1b-harness.gp
set terminal svg size 800,420 noenhanced font 'sans,12' background rgb 'white'
set output 'curve_fig1b-harness.svg'
set encoding utf8
set grid
set title 'fig1b-harness'
set xlabel 'c'
set ylabel ''
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'curve_fig1b-harness.dat' index 0 using 1:2 with linespoints title 'horizon_a', \
     'curve_fig1b-harness.dat' index 1 using 1:2 with linespoints title 'horizon_b'
unset output
