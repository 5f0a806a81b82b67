% Gripper: two balls change rooms, one each way (macrogen suggest tests).
#const timemax = 12.
time(0..timemax).
room(a). room(b).
ball(1). ball(2).
hand(left). hand(right).
at_robby(a,0).
at_ball(1,a,0). at_ball(2,b,0).
empty(left,0). empty(right,0).
goal_at(1,b). goal_at(2,a).
