% Standard: the simple articulated-object model.
%
% A chain of N links (called joints in the instance format) hangs from a fixed base element 0
% with orientation 0. Rotating link J1 about its joint with J2 = J1 - 1 moves it one step of
% `granularity` degrees, and every link beyond it turns by the same amount. Reads the published
% instance format unchanged (see docs/domain.md): angles/1, #const granularity,
% #const timemax, time/1, joint/1, isLinked/2, hasAngle(J,A,0), goal(J,A).

% ---- static relations ---------------------------------------------------------------------

% J1 turns about its joint with J2: the links of the chain, and the fixed base element 0
% before link 1 (isLinked/2 itself comes from the instance only).
linked(J2,J1) :- isLinked(J2,J1).
linked(0,1) :- joint(1).

% A one step from Ai, in either direction, across 360/0 as well.
next_angle(A,Ai) :- angles(A), angles(Ai), (A - Ai + 360) \ 360 = granularity.
next_angle(A,Ai) :- angles(A), angles(Ai), (Ai - A + 360) \ 360 = granularity.

% ---- the action ---------------------------------------------------------------------------

{ changeAngleF(J1,J2,A,Ai,T) } :- linked(J2,J1), next_angle(A,Ai), time(T), T < timemax,
    hasAngle(J1,Ai,T).

% ---- effects ------------------------------------------------------------------------------

hasAngle(J1,A,T+1) :- changeAngleF(J1,J2,A,Ai,T).
hasAngle(J,(B + A - Ai + 360) \ 360,T+1) :- changeAngleF(J1,J2,A,Ai,T), joint(J), J > J1,
    hasAngle(J,B,T).

% ---- frame --------------------------------------------------------------------------------

hasAngle(J,B,T+1) :- hasAngle(J,B,T), time(T), T < timemax, not moved(J,T).
moved(J1,T) :- changeAngleF(J1,J2,A,Ai,T).
moved(J,T)  :- changeAngleF(J1,J2,A,Ai,T), joint(J), J > J1.

% ---- one action per step ------------------------------------------------------------------

:- time(T), #count{ J1,J2,A,Ai : changeAngleF(J1,J2,A,Ai,T) } > 1.

% ---- goal ---------------------------------------------------------------------------------

:- goal(J,A), not hasAngle(J,A,timemax).

#show changeAngleF/5.
