% Blocks world with a hand (own encoding, for the export's tests): the four classical actions,
% `table` is no block; one action per step, registered by action/2.
{ pick_up(X,T) } :- block(X), clear(X,T), ontable(X,T), handempty(T), time(T), T < timemax.
{ put_down(X,T) } :- block(X), holding(X,T), time(T), T < timemax.
{ stack(X,Y,T) } :- block(X), block(Y), X != Y, holding(X,T), clear(Y,T), time(T), T < timemax.
{ unstack(X,Y,T) } :- block(X), block(Y), X != Y, on(X,Y,T), clear(X,T), handempty(T),
    time(T), T < timemax.

holding(X,T+1) :- pick_up(X,T).
holding(X,T+1) :- unstack(X,Y,T).
clear(Y,T+1) :- unstack(X,Y,T).
ontable(X,T+1) :- put_down(X,T).
clear(X,T+1) :- put_down(X,T).
clear(X,T+1) :- stack(X,Y,T).
on(X,Y,T+1) :- stack(X,Y,T).
handempty(T+1) :- put_down(X,T).
handempty(T+1) :- stack(X,Y,T).

action(pick_up(X),T) :- pick_up(X,T).
action(put_down(X),T) :- put_down(X,T).
action(stack(X,Y),T) :- stack(X,Y,T).
action(unstack(X,Y),T) :- unstack(X,Y,T).
:- time(T), #count{ A : action(A,T) } > 1.

ontable(X,T+1) :- ontable(X,T), time(T), T < timemax, not pick_up(X,T).
clear(X,T+1) :- clear(X,T), time(T), T < timemax, not pick_up(X,T), not unstack(X,_,T),
    not stack(_,X,T).
handempty(T+1) :- handempty(T), time(T), T < timemax, not pick_up(_,T), not unstack(_,_,T).
holding(X,T+1) :- holding(X,T), time(T), T < timemax, not put_down(X,T), not stack(X,_,T).
on(X,Y,T+1) :- on(X,Y,T), time(T), T < timemax, not unstack(X,Y,T).

:- goal_on(X,Y), not on(X,Y,timemax).
:- goal_clear(X), not clear(X,timemax).
#defined goal_clear/1.
