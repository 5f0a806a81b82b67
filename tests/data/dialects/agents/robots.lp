% Robots on a grid that move together (the style of asprilo's encodings; own encoding,
% written for macrogen's tests): one move per robot and step, the action at t reading t-1,
% vertex and edge (swap) collisions as constraints, the horizon as `#const horizon`.
#const horizon = 4.
time(1..horizon).
dir(-1,0;1,0;0,-1;0,1).
{ move(R,DX,DY,T) : dir(DX,DY) } 1 :- robot(R), time(T).
position(R,X+DX,Y+DY,T) :- move(R,DX,DY,T), position(R,X,Y,T-1).
:- move(R,DX,DY,T), position(R,X,Y,T-1), not node(X+DX,Y+DY).
position(R,X,Y,T) :- position(R,X,Y,T-1), not move(R,_,_,T), time(T).
:- position(R1,X,Y,T), position(R2,X,Y,T), R1 < R2.
:- move(R1,DX,DY,T), position(R1,X,Y,T-1), move(R2,-DX,-DY,T), position(R2,X+DX,Y+DY,T-1), R1 < R2.
position(R,X,Y,0) :- init(R,X,Y).
:- goal(R,X,Y), not position(R,X,Y,horizon).
