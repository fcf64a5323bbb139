# tcbench report plot; render with: gnuplot min-horizon_orbital.gp
set terminal svg size 800,420 noenhanced font 'sans,12' background rgb 'white'
set output 'min-horizon_orbital.svg'
set encoding utf8
set grid
set title 'orbital: minimal horizons'
unset xlabel
set ylabel 'minimal horizon N'
set logscale y
set autoscale fix
set offsets 0, 0, graph 0.05, graph 0.05
set key outside right top vertical box
set xtics rotate by -35 left ('none' 0, 'lqr' 1, 'lqr-tail' 2, 'adp-pi' 3, 'avi' 4, 'avi-seed2' 5, 'avi-seed3' 6, 'avi-seed4' 7, 'avi-seed5' 8, 'avi-tol0.9' 9, 'avi-tol0.5' 10, 'avi-tol0.1' 11)
set xrange [-0.5:11.5]
plot 'min-horizon_orbital.dat' index 0 using 1:2 with points pointsize 1.5 title 'theoretical (certificate)', \
     'min-horizon_orbital.dat' index 1 using 1:2 with points pointsize 1.5 title 'empirical'
unset output
