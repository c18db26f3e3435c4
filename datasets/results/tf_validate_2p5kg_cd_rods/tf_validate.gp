set terminal pngcairo size 1000,600 enhanced font 'Sans,11'
set output 'datasets/results/tf_validate_2p5kg_cd_rods/tf_validate.png'
set datafile separator ','
set key top right
set grid
set title 'ZMP per end-effector force, fixed base, chirp 1-100 Hz, cd arm, 2.50 kg'
set xlabel 'frequency (Hz)'
set ylabel '|x_{zmp} / F_x| (dB re 1 m/N)'
set logscale x
plot 'datasets/results/tf_validate_2p5kg_cd_rods/tf_validate.csv' using 1:2 with lines lw 2 title 'simulated (MuJoCo contact ZMP)', 'datasets/results/tf_validate_2p5kg_cd_rods/tf_validate.csv' using 3:4 with lines lw 2 title 'G(s), core reduced model'
