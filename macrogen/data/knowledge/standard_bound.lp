% An admissible bound on the steps left, as constraints, for standard.lp: load it beside the
% encoding. Each changeAngleF changes one link's angle relative to the link before it (the
% base element for link 1) by one step, so at time T at least the sum of the links' circular
% distances to their goal relative angles is left. At time 0 this is the closed-form optimum.
rel(J,D,T) :- isLinked(J2,J), hasAngle(J2,A,T), hasAngle(J,B,T), D = (B - A + 360) \ 360.
rel(J,A,T) :- joint(J), hasAngle(J,A,T), not isLinked(_,J).
goal_rel(J,D) :- isLinked(J2,J), goal(J2,A), goal(J,B), D = (B - A + 360) \ 360.
goal_rel(J,A) :- joint(J), goal(J,A), not isLinked(_,J).
dist(J,K,T) :- rel(J,D,T), goal_rel(J,G), K = ((D - G + 360) \ 360) / granularity,
    K * 2 <= 360 / granularity.
dist(J,K,T) :- rel(J,D,T), goal_rel(J,G), K = ((G - D + 360) \ 360) / granularity,
    K * 2 < 360 / granularity.
:- time(T), #sum{ K,J : dist(J,K,T) } > timemax - T.
