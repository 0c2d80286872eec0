name : bom
type : tsp
comment : hand-written seed (made-up points, UTF-8 BOM, lower-case keys)
dimension : 3
edge_weight_type : euc_2d
edge_weight_format : FUNCTION
node_coord_section
1 1 1
2 2 2
3 3 3
eof
