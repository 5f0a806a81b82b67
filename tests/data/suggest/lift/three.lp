% Lift: three passengers, each on a floor of their own (macrogen suggest tests).
#const last = 12.
time(0..last).
floor(1..4).
passenger(ann). passenger(bob). passenger(cy).
lift_at(1,0).
waiting(ann,1,0). waiting(bob,3,0). waiting(cy,4,0).
dest(ann,2). dest(bob,1). dest(cy,2).
