# Physics tests (C++), bad-input tests and MPI consistency tests.
# Every test asserts a number against a formula or reference with a tolerance.

set(RICOCHET_EXE $<TARGET_FILE:ricochet>)
set(TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(ricochet_cxx_test name)
  add_executable(test_${name} ${name}.cc)
  target_link_libraries(test_${name} ricochet_lib)
  deal_ii_setup_target(test_${name})
  add_test(NAME ${name} COMMAND test_${name})
endfunction()

# Tests that register themselves (issue 30 item 5): a parameter file
# anywhere below tests/ carries its tests in its header comment,
#   # Test: NAME run CHECKER ARGS...    CHECKER runs the study itself:
#                                       python3 CHECKER RICOCHET FILE RANKS ARGS
#   # Test: NAME check CHECKER [--set ENTRY=VALUE...] ARGS...
#                                       tests/run_and_check.py runs the study
#                                       (its entries changed), then CHECKER
#                                       OUTPUT_DIRECTORY ARGS
#   # Test: NAME error REGEX ENTRY=VALUE...
#                                       bad input: the file with the entries
#                                       changed (check_tools.write_study) must
#                                       fail in --check and in a run with a
#                                       message matching REGEX, doing no work
#                                       (tests/expect_error.py); error-run:
#                                       only the run must (mesh errors)
#   # Test: NAME script CHECKER ARGS... a checker with its own command line:
#                                       python3 CHECKER ARGS, where {ricochet}
#                                       and {file} stand for the executable
#                                       and the input
#   # MPI: N                            ranks of every test of the file (1;
#                                       for script: the processors it takes)
#   # Labels: LABEL...                  e.g. long (not in the default set)
#   # Base: PATH                        the tests run on PATH (from the source
#                                       root, e.g. a study in parameter_files/)
#                                       instead of this file; a *.test file
#                                       is such a description and needs one
# and this function adds them at configure time: a new test is a new file
# (or a new line in one), no edit of this list. (A value holding ';' cannot
# pass through CMake's lists: such tests keep their add_test.)
function(ricochet_register_tests)
  file(GLOB_RECURSE inputs CONFIGURE_DEPENDS ${TEST_DIR}/*.prm
       ${TEST_DIR}/*.test)
  foreach(file ${inputs})
    file(STRINGS ${file} header REGEX "^# (Test|MPI|Labels|Base):")
    set(input ${file})
    set(ranks 1)
    set(labels "")
    set(tests "")
    foreach(line IN LISTS header)
      if(line MATCHES "^# MPI: *([0-9]+) *$")
        set(ranks ${CMAKE_MATCH_1})
      elseif(line MATCHES "^# Base: *([^ ]+) *$")
        set(input ${CMAKE_SOURCE_DIR}/${CMAKE_MATCH_1})
        if(NOT EXISTS ${input})
          message(FATAL_ERROR "${file}: '${line}': no file ${input}")
        endif()
      elseif(line MATCHES "^# Labels: *(.+)$")
        separate_arguments(labels UNIX_COMMAND "${CMAKE_MATCH_1}")
      elseif(line MATCHES "^# Test: *(.+)$")
        list(APPEND tests "${CMAKE_MATCH_1}")
      else()
        message(FATAL_ERROR "${file}: header line '${line}': expected "
                            "'# MPI: N', '# Labels: ...', '# Base: PATH' or "
                            "'# Test: NAME KIND CHECKER ARGS'")
      endif()
    endforeach()
    if(file MATCHES "\\.test$" AND input STREQUAL file)
      message(FATAL_ERROR "${file}: a .test file needs '# Base: PATH'")
    endif()
    foreach(test IN LISTS tests)
      separate_arguments(words UNIX_COMMAND "${test}")
      list(LENGTH words n)
      if(n LESS 3)
        message(FATAL_ERROR "${file}: '# Test: ${test}': expected NAME KIND CHECKER [ARGS]")
      endif()
      list(POP_FRONT words name kind checker)
      if(kind STREQUAL "run")
        add_test(NAME ${name}
                 COMMAND /usr/bin/python3 ${TEST_DIR}/${checker} ${RICOCHET_EXE}
                         ${input} ${ranks} ${words})
      elseif(kind STREQUAL "check")
        add_test(NAME ${name}
                 COMMAND /usr/bin/python3 ${TEST_DIR}/run_and_check.py
                         ${RICOCHET_EXE} ${input} ${ranks}
                         ${TEST_DIR}/${checker} ${words})
      elseif(kind STREQUAL "script")
        # A checker with its own command line: {ricochet} and {file} stand
        # for the executable and the input.
        set(arguments "")
        foreach(word IN LISTS words)
          string(REPLACE "{ricochet}" "${RICOCHET_EXE}" word "${word}")
          string(REPLACE "{file}" "${input}" word "${word}")
          list(APPEND arguments "${word}")
        endforeach()
        add_test(NAME ${name}
                 COMMAND /usr/bin/python3 ${TEST_DIR}/${checker} ${arguments})
      elseif(kind STREQUAL "error" OR kind STREQUAL "error-run")
        # (Here "checker" is the expected message's regex.)
        set(run_only "")
        if(kind STREQUAL "error-run")
          set(run_only --run-only)
        endif()
        add_test(NAME ${name}
                 COMMAND /usr/bin/python3 ${TEST_DIR}/expect_error.py ${run_only}
                         ${RICOCHET_EXE} ${input} ${checker} ${words})
      else()
        message(FATAL_ERROR "${file}: '# Test: ${test}': the kind must be run, check, script, error or error-run, not '${kind}'")
      endif()
      set_tests_properties(${name}
                     PROPERTIES PROCESSORS ${ranks})
      if(labels)
        set_tests_properties(${name}
                     PROPERTIES LABELS "${labels}")
      endif()
    endforeach()
  endforeach()
endfunction()
ricochet_register_tests()

ricochet_cxx_test(jaumann_simple_shear)
ricochet_cxx_test(kernel_consistency)
ricochet_cxx_test(spinning_particle)
ricochet_cxx_test(free_vibration)
ricochet_cxx_test(mixed_fidelity_transfer)
ricochet_cxx_test(contact_sizing)
ricochet_cxx_test(j2_material_point)
# Choices declared once and time-series rows by name (issue 30).
ricochet_cxx_test(choices_and_rows)
# The moving-mesh interface of the coupling (position source, stage hook,
# stable step, step-averaged loads) on the oscillating-cylinder study.
add_executable(test_gas_position_source gas_position_source.cc)
target_link_libraries(test_gas_position_source ricochet_lib)
deal_ii_setup_target(test_gas_position_source)
add_test(NAME gas_position_source
         COMMAND test_gas_position_source
                 ${CMAKE_SOURCE_DIR}/parameter_files/gas-oscillating-cylinder.prm)

# The rezone's conservative remap on its own: conservation to round-off,
# second order (issue 34 item 6).
add_executable(test_gas_remap_cycle gas_remap_cycle.cc)
target_link_libraries(test_gas_remap_cycle ricochet_lib)
deal_ii_setup_target(test_gas_remap_cycle)
add_test(NAME gas_remap_cycle
         COMMAND test_gas_remap_cycle
                 ${CMAKE_SOURCE_DIR}/parameter_files/gas-closed-box.prm)

# Bad input: a clear message naming subsection, entry, value and what is
# allowed, a non-zero exit code, and no work done. The particle, material,
# contact and simulation cases register from the header of
# tests/inputs/base.prm (kind error, tests/expect_error.py).

# Parallel: the same time series on 1 and 2 ranks.
add_test(NAME mpi_two_ranks_same_timeseries
         COMMAND ${TEST_DIR}/compare_ranks.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/two_spheres_mpi.prm 2)
set_tests_properties(mpi_two_ranks_same_timeseries
                     PROPERTIES PROCESSORS 2)

ricochet_cxx_test(gmsh_particle)
target_compile_definitions(test_gmsh_particle PRIVATE
                           RICOCHET_TEST_INPUTS="${TEST_DIR}/inputs")

# Contact with rigid walls (issue 3, first part).
set(PRM_DIR ${CMAKE_SOURCE_DIR}/parameter_files)
# The same sphere as a body of revolution (Two-dimensional model =
# axisymmetric), against the same Hertz solution and tolerances.
# Axisymmetric against 3D for the same collision: rebound ratio, filtered
# peak force and contact duration within 2 %. Elastic (the Hertz sphere) and
# elastic-perfectly plastic (100 V_y; parameter_files/plastic-sphere-wall.prm).
add_test(NAME axisymmetric_vs_3d_elastic
         COMMAND ${TEST_DIR}/check_axisymmetric_vs_3d.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/hertz-sphere-wall.prm wall0_p0 0.02)
add_test(NAME axisymmetric_vs_3d_plastic
         COMMAND ${TEST_DIR}/check_axisymmetric_vs_3d.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/plastic-sphere-wall.prm wall0_p0 0.02
                 "s/grading = 0.7/grading = 1/")
set_tests_properties(axisymmetric_vs_3d_elastic axisymmetric_vs_3d_plastic
                     PROPERTIES PROCESSORS 2)
# The elastic comparison has the label long (28 s; issue 34's heat checks
# took its room in the default set); the plastic one stays.
set_tests_properties(axisymmetric_vs_3d_elastic PROPERTIES LABELS long)
add_test(NAME mpi_two_ranks_wall_contact
         COMMAND ${TEST_DIR}/compare_ranks.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/oblique-impact.prm 2)
set_tests_properties(mpi_two_ranks_wall_contact
                     PROPERTIES PROCESSORS 2)

# Contact between particles (issue 3, second part).
add_test(NAME mpi_two_ranks_particle_contact
         COMMAND ${TEST_DIR}/compare_ranks.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/head_on_coarse.prm 2)
set_tests_properties(mpi_two_ranks_particle_contact
                     PROPERTIES PROCESSORS 2)

# Regression of elastic rebound ratios, peak forces and contact durations at
# 50, 100 and 150 m/s per particle, run on 2 ranks as the references were
# written. 3D: relative 1e-6 (1 and 2 ranks agree to all 9 digits). 2D: per
# column (normal and speed rebound ratio, filtered peak force, duration) a
# few times what 1 and 2 ranks differ by (measured 1.1e-5, 1.1e-5, 1e-8,
# 4.6e-4: the coarse 2D line contact amplifies round-off; contact end is
# decided within a step), so a change of the rebound ratio by 1e-4 shows.
set(rebound_tolerance_2d 5e-5,5e-5,1e-5,2e-3)
set(rebound_tolerance_3d 1e-6)
foreach(d 2d 3d)
  add_test(NAME rebound_regression_elastic_${d}
           COMMAND ${TEST_DIR}/rebound_regression.sh ${RICOCHET_EXE}
                   ${TEST_DIR}/inputs/rebound_${d}.prm
                   ${TEST_DIR}/references/rebound_elastic_${d}.txt 2
                   ${rebound_tolerance_${d}})
  set_tests_properties(rebound_regression_elastic_${d}
                     PROPERTIES PROCESSORS 2)
endforeach()

# Coulomb friction of a block dragged over a wall: mu_d N while sliding,
# no sliding below mu_s N (parameter_files/sliding-block.prm).

# Contact patch test: uniform interface pressure between stacked blocks
# (parameter_files/contact-patch.prm), matching and non-matching meshes.

# Hertz for two elastic spheres (parameter_files/hertz-elastic-spheres.prm):
# as bodies of revolution in the default set (4 s; measured F/F_H = 1.018,
# t_c/t_H = 0.986), in 3D with 11k cells and one level finer with the label
# long (about 3.5 and 15 min on 2 cores).
add_test(NAME particle_hertz_spheres_axisymmetric
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/hertz-elastic-spheres.prm 2 ${TEST_DIR}/check_hertz_spheres.py
                 "s/set Dimension = 3/set Dimension = 2\\n  set Two-dimensional model = axisymmetric/; s/set Shape = sphere/set Shape = disk/g; s/set Center = -1.0002e-3, 0, 0/set Center = -1.0002e-3, 0/; s/set Center = 1.0002e-3, 0, 0/set Center = 1.0002e-3, 0/; s/set Velocity = 0.5, 0, 0/set Velocity = 0.5, 0/; s/set Velocity = -0.5, 0, 0/set Velocity = -0.5, 0/; s/set Local refinement direction = 1, 0, 0/set Local refinement direction = 1, 0/; s/set Local refinement direction = -1, 0, 0/set Local refinement direction = -1, 0/")
set_tests_properties(particle_hertz_spheres_axisymmetric
                     PROPERTIES PROCESSORS 2)
# Axisymmetric, per column as in 2D: elastic 1 vs 2 ranks measured 2.3e-5,
# 2.3e-5, 8.4e-7, 3.7e-3; elastic-plastic 1.0e-3, 1.0e-3, 8.4e-4, 3.7e-3.
set(rebound_tolerance_elastic 1e-4,1e-4,1e-5,8e-3)
set(rebound_tolerance_j2 2e-3,2e-3,2e-3,8e-3)
foreach(model elastic j2)
  if(model STREQUAL "elastic")
    set(input rebound_axisymmetric)
  else()
    set(input rebound_axisymmetric_j2)
  endif()
  add_test(NAME rebound_regression_${model}_axisymmetric
           COMMAND ${TEST_DIR}/rebound_regression.sh ${RICOCHET_EXE}
                   ${TEST_DIR}/inputs/${input}.prm
                   ${TEST_DIR}/references/${input}.txt 2
                   ${rebound_tolerance_${model}})
  set_tests_properties(rebound_regression_${model}_axisymmetric
                     PROPERTIES PROCESSORS 2)
endforeach()
# Elastic-perfectly plastic sphere on a rigid wall against Thornton (1997)
# (scripts/thornton-study, axisymmetric, meshes graded to resolution N =
# contact radius / smallest cell). Near yield (1.25 and 2 V_y) and at 10
# V_y: the two meshes within 1 %, Thornton within 5 % below 1.5 V_y
# (measured 0.8 %), the N = 16 result within 1 % of the converged N = 32
# one at 2 and 10 V_y (tests/references/thornton_wall.txt), and plasticity
# accounts for the lower rebound: an elastic twin on the same mesh rebounds
# at 1.0000, and e_el^2 - e^2 equals the plastic work per impact energy
# within 15 % (measured 2.2 %, 5.1 %, 10 %; the rest is the elastic
# vibration left in the sphere), so a purely elastic run fails. At 100 and
# 1000 V_y: the two meshes within 1 % and the N = 32 result within 1 % of
# the converged N = 64 reference.
# The default set runs 1.25 V_y against Thornton's published law within 5
# % (the one comparison with Thornton in the default set); the three
# speeds, with the regression reference at 2 and 10 V_y, have the label
# long (since the normal contact damping's step bound, 165 s). (Until
# issue 32's packed and fluidized beds, the default set ran 2 V_y too.)
add_test(NAME thornton_near_yield
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/thornton-study
                 --exe ${RICOCHET_EXE} --out thornton-near-yield --np 2
                 --ratios 1.25,2,10 --resolutions 8,16
                 --check-converged 0.01 --check-thornton-below 1.5 0.05
                 --check-plastic 0.15
                 --check-reference ${TEST_DIR}/references/thornton_wall.txt 0.01)
set_tests_properties(thornton_near_yield
                     PROPERTIES LABELS long)
add_test(NAME thornton_near_yield_1p25vy
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/thornton-study
                 --exe ${RICOCHET_EXE} --out thornton-near-yield-1p25vy --np 2
                 --ratios 1.25 --resolutions 8,16
                 --check-converged 0.01 --check-thornton-below 1.5 0.05
                 --check-plastic 0.15)
# The default set runs 1000 V_y (about 30 s), the label long 100 V_y too.
add_test(NAME thornton_high_speed
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/thornton-study
                 --exe ${RICOCHET_EXE} --out thornton-high-speed --np 2
                 --ratios 1000 --resolutions 16,32 --check-converged 0.01
                 --check-reference ${TEST_DIR}/references/thornton_wall.txt 0.01)
add_test(NAME thornton_high_speed_100vy
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/thornton-study
                 --exe ${RICOCHET_EXE} --out thornton-high-speed-100vy --np 2
                 --ratios 100 --resolutions 16,32 --check-converged 0.01
                 --check-reference ${TEST_DIR}/references/thornton_wall.txt 0.01)
set_tests_properties(thornton_high_speed_100vy
                     PROPERTIES LABELS long)
set_tests_properties(thornton_near_yield thornton_near_yield_1p25vy thornton_high_speed thornton_high_speed_100vy
                     PROPERTIES PROCESSORS 2)
add_test(NAME rebound_regression_j2_3d
         COMMAND ${TEST_DIR}/rebound_regression.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/rebound_3d_j2.prm
                 ${TEST_DIR}/references/rebound_j2_3d.txt 2 1e-6)
set_tests_properties(rebound_regression_j2_3d
                     PROPERTIES PROCESSORS 2)

# J2 plasticity (issue 5): material point, volumetric locking, collisions.
add_test(NAME j2_volumetric_locking
         COMMAND ${TEST_DIR}/check_locking.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/plastic-upsetting.prm)
# The study scripts/run runs, as shipped (parameter_files/coupled-collision.prm,
# 2 ranks): the seed's findings (J2 rebound in 0.16-0.5, the flow's push
# across the path, symmetric; the force on the line of centres), the open
# channel's mass balance (change less net inflow) to 1e-12, the log's
# plane-strain units (N/m, J/m), and a regression of its printed numbers
# within 1 % (tests/check_shipped_study.py).
add_test(NAME j2_extreme_impact_500
         COMMAND ${TEST_DIR}/check_extreme_impact.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/rebound_3d_j2.prm)
set_tests_properties(j2_extreme_impact_500
                     PROPERTIES PROCESSORS 2)

# Gas (issue 4): exact Riemann solutions (L1 error of the density at three
# resolutions and the observed order), positivity in the near-vacuum "123"
# problem, conservation in a closed box, 1 vs 2 ranks.
# Navier–Stokes: the same blast with viscosity, heat conduction (Prandtl
# 0.72) and no-slip adiabatic walls (walls at rest do no work and pass no
# heat): mass and energy to round-off, 1, 2 and 3 ranks bit-identical, 2D
# and 3D. (The entry is inserted into Gas: gas-closed-box.prm is inviscid.)
# End time 0.6 ms: later, the reflected shocks amplify the round-off that
# breaks the mirror symmetry (a blast in a box is physically unstable): the
# momentum grows from 1e-17 to 5e-9 of M c by 1 ms with viscosity and to
# 1e-6 by 4 ms with or without it; until 0.6 ms it stays below 1e-16. In
# 3D (20^3 cells) the converging spherical blast amplifies it sooner
# (1e-17 at 0.25 ms, 3e-15 by 0.45 ms inviscid, 4e-12 by 0.5 ms viscous).
set(GAS_BOX_3D "Simulation/Dimension=3" "Subdivisions=20, 20, 20"
    "Lower corner=-0.5, -0.5, -0.5" "Upper corner=0.5, 0.5, 0.5"
    "Initial velocity=0\; 0\; 0" "End time=2.5e-4"
    "Initial density=(x*x + y*y + z*z < 0.01 ? 1e6 : 1e5) / (287.05 * 300)"
    "Initial pressure=x*x + y*y + z*z < 0.01 ? 1e6 : 1e5")
add_test(NAME gas_closed_box_viscous_3d
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_gas.py closed-box
                 ${RICOCHET_EXE} ${PRM_DIR}/gas-closed-box.prm
                 Gas/Viscosity=0.5 "Type=no-slip wall" ${GAS_BOX_3D})
add_test(NAME gas_mpi_ranks_viscous_3d
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_gas.py ranks
                 ${RICOCHET_EXE} ${PRM_DIR}/gas-closed-box.prm
                 Gas/Viscosity=0.5 "Type=no-slip wall" ${GAS_BOX_3D} --ranks=2)
# The default shock switch (HLLE blended in at strong pressure jumps): mass
# and energy to round-off; its kinks amplify the round-off that breaks the
# mirror symmetry (measured 6.7e-8 of M c; pure HLLC 2e-14).
# HLLE with Venkatakrishnan's limiter: the combination that differed by
# 1e-3 between partitions before the faces were sorted globally.
# Bit-identical on 1, 2 and 3 ranks on every kind of gas mesh: the box
# (above), a channel with holes, a plate with a hole and a Gmsh O-grid.
# (Before the faces were sorted by CellId, 3 ranks differed from 1 by
# 1e-14 on the box after 2 steps and by 7.7e-5 on the channel with holes.)
set_tests_properties(gas_closed_box_viscous_3d gas_mpi_ranks_viscous_3d
                     PROPERTIES PROCESSORS 2)
# Compressible Couette flow with heat against the exact Navier–Stokes
# solution (issue: observed order >= 1.8; measured 2.00 for T and u in all
# three cases between 32 and 64 cells); the isothermal case also checks the
# wall shear force mu U / H A of the time series to 1e-6.
foreach(case isothermal adiabatic sutherland)
  add_test(NAME gas_couette_${case}
           COMMAND /usr/bin/python3 ${TEST_DIR}/check_couette.py ${RICOCHET_EXE}
                   ${PRM_DIR}/gas-couette-heat.prm 16,32,64 --case ${case}
                   --min-order 1.8)
endforeach()
function(ricochet_gas_error_test name edit regex)
  add_test(NAME bad_input_${name}
           COMMAND ${TEST_DIR}/expect_error.sh ${RICOCHET_EXE}
                   ${PRM_DIR}/gas-sod.prm "${edit}" "${regex}")
endfunction()
ricochet_gas_error_test(gas_mesh_motion_displacement
                        "s/subsection Gas/subsection Gas\\n  subsection Mesh motion\\n    set Type = function\\n    set Displacement = x*; 0\\n  end/"
                        "Gas/Mesh motion.*Displacement.*x\\*; 0.*2 expressions in x, y, t")

# The other fluxes and first order on Sod (measured L1 at 400 cells: HLLE
# 1.44e-3, Rusanov 1.84e-3, first-order HLLC 8.4e-3, orders 0.87/0.90/0.66).
# Minmod (Barth–Jespersen with half the neighbour range): the most
# diffusive limiter, between Barth–Jespersen (1.38e-3) and first order.
# Smooth flow: second order in L1 (issue: >= 1.8; measured 2.29 with the
# Venkatakrishnan limiter between 64^2 and 128^2 cells).
# The low-Mach correction (Gas/Low Mach correction, Thornber et al. 2008)
# on a stationary isentropic vortex at Mach 0.055 against the exact steady
# state after one core revolution: with it, L1(u) / u_max <= 4e-3 (measured
# 1.45e-3) and >= 99 % of the kinetic energy kept (99.79 %), and at least 4x
# less error than without (7.3x). tests/check_low_mach_vortex.py, 30 s.
# Subsonic inflow (total p, T) and outflow (static p): the channel settles
# to the uniform isentropic state of p0/p (measured deviation 2e-10).
# Parallel HDF5/XDMF fields (2 ranks) agree with cells.csv and gas.pvd.
# Bow shock in front of a circular cylinder (tests/check_standoff.py).
# References: an independent solver, rhoCentralFoam (Kurganov flux, body-
# fitted polar meshes at four resolutions, run on this machine; issue 16):
# Delta/R = 0.700 +- 0.002 at Mach 3, 0.447 +- 0.002 at Mach 6. Ours (HLLE,
# Venkatakrishnan) at 3/4/5 refinements: Mach 3 0.7219 / 0.7031 / 0.7006,
# Mach 6 0.4587 / 0.4529 / 0.4478 (converging on the reference). Asserted:
# the reference within 1 % on the finest mesh a test can afford (Mach 3 at 4
# refinements; Mach 6 at 4 refinements within 2 %, at 5 within 1 % in the
# long set), symmetry, Billig's fit (7.4 % low at Mach 3) as a loose check.
# Gmsh import: the same flow on an O-grid mesh read from a .msh file
# (tests/make_ogrid_msh.py, 12.8k cells, boundary ids named in the .prm).
add_test(NAME gas_cylinder_gmsh_ogrid
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_standoff.py ${RICOCHET_EXE}
                 ${PRM_DIR}/gas-cylinder-mach3.prm --ogrid ""
                 --reference 0.700 --reference-tolerance 0.01
                 --billig-tolerance 0.10)
set_tests_properties(gas_cylinder_gmsh_ogrid
                     PROPERTIES PROCESSORS 2)
# An initial state that is not finite (1/0, sqrt(-1)) or not positive is
# refused before any step, naming the entry and the place (issue 16 item 5;
# it used to fail at step 0 with CFL advice; on 2 ranks both stop with it).
add_test(NAME bad_input_gas_initial_velocity_not_finite
         COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE} ${PRM_DIR}/gas-sod.prm
                 "s#set Initial velocity = 0; 0#set Initial velocity = sqrt(x - 2); 0#"
                 "Initial velocity = sqrt.x - 2.; 0 is not finite at x = ")
# A mesh whose boundary id (0: square.msh has no boundary lines) is not
# named in 'Boundary ids' stops the run before any step.
add_test(NAME bad_input_gas_gmsh_unnamed_id
         COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE}
                 ${PRM_DIR}/gas-cylinder-mach3.prm
                 "s/set Domain = plate with hole/set Domain = gmsh/; s#set Mesh file =.*#set Mesh file = ${TEST_DIR}/inputs/square.msh#"
                 "boundary faces of id 0, which .Boundary ids")
# Meshes with holes generated in code (Domain = channel with holes): two
# mirror-symmetric cylinders loaded by a blast get equal and opposite
# forces (measured 1e-7 relative) and the box keeps mass and energy; a
# 3D box with a spherical hole converges to the exact gas volume at second
# order (measured 1.96).
function(ricochet_holes_error_test name edit regex)
  add_test(NAME bad_input_${name}
           COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE}
                   ${PRM_DIR}/gas-two-holes-blast.prm "${edit}" "${regex}")
endfunction()
ricochet_holes_error_test(gas_hole_off_block_centre
  "s/set Hole centers = .*/set Hole centers = -2.5e-3, 0; 2e-3, 0/"
  "hole 1 at .* is not at the centre of a block")
# Holes of different radii in one channel: the gas area converges to the
# box's minus pi (R1^2 + R2^2) (measured order 1.998, 3.4e-5 at 4
# refinements).
# HLLC with the shock switch (Gas/Shock switch pressure ratio = 2) at the
# Mach 3 cylinder: without it HLLC forms a carbuncle (densities above and
# below the axis differ by 110 %, Delta/R = 0.719); with it 0.7032, the
# rows agree to 7.8e-3.

# The test helpers themselves: compare_csv.py fails on NaN, inf, a missing
# column or row; edit_prm.py on an edit that changes nothing; write_study on
# an entry it cannot place; run_checks on a NaN measurement.
add_test(NAME test_helpers_fail_on_bad_input
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_helpers.py)
# `ricochet --print-parameters > all.prm` is a valid study as printed, and
# runs after an edit (the round trip README promises).
add_test(NAME print_parameters_round_trip
         COMMAND ${TEST_DIR}/check_print_parameters.sh ${RICOCHET_EXE})
# A meshed particle has the mass of the body it models (within 1e-3;
# masses integrated over the curved reference geometry), Q2 also its moment
# of inertia; Q1 inertia (lumped at the nodes) converges at second order.
add_test(NAME particle_mass_of_the_body
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_body_mass.py ${RICOCHET_EXE})

# 3 and 4 MPI ranks (oversubscribed on 2 cores). 3D contact across rank
# boundaries: the time series of 1 and N ranks agree to 1e-9 of each
# column's scale (measured 6e-14; the stable step is now found on the same
# cells on every partition). The total momentum, angular momentum and spins
# of a head-on pair are zero up to round-off: judged against m v, m v R and
# v / R. Axisymmetric elastic-plastic contact, 1 vs 3 ranks: the collision
# results within 1e-9 (measured at b365f04: rebound ratio 6e-15, filtered
# peak force 1e-16, duration 0, impulse 3e-15, plastic work 2e-15; an
# earlier version amplified the contact sums' round-off to 2e-3).
foreach(n 3 4)
  add_test(NAME mpi_${n}_ranks_particle_contact
           COMMAND ${TEST_DIR}/compare_ranks.sh ${RICOCHET_EXE}
                   ${TEST_DIR}/inputs/head_on_coarse.prm ${n} 1e-9 --scale
                   momentum_=1.6e-3 angular_momentum_=1.6e-6 p0_w=5e4 p1_w=5e4)
  set_tests_properties(mpi_${n}_ranks_particle_contact
                     PROPERTIES PROCESSORS 2)
endforeach()
add_test(NAME mpi_3_ranks_wall_contact
         COMMAND ${TEST_DIR}/compare_ranks.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/oblique-impact.prm 3)
add_test(NAME mpi_3_ranks_axisymmetric_j2
         COMMAND bash -c "sed s/SPEED/150/g ${TEST_DIR}/inputs/rebound_axisymmetric_j2.prm > axisymmetric-j2-150.prm && /usr/bin/python3 ${TEST_DIR}/compare_summaries.py ${RICOCHET_EXE} $PWD/axisymmetric-j2-150.prm 3 1e-9 pair0_1_normal_rebound_ratio pair0_1_peak_normal_force_filtered pair0_1_contact_duration pair0_1_impulse_x p0_plastic_work")
set_tests_properties(mpi_3_ranks_wall_contact mpi_3_ranks_axisymmetric_j2
                     PROPERTIES PROCESSORS 2)
# Plane wave in a bar hitting a wall end-on (parameter_files/bar-impact.prm):
# contact time 2 L / c, force rho c v A (elementary wave theory).
# Linear, Swift, Ludwik and table hardening in a full simulation: uniaxial
# compression of a cube between frictionless walls, wall stress = the flow
# curve at the reported plastic strain, and that strain = the log strain.
add_test(NAME j2_hardening_laws_uniaxial
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_hardening.py ${RICOCHET_EXE})
# Time-step halving of an elastic-plastic collision: the answer converges
# and the energy balance error falls at second order.
# Q2 elements in a collision: the axisymmetric Hertz sphere on a wall
# (measured F/F_H = 1.017, t_c/t_H = 0.990 with the real sphere's mass).
# Friction between two particles: oblique sphere-sphere impact in gross
# sliding against impulse theory (parameter_files/oblique-pair.prm).
# Gas accuracy in 3D: Sod's tube as a box of N x 2 x 2 hexahedra against the
# exact solution (measured L1(rho) 1.419e-3 at 400 cells, as in 2D).
# Toro's five Riemann problems (Table 4.1; test 5 from x0 = 0.4) with the
# default scheme (HLLC + shock switch, the characteristic limiter, SSP-RK3,
# CFL 0.5), L1(rho) at 100-800 cells. Each must be at least as accurate as
# the central-upwind reference of issue 16 on every mesh (Kurganov-Noelle-
# Petrova, van Leer, forward Euler at CFL 0.25: scripts/central-upwind-
# reference, which reproduces the issue's test 3 numbers), within 10 % of
# the value measured at 800 cells (session 15) and converging (order >= 0.5
# between 400 and 800 cells; test 2 from 100 cells: its near-vacuum centre
# keeps a start-up entropy error that every scheme carries and that stalls
# the order between 400 and 1600 cells). Seen to fail: the Barth-Jespersen
# limiter of sessions 6-14 exceeds the reference on every mesh of tests 1,
# 3, 4 and 5 (by 6-44 %).
set(toro_max_error_1 6.3e-4)
set(toro_max_error_2 7.6e-4)
set(toro_max_error_3 1.41e-2)
set(toro_max_error_4 1.73e-2)
set(toro_max_error_5 6.25e-2)
set(toro_reference_1 5.680e-3,3.055e-3,1.532e-3,7.491e-4)
set(toro_reference_2 1.635e-2,1.412e-2,1.145e-2,9.213e-3)
set(toro_reference_3 1.219e-1,7.089e-2,3.118e-2,1.611e-2)
set(toro_reference_4 1.141e-1,6.642e-2,3.151e-2,1.914e-2)
set(toro_reference_5 4.017e-1,2.020e-1,1.079e-1,6.894e-2)
set(toro_order_1 --min-order 0.5)
set(toro_order_2 --min-order 0.8 --order-from 100)
set(toro_order_3 --min-order 0.5)
set(toro_order_4 --min-order 0.5)
set(toro_order_5 --min-order 0.5)
foreach(t 1 2 3 4 5)
  add_test(NAME gas_toro_${t}
           COMMAND /usr/bin/python3 ${TEST_DIR}/check_riemann.py ${RICOCHET_EXE}
                   ${PRM_DIR}/gas-sod.prm toro${t} 100,200,400,800
                   --max-error ${toro_max_error_${t}} ${toro_order_${t}}
                   --reference ${toro_reference_${t}})
endforeach()

# Toro's test 3 run past the time its shock (pressure ratio 46,000) and its
# contact leave through the transmissive boundary (t = 0.03): positive
# throughout and the interior still the exact solution (L1 2.5e-4 at 800
# cells, order 0.90). It stopped at step 2347 with a negative pressure in
# the last cell before the limiter bounded the reconstruction at open
# boundary faces too (issue 16 item 5). Seen to fail: the characteristic
# limiter at the cells of open boundaries too (4.30e-4: an entropy error
# stays behind where the contact left).

# The gas extremes (issue 16 item 5; label `extremes`, part of the default
# set: about 1 min in all). Strong blasts (pressure ratios 1e3, 1e6, 1e10)
# leave through every boundary type: positive, energy balanced by the
# boundary fluxes (the walls failed at 1e6 and 1e10 before the limiter kept
# wall-face states above half the cell's: seen). A Mach 20 stream against a
# wall (the reflected shock of pressure ratio 674; measured L1(rho)
# 1.71e-1 at 400 cells, order 0.97: a start-up error at the wall and
# post-shock noise of the slow shock dominate) and two rarefactions that
# open a vacuum (5x the speeds of the 123 problem; 4.07e-3 at 800 cells,
# Barth-Jespersen 6.73e-3) against their exact solutions. A Mach 20
# cylinder with the default scheme (HLLC, shock switch, characteristic
# limiter): positive, symmetric to 1e-2 (measured 7e-14; Barth-Jespersen
# 2.3e-6), stand-off within 5 % of Billig (measured -3.3 %).
# Seen to fail: 'Shock switch layers = 0' (the carbuncle: asymmetry 8.5e-2).
# Twenty times the 123 problem's speeds (Mach 53 each side, t = 0.01): the
# second-order update next to the vacuum loses positivity (step 27 at 200
# cells, with HLLC or HLLE, at CFL 0.25 too) and the step is taken again
# with those cells at first order (Gas/Positivity retries). Measured L1(rho)
# 2.69e-2 / 2.41e-2 / 2.04e-2 / 1.60e-2 at 100-800 cells (order 0.35 at the
# finest; Barth-Jespersen 4.29e-2 ... 2.64e-2, Order 1 9.54e-2 ...
# 2.86e-2). Seen to fail: Positivity retries = 0 stops at step 27
# (Barth-Jespersen).
# A gas step that collapses (a near vacuum in a Navier-Stokes run: its
# viscous limit shrinks with the density) is warned about once, naming the
# limiting cell and the cause; the inviscid vacuum above gives no warning
# (tests/check_gas_step_warning.sh, 10 s). Seen to fail: viscosity 1e-3
# (the step falls only 30x: no warning).
add_test(NAME gas_extremes_step_collapse_warning
         COMMAND ${TEST_DIR}/check_gas_step_warning.sh ${RICOCHET_EXE} ${PRM_DIR}/gas-123.prm)
set_tests_properties(gas_extremes_step_collapse_warning
                     PROPERTIES LABELS extremes)

# Contact forces readable at the reference study's speeds (issue 13): the
# normal contact damping makes sampled and filtered peaks agree within 5 %
# in the six axisymmetric reference collisions at the 3D safety factor 0.8,
# stable, with the elastic ones losing < 0.5 % to the damper
# (tests/check_reference_study.py; measured 1.004-1.031, < 2e-4).
add_test(NAME reference_study_clean_forces
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_reference_study.py clean-forces)
# The J2 150 m/s peak force mesh-converged within 3 % (2 vs 3 local levels).
add_test(NAME j2_peak_force_mesh_convergence
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_reference_study.py mesh-convergence)
# Oblique elastic-plastic impact with friction: the direction of the peak
# force steady within 1 degree (sampled vs filtered), friction ratio mu.
set_tests_properties(reference_study_clean_forces j2_peak_force_mesh_convergence
                     PROPERTIES PROCESSORS 2)

# Moving gas mesh (ALE, issue 14). Free-stream preservation: a uniform
# flow stays uniform to 1e-12 while the interior vertices move randomly
# (0.2 of the cell size), in 2D (1 rank) and 3D (2 ranks); cell volumes
# advanced by the faces' swept volumes equal the exact volumes of the
# moved vertices (tests/check_freestream.py; measured 3e-14 and 7e-14 /
# 7e-13; without the ALE flux term the density drifts by 5 % in 10 steps
# and the run loses positivity).
add_test(NAME gas_moving_mesh_freestream_3d
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/gas_freestream_moving.prm 2 ${TEST_DIR}/check_freestream.py
                 "s/set Dimension = 2/set Dimension = 3/; s/set Lower corner = 0, 0/set Lower corner = 0, 0, 0/; s/set Upper corner = 1, 1/set Upper corner = 1, 1, 1/; s/set Subdivisions = 16, 16/set Subdivisions = 8, 8, 8/; s/set Initial velocity = 100; 50/set Initial velocity = 100; 50; -30/; s/set Velocity = 100, 50/set Velocity = 100, 50, -30/g"
                 1.2 100,50,-30 1e5)
set_tests_properties(gas_moving_mesh_freestream_3d
                     PROPERTIES PROCESSORS 2)
# A blast in a closed box on a randomly moving mesh: mass and energy kept
# to round-off (measured 4e-14, 2e-14; the moving mesh breaks the mirror
# symmetry, so the momentum the walls give is not zero: 6e-5 of M c), and
# 1, 2, 3 ranks bit-identical.
# A piston (moving end wall, stretching mesh) pushed into gas at rest and
# withdrawn from it at 0.5 (Mach 0.42): shock / rarefaction against the
# exact solution (tests/check_riemann.py piston-push, piston-pull; measured
# L1(rho) 8.0e-4 / 6.8e-4 at 400 cells, order 0.98 / 1.01; the star
# velocity equals the piston's).
# Every study in parameter_files/ is valid input (ricochet --check parses it
# and checks every value, as a run would before any work).
file(GLOB RICOCHET_STUDIES ${PRM_DIR}/*.prm)
foreach(study ${RICOCHET_STUDIES})
  get_filename_component(name ${study} NAME_WE)
  add_test(NAME parameter_file_valid_${name} COMMAND ${RICOCHET_EXE} --check ${study})
  set_tests_properties(parameter_file_valid_${name}
                     PROPERTIES
                       PASS_REGULAR_EXPRESSION "is valid")
endforeach()
# A cylinder oscillating (translation and rotation) in a closed box on a
# moving mesh, the cells around it moving rigidly and blended out
# (parameter_files/gas-oscillating-cylinder.prm, Gas/Mesh motion/Type =
# rigid body): mass kept to round-off, volumes consistent, 1 = 2 ranks
# bit-identical.
# Galilean check: a cylinder / sphere moving at Mach 2 through gas at rest
# on the moving mesh against the same body at rest in a Mach 2 stream
# (force histories and surface pressures within 1 %; tests/check_galilean.py).
# Two bodies, each with its own rigid motion and boundary id, in a closed box
# (mass, energy balance, volumes to round-off; mirrored forces).
# The Laplace mesh motion takes the 2.5 cm translation that folds the blend
# law (gas_moving_mesh_quality_stop) with every conservation check.
add_test(NAME gas_moving_mesh_laplacian_large_motion
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/gas-oscillating-cylinder.prm 2 ${TEST_DIR}/check_moving_body.py
                 "s/set Translation = 0.002 \\* sin/set Translation = 0.025 * sin/; s/    set Blend radius = 0.04/    set Blend radius = 0.04\\n    set Interior motion = laplacian/; s/set End time = 1e-3/set End time = 2.5e-4/"
                 --min-jacobian=0.1)
set_tests_properties(gas_moving_mesh_laplacian_large_motion
                     PROPERTIES PROCESSORS 2)
# Gap closure: two cylinders driven together until the gap closes, held and
# driven apart (tests/check_gap_closure.py), and 1 vs 2 ranks through the
# closing.
add_test(NAME bad_input_gas_mesh_motion_blend_reaches_wall
         COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE} ${PRM_DIR}/gas-sod.prm
                        "s/subsection Gas/subsection Gas\\n  set Domain = plate with hole\\n  set Hole centers = 0.5, 0.0025\\n  set Hole radius = 0.001\\n  subsection Mesh motion\\n    set Type = rigid body\\n    set Body center = 0.5, 0.0025\\n    set Rigid radius = 0.0015\\n    set Blend radius = 0.3\\n  end/"
                        "boundary vertex at .* lies between the Rigid radius and the Blend radius")
# The gas's failure report: a one-row piston channel stretched at up to
# 40,000 m/s stops (with Gas/Positivity retries = 0) with a message naming
# the step, cell, state, boundaries and face speed, after writing the
# failed state; with the default retries it completes, mass kept to 1e-12
# (tests/check_gas_failure.sh).
add_test(NAME gas_failure_report
         COMMAND ${TEST_DIR}/check_gas_failure.sh ${RICOCHET_EXE} ${PRM_DIR}/gas-piston.prm)
# The mesh-quality monitor stops a moving mesh that would fold a cell,
# naming it, after writing the last good state (tests/check_mesh_quality_stop.sh).
add_test(NAME gas_moving_mesh_quality_stop
         COMMAND ${TEST_DIR}/check_mesh_quality_stop.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/gas-oscillating-cylinder.prm)
set_tests_properties(gas_moving_mesh_quality_stop
                     PROPERTIES PROCESSORS 2)

# --- Particles in the gas (issue 15): tests/check_coupled.py ---------------
# Lame: an elastic disk / sphere in gas at rest at 100 MPa settles at
# u_r = -p R (1 + nu)(1 - 2 nu)/E (plane strain) / -p R (1 - 2 nu)/E within
# 1 %; the uniform pressure's net force is zero to round-off; the gas's
# work is P dV within 2 % (3D: dV of the faceted hole, 0.935 of the
# sphere's at refinement 2; measured 0.996).
# The same disk in a gas mesh read from Gmsh (Domain = gmsh, Hole centers =
# particles): tests/inputs/lame_ogrid.msh is `tests/make_ogrid_msh.py
# lame_ogrid.msh --radius 1e-3 --half-width 0.01 --angular 8 --radial 6
# --first-cell 4e-4` (48 cells), refined twice on the particle's circle
# (fit_holes_to_spheres), on 2 ranks. Same checks; refined on straight chords instead,
# the hole loses area and the P dV work is 0.866 (fails the 2 %).
set(GMSH_LAME_EDIT "s#set Domain = channel with holes#set Domain = gmsh\\n  set Mesh file = ${TEST_DIR}/inputs/lame_ogrid.msh\\n  set Boundary ids = left: 1; right: 2; bottom: 3; top: 4; hole: 5#; s/set Hole centers = 0, 0/set Hole centers = particles/; /Domain = gmsh/,$ s/Global refinement = 3/Global refinement = 2/")
add_test(NAME coupled_lame_disk_gmsh
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/coupled_lame_2d.prm 2 ${TEST_DIR}/check_coupled.py
                 "${GMSH_LAME_EDIT}" lame 2 1e8 1e-3 200e9 0.3)
set_tests_properties(coupled_lame_disk_gmsh
                     PROPERTIES PROCESSORS 2)
# A Gmsh hole that is not the particle's surface, or one hole id too many.
add_test(NAME bad_input_coupled_gmsh_hole_not_on_particle
         COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE} ${TEST_DIR}/inputs/coupled_lame_2d.prm
                 "${GMSH_LAME_EDIT}; s/set Center = 0, 0/set Center = 1e-4, 0/"
                 "hole of boundary id 5 .hole 0. must lie on the sphere of particle 0 .center 0.0001 0, radius 0.001., but its vertices are 0.0009 to 0.0011")
add_test(NAME bad_input_coupled_gmsh_hole_count
         COMMAND ${TEST_DIR}/expect_error.sh ${RICOCHET_EXE} ${TEST_DIR}/inputs/coupled_lame_2d.prm
                 "${GMSH_LAME_EDIT}; s/hole: 5/hole: 5, 7/"
                 "or gmsh with Hole centers = particles, with one hole per particle .hole p around particle p.: 1 particle.s., 2 hole.s.")
# One-way (Coupling/Mode): the disk is loaded as before (Lame within 1 %) but
# the gas does not see it shrink: no work on the gas boundary (the two-way
# runs above check that work is P dV within 2 %).
# A disk at 50 m/s through air in a closed box: total momentum to round-off
# with the load held over each gas step, within 1e-11 with it re-evaluated
# at every subcycle; no energy created by the transfer; the gas's drag is
# what linear acoustics says: the largest (first-step) drag within 10 % of
# F0 = pi rho c U R (measured 1.051), the drag within 0.1 F0 of the
# linear-acoustic transient over c t / R in [0.25, 2] (measured 0.062), and
# the disk's speed loss its drag's impulse over its mass within 1 %
# (measured 0.99993). The same in 3D on 2 and 3 ranks (coupled_box_3d.prm:
# largest drag 1.017 of 4/3 pi R^2 rho c U; its transient decays more slowly
# than exp(-tau) cos(tau) on this coarse hole, 96 faces, and is not
# asserted).
# One-way: the gas's force on the disk still balances the gas's momentum.
# A disk / sphere spinning at 2e4 rad/s in inviscid gas at rest (50 MPa)
# keeps its angular momentum to what the faceting explains, with either load
# exchange: no gain (1e-12), the loss below the faceted surface's acoustic
# bound (measured 2D 4.2e-9 / bound 2.4e-3, 3D 2.0e-5 / 8.9e-3), and every
# subcycle within 10 % of the CFL 0.125 reference (2D +4.3 %, 3D +0.39 %),
# its error at most 0.1 (2D) / 0.4 (3D) of every gas step's (measured
# 1.2e-3 / 0.23). Before every subcycle took the gas's step-averaged normal
# stress (the force's part across the end-of-step normal was held as a
# shear) the disk gained 5.2e-3 here (tests/check_spinning_body.py).
# Axisymmetric: a spin about the axis is a swirl, which the meridian-plane
# gas does not carry; it does not apply.
# (coupled_spinning_disk/sphere_angular_momentum: registered by the
# headers of tests/inputs/coupled_spin_2d.prm and coupled_spin_3d.prm.)
# Bad input: a gas hole finer than the particle's surface (its vertices are
# not points of the particle) and a hole that is not the particle.
# Two elastic disks collide head-on inside the gas (gap closure: the gas
# closes the cells between the touching surfaces and reopens them): the
# rebound and peak force of the collision in vacuum, gas mass to 1e-12,
# total energy within 1e-3 of the impact energy.
# The same collision in viscous air with k-epsilon and no-slip particle
# surfaces (wall functions): the checks above hold and k stays positive
# through closing and reopening. Before the no-slip mirror took the face's
# swept-volume speed as the wall's normal speed, the turning hole faces
# pushed mass through the wall: 2.4e-8 of it (fails the 1e-12).
# The coupling's defaults (no subsection Coupling: rigid zone 1, blend zone
# 3, gap closure auto = 0.1 and 0.6 R) run the head-on collision of two
# disks one diameter apart, with the checks above (tests/
# check_coupled_collision.py --coupling-defaults). With the old defaults
# (rigid zone 1.5, blend 4, no gap closure) it stopped at 2.5 us with a
# folded gas cell, long before contact.
# Scenes that would fold the gas between two closing particles are refused
# before any work, naming the time and the values that work: no gap
# closure (they would touch at 5 us), rigid zones that meet before contact
# (1.5 R: at 0 s, already within 0.1 mm of each other's), and a blend zone
# reaching the other particle's surface (the gas hole would not follow it).
# Added mass: a particle as light as the gas stays stable because the gas
# step is limited (ratio 0.1); one ten times lighter is stopped with a
# message naming the cause.

# --- The axisymmetric tier (issue 15): bodies of revolution about x, the gas
# in the meridian plane (ring volumes and areas, the hoop pressure source,
# half holes on the axis) ----------------------------------------------------
# Free-stream preservation on a moving mesh: a uniform axial flow, and gas at
# rest around two graded half holes, stay uniform to 1e-12 (measured 4e-15 and
# 3e-14); the swept ring volumes match the moved vertices to 1e-11.
# The planar shock passing a fixed sphere in the axisymmetric gas: peak drag
# within 10 % of Mehta et al. 2016 and its time within 0.1 tau at Mach
# 1.22-6 (refinement 5, 6,144 cells; measured within 0.8 %).
add_test(NAME gas_axisymmetric_shock_sphere_peak_drag
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_shock_sphere.py --axisymmetric
                 ${RICOCHET_EXE} 1 5 1.22 1.5 2 3 6)
# Navier-Stokes in the meridian plane: the gas between coaxial cylinders, the
# outer one sliding along the axis (annular Couette with viscous heating):
# velocity and temperature against the exact log profiles at second order
# (measured 2.00) and the wall shear 2 pi mu C L within 1e-3 (2e-5 at 64
# cells; a planar run of the same box fails by 100x).
# The hoop viscous stress: a radial source flow v = Q/r (irrotational,
# divergence-free) has no viscous force, the radial stress's divergence
# being cancelled by -tau_thth/r: the Navier-Stokes and Euler runs agree
# within 0.1 of what the uncancelled stress would give (measured 0.033;
# without the hoop stress 1.016). The sphere drag below barely sees it
# (M 2: 1.4581 without, 1.4632 with).
# Drag of a fixed sphere at M = 2, Re = 300 in the axisymmetric gas (steady,
# axisymmetric wake) within 5 % of Nagata et al. 2020 (1.458; measured 1.4632
# at refinement 3, 1.4440 at 4, 1.4598 at 5), settled within 1 % (4 s on one
# core; the 3D test, gas_sphere_drag_nagata_mach2, is labelled long).
add_test(NAME gas_axisymmetric_sphere_drag_nagata_mach2
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_sphere_drag.py ${RICOCHET_EXE} 1 2 0.05
                 --axisymmetric)
# Drag at M = 0.3, Re = 300: the axisymmetric (steady) solution within 5 %
# of Nagata's 3D DNS (0.6644; measured 0.6564, -1.2 %, over the last two
# shedding periods' worth, 14.6 D/U of 41.7, settled to 0.13 %; refinement
# 4, about 17 min on one core: label long).
add_test(NAME gas_axisymmetric_sphere_drag_nagata_mach03
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_sphere_drag.py ${RICOCHET_EXE} 1 0.3 0.05
                 --axisymmetric --window-du=14.6 "Gas/Global refinement=4"
                 "Simulation/End time=4e-4")
set_tests_properties(gas_axisymmetric_sphere_drag_nagata_mach03
                     PROPERTIES LABELS long)
# A free sphere accelerated behind a Mach 1.5 shock (Re 300, M 0.6 relative,
# two-way coupled, axisymmetric): the velocity gained over [20, 60] us within
# 10 % of the quasi-steady law of Parmar et al. 2010 integrated from the
# simulated velocity at 20 us (measured +5.2 %; refinement 5: +4.2 %), and
# faster at 20 us than that law alone from rest (the shock's passage). About
# 60 s: label long.
# Lame: the elastic sphere's meridian half disk in gas at 100 MPa settles at
# u_r = -p R (1 - 2 nu)/E within 1 % (measured 0.99992, 0.99990), axial net
# force zero to round-off, P dV work within 2 % (0.989).
add_test(NAME coupled_lame_sphere_axisymmetric
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/coupled_lame_axisymmetric.prm 1 ${TEST_DIR}/check_coupled.py
                 "" lame axisymmetric 1e8 1e-3 200e9 0.3)
# Two elastic spheres collide head-on inside the axisymmetric gas (gap
# closure on the axis): the collision in vacuum (rebound within 0.01,
# filtered peak force within 2 %), gas mass to 1e-12, total energy within
# 1e-3 of the impact energy (2 ranks).
# Conservative transfer: with the load held over each gas step, each disk's
# nodal force equals the gas's hole force to round-off, and the moments
# agree to 1e-6 of |F| R (the solid's nodes and the gas's faces differ by the
# surface prediction), in the coupled collision's cross-flow before contact.
add_test(NAME coupled_transfer_force_moment
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/coupled-collision.prm 1 ${TEST_DIR}/check_coupled.py
                 "s/set Load exchange = every subcycle/set Load exchange = every gas step/; s/set End time = 2.5e-5/set End time = 8e-6/; s/set Time series interval = 20/set Time series interval = 1/"
                 transfer 1e-3)
# The same on 3 ranks (RemotePointEvaluation carries the maps: the one-rank
# tables are bypassed) and in 3D on 2 ranks (the two spheres of
# coupled_collision_3d.prm in still air before contact).
add_test(NAME coupled_transfer_force_moment_3_ranks
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${PRM_DIR}/coupled-collision.prm 3 ${TEST_DIR}/check_coupled.py
                 "s/set Load exchange = every subcycle/set Load exchange = every gas step/; s/set End time = 2.5e-5/set End time = 8e-6/; s/set Time series interval = 20/set Time series interval = 1/"
                 transfer 1e-3)
set_tests_properties(coupled_transfer_force_moment_3_ranks
                     PROPERTIES PROCESSORS 2)
add_test(NAME coupled_transfer_force_moment_3d
         COMMAND ${TEST_DIR}/run_and_check.sh ${RICOCHET_EXE}
                 ${TEST_DIR}/inputs/coupled_collision_3d.prm 2 ${TEST_DIR}/check_coupled.py
                 "s/  set Rigid zone ratio = 1.001/  set Rigid zone ratio = 1.001\\n  set Load exchange = every gas step/; s/set End time = 2.5e-5/set End time = 6e-6/; s/set Time series interval = 20/set Time series interval = 1/"
                 transfer 1e-3)
set_tests_properties(coupled_transfer_force_moment_3d
                     PROPERTIES PROCESSORS 2)
# The coupled collision on 1 and 3 ranks: rebound, filtered peak force,
# contact time and final velocities agree within 1e-9 (measured 6e-16 and
# 4e-14: the gas is partition-independent, the 2D contact sums nearly so).
# A planar shock passing a fixed sphere (inviscid, Mach 1.22-6): the peak
# unsteady drag coefficient within 10 % of Mehta et al. 2016 and its time
# within 0.1 tau (measured 0.2-2.2 %; tests/check_shock_sphere.py). With
# Barth-Jespersen: on this coarse mesh (refinement 4) the characteristic
# limiter's sharper reflected shock peaks high at Mach 6 (1.584, +10.0 %;
# Mach 3 +3.2 %), converging with the mesh (axisymmetric refinement 4 / 5
# / 6: +11.5 / +0.9 / +0.6 %); the default limiter is checked by
# gas_axisymmetric_shock_sphere_peak_drag at refinement 5.
add_test(NAME gas_shock_sphere_peak_drag
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_shock_sphere.py
                 --limiter barth-jespersen ${RICOCHET_EXE} 2 4 1.22 1.5 2 3 6)
# Label long (40 s; issue 34): the default set keeps the axisymmetric
# twin, gas_axisymmetric_shock_sphere_peak_drag, with the default limiter.
set_tests_properties(gas_shock_sphere_peak_drag
                     PROPERTIES PROCESSORS 2 LABELS long)
# Steady drag of a fixed sphere at M = 2, Re = 300 (Navier-Stokes, graded
# O-grid) within 5 % of the DNS of Nagata et al. 2020 (1.458; measured
# 1.463) and settled within 1 % (tests/check_sphere_drag.py, 90 s on 2
# cores: label long to keep the default set under 20 minutes).
add_test(NAME gas_sphere_drag_nagata_mach2
         COMMAND /usr/bin/python3 ${TEST_DIR}/check_sphere_drag.py ${RICOCHET_EXE} 2 2 0.05)
set_tests_properties(gas_sphere_drag_nagata_mach2
                     PROPERTIES PROCESSORS 2 LABELS long)
# Parmar (2010) and Loth (2008) drag laws against the reference sheet's
# implementation values (tests/drag_laws.py).
add_test(NAME drag_laws_implementation
         COMMAND /usr/bin/python3 ${TEST_DIR}/drag_laws.py)
# The reference study in the gas (scripts/reference-study --gas, moderate
# driver and vacuum, 50/100/150 m/s): rebound, peak force, flattening,
# plastic strain, cross-flow push and drift against golden tables within
# 1e-5, contact time within 2e-3, peak force on the line of centres; the
# flow pushes the disks along it while changing the collision by < 1 %.
# (tests/check_coupled_study.py; J2 at 150 m/s is the case that needs the
# closed cells to keep only a positive volume.) Both have the label long
# (42 and 43 s; issue 32's drag checks and issue 34's heat checks took
# their room in the default set): the default set keeps the collisions in
# the gas of coupled_collision_in_gas*, which run the same coupling.
foreach(material elastic j2)
  set(study_material ${material})
  if(material STREQUAL "j2")
    set(study_material elastic-plastic)
  endif()
  add_test(NAME coupled_study_regression_${material}
           COMMAND /usr/bin/python3 ${TEST_DIR}/check_coupled_study.py ${study_material}
                   ${TEST_DIR}/references/coupled_study_${material}.csv)
  set_tests_properties(coupled_study_regression_${material}
                     PROPERTIES PROCESSORS 2)
endforeach()
set_tests_properties(coupled_study_regression_elastic
                     coupled_study_regression_j2 PROPERTIES LABELS long)
# Gas/Box margins (the box built around the particles): a count that does
# not fit the dimension, and margins together with corners, are refused
# naming the entry (parameter_files/coupled-collision.prm sets margins).
# k-epsilon turbulence (issue 16 item 2). Fully developed channel with wall
# functions (parameter_files/gas-turbulent-channel.prm, Re_tau ~ 970, wall
# y* 48): the wall shear balances the body force (0.3 %), C_f against
# Dean's correlation within 6 % (measured -5.3 %; -5.0 .. -5.7 % at 10 .. 40
# cells, i.e. converged: the model's value, see doc/validation.md), u+ of
# the log-layer cells within 5 % of ln(y+)/0.41 + 5.2 (measured 1.8 %), the
# profile symmetric. On 2 ranks: bit-identical to 1 rank.
# The same strip in 3D (one cell deep, transmissive front and back): the
# same checks; C_f and U_b equal the 2D ones to 7e-9 (measured).
# The axisymmetric pipe (parameter_files/gas-turbulent-pipe-axisymmetric.prm,
# Re_tau ~ 970, Re_D 36 600, wall y* 48): the Darcy friction factor against
# Prandtl's law within 5 % (measured -0.44 %; -0.51 .. -0.66 % at 7-20
# cells; Blasius -2.3 %), u+ within 5 % of the log law (2.0 %): the k-epsilon
# terms of the axisymmetric mode.
# Sources and inflow turbulence without shear: decaying grid turbulence
# from the inflow's intensity and length scale against the exact power law
# (measured 0.45 % in k, 0.88 % in eps); the gas at rest in a box with M_t^2
# 0.08 against the ODE with Sarkar's dilatation dissipation (0.33 %; the
# ODE without it is 21 % off; with 10x the time step 2.3 %: first order in
# time); the box on a randomly moving mesh keeps k and epsilon uniform to
# 1e-14 (0.5 % apart before the update took each stage's face areas).
foreach(case inflow box box-moving)
  add_test(NAME gas_turbulence_decay_${case}
           COMMAND /usr/bin/python3 ${TEST_DIR}/check_turbulence_decay.py ${RICOCHET_EXE}
                   ${PRM_DIR}/gas-turbulence-decay.prm ${case})
endforeach()
# Gas partly at rest with Initial reference speed = 0 would start with k = 0
# there: refused before any step (every cell is checked, not the first).
add_test(NAME bad_input_gas_k_epsilon_zero_initial_k
         COMMAND ${TEST_DIR}/expect_error.sh --run-only ${RICOCHET_EXE}
                 ${PRM_DIR}/gas-turbulence-decay.prm
                 "s/set Initial velocity = 50; 0/set Initial velocity = x < 0.5 ? 50 : 0; 0/; s/set Initial reference speed = 1/set Initial reference speed = 0/"
                 "Gas/Turbulence.*Initial reference speed.*a speed > 0 where the gas starts at rest")
# Zero-pressure-gradient flat plate with wall functions
# (parameter_files/gas-flat-plate.prm, Mach 0.29, Re_x 6.5e5 .. 1.9e6, wall
# y* 65-70): the local c_f against 0.0592 Re_x^(-1/5) within 10 %
# (measured -7.1 % at x = 0.1 m .. -3.7 % at 0.3 m; -7.4 .. -4.0 % on 1.5x
# finer cells), steady drag.
# The low-Reynolds model (Launder-Sharma) resolved to the wall: half
# channel at Re_tau 180, wall cell at y+ 1.0 (90 cells): C_f against Dean
# within 6 % (measured -5.0 %), u+ at 30 <= y+ <= 0.3 Re_tau within 5 % of
# the log law (measured 4.1 %). About 100 s.

# The measured run time of each test (tests/ctest-costs.txt, "name
# seconds", copied from a build's Testing/Temporary/CTestCostData.txt)
# as its COST: a fresh clone has no cost data of its own, and ctest -j
# then starts tests in declaration order, leaving the longest ones to run
# alone at the end. With the costs it starts the longest first.
file(STRINGS ${TEST_DIR}/ctest-costs.txt cost_lines)
get_property(registered DIRECTORY PROPERTY TESTS)
foreach(line IN LISTS cost_lines)
  if(line MATCHES "^([^ ]+) ([0-9.]+)$")
    if(CMAKE_MATCH_1 IN_LIST registered)
      set_tests_properties(${CMAKE_MATCH_1} PROPERTIES COST ${CMAKE_MATCH_2})
    endif()
  endif()
endforeach()
