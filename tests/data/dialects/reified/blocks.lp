% Blocks world in the style of ASP courses (own encoding, written for macrogen's tests):
% reified fluents holds(on(X,Y),T) and actions occurs(move(X,Y),T), the action at t reading
% t-1, the horizon `#const n` with time(1..n), the actions' domain as action/1 facts, one
% generic choice, preconditions as constraints, deletes through del/2 and a generic frame.
#const n = 3.
time(1..n).
location(table).
location(X) :- block(X).
action(move(X,Y)) :- block(X), location(Y), X != Y.
{ occurs(A,T) : action(A) } 1 :- time(T).
:- occurs(move(X,Y),T), holds(on(Z,X),T-1).
:- occurs(move(X,Y),T), holds(on(Z,Y),T-1), block(Y).
:- occurs(move(X,Y),T), holds(on(X,Y),T-1).
holds(on(X,Y),T) :- occurs(move(X,Y),T).
del(on(X,Z),T) :- occurs(move(X,Y),T), holds(on(X,Z),T-1).
holds(F,T) :- holds(F,T-1), not del(F,T), time(T).
holds(F,0) :- init(F).
:- goal(F), not holds(F,n).
