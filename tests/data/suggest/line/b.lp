#const timemax = 12.
time(0..timemax).
cell(1..6). package(p). package(q).
cart(2,0). empty(0).
at(p,2,0). at(q,6,0).
goal(p,5). goal(q,3).
