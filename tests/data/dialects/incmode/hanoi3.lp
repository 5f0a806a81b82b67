% three disks on peg a, to peg c: the optimum is 2^3 - 1 = 7 moves
peg(a;b;c).
disk(1..3).
init_on(1..3,a).
goal_on(1..3,c).
