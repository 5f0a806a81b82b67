% Blocks: two towers of two, each turned upside down (macrogen suggest tests).
#const horizon = 6.
time(0..horizon).
block(a). block(b). block(c). block(d).
on(a,table,0). on(b,a,0). on(c,table,0). on(d,c,0).
clear(b,0). clear(d,0).
goal_on(a,c). goal_on(c,table). goal_on(b,d). goal_on(d,table).
