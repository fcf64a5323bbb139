# tcbench report plot; render with: gnuplot figure-fig3-N10_states.gp
set terminal svg size 800,1040 noenhanced font 'sans,12' background rgb 'white'
set output 'figure-fig3-N10_states.svg'
set encoding utf8
set grid
set multiplot layout 4,1 title 'orbital: closed-loop states, N = 10, initial state 0'
set title 'x1'
set xlabel 'k'
set ylabel 'x1'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'figure-fig3-N10_states.dat' index 0 using 1:2 with lines title 'none', \
     'figure-fig3-N10_states.dat' index 1 using 1:2 with lines title 'avi', \
     'figure-fig3-N10_states.dat' index 2 using 1:2 with lines title 'bounds'
set title 'x2'
set xlabel 'k'
set ylabel 'x2'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig3-N10_states.dat' index 3 using 1:2 with lines title 'none', \
     'figure-fig3-N10_states.dat' index 4 using 1:2 with lines title 'avi', \
     'figure-fig3-N10_states.dat' index 5 using 1:2 with lines title 'bounds'
set title 'x3'
set xlabel 'k'
set ylabel 'x3'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig3-N10_states.dat' index 6 using 1:2 with lines title 'none', \
     'figure-fig3-N10_states.dat' index 7 using 1:2 with lines title 'avi', \
     'figure-fig3-N10_states.dat' index 8 using 1:2 with lines title 'bounds'
set title 'x4'
set xlabel 'k'
set ylabel 'x4'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig3-N10_states.dat' index 9 using 1:2 with lines title 'none', \
     'figure-fig3-N10_states.dat' index 10 using 1:2 with lines title 'avi', \
     'figure-fig3-N10_states.dat' index 11 using 1:2 with lines title 'bounds'
unset multiplot
unset output
