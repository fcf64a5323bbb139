# tcbench report plot; render with: gnuplot cost-ratio_orbital.gp
set terminal svg size 800,420 noenhanced font 'sans,12' background rgb 'white'
set output 'cost-ratio_orbital.svg'
set encoding utf8
set grid
set title 'orbital: cost ratio against horizon (median over initial states)'
set xlabel 'horizon N'
set ylabel 'closed-loop cost / V_inf - 1'
set logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'cost-ratio_orbital.dat' index 0 using 1:2 with linespoints title 'none *', \
     'cost-ratio_orbital.dat' index 1 using 1:2 with linespoints title 'lqr', \
     'cost-ratio_orbital.dat' index 2 using 1:2 with linespoints title 'lqr-tail *', \
     'cost-ratio_orbital.dat' index 3 using 1:2 with linespoints title 'adp-pi', \
     'cost-ratio_orbital.dat' index 4 using 1:2 with linespoints title 'avi', \
     'cost-ratio_orbital.dat' index 5 using 1:2 with linespoints title 'avi-seed2', \
     'cost-ratio_orbital.dat' index 6 using 1:2 with linespoints title 'avi-seed3', \
     'cost-ratio_orbital.dat' index 7 using 1:2 with linespoints title 'avi-seed4', \
     'cost-ratio_orbital.dat' index 8 using 1:2 with linespoints title 'avi-seed5', \
     'cost-ratio_orbital.dat' index 9 using 1:2 with linespoints title 'avi-tol0.9', \
     'cost-ratio_orbital.dat' index 10 using 1:2 with linespoints title 'avi-tol0.5', \
     'cost-ratio_orbital.dat' index 11 using 1:2 with linespoints title 'avi-tol0.1'
unset output
