% two balls from room a to room b with two grippers: 5 steps
#const timemax = 8.
time(0..timemax).
room(a;b). ball(b1;b2). gripper(left;right).
at_robby(a,0). at(b1,a,0). at(b2,a,0). free(left,0). free(right,0).
goal_at(b1,b). goal_at(b2,b).
