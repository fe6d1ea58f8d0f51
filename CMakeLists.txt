# ibond — implicit solver for bonded-particle agglomerates (SUNDIALS CVODES + KLU).
cmake_minimum_required(VERSION 3.22)
project(ibond VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)  # METIS nested dissection for KLU (klu_ordering = "metis")
find_library(UMFPACK_LIBRARY umfpack REQUIRED)  # multifrontal LU (sparse_lu = "umfpack"), BLAS from libblas.so.3
find_path(NLOPT_INCLUDE_DIR nlopt.h REQUIRED)    # Debian libnlopt-dev (clump volume fit, placement)
find_library(NLOPT_LIBRARY nlopt REQUIRED)

# The model library (pure force laws + registry) and the solver core.
file(GLOB IBOND_MODEL_SOURCES CONFIGURE_DEPENDS models/*.cpp)
file(GLOB IBOND_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/geometry/*.cpp src/solver/*.cpp src/io/*.cpp src/effects/*.cpp)
# The build information (src/core/build_info.hpp): regenerated at every build, rewritten only when it changes.
set(IBOND_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(ibond_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${IBOND_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_info.cmake
  BYPRODUCTS ${IBOND_BUILD_INFO}
  COMMENT "build information (version, git commit)")
add_library(ibond_lib STATIC ${IBOND_MODEL_SOURCES} ${IBOND_CORE_SOURCES} ${IBOND_BUILD_INFO})
add_dependencies(ibond_lib ibond_build_info)
target_include_directories(ibond_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR} ${KLU_INCLUDE_DIR} ${NLOPT_INCLUDE_DIR})
target_link_libraries(ibond_lib PUBLIC
  Eigen3::Eigen
  SUNDIALS::cvodes_shared SUNDIALS::idas_shared SUNDIALS::sunlinsolklu_shared SUNDIALS::sunmatrixsparse_shared SUNDIALS::nvecserial_shared
  ${KLU_LIBRARY} ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${NLOPT_LIBRARY} tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt
  Threads::Threads)

file(GLOB IBOND_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(ibond ${IBOND_CLI_SOURCES})
target_link_libraries(ibond PRIVATE ibond_lib CLI11::CLI11)
target_compile_definitions(ibond PRIVATE IBOND_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

enable_testing()
add_subdirectory(tests)
