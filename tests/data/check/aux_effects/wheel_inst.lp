#const timemax = 5.
#const size = 3.
wheel(1). wheel(2).
seat(a,1). seat(b,1). seat(c,2).
at(a,0,0). at(b,1,0). at(c,2,0).
goal(a,2). goal(b,0). goal(c,0).
must_jam(1).
