% Lift: two passengers going up from different floors (macrogen suggest tests).
#const last = 10.
time(0..last).
floor(1..4).
passenger(ann). passenger(bob).
lift_at(1,0).
waiting(ann,1,0). waiting(bob,2,0).
dest(ann,3). dest(bob,4).
