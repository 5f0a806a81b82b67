% Gripper: the robot starts in room a, the balls wait in room b and go to room a.
#const timemax = 12.
time(0..timemax).
room(a). room(b).
ball(1). ball(2). ball(3).
hand(left). hand(right).
at_robby(a,0).
at_ball(1,b,0). at_ball(2,b,0). at_ball(3,b,0).
empty(left,0). empty(right,0).
goal_at(1,a). goal_at(2,a). goal_at(3,a).
