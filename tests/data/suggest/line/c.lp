#const timemax = 12.
time(0..timemax).
cell(1..6). package(p).
cart(6,0). empty(0).
at(p,6,0).
goal(p,3).
