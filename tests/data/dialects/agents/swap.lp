% two robots in a corridor of 3 by 2 swap their ends: 4 steps, each robot moving in some
node(1..3,1..2).
robot(1;2).
init(1,1,1). init(2,3,1).
goal(1,3,1). goal(2,1,1).
