# Ma et al. 2023's energy proxy against the dynamics model (issue 11): does the weighted rotation f = sum_i w_i |dtheta_i|
# (Ma section 4.2.1, weights P_i / 1000 W of Table 3) predict the electrical energy of a move? Simulated AUBO-i5 moves
# (the embedded aubo_i5: AUBO's URDF inertials; winding resistances and the 46 W idle power ASSUMED), each evaluated
# A -> B and B -> A by the `dynamics` model (energy/energy_model.hpp: KDL inverse dynamics along the synchronised
# trapezoid, copper loss, shared-bus regeneration), scored with three predictors on the same moves: ma-proxy, the
# motion time alone, and the unweighted rotation sum_i |dtheta_i|.
#   pickopt run embedded:energy_proxy_vs_dynamics --out DIR && pickopt report DIR --group-by entry,problem.source,problem.idle_power
#   pickopt plot moves DIR --out moves.png            # the predictor vs E(A->B), and E(A->B) vs E(B->A), per move
#
# Moves: `random` draws both configurations uniformly inside the joint limits (+-175 deg; the straight joint-space line
# is not checked for collisions); `picking` draws the segments of a picking scene (20 fruits in the plan task's
# 0.5 m disc 0.4 m up, horizontal approach, one drop-off; 15 reachable) in the proportions of a plan of every fruit:
# start, approach (pre-pick -> pick at V1 / 10, Ma eq. 3), deliver (pick -> drop-off) and between (drop-off -> next
# pre-pick), the nearest IK branch at the target. A run is one batch of 200 moves; its moves depend on the scenario and
# the repetition only, so the three predictors are scored on the same moves; 5 repetitions per scenario. The
# dynamics energy is swept with and without the idle power P0 (46 W x the motion time: 42 % of a random move's
# energy, 64 % of a picking move's), since P0 alone ties the energy to the time.
#
# The anchor (issue 11, held out): Ma's proxy correlates with the dynamic energy only r = 0.3-0.6, mostly through the
# move time, and E(A->B) and E(B->A) are nearly uncorrelated because of gravity. What we get (master seed 1, mean
# +- std over 5 batches of 200 moves, r_energy / r_time_energy / partial_r_given_time / r_reverse):
#   random moves, with P0:     proxy r = 0.45 +- 0.03, time r = 0.46, proxy given time 0.20, E(A->B) vs E(B->A) -0.02
#   random moves, without P0:  proxy r = 0.47 +- 0.03, time r = 0.32, proxy given time 0.37, E(A->B) vs E(B->A)  0.25
#   picking moves, with P0:    proxy r = 0.66 +- 0.04, time r = 0.96, proxy given time 0.34, E(A->B) vs E(B->A)  0.84
#   picking moves, without P0: proxy r = 0.75 +- 0.03, time r = 0.59, proxy given time 0.65, E(A->B) vs E(B->A)  0.29
# So on random moves the anchor holds: r = 0.45, no better than the time alone, and E(A->B) and E(B->A) are
# uncorrelated (the energy difference follows the work against gravity, r_asymmetry_work 0.99). On picking moves the
# proxy does better than the anchor says (0.66-0.75), but with P0 the motion time alone predicts the energy far better
# (0.96); the proxy adds a little given the time (partial r 0.34), more without P0 (0.65). The picking moves' two
# directions correlate (0.84) through P0 x the shared time; without P0, 0.29. The unweighted rotation does about as
# well as Ma's weights (0.64-0.72 picking, 0.37-0.38 random). Every number rests on the assumed idle power and winding
# resistances, and no motor or drive losses beyond copper are modelled: a measured arm may differ. The one picking
# point far above the others (514 J) is an approach: one fruit's pre-pick branch has no pick branch nearby, so the
# nearest one turns 70 weight x deg over 9.7 s at V1 / 10 (a planner minimising over both branches avoids it).
name: energy-proxy-vs-dynamics
description: Ma's weighted rotation, the motion time and the unweighted rotation as predictors of the dynamics energy of AUBO-i5 moves
task: moves
problem:
  robot: aubo_i5
  moves: 200
  profile: trapezoid
seed: 1
outputs: {moves: true}
sweep:
  list:
    - {problem.source: random}
    - {problem.source: picking, problem.generate.fruits: 20}
  grid: {problem.idle_power: [true, false]}
entries:
  - {label: Ma proxy, method: ma-proxy, runs: 5}
  - {label: motion time, method: time, runs: 5}
  - {label: joint rotation, method: rotation, runs: 5}
