% A walker on a line of cells (own encoding, for the export's tests): 'right' steps to the
% next cell (a computed argument: the cell it leaves, Y, is no parameter), 'hop' to any odd
% cell from wherever it stands (a wildcard: at(_,T)). Both get parameters of the export's own.
{ right(X,T) } :- cell(X), at(Y,T), X = Y+1, time(T), T < timemax.
{ hop(X,T) } :- cell(X), odd(X), at(_,T), not at(X,T), time(T), T < timemax.

at(X,T+1) :- right(X,T).
at(X,T+1) :- hop(X,T).
at(Y,T+1) :- at(Y,T), time(T), T < timemax, not right(_,T), not hop(_,T).

:- time(T), #count{ X : right(X,T); X : hop(X,T) } > 1.
:- goal(X), not at(X,timemax).
