% An admissible bound on the steps left, as constraints, for saes.lp (and encodings built on
% it): load it beside the encoding. It keeps every plan of at most timemax steps and cuts the
% partial plans that can no longer reach the goal in the steps left.
%
% Each changeAngle moves one joint's relative angle (the angle between its two links) by one
% step of the granularity, so a joint J off its goal needs dist(J) more rotations; and each
% such joint needs a session of its own (a move, a take, a release), of which only the
% current one may have paid for its setup already. So at least
%     sum of dist(J) + setup * #{J : dist(J) > 0} - setup
% steps are left, where setup is what a session costs besides its rotations: 3 simple actions
% in saes.lp. It holds for any encoding whose steps rotate at most once and whose sessions
% cost at least `setup` steps besides their rotations: with the published macros (maes.lp), a
% session of k rotations takes at least k+1 macro steps (linkToCentralTake, the rotations, the
% last one with its release), so setup = 1 there (macrogen plan ... --const setup=1).
% Loaded with a macro encoding and left at setup = 3 it is NOT admissible (it cuts plans that
% use macros, and a plan it allows is then called optimal when it is not); for other macros,
% work out what a session costs in their steps, or use it only with the simple actions.
#const setup = 3.

rel(J,D,T) :- connected(J,L1), connected(J,L2), L1 < L2, hasAngle(L1,A,T), hasAngle(L2,B,T),
    D = (B - A + 360) \ 360.
goal_rel(J,D) :- connected(J,L1), connected(J,L2), L1 < L2, goal(L1,A), goal(L2,B),
    D = (B - A + 360) \ 360.
dist(J,K,T) :- rel(J,D,T), goal_rel(J,G), K = ((D - G + 360) \ 360) / granularity,
    K * 2 <= 360 / granularity.
dist(J,K,T) :- rel(J,D,T), goal_rel(J,G), K = ((G - D + 360) \ 360) / granularity,
    K * 2 < 360 / granularity.
off_goal(T) :- dist(J,K,T), K > 0.
:- time(T), #sum{ K,d,J : dist(J,K,T); setup,o,J : dist(J,K,T), K > 0;
    -setup,z : off_goal(T) } > timemax - T.
