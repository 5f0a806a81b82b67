% Wheels of seats (own encoding, written for macrogen's tests): `spin` moves every seat of its
% wheel one place on through an auxiliary, `shifted/3`, that is both the spin's conditional
% effect (`at(S,Q,T+1) :- shifted(S,Q,T)`) and the exception of the frame of `at/3` (the
% study's `affected`). The action at T reads T and writes T+1.
time(0..timemax).
place(0..size-1).

{ spin(W,T) } :- wheel(W), time(T), T < timemax, not stuck(W,T).
shifted(S,Q,T) :- spin(W,T), seat(S,W), at(S,P,T), place(Q), Q = (P+1)\size.
at(S,Q,T+1) :- shifted(S,Q,T), T < timemax.

{ jam(W,T) } :- wheel(W), time(T), T < timemax, not stuck(W,T).
stuck(W,T+1) :- jam(W,T).

at(S,P,T+1) :- at(S,P,T), not shifted(S,_,T), time(T), T < timemax.
stuck(W,T+1) :- stuck(W,T), time(T), T < timemax.

:- time(T), #count{ spin(W) : spin(W,T); jam(W) : jam(W,T) } > 1.

:- goal(S,P), not at(S,P,timemax).
:- must_jam(W), not stuck(W,timemax).
