% A cart on a line of cells carries packages: load where it stands, drive to a neighbouring
% cell, unload. Style: one predicate per fluent, time as last argument (read at T, written at
% T+1), inertia with exceptions, at most one action per step. Used by tests/test_suggest.py
% for iterated macros: a delivery is load ; drive^k ; unload.

{ load(P,C,T) }     :- package(P), cell(C), time(T), T < timemax, at(P,C,T), cart(C,T), empty(T).
{ drive(C1,C2,T) }  :- next(C1,C2), time(T), T < timemax, cart(C1,T).
{ unload(P,C,T) }   :- package(P), cell(C), time(T), T < timemax, carried(P,T), cart(C,T).

next(C1,C2) :- cell(C1), cell(C2), |C1-C2| = 1.

carried(P,T+1) :- load(P,_,T).
at(P,C,T+1)    :- unload(P,C,T).
empty(T+1)     :- unload(_,_,T).
cart(C2,T+1)   :- drive(_,C2,T).

at(P,C,T+1)    :- at(P,C,T), not load(P,C,T), time(T), T < timemax.
carried(P,T+1) :- carried(P,T), not unload(P,_,T), time(T), T < timemax.
empty(T+1)     :- empty(T), not load(_,_,T), time(T), T < timemax.
cart(C,T+1)    :- cart(C,T), not drive(C,_,T), time(T), T < timemax.

:- time(T), T < timemax, 2 { load(_,_,T); drive(_,_,T); unload(_,_,T) }.

:- goal(P,C), not at(P,C,timemax).
