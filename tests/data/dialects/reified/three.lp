% b on a, a and c on the table; the goal a on b on c: two moves (b to c, a to b)
block(a;b;c).
init(on(a,table)). init(on(b,a)). init(on(c,table)).
goal(on(a,b)). goal(on(b,c)). goal(on(c,table)).
