% SAES, compact: the extended articulated-object model of saes.lp with the same actions, the same
% fluents and the same plans, written to ground less.
%
% In saes.lp the effect of a rotation on the links of its far side is a rule over
% changeAngle(L1,L2,J,A1,A2,G1,G2,T) x far_side(L,L1,L2) x hasAngle(L,A,T): every rotation atom
% (each joint, angle pair and gripper pair) times every far-side link and angle, about 4.8
% million ground rules for 12 links at 12 angles over 70 steps. Here a rotation first says by
% how much it turns its link (rotated/4, one atom per link pair, turn and step) and the far side
% follows that: 0.6 million. The plans are those of saes.lp, step for step (tests/
% test_compact.py checks every successor of random states against saes.lp with clingo, and
% optimal lengths against the domain's exact optimum); `macrogen plan` replays every plan
% found on the encoding given. The knowledge files of saes.lp (saes_symmetry.lp,
% saes_bound.lp, saes_heuristic.lp) read the same predicates and apply unchanged.
%
% The model:
% A chain of links joined by joints, reshaped by a dual-arm robot: a joint is brought to the
% centre of the workspace, both links at that joint are grasped, one of them is rotated by one
% step of `granularity` degrees (the links on its far side turn with it), and the grippers let
% go. Reads the published instance format unchanged (see docs/domain.md): angles/1,
% #const granularity, #const timemax, time/1, gripper/1, link/1, joint/1, connected/2, and the
% initial state free(G,0), in_centre(J,0), hasAngle(L,A,0); the goal is goal(L,A).
%
% Plain time-indexed style: the last argument of every fluent and action is the time step;
% actions are chosen at 0..timemax-1, their effects hold at T+1, fluents persist by frame rules
% whose exceptions name the actions that delete them.

% ---- static relations ---------------------------------------------------------------------

% A1 is one rotation step away from A2, in either direction, across 360/0 as well.
next_angle(A1,A2) :- angles(A1), angles(A2), (A1 - A2 + 360) \ 360 = granularity.
next_angle(A1,A2) :- angles(A1), angles(A2), (A2 - A1 + 360) \ 360 = granularity.

% Link L turns with L1 when L1 is rotated about its joint with L2 (L lies beyond L1).
far_side(L,L1,L2) :- connected(J,L1), connected(J,L2), L1 > L2, link(L), L > L1.
far_side(L,L1,L2) :- connected(J,L1), connected(J,L2), L1 < L2, link(L), L < L1.

% ---- actions ------------------------------------------------------------------------------

% Bring joint J (between L and its neighbour) to the centre, using a free gripper G.
{ move_link_to_central(L,J,G,T) } :- connected(J,L), gripper(G), time(T), T < timemax,
    free(G,T), not in_hand(L,T), not in_centre(J,T).

% Grasp the two links L1, L2 at the centred joint J, with grippers G1 and G2.
{ take_links_to_move(L1,L2,J,G1,G2,T) } :- connected(J,L1), connected(J,L2), L1 != L2,
    gripper(G1), gripper(G2), G1 != G2, time(T), T < timemax,
    in_centre(J,T), free(G1,T), free(G2,T), not in_hand(L1,T), not in_hand(L2,T).

% Rotate the grasped link L1 from angle A2 to the neighbouring angle A1, L2 held still.
{ changeAngle(L1,L2,J,A1,A2,G1,G2,T) } :- connected(J,L1), connected(J,L2), L1 != L2,
    gripper(G1), gripper(G2), G1 != G2, next_angle(A1,A2), time(T), T < timemax,
    in_centre(J,T), grasped(G1,L1,T), grasped(G2,L2,T), hasAngle(L1,A2,T).

% Let go of both links; the grippers are free at the next step.
{ release_links(L1,L2,J,G1,G2,T) } :- connected(J,L1), connected(J,L2), L1 != L2,
    gripper(G1), gripper(G2), G1 != G2, time(T), T < timemax,
    grasped(G1,L1,T), grasped(G2,L2,T).

% ---- effects ------------------------------------------------------------------------------

in_centre(J,T+1) :- move_link_to_central(L,J,G,T).

grasped(G1,L1,T+1) :- take_links_to_move(L1,L2,J,G1,G2,T).
grasped(G2,L2,T+1) :- take_links_to_move(L1,L2,J,G1,G2,T).
in_hand(L1,T+1)    :- take_links_to_move(L1,L2,J,G1,G2,T).
in_hand(L2,T+1)    :- take_links_to_move(L1,L2,J,G1,G2,T).

hasAngle(L1,A1,T+1) :- changeAngle(L1,L2,J,A1,A2,G1,G2,T).
% the turn of the rotated link, in degrees (0..359): what the far side turns by
rotated(L1,L2,(A1 - A2 + 360) \ 360,T) :- changeAngle(L1,L2,J,A1,A2,G1,G2,T).
hasAngle(L,(A + D) \ 360,T+1) :- rotated(L1,L2,D,T), far_side(L,L1,L2), hasAngle(L,A,T).

free(G1,T+1) :- release_links(L1,L2,J,G1,G2,T).
free(G2,T+1) :- release_links(L1,L2,J,G1,G2,T).

% ---- frame: a fluent persists unless an action of the step deletes it ----------------------

% Moving a joint to the centre takes every other joint out of it.
in_centre(J,T+1) :- in_centre(J,T), time(T), T < timemax, not move_link_to_central(_,_,_,T).

free(G,T+1) :- free(G,T), time(T), T < timemax,
    not take_links_to_move(_,_,_,G,_,T), not take_links_to_move(_,_,_,_,G,T).

grasped(G,L,T+1) :- grasped(G,L,T), time(T), T < timemax,
    not release_links(L,_,_,G,_,T), not release_links(_,L,_,_,G,T).

in_hand(L,T+1) :- in_hand(L,T), time(T), T < timemax,
    not release_links(L,_,_,_,_,T), not release_links(_,L,_,_,_,T).

% A rotation turns the rotated link and every link on its far side.
hasAngle(L,A,T+1) :- hasAngle(L,A,T), time(T), T < timemax, not turned(L,T).
turned(L1,T) :- changeAngle(L1,L2,J,A1,A2,G1,G2,T).
turned(L,T)  :- rotated(L1,L2,D,T), far_side(L,L1,L2).

% ---- one action per step (a step may also be idle) ----------------------------------------

action(T,move_link_to_central(L,J,G))         :- move_link_to_central(L,J,G,T).
action(T,take_links_to_move(L1,L2,J,G1,G2))   :- take_links_to_move(L1,L2,J,G1,G2,T).
action(T,changeAngle(L1,L2,J,A1,A2,G1,G2))    :- changeAngle(L1,L2,J,A1,A2,G1,G2,T).
action(T,release_links(L1,L2,J,G1,G2))        :- release_links(L1,L2,J,G1,G2,T).
:- time(T), #count{ X : action(T,X) } > 1.

% ---- goal ---------------------------------------------------------------------------------

:- goal(L,A), not hasAngle(L,A,timemax).

#show move_link_to_central/4.
#show take_links_to_move/6.
#show changeAngle/8.
#show release_links/6.
