# tcbench report plot; render with: gnuplot curve_fig1a-reading-B.gp
set terminal svg size 800,420 noenhanced font 'sans,12' background rgb 'white'
set output 'curve_fig1a-reading-B.svg'
set encoding utf8
set grid
set title 'fig1a-reading-B'
set xlabel 'c'
set ylabel 'horizon_b'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'curve_fig1a-reading-B.dat' index 0 using 1:2 with linespoints title 'horizon_b'
unset output
