name: orchard-row
problem:
  fruits: /data/orchard/row3.csv
  objective: distance-3d
  start: apple-1
  end: apple-9
entries:
  - {label: ls, solver: ls, runs: 5, set: {neighbours: 10, init: random, starts: 4, kicks: 100, kick_segment: 30}}
  - {label: bnb, solver: bnb, set: {root_iterations: 100, eliminate: true, branching: natural, asymmetric_bound: auto}}
  - {label: random, solver: random, set: {samples: 1000}}
reference: bnb
