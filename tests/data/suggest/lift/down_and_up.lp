% Lift: one passenger up, one down (macrogen suggest tests).
#const last = 10.
time(0..last).
floor(1..4).
passenger(ann). passenger(bob).
lift_at(2,0).
waiting(ann,2,0). waiting(bob,4,0).
dest(ann,3). dest(bob,1).
