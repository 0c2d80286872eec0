# Regenerate every table and figure of paper/main.tex with the built pickopt (CMake script mode: no shell, no Python).
#
#   cmake -DPICKOPT=build/experiments/pickopt -DOUT=build/paper -P paper/regenerate.cmake
#   cmake -DPICKOPT=build/experiments/pickopt -DOUT=build/paper-ci -DSIZE=ci -P paper/regenerate.cmake   # CI: seconds
#
# Options: SIZE=full (the shipped descriptors, as the paper) or ci (paper/ci/*.yaml: the same experiments with 3
# values x 3 runs, and TSPLIB up to 52 nodes); FIGURES=AUTO (draw when gnuplot is found), ON (required) or OFF;
# THREADS (default 1); SHARED_DATA (../shared/data: TSPLIB instances for the benchmark table).
#
# Writes OUT/runs/<experiment>/ (pickopt run --out: rows, plan, meta), OUT/tables/*.tex (pickopt report --format
# latex, --layout bench for the TSPLIB table, and the calibration table), OUT/figures/*.png (pickopt plot) with their data (*.dat),
# OUT/data/ (calibration results as JSON), OUT/main.tex (a copy, to build beside them) and OUT/generated.stamp.
# Every run directory is made afresh. The TSPLIB benchmark is skipped (and reported) when SHARED_DATA has no TSPLIB
# data: main.tex marks what is missing as "not yet generated"; every other failure stops the script.
cmake_minimum_required(VERSION 3.25)

foreach(var PICKOPT OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "regenerate.cmake: -D${var}=... is required (see the comment at the top)")
  endif()
endforeach()
if(NOT DEFINED SIZE)
  set(SIZE full)
endif()
if(NOT SIZE MATCHES "^(full|ci)$")
  message(FATAL_ERROR "regenerate.cmake: SIZE must be full or ci (got '${SIZE}')")
endif()
if(NOT DEFINED FIGURES)
  set(FIGURES AUTO)
endif()
if(NOT DEFINED THREADS)
  set(THREADS 1)
endif()
set(PAPER_DIR ${CMAKE_CURRENT_LIST_DIR})
get_filename_component(SOURCE_ROOT ${PAPER_DIR}/.. ABSOLUTE)
if(NOT DEFINED SHARED_DATA)
  set(SHARED_DATA ${SOURCE_ROOT}/../shared/data)
endif()
get_filename_component(OUT ${OUT} ABSOLUTE)
if(NOT EXISTS ${PICKOPT})
  message(FATAL_ERROR "regenerate.cmake: no pickopt at ${PICKOPT} (build it: cmake --build build --target pickopt)")
endif()
file(MAKE_DIRECTORY ${OUT}/runs ${OUT}/tables ${OUT}/figures ${OUT}/data ${OUT}/data/calibration)
file(REMOVE ${OUT}/generated.stamp)

find_program(GNUPLOT gnuplot)
if(DEFINED ENV{PICKOPT_GNUPLOT})
  set(GNUPLOT $ENV{PICKOPT_GNUPLOT})
endif()
if(FIGURES STREQUAL "AUTO")
  if(GNUPLOT)
    set(FIGURES ON)
  else()
    set(FIGURES OFF)
    message(STATUS "paper: gnuplot not found (Debian package gnuplot-nox): figures skipped")
  endif()
endif()

set(skipped "")

