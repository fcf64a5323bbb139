# tcbench report plot; render with: gnuplot figure-fig2-N10_inputs.gp
set terminal svg size 800,720 noenhanced font 'sans,12' background rgb 'white'
set output 'figure-fig2-N10_inputs.svg'
set encoding utf8
set grid
set multiplot layout 2,1 title 'orbital: closed-loop inputs, N = 10, initial state 0'
set title 'u1'
set xlabel 'k'
set ylabel 'u1'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set key top right vertical box
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N10_inputs.dat' index 0 using 1:2 with steps title 'avi-tol0.9', \
     'figure-fig2-N10_inputs.dat' index 1 using 1:2 with steps title 'avi-tol0.5', \
     'figure-fig2-N10_inputs.dat' index 2 using 1:2 with steps title 'avi-tol0.1', \
     'figure-fig2-N10_inputs.dat' index 3 using 1:2 with steps title 'avi', \
     'figure-fig2-N10_inputs.dat' index 4 using 1:2 with steps title 'bounds'
set title 'u2'
set xlabel 'k'
set ylabel 'u2'
unset logscale y
set autoscale fix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
unset key
set xtics autofreq
set autoscale xfix
plot 'figure-fig2-N10_inputs.dat' index 5 using 1:2 with steps title 'avi-tol0.9', \
     'figure-fig2-N10_inputs.dat' index 6 using 1:2 with steps title 'avi-tol0.5', \
     'figure-fig2-N10_inputs.dat' index 7 using 1:2 with steps title 'avi-tol0.1', \
     'figure-fig2-N10_inputs.dat' index 8 using 1:2 with steps title 'avi', \
     'figure-fig2-N10_inputs.dat' index 9 using 1:2 with steps title 'bounds'
unset multiplot
unset output
