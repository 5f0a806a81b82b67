% Search guidance for saes.lp with saes_bound.lp in the satisficing mode: `macrogen plan
% --satisficing` loads it, with clingo's --heuristic=Domain, when the encoding is the shipped
% saes.lp (the one-shot engine solves each horizon with it). A #heuristic changes only the
% order in which clingo decides atoms, never which answer sets exist: every plan is still a
% plan of saes.lp, and no plan length is lost. It reads rel/3, goal_rel/2 and dist/3 of
% saes_bound.lp.
%
% Decide the steps in time order (a forward search), and at each step prefer what makes
% progress: a rotation that brings its joint's relative angle nearer the goal, a move or a
% take at a joint that is off its goal, a release at a joint that is on it.

% turning L1 from A2 to A1 about its joint with L2 changes the joint's relative angle by S
sat_turn_by(L1,L2,A1,A2,S) :- connected(J,L1), connected(J,L2), L1 > L2, next_angle(A1,A2),
    S = (A1 - A2 + 360) \ 360.
sat_turn_by(L1,L2,A1,A2,S) :- connected(J,L1), connected(J,L2), L1 < L2, next_angle(A1,A2),
    S = (A2 - A1 + 360) \ 360.

#heuristic changeAngle(L1,L2,J,A1,A2,G1,G2,T) : sat_turn_by(L1,L2,A1,A2,S), rel(J,D,T),
    goal_rel(J,G), dist(J,K,T), ((D + S - G + 360) \ 360) / granularity < K. [2, true]
#heuristic changeAngle(L1,L2,J,A1,A2,G1,G2,T) : sat_turn_by(L1,L2,A1,A2,S), rel(J,D,T),
    goal_rel(J,G), dist(J,K,T), ((G - D - S + 720) \ 360) / granularity < K. [2, true]
#heuristic move_link_to_central(L,J,G,T) : dist(J,K,T), K > 0. [1, true]
#heuristic take_links_to_move(L1,L2,J,G1,G2,T) : dist(J,K,T), K > 0. [1, true]
#heuristic release_links(L1,L2,J,G1,G2,T) : dist(J,0,T). [1, true]
#heuristic move_link_to_central(L,J,G,T) : time(T). [timemax - T, level]
#heuristic take_links_to_move(L1,L2,J,G1,G2,T) : time(T). [timemax - T, level]
#heuristic changeAngle(L1,L2,J,A1,A2,G1,G2,T) : time(T). [timemax - T, level]
#heuristic release_links(L1,L2,J,G1,G2,T) : time(T). [timemax - T, level]
