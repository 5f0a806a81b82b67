#const timemax = 12.
time(0..timemax).
cell(1..6). package(p). package(q).
cart(1,0). empty(0).
at(p,1,0). at(q,4,0).
goal(p,4). goal(q,1).
