% Dials turned one notch at a time and then locked (own encoding, written for macrogen's
% tests): `turn` checks its move through a helper of its own (`ok/3` and a constraint), the
% style of the study's rotation check. The action at T reads T and writes T+1.
time(0..timemax).
pos(0..size-1).

{ turn(D,A,B,T) } :- dial(D), pos(A), pos(B), time(T), T < timemax, at(D,A,T), not locked(D,T).
ok(A,B,T) :- turn(D,A,B,T), B = A+1.
ok(A,0,T) :- turn(D,A,B,T), A = size-1.
:- turn(D,A,B,T), not ok(A,B,T).
at(D,B,T+1) :- turn(D,A,B,T).

{ lock(D,T) } :- dial(D), time(T), T < timemax, not locked(D,T).
locked(D,T+1) :- lock(D,T).

at(D,A,T+1) :- at(D,A,T), time(T), T < timemax, not turn(D,A,_,T).
locked(D,T+1) :- locked(D,T), time(T), T < timemax.

action(T,turn(D,A,B)) :- turn(D,A,B,T).
action(T,lock(D)) :- lock(D,T).
:- time(T), #count{ X : action(T,X) } > 1.

:- goal(D,A), not at(D,A,timemax).
:- must_lock(D), not locked(D,timemax).
