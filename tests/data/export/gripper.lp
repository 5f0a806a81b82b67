% Gripper (own encoding, for the export's tests): a robot with grippers carries balls
% between rooms; one action per step.
{ move(From,To,T) } :- room(From), room(To), From != To, at_robby(From,T), time(T), T < timemax.
{ pick(B,R,G,T) } :- ball(B), room(R), gripper(G), at(B,R,T), at_robby(R,T), free(G,T),
    time(T), T < timemax.
{ drop(B,R,G,T) } :- ball(B), room(R), gripper(G), carry(B,G,T), at_robby(R,T),
    time(T), T < timemax.

at_robby(To,T+1) :- move(From,To,T).
carry(B,G,T+1) :- pick(B,R,G,T).
at(B,R,T+1) :- drop(B,R,G,T).
free(G,T+1) :- drop(B,R,G,T).

at_robby(R,T+1) :- at_robby(R,T), time(T), T < timemax, not move(R,_,T).
at(B,R,T+1) :- at(B,R,T), time(T), T < timemax, not pick(B,R,_,T).
free(G,T+1) :- free(G,T), time(T), T < timemax, not pick(_,_,G,T).
carry(B,G,T+1) :- carry(B,G,T), time(T), T < timemax, not drop(B,_,G,T).

:- time(T), #count{ A,B : move(A,B,T); B,R,G : pick(B,R,G,T); B,R,G : drop(B,R,G,T) } > 1.

:- goal_at(B,R), not at(B,R,timemax).
