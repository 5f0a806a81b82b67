% Blocks: take a tower of three apart and build another (macrogen suggest tests).
#const horizon = 6.
time(0..horizon).
block(a). block(b). block(c). block(d).
on(a,table,0). on(b,a,0). on(c,table,0). on(d,c,0).
clear(b,0). clear(d,0).
goal_on(b,table). goal_on(a,b). goal_on(d,table). goal_on(c,d).
