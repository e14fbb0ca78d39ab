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

ricochet_cxx_test(jaumann_simple_shear)
ricochet_cxx_test(kernel_consistency)
