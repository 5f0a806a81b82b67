% Blocks: turn a tower of three upside down (macrogen suggest tests).
#const horizon = 6.
time(0..horizon).
block(a). block(b). block(c).
on(a,table,0). on(b,a,0). on(c,b,0).
clear(c,0).
goal_on(c,table). goal_on(b,c). goal_on(a,b).
