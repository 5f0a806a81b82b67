% Symmetry breaking for saes.lp: load it beside the encoding (macrogen plan saes.lp INSTANCE
% --add saes_symmetry.lp). It removes plans that differ from others only in arguments that
% change nothing or in the order of steps that commute, and keeps every optimal plan length.
% Everything but the last rule is local to one action, so that macros composed from
% saes.lp + saes_symmetry.lp carry it over.

% A move only centres joint J: the link named like the joint and the least gripper stand for
% the others (when a gripper is free both are, and no link is in hand).
least_gripper(G) :- gripper(G), #count{ X : gripper(X), X < G } = 0.
:- move_link_to_central(L,J,G,T), L != J.
:- move_link_to_central(L,J,G,T), not least_gripper(G).

% A grasp and a release name the lower link first; the lower gripper holds it.
:- take_links_to_move(L1,L2,J,G1,G2,T), L1 > L2.
:- take_links_to_move(L1,L2,J,G1,G2,T), G1 > G2.
:- release_links(L1,L2,J,G1,G2,T), L1 > L2.

% Sessions at different joints commute: joints are moved to the centre in increasing order
% (the session at the joint that starts in the centre needs no move and may come first).
passed(J2,T+1) :- move_link_to_central(L,J,G,T), joint(J2), J2 <= J.
passed(J,T+1) :- passed(J,T), time(T), T < timemax.
:- move_link_to_central(L,J,G,T), passed(J,T).

% Rotations within a session commute: the upper link's turns come before the lower link's,
% and a link never turns back before its session ends.
lower_turned(J,T+1) :- changeAngle(L1,L2,J,A1,A2,G1,G2,T), L1 < L2.
lower_turned(J,T+1) :- lower_turned(J,T), time(T), T < timemax, not release_links(_,_,J,_,_,T).
:- changeAngle(L1,L2,J,A1,A2,G1,G2,T), L1 > L2, lower_turned(J,T).
step_dir(A1,A2,1) :- next_angle(A1,A2), (A1 - A2 + 360) \ 360 = granularity.
step_dir(A1,A2,-1) :- next_angle(A1,A2), (A2 - A1 + 360) \ 360 = granularity.
went(L1,D,T+1) :- changeAngle(L1,L2,J,A1,A2,G1,G2,T), step_dir(A1,A2,D).
went(L,D,T+1) :- went(L,D,T), time(T), T < timemax,
    not release_links(L,_,_,_,_,T), not release_links(_,L,_,_,_,T).
:- changeAngle(L1,L2,J,A1,A2,G1,G2,T), step_dir(A1,A2,D), went(L1,-D,T).

% Idle steps come last: an action at T needs one at T-1.
occ(T) :- action(T,_).
:- occ(T), T > 0, not occ(T-1).
