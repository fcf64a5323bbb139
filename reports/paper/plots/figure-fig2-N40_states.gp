# tcbench report plot; render with: gnuplot figure-fig2-N40_states.gp
set terminal svg size 800,1040 noenhanced font 'sans,12' background rgb 'white'
set output 'figure-fig2-N40_states.svg'
set encoding utf8
set grid
set multiplot layout 4,1 title 'orbital: closed-loop states, N = 40, initial state 0'
set title 'x1'
set xlabel 'k'
set ylabel 'x1'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N40_states.dat' index 0 using 1:2 with lines title 'avi-tol0.9', \
     'figure-fig2-N40_states.dat' index 1 using 1:2 with lines title 'avi-tol0.5', \
     'figure-fig2-N40_states.dat' index 2 using 1:2 with lines title 'avi-tol0.1', \
     'figure-fig2-N40_states.dat' index 3 using 1:2 with lines title 'avi', \
     'figure-fig2-N40_states.dat' index 4 using 1:2 with lines title 'bounds'
set title 'x2'
set xlabel 'k'
set ylabel 'x2'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N40_states.dat' index 5 using 1:2 with lines title 'avi-tol0.9', \
     'figure-fig2-N40_states.dat' index 6 using 1:2 with lines title 'avi-tol0.5', \
     'figure-fig2-N40_states.dat' index 7 using 1:2 with lines title 'avi-tol0.1', \
     'figure-fig2-N40_states.dat' index 8 using 1:2 with lines title 'avi', \
     'figure-fig2-N40_states.dat' index 9 using 1:2 with lines title 'bounds'
set title 'x3'
set xlabel 'k'
set ylabel 'x3'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N40_states.dat' index 10 using 1:2 with lines title 'avi-tol0.9', \
     'figure-fig2-N40_states.dat' index 11 using 1:2 with lines title 'avi-tol0.5', \
     'figure-fig2-N40_states.dat' index 12 using 1:2 with lines title 'avi-tol0.1', \
     'figure-fig2-N40_states.dat' index 13 using 1:2 with lines title 'avi', \
     'figure-fig2-N40_states.dat' index 14 using 1:2 with lines title 'bounds'
set title 'x4'
set xlabel 'k'
set ylabel 'x4'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N40_states.dat' index 15 using 1:2 with lines title 'avi-tol0.9', \
     'figure-fig2-N40_states.dat' index 16 using 1:2 with lines title 'avi-tol0.5', \
     'figure-fig2-N40_states.dat' index 17 using 1:2 with lines title 'avi-tol0.1', \
     'figure-fig2-N40_states.dat' index 18 using 1:2 with lines title 'avi', \
     'figure-fig2-N40_states.dat' index 19 using 1:2 with lines title 'bounds'
unset multiplot
unset output
