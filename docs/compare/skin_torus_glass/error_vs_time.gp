# Written by pivol compare; run `gnuplot error_vs_time.gp` here to redraw.
set terminal pngcairo size 960,600 font 'DejaVu Sans,11'
if (!exists('out')) out = 'error_vs_time.png'
set output out
set datafile separator ','
set logscale xy
set grid
set key outside right
set xlabel 'time to image: preparation + rendering (s)'
set ylabel 'relative MSE against the reference (epsilon 0.01)'
set title 'error against time: scenes/skin_torus_glass.json' noenhanced
plot 'results.csv' skip 1 using (strcol(1) eq 'direct' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'direct' noenhanced, \
     'results.csv' skip 1 using (strcol(1) eq 'pi-wkb' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'pi-wkb' noenhanced, \
     'results.csv' skip 1 using (strcol(1) eq 'hybrid' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'hybrid' noenhanced, \
     'results.csv' skip 1 using (strcol(1) eq 'mc-diffusion' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'mc-diffusion' noenhanced, \
     'results.csv' skip 1 using (strcol(1) eq 'volpath' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'volpath' noenhanced, \
     'results.csv' skip 1 using (strcol(1) eq 'mc-raymarch' ? $5 : 1/0):9 with linespoints lw 2 pt 7 title 'mc-raymarch' noenhanced, \
     4.777423e-03 with lines dt 2 lc 'gray40' title 'noise of the reference'
