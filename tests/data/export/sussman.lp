% the Sussman anomaly: c on a, a and b on the table; goal a on b on c: 6 steps
#const timemax = 8.
time(0..timemax).
block(a;b;c).
on(c,a,0). ontable(a,0). ontable(b,0). clear(c,0). clear(b,0). handempty(0).
goal_on(a,b). goal_on(b,c).
