; Two balls from rooma to roomb. Optimal (one action a step): pick b1, pick b2 (two grippers),
; move rooma roomb, drop b1, drop b2 = 5 steps; 4 cannot do: each ball needs a pick and a drop,
; and the robot must move once.
(define (problem gripper-2)
  (:domain gripper)
  (:objects rooma roomb - room b1 b2 - ball left right - gripper)
  (:init (at-robby rooma) (at b1 rooma) (at b2 rooma) (free left) (free right))
  (:goal (and (at b1 roomb) (at b2 roomb))))
