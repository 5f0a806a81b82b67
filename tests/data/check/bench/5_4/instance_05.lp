angles(0). angles(90). angles(180). angles(270).
#const granularity = 90 .
#const timemax = 10 .
time(0..timemax).
gripper(0). gripper(1).
link(1..5).
joint(1..4).
free(0,0). free(1,0).
hasAngle(1,0,0).
hasAngle(2,90,0).
hasAngle(3,270,0).
hasAngle(4,90,0).
hasAngle(5,90,0).
connected(1,1). connected(1,2).
connected(2,2). connected(2,3).
connected(3,3). connected(3,4).
connected(4,4). connected(4,5).
goal(1,270).
goal(2,0).
goal(3,270).
goal(4,90).
goal(5,90).
