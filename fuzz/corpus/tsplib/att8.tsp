NAME : att8
COMMENT : 8 made-up points for the ATT (pseudo-Euclidean) distance; real instances are added from ../shared
TYPE : TSP
DIMENSION : 8
EDGE_WEIGHT_TYPE : ATT
NODE_COORD_SECTION
1 6000 1500
2 2200 30
3 5500 1400
4 400 800
5 3100 1600
6 7600 4400
7 7500 4900
8 1800 3400
