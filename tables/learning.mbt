# learning.mbt: Q-learning of driving in the simulator (dissertation 3.2; `mbl learn --sim`).
# The robot stands in an empty world; whenever it has no interim goal, LEARN sets a random
# point in the camera's field of view as the next one, and the learning driver explores its
# way there with the Q-learner's actions (tables/learning.yaml has the settings).
LEARN 0 1 !PURSUING ; nothing to do: pick a random learning goal
