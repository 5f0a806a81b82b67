% Blocks world with inertia written as a choice rule (own encoding, written for macrogen's
% tests in the style of the Potassco guide): a block may keep its place from the step before,
% a move forces its new place, and 'exactly one place per block' at every step pins the rest.
% The action at t reads t-1; the horizon is the instance's #const.
time(0..horizon).
{ move(B,X,T) : block(B), place(X) } 1 :- time(T), T > 0.
:- move(B,X,T), on(_,B,T-1).
:- move(B,X,T), on(_,X,T-1), block(X).
:- move(B,B,T).
on(B,X,T) :- move(B,X,T).
{ on(B,X,T) } :- on(B,X,T-1), time(T), T > 0.
:- block(B), time(T), not 1 { on(B,X,T) : place(X) } 1.
:- goal(B,X), not on(B,X,horizon).
