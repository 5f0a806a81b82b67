% from cell 1 to cell 4: hop(3) ; right(4), 2 steps
#const timemax = 4.
time(0..timemax).
cell(1..4). odd(1;3).
at(1,0).
goal(4).
