% An instance of choice_inertia.lp: c on the table, b on a; the tower a, b, c wanted (optimum 2: b onto c, a onto b).
#const horizon=3.
block(a;b;c). place(a;b;c;table).
on(a,table,0). on(b,a,0). on(c,table,0).
goal(a,b). goal(b,c). goal(c,table).
