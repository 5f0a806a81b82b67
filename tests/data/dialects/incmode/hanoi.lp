% Towers of Hanoi in clingo's incremental mode (own encoding, written for macrogen's tests in
% the style of clingo's incremental examples): `#include <incmode>`, the parts base, step(t)
% and check(t), the query(t) external that incmode declares, the move at t reading the state
% at t-1 and writing t, preconditions written as integrity constraints.
#include <incmode>.

#program base.
on(D,P,0) :- init_on(D,P).

#program step(t).
1 { move(D,P,t) : disk(D), peg(P) } 1.

% a move takes the top disk of its peg: no smaller disk lies on it
moved(D,t)   :- move(D,_,t).
blocked(D,t) :- on(D2,P,t-1), on(D,P,t-1), D2 < D.
:- move(D,_,t), blocked(D,t).
% and puts it on a peg whose top disk is larger (or that is empty)
:- move(D,P,t), on(D2,P,t-1), D2 < D.
:- move(D,P,t), on(D,P,t-1).

on(D,P,t) :- move(D,P,t).
on(D,P,t) :- on(D,P,t-1), not moved(D,t).

#program check(t).
:- query(t), goal_on(D,P), not on(D,P,t).

#show move/3.
