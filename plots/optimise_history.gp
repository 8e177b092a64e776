# floqtrack — convergence of an optimisation.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/opt'; term='png'; outfile='out/opt/optimise_history.png'" plots/optimise_history.gp
#
# optimise_history.csv: evaluation, phase (0 global search, 1.. local searches), the variables,
# objective, best_objective (the best feasible value so far), constraints, feasible. Every
# evaluation is a point (grey where infeasible), the best so far a line.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/optimise_history." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set datafile missing ""
set title title noenhanced
set grid xtics ytics lc rgb "#dddddd"
set xlabel "evaluation"
set ylabel "objective"
set key outside right top vertical
h = dir . "/optimise_history.csv"
plot h using "evaluation":(column("feasible") == 1 && column("phase") == 0 ? column("objective") : NaN) \
         with points pt 7 ps 0.7 lc rgb "#6a9fd0" title "global search", \
     h using "evaluation":(column("feasible") == 1 && column("phase") > 0 ? column("objective") : NaN) \
         with points pt 7 ps 0.7 lc rgb "#e08030" title "local search", \
     h using "evaluation":(column("feasible") == 0 ? column("objective") : NaN) \
         with points pt 6 ps 0.7 lc rgb "#a0a0a0" title "infeasible", \
     h using "evaluation":"best_objective" with steps lw 2.5 lc rgb "#202020" title "best so far"
