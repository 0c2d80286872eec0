NAME: euc5
TYPE: TSP
COMMENT: hand-written seed (made-up points), CRLF line ends, DIMENSION: without space
DIMENSION: 5
EDGE_WEIGHT_TYPE: EUC_2D
NODE_COORD_SECTION
  1 12 40
  2 31 7
  3 55 62
  5 8 19
  4 44 25
EOF
