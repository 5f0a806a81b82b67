; The Sussman anomaly: C on A, B on the table; goal A on B on C. Optimal: unstack c a,
; put-down c, pick-up b, stack b c, pick-up a, stack a b = 6 steps; 5 cannot: all three blocks
; must move (C is on A, which must end above C), two actions each.
(define (problem sussman)
  (:domain blocks)
  (:objects a b c - block)
  (:init (on c a) (ontable a) (ontable b) (clear c) (clear b) (handempty))
  (:goal (and (on a b) (on b c))))
