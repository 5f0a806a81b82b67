#const timemax = 6.
#const size = 3.
dial(1). dial(2).
at(1,1,0). at(2,2,0).
goal(1,0). goal(2,1).
must_lock(1). must_lock(2).
