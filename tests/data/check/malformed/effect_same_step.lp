% turn_lock locks its dial at its own step (locked(D,T)), which the goal reads at timemax
% (own encoding for macrogen tests: dial_macros.lp of ../helpers with one change)
time(0..timemax).
pos(0..size-1).

{ turn(D,A,B,T) } :- dial(D), pos(A), pos(B), time(T), T < timemax, at(D,A,T), not locked(D,T).
ok(A,B,T) :- turn(D,A,B,T), B = A+1.
ok(A,0,T) :- turn(D,A,B,T), A = size-1.
:- turn(D,A,B,T), not ok(A,B,T).
at(D,B,T+1) :- turn(D,A,B,T).

{ lock(D,T) } :- dial(D), time(T), T < timemax, not locked(D,T).
locked(D,T+1) :- lock(D,T).

at(D,A,T+1) :- at(D,A,T), time(T), T < timemax, not turn(D,A,_,T), not turn_lock(D,A,_,T).
locked(D,T+1) :- locked(D,T), time(T), T < timemax.

action(T,turn(D,A,B)) :- turn(D,A,B,T).
action(T,lock(D)) :- lock(D,T).
:- time(T), #count{ X : action(T,X) } > 1.

:- goal(D,A), not at(D,A,timemax).
:- must_lock(D), not locked(D,timemax).

% turn ; lock as one action, written by hand with a helper of its own: `good/3` for the
% composition's turn_lock__ok_1/6 (renamed, and without the dial: one action per step)
{ turn_lock(D,A,B,T) } :- dial(D), pos(A), pos(B), time(T), T < timemax, at(D,A,T),
    not locked(D,T).
good(A,B,T) :- turn_lock(D,A,B,T), B = A+1.
good(X,0,T) :- turn_lock(D,X,Y,T), X = size-1.
:- turn_lock(D,A,B,T), not good(A,B,T).
at(D,B,T+1) :- turn_lock(D,A,B,T).
locked(D,T) :- turn_lock(D,A,B,T).
action(T,turn_lock(D,A,B)) :- turn_lock(D,A,B,T).
