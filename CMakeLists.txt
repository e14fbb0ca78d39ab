cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release or Debug)" FORCE)
endif()

project(ricochet LANGUAGES CXX)

if(NOT DEAL_II_WITH_MPI OR NOT DEAL_II_WITH_P4EST)
  message(FATAL_ERROR "Ricochet needs deal.II configured with MPI and p4est.")
endif()

# The hot loops are our own and are compiled for this machine's vector unit
# (Debian's deal.II is built -O2 without SIMD); see doc/architecture.md.
set(RICOCHET_KERNEL_FLAGS -O3 -march=native -fno-math-errno
    CACHE STRING "Extra flags for the vectorised kernels")

file(GLOB_RECURSE RICOCHET_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM RICOCHET_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)
file(GLOB RICOCHET_KERNEL_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/source/*/*_kernel.cc)
# The gas metrics are recomputed every stage on a moving mesh; the rigid
# particles' normal laws and ellipsoid overlaps run for every contact at
# every step.
list(APPEND RICOCHET_KERNEL_SOURCES ${CMAKE_SOURCE_DIR}/source/fluid/fv_geometry.cc
     ${CMAKE_SOURCE_DIR}/source/dem/contact_law.cc
     ${CMAKE_SOURCE_DIR}/source/dem/ellipsoid_geometry.cc)
set_source_files_properties(${RICOCHET_KERNEL_SOURCES} PROPERTIES
                            COMPILE_OPTIONS "${RICOCHET_KERNEL_FLAGS}")

add_library(ricochet_lib SHARED ${RICOCHET_SOURCES})
target_include_directories(ricochet_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_options(ricochet_lib PRIVATE -Wall -Wextra)
deal_ii_setup_target(ricochet_lib)

add_executable(ricochet source/main.cc)
target_link_libraries(ricochet ricochet_lib)
deal_ii_setup_target(ricochet)

add_executable(ricochet-bench benchmarks/solid_step.cc)
target_link_libraries(ricochet-bench ricochet_lib)
deal_ii_setup_target(ricochet-bench)
add_executable(ricochet-contact-bench benchmarks/contact_step.cc)
target_link_libraries(ricochet-contact-bench ricochet_lib)
deal_ii_setup_target(ricochet-contact-bench)

enable_testing()
add_subdirectory(tests)
