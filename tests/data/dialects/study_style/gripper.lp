% A robot with two grippers carrying balls between rooms (own encoding, written for macrogen's
% tests in the conventions of the published study's SAES): the action at T reads the state at
% T and writes most effects at T+1 but one at T itself (`free(G,T) :- drop(..,T)`), the time
% guard `time(T), T < timemax+1`, the goal at timemax+1, registries with the step inside the
% term (`action(T, pick(B,R,G,T))`) and exactly one action per step by `#count{..} != 1`, a
% quantified delete through a `test/2` registry and an aggregate (`#count{Z : test(T,Z)} = 0`).

{move(R1,R2,T)} :- room(R1), room(R2), R1 != R2, at_robby(R1,T), time(T).
test(T, move(R1,R2,T)) :- move(R1,R2,T).
at_robby(R2,T+1) :- move(_,R2,T), T < timemax+1.
at_robby(R,T+1) :- at_robby(R,T), #count{Z : test(T,Z)} = 0, T < timemax+1.

{pick(B,R,G,T)} :- ball(B), room(R), gripper(G), at(B,R,T), at_robby(R,T), free(G,T), time(T).
carry(B,G,T+1) :- pick(B,_,G,T), T < timemax+1.

{drop(B,R,G,T)} :- ball(B), room(R), gripper(G), carry(B,G,T), at_robby(R,T), time(T).
at(B,R,T+1) :- drop(B,R,_,T), T < timemax+1.
free(G,T) :- drop(_,_,G,T), T < timemax+1.

action(T, move(R1,R2,T)) :- move(R1,R2,T).
action(T, pick(B,R,G,T)) :- pick(B,R,G,T).
action(T, drop(B,R,G,T)) :- drop(B,R,G,T).
:- time(T), #count{Z : action(T,Z)} != 1.

at(B,R,T+1) :- at(B,R,T), not pick(B,R,_,T), T < timemax+1.
free(G,T+1) :- free(G,T), not pick(_,_,G,T), T < timemax+1.
carry(B,G,T+1) :- carry(B,G,T), not drop(B,_,G,T), T < timemax+1.

:- goal_at(B,R), not at(B,R,timemax+1).
