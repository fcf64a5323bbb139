# tcbench report plot; render with: gnuplot curve_ka-seed-vbar50.gp
set terminal svg size 800,420 noenhanced font 'sans,12' background rgb 'white'
set output 'curve_ka-seed-vbar50.svg'
set encoding utf8
set grid
set title 'ka-seed-vbar50'
set xlabel 'tail'
set ylabel 'horizon'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'curve_ka-seed-vbar50.dat' index 0 using 1:2 with linespoints title 'horizon'
unset output