# Run pickopt with ARGN; stdout into OUTPUT_FILE when given. OPTIONAL: a failure is reported and recorded in
# `skipped` (and the output file removed) instead of stopping the script.
function(pickopt_step what)
  cmake_parse_arguments(S "OPTIONAL" "OUTPUT_FILE;RESULT" "ARGS" ${ARGN})
  execute_process(COMMAND ${PICKOPT} ${S_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  if(NOT rc EQUAL 0)
    if(S_OUTPUT_FILE)
      file(REMOVE ${S_OUTPUT_FILE})
    endif()
    if(S_OPTIONAL)
      message(STATUS "paper: not generated: ${what}: ${err}")
      set(skipped "${skipped}${what}: ${err}\n" PARENT_SCOPE)
      if(S_RESULT)
        set(${S_RESULT} FALSE PARENT_SCOPE)
      endif()
      return()
    endif()
    message(FATAL_ERROR "paper: ${what} failed (exit ${rc}): pickopt ${S_ARGS}\n${err}")
  endif()
  if(err)
    message(STATUS "paper: ${what}: ${err}")
  endif()
  if(S_OUTPUT_FILE)
    file(WRITE ${S_OUTPUT_FILE}.tmp "${out}")
    file(RENAME ${S_OUTPUT_FILE}.tmp ${S_OUTPUT_FILE})
  endif()
  if(S_RESULT)
    set(${S_RESULT} TRUE PARENT_SCOPE)
  endif()
  message(STATUS "paper: ${what}")
endfunction()

# A fresh run directory of descriptor DESC under OUT/runs/NAME.
function(run_experiment name desc)
  cmake_parse_arguments(R "OPTIONAL" "RESULT" "" ${ARGN})
  file(REMOVE_RECURSE ${OUT}/runs/${name})
  set(opt "")
  if(R_OPTIONAL)
    set(opt OPTIONAL)
  endif()
  pickopt_step("run ${name}" ${opt} RESULT ok ARGS run ${desc} --out ${OUT}/runs/${name} --threads ${THREADS})
  set(skipped "${skipped}" PARENT_SCOPE)
  if(R_RESULT)
    set(${R_RESULT} ${ok} PARENT_SCOPE)
  endif()
endfunction()

# "1.6789e-03" -> "1.68" (shifted by SHIFT decimal places: 3 for m -> mm, 2 for a fraction -> %), DIGITS decimals,
# rounded half up. CMake's math() is integer-only: this works on the decimal digits.
function(decimal_text value shift digits out_var)
  if(NOT value MATCHES "^(-?)([0-9]+)(\\.([0-9]+))?([eE]([-+]?[0-9]+))?$")
    set(${out_var} "${value}" PARENT_SCOPE)
    return()
  endif()
  set(sign "${CMAKE_MATCH_1}")
  set(int "${CMAKE_MATCH_2}")
  set(frac "${CMAKE_MATCH_4}")
  set(exp "${CMAKE_MATCH_6}")
  if(exp STREQUAL "")
    set(exp 0)
  endif()
  string(LENGTH "${int}" int_len)
  math(EXPR point "${int_len} + ${exp} + ${shift}")
  set(all "${int}${frac}")
  while(point LESS 1)
    set(all "0${all}")
    math(EXPR point "${point} + 1")
  endwhile()
  math(EXPR keep "${point} + ${digits}")
  string(LENGTH "${all}" len)
  while(len LESS_EQUAL keep)
    set(all "${all}0")
    math(EXPR len "${len} + 1")
  endwhile()
  string(SUBSTRING "${all}" 0 ${keep} head)
  string(SUBSTRING "${all}" ${keep} 1 next)
  string(REGEX MATCH "[1-9][0-9]*" head "${head}")  # without leading zeros (math() reads no octal, REPLACE re-anchors ^)
  if(head STREQUAL "")
    set(head 0)
  endif()
  if(next GREATER_EQUAL 5)
    math(EXPR head "${head} + 1")
  endif()
  string(LENGTH "${head}" hl)
  while(hl LESS_EQUAL digits)
    set(head "0${head}")
    math(EXPR hl "${hl} + 1")
  endwhile()
  math(EXPR cut "${hl} - ${digits}")
  string(SUBSTRING "${head}" 0 ${cut} whole)
  if(digits GREATER 0)
    string(SUBSTRING "${head}" ${cut} ${digits} part)
    set(text "${whole}.${part}")
  else()
    set(text "${whole}")
  endif()
  if(sign AND NOT text MATCHES "^[0.]+$")
    set(text "-${text}")
  endif()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# Method and instance names in a LaTeX cell (they hold no backslashes or braces).
function(latex_escape text out_var)
  foreach(c "_" "&" "%" "#" "$")
    string(REPLACE "${c}" "\\${c}" text "${text}")
  endforeach()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# ---- Zhang et al. 2024 Tables 2-4 and Figs. 16-18 --------------------------------------------------------------
foreach(spec "2;Ts;16;--logx" "3;M;17;" "4;alpha;18;")
  list(GET spec 0 t)
  list(GET spec 1 param)
  list(GET spec 2 fig)
  list(GET spec 3 logx)
  set(name zhang2024_table${t})
  if(SIZE STREQUAL "ci")
    set(desc ${PAPER_DIR}/ci/${name}.yaml)
  else()
    set(desc embedded:${name})
  endif()
  run_experiment(${name} ${desc})
  pickopt_step("Table ${t} (LaTeX)" OUTPUT_FILE ${OUT}/tables/${name}.tex ARGS report ${OUT}/runs/${name} --layout zhang --format latex)
  pickopt_step("Table ${t} (CSV)" OUTPUT_FILE ${OUT}/tables/${name}.csv ARGS report ${OUT}/runs/${name} --format csv)
  if(FIGURES)
    # Zhang's figures have linear axes; Ts spans 100-5500, so Fig. 16 is drawn on a linear axis too (--logx: see below).
    pickopt_step("Fig. ${fig} (${param} trend)" ARGS plot trend ${OUT}/runs/${name} --param ${param}
                 --out ${OUT}/figures/zhang2024_fig${fig}_${param}.png --data-out ${OUT}/figures/zhang2024_fig${fig}_${param}.dat)
    if(logx)
      pickopt_step("Fig. ${fig} (${param} trend, log axis)" ARGS plot trend ${OUT}/runs/${name} --param ${param} --logx
                   --out ${OUT}/figures/zhang2024_fig${fig}_${param}_log.png)
    endif()
  endif()
endforeach()

# ---- random traversal vs SA vs NN + local search vs proven optimum (Zhang Table 6's comparison) -------------------
run_experiment(default embedded:default)
pickopt_step("comparison table (LaTeX)" OUTPUT_FILE ${OUT}/tables/default.tex ARGS report ${OUT}/runs/default --layout zhang --format latex)

# ---- convergence (Fig. 20) and routes (Figs. 19, 24): rows with traces and routes -------------------------------
if(SIZE STREQUAL "ci")
  set(final_desc ${PAPER_DIR}/ci/zhang2024_sa_final.yaml)
else()
  set(final_desc ${PAPER_DIR}/descriptors/zhang2024_sa_final.yaml)
endif()
run_experiment(zhang2024_sa_final ${final_desc})
pickopt_step("SA final parameters table (LaTeX)" OUTPUT_FILE ${OUT}/tables/zhang2024_sa_final.tex
             ARGS report ${OUT}/runs/zhang2024_sa_final --layout zhang --format latex)
if(FIGURES)
  pickopt_step("Fig. 20 (convergence)" ARGS plot convergence ${OUT}/runs/zhang2024_sa_final
               --entry "SA (T < Tf)" --entry "SA (stagnation K = 9)"
               --out ${OUT}/figures/zhang2024_fig20_convergence.png --data-out ${OUT}/figures/zhang2024_fig20_convergence.dat)
  pickopt_step("Fig. 20 (convergence, log axis)" ARGS plot convergence ${OUT}/runs/zhang2024_sa_final
               --entry "SA (T < Tf)" --entry "SA (stagnation K = 9)" --logx --out ${OUT}/figures/zhang2024_fig20_convergence_log.png)
  pickopt_step("Figs. 19/24 (routes)" ARGS plot route ${OUT}/runs/zhang2024_sa_final
               --entry "random traversal" --entry "SA (T < Tf)"
               --out ${OUT}/figures/zhang2024_fig19_routes.png --data-out ${OUT}/figures/zhang2024_fig19_routes.dat)
endif()

# ---- calibration: synthetic point pairs (paper/data/make_pairs.py), three methods ------------------------------
set(pairs ${PAPER_DIR}/data/zhang2024_pairs_synthetic.csv)
set(cal_dir ${OUT}/data/calibration)
set(cal_names affine-ls rigid-svd rigid-svd+ransac ceres-huber)
set(cal_args_affine-ls --method affine-ls)
set(cal_args_rigid-svd --method rigid-svd)
set(cal_args_rigid-svd+ransac --method rigid-svd --ransac 0.005)
set(cal_args_ceres-huber --method ceres --loss huber:0.002)
set(cal_files "")
set(cal_rows "")
foreach(n ${cal_names})
  pickopt_step("calibration ${n}" OUTPUT_FILE ${cal_dir}/${n}.json ARGS calibrate --pairs ${pairs} ${cal_args_${n}} --format json)
  list(APPEND cal_files ${cal_dir}/${n}.json)
  file(READ ${cal_dir}/${n}.json j)
  string(JSON pairs_n GET "${j}" pairs)
  string(JSON inliers_n GET "${j}" inlier_count)
  set(cells "")
  foreach(key rms_m max_m loo_rms_m)
    string(JSON v ERROR_VARIABLE jerr GET "${j}" ${key})
    if(NOT jerr STREQUAL "NOTFOUND" OR v STREQUAL "null" OR v STREQUAL "")
      set(v "--")
    else()
      decimal_text("${v}" 3 2 v)
    endif()
    string(APPEND cells " & ${v}")
  endforeach()
  latex_escape("${n}" label)
  string(APPEND cal_rows "${label} & ${pairs_n} & ${inliers_n}${cells} \\\\\n")
endforeach()
file(WRITE ${OUT}/tables/calibration.tex
  "\\begin{tabular}{lrrrrr}\n\\toprule\nmethod & pairs & inliers & rms (mm) & max (mm) & leave-one-out rms (mm) \\\\\n\\midrule\n${cal_rows}\\bottomrule\n\\end{tabular}\n")
message(STATUS "paper: calibration table")
if(FIGURES)
  pickopt_step("calibration residuals figure" ARGS plot residuals ${cal_dir}/affine-ls.json ${cal_dir}/rigid-svd.json ${cal_dir}/rigid-svd+ransac.json
               --out ${OUT}/figures/calibration_residuals.png --data-out ${OUT}/figures/calibration_residuals.dat)
endif()

# ---- joint-space plans (Ma et al. 2023 Tables 4-8, Figs. 11-13; Zhang et al. 2024 Table 6): seconds at full size ---
run_experiment(ma2023_rounds ${PAPER_DIR}/descriptors/ma2023_rounds.yaml)
pickopt_step("Ma Tables 4-6 rounds (LaTeX)" OUTPUT_FILE ${OUT}/tables/ma2023_rounds.tex
             ARGS report ${OUT}/runs/ma2023_rounds --layout rounds --group-by problem.generate.fruits --format latex)
run_experiment(ma2023_tables4_6 embedded:ma2023_tables4_6)
pickopt_step("Ma Tables 4-6 methods (LaTeX)" OUTPUT_FILE ${OUT}/tables/ma2023_methods.tex
             ARGS report ${OUT}/runs/ma2023_tables4_6 --group-by entry,problem.generate.fruits
             --metrics weighted_joint_cost,motion_time_s,runtime_s --format latex)
run_experiment(ma2023_tables7_8 embedded:ma2023_tables7_8)
pickopt_step("Ma Tables 7-8 (LaTeX)" OUTPUT_FILE ${OUT}/tables/ma2023_tables7_8.tex
             ARGS report ${OUT}/runs/ma2023_tables7_8 --group-by entry,problem.generate.fruits
             --metrics energy_wh,weighted_joint_cost,motion_time_s,distance_m --format latex)
run_experiment(zhang2024_table6 embedded:zhang2024_table6)
pickopt_step("Zhang Table 6 (LaTeX)" OUTPUT_FILE ${OUT}/tables/zhang2024_table6.tex
             ARGS report ${OUT}/runs/zhang2024_table6 --group-by entry,problem.generate.fruits
             --metrics motion_time_s,weighted_joint_cost,runtime_s --format latex)
pickopt_step("plan of 10 pears (JSON)" OUTPUT_FILE ${OUT}/data/ma2023_plan_pears10.json
             ARGS plan --robot rocr6 --fruits ${PAPER_DIR}/data/pears10.csv --drop-off 0,-0.385,0.25 --solver multi-weight --format json)
if(FIGURES)
  pickopt_step("Figs. 11-13 (joint angles)" ARGS plot joints ${OUT}/data/ma2023_plan_pears10.json
               --out ${OUT}/figures/ma2023_fig11_joints.png --data-out ${OUT}/figures/ma2023_fig11_joints.dat)
  pickopt_step("energy per move of the 10-pear plan" ARGS plot energy ${OUT}/data/ma2023_plan_pears10.json
               --out ${OUT}/figures/ma2023_energy_per_move.png --data-out ${OUT}/figures/ma2023_energy_per_move.dat)
endif()

# ---- multiple arms (issue 12): Zhang Tables 7-9, an allocation in the style of Fig. 13 ------------------------------
foreach(t 7 8)
  if(SIZE STREQUAL "ci")
    set(desc ${PAPER_DIR}/ci/zhang2024_table${t}.yaml)
  else()
    set(desc embedded:zhang2024_table${t})
  endif()
  run_experiment(zhang2024_table${t} ${desc})
endforeach()
pickopt_step("Zhang Table 7 (LaTeX)" OUTPUT_FILE ${OUT}/tables/zhang2024_table7.tex
             ARGS report ${OUT}/runs/zhang2024_table7 --group-by entry,problem.generate.fruits
             --metrics region.R1,region.R2,region.R1+R2,volume.R1,volume.R2,volume_spread,makespan,reduction_vs_greedy_pct,proven --format latex)
pickopt_step("Zhang Table 8 (LaTeX)" OUTPUT_FILE ${OUT}/tables/zhang2024_table8.tex
             ARGS report ${OUT}/runs/zhang2024_table8 --group-by entry,problem.bases_m,problem.generate.fruits
             --metrics shared_fruits,region.R1+R2+R3,volume_spread,makespan,reduction_vs_greedy_pct,proven --format latex)
run_experiment(zhang2024_table9 embedded:zhang2024_table9)
pickopt_step("Zhang Table 9 (LaTeX)" OUTPUT_FILE ${OUT}/tables/zhang2024_table9.tex
             ARGS report ${OUT}/runs/zhang2024_table9 --group-by entry,problem.generate.fruits
             --metrics time_s.R1,time_s.R2,makespan,proven --format latex)
foreach(m zhang-greedy makespan)
  pickopt_step("three arms, ${m} (JSON)" OUTPUT_FILE ${OUT}/data/allocation_triangle_${m}.json
               ARGS allocate --bases "0,0 1,0 0.5,0.8660254" --generate 40 --generate-seed 1 --method ${m} --format json)
  if(FIGURES)
    pickopt_step("three arms, ${m} (figure)" ARGS plot allocation ${OUT}/data/allocation_triangle_${m}.json
                 --out ${OUT}/figures/allocation_triangle_${m}.png --data-out ${OUT}/figures/allocation_triangle_${m}.dat)
  endif()
endforeach()

# ---- energy predictors against the dynamics model (issue 11): Ma's proxy and the motion time, AUBO-i5 moves ------
run_experiment(energy_proxy_vs_dynamics embedded:energy_proxy_vs_dynamics)
pickopt_step("energy proxy vs dynamics (LaTeX)" OUTPUT_FILE ${OUT}/tables/energy_proxy_vs_dynamics.tex
             ARGS report ${OUT}/runs/energy_proxy_vs_dynamics --group-by entry,problem.source,problem.idle_power
             --metrics r_energy,r_time_energy,partial_r_given_time,r_reverse,energy_mean_j,negative_work_share --format latex)
if(FIGURES)
  pickopt_step("energy proxy vs dynamics (figure)" ARGS plot moves ${OUT}/runs/energy_proxy_vs_dynamics --method ma-proxy
               --out ${OUT}/figures/energy_proxy_vs_dynamics.png --data-out ${OUT}/figures/energy_proxy_vs_dynamics.dat)
endif()

# ---- the objectives against each other (issue 11): each objective's proven-optimal plan priced in all the others --
run_experiment(objectives_study embedded:objectives_study)
pickopt_step("objectives study (LaTeX)" OUTPUT_FILE ${OUT}/tables/objectives_study.tex
             ARGS report ${OUT}/runs/objectives_study --group-by problem.drop_off_m,problem.objective
             --metrics distance_m,weighted_joint_cost,motion_time_s,energy_wh,gear_damage_ppm --format latex)

# ---- TSPLIB benchmark: solvers against proven optima --------------------------------------------------------------
if(EXISTS ${SHARED_DATA}/tsplib/optima.csv)
  if(SIZE STREQUAL "ci")
    set(bench_args --solvers nearest,ls,sa,bnb --max-n 52)
  else()
    set(bench_args --solvers nearest,ls,sa,aco-pso,bnb --max-n 100)
  endif()
  file(REMOVE_RECURSE ${OUT}/runs/tsplib_benchmark)
  pickopt_step("TSPLIB benchmark" ARGS bench --data ${SHARED_DATA}/tsplib ${bench_args} --out ${OUT}/runs/tsplib_benchmark
               --threads ${THREADS} --quiet)
  pickopt_step("TSPLIB table (LaTeX)" OUTPUT_FILE ${OUT}/tables/tsplib.tex
               ARGS report ${OUT}/runs/tsplib_benchmark --layout bench --format latex)
else()
  set(skipped "${skipped}TSPLIB benchmark: no ${SHARED_DATA}/tsplib/optima.csv\n")
  message(STATUS "paper: not generated: TSPLIB benchmark (no ${SHARED_DATA}/tsplib/optima.csv; set -DSHARED_DATA=...)")
endif()

# Every \gtable{NAME} and \gfigure{NAME} of main.tex must have been written (figures only when drawn), unless its step
# was skipped and recorded above: a table the text cites but no step makes is a failure here, not a silent
# "not yet generated" box in the PDF.
file(READ ${PAPER_DIR}/main.tex tex)
string(REGEX MATCHALL "\\\\g(table|figure)(\\[[^]]*\\])?{[^}]+}" includes "${tex}")
set(missing "")
foreach(inc ${includes})
  string(REGEX REPLACE ".*{([^}]+)}$" "\\1" name "${inc}")
  if(inc MATCHES "^\\\\gtable")
    set(file ${OUT}/tables/${name}.tex)
  elseif(FIGURES)
    set(file ${OUT}/figures/${name}.png)
  else()
    continue()
  endif()
  if(NOT EXISTS ${file} AND NOT (name STREQUAL "tsplib" AND skipped MATCHES "TSPLIB"))
    list(APPEND missing ${file})
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "paper: main.tex includes files no step wrote: ${missing}")
endif()

configure_file(${PAPER_DIR}/main.tex ${OUT}/main.tex COPYONLY)
file(WRITE ${OUT}/skipped.txt "${skipped}")
file(WRITE ${OUT}/generated.stamp "pickopt ${PICKOPT}, SIZE=${SIZE}, FIGURES=${FIGURES}\n")
if(skipped)
  message(STATUS "paper: done in ${OUT}; not generated (see ${OUT}/skipped.txt):\n${skipped}")
else()
  message(STATUS "paper: done in ${OUT}")
endif()
