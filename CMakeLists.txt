# paco-mt10: PaCo multi-task SAC and an MT10 re-implementation, CPU only, one process.
cmake_minimum_required(VERSION 3.18)
project(paco_mt10 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -march=native: the binary is built where it runs (the hot path is AVX-512 / AVX2 GEMM work).
# no -ffast-math: losses, log-probs and the physics need IEEE semantics (NaN checks must work).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -march=native")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# ccache, where installed, makes rebuilds of other checkouts of the project cheap
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

#---- dependencies (all Debian packages, see third_party_notes/) ----
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
# Debian's MuJoCo CMake config needs libqhull-dev for an include dir we do not use: link directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(CBLAS_INCLUDE_DIR cblas.h PATHS /usr/include/x86_64-linux-gnu /usr/include/openblas REQUIRED)
find_library(OPENBLAS_LIBRARY openblas REQUIRED)
find_path(CXXOPTS_INCLUDE_DIR cxxopts.hpp REQUIRED)
find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)

#---- optional: headless rendering for `render` and train's video_every ----
# MuJoCo 2.2 loads its GL functions through whichever of eglGetProcAddress / OSMesaGetProcAddress
# the process has (EGL first), so exactly one of the two is linked: EGL (libegl-dev +
# libgl1-mesa-dri: Mesa's surfaceless platform, llvmpipe without a GPU) unless it is missing or
# PACO_RENDER_GL=osmesa (libosmesa6-dev). Without either the build works and `render` says what
# to install. zlib (zlib1g-dev), where found, compresses the PNG frames.
set(PACO_RENDER_GL "auto" CACHE STRING "headless GL for rendering: auto | egl | osmesa | off")
set(PACO_RENDER_DEFS "")
set(PACO_RENDER_LIBS "")
find_path(EGL_INCLUDE_DIR EGL/egl.h)
find_library(EGL_LIBRARY EGL)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(OSMESA_LIBRARY OSMesa)
if(PACO_RENDER_GL MATCHES "^(auto|egl)$" AND EGL_INCLUDE_DIR AND EGL_LIBRARY)
  set(PACO_RENDER_DEFS PACO_HAVE_RENDER PACO_RENDER_EGL)
  set(PACO_RENDER_LIBS ${EGL_LIBRARY})
  message(STATUS "render: EGL (${EGL_LIBRARY})")
elseif(PACO_RENDER_GL MATCHES "^(auto|osmesa)$" AND OSMESA_INCLUDE_DIR AND OSMESA_LIBRARY)
  set(PACO_RENDER_DEFS PACO_HAVE_RENDER PACO_RENDER_OSMESA)
  set(PACO_RENDER_LIBS ${OSMESA_LIBRARY})
  message(STATUS "render: OSMesa (${OSMESA_LIBRARY})")
else()
  message(STATUS "render: no headless GL (libegl-dev or libosmesa6-dev): `render` will say so")
endif()
find_package(ZLIB QUIET)
set(PACO_ZLIB_DEFS "")
if(ZLIB_FOUND)
  set(PACO_ZLIB_DEFS PACO_HAVE_ZLIB)
  list(APPEND PACO_RENDER_LIBS ZLIB::ZLIB)
endif()

# the commit goes into a generated header on every build (not at configure time only)
set(PACO_GIT_HEADER ${CMAKE_BINARY_DIR}/generated/paco_git_commit.h)
add_custom_target(paco_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${PACO_GIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${PACO_GIT_HEADER}
  COMMENT "git commit -> paco_git_commit.h")

#---- one static library per module, so a test links only what it checks ----
function(paco_module name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX ".*/main\\.cpp$")
  # an empty module still gets a library (so every module can be linked before it has code)
  set(stub ${CMAKE_BINARY_DIR}/module_${name}.cpp)
  file(WRITE ${stub} "// module ${name}\n")
  add_library(paco_${name} STATIC ${srcs} ${stub})
  target_include_directories(paco_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
endfunction()

# the folders, lowest layer first: util <- env (<- render), nn, run; nn <- sac <- paco <- config
# (the trainer's keys, whose preset key lists the learner's presets) <- train <- sweep (grids of
# runs), bench, analyse <- cli. The one
# key table is in util, so the learner (paco) registers its keys without depending on config.
foreach(m util env render nn sac paco config run train sweep bench analyse cli)
  paco_module(${m})
endforeach()

set(PACO_COMMON_DEFS
  PACO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PACO_BUILD_FLAGS="${CMAKE_CXX_FLAGS_RELEASE}")

target_include_directories(paco_util PUBLIC ${MUJOCO_INCLUDE_DIR} ${CBLAS_INCLUDE_DIR} ${CXXOPTS_INCLUDE_DIR})
target_compile_definitions(paco_util PUBLIC ${PACO_COMMON_DEFS})
target_link_libraries(paco_util PUBLIC ${MUJOCO_LIBRARY} ${OPENBLAS_LIBRARY} OpenMP::OpenMP_CXX
                      Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(paco_env PUBLIC paco_util)
target_link_libraries(paco_nn PUBLIC paco_util)
target_link_libraries(paco_config PUBLIC paco_util PRIVATE paco_nn paco_paco)
target_link_libraries(paco_sac PUBLIC paco_nn)
target_link_libraries(paco_paco PUBLIC paco_sac)
# the GL choice is private to src/render (render::available() tells the rest at run time); zlib's
# define is public, for the PNG test
target_link_libraries(paco_render PUBLIC paco_env ${PACO_RENDER_LIBS})
target_compile_definitions(paco_render PRIVATE ${PACO_RENDER_DEFS} PUBLIC ${PACO_ZLIB_DEFS})
target_link_libraries(paco_run PUBLIC paco_util)
target_link_libraries(paco_train PUBLIC paco_config paco_run paco_env paco_paco paco_render)
target_link_libraries(paco_sweep PUBLIC paco_train)
target_link_libraries(paco_bench PUBLIC paco_train)
target_link_libraries(paco_analyse PUBLIC paco_util)
target_link_libraries(paco_cli PUBLIC paco_bench paco_train paco_sweep paco_analyse)
# the commit goes into config.json and the benchmarks' JSON
foreach(m config bench)
  add_dependencies(paco_${m} paco_git_commit)
  target_include_directories(paco_${m} PRIVATE ${CMAKE_BINARY_DIR}/generated)
endforeach()

#---- the program: ./paco_mt10 at the repo root ----
add_executable(paco_mt10 src/cli/main.cpp)
target_link_libraries(paco_mt10 PRIVATE paco_cli)
set_target_properties(paco_mt10 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

#---- tests: one doctest binary per test/test_<module>.cpp, run through ctest ----
enable_testing()
add_library(paco_doctest_main OBJECT test/doctest_main.cpp)
target_include_directories(paco_doctest_main PUBLIC ${DOCTEST_INCLUDE_DIR})
target_link_libraries(paco_doctest_main PUBLIC paco_util)
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/test/test_*.cpp)
foreach(t ${test_srcs})
  get_filename_component(tname ${t} NAME_WE)
  add_executable(${tname} ${t} $<TARGET_OBJECTS:paco_doctest_main>)
  target_include_directories(${tname} PRIVATE ${DOCTEST_INCLUDE_DIR} ${CMAKE_SOURCE_DIR}/test)
  # each suite links the folder it checks (test_<folder>[_subject].cpp); suites that run the
  # program or span the application layers link the cli library
  string(REGEX REPLACE "^test_([a-z]+).*$" "\\1" folder ${tname})
  if(TARGET paco_${folder} AND NOT folder STREQUAL "nn")
    target_link_libraries(${tname} PRIVATE paco_${folder})
  elseif(folder STREQUAL "nn")
    target_link_libraries(${tname} PRIVATE paco_nn paco_bench)
  else()
    target_link_libraries(${tname} PRIVATE paco_cli)
  endif()
  target_compile_definitions(${tname} PRIVATE PACO_MAIN_BINARY="${CMAKE_BINARY_DIR}/paco_mt10")
  add_dependencies(${tname} paco_mt10)
  add_test(NAME ${tname} COMMAND ${tname} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

#---- the result scripts (run/*.py, Debian's /usr/bin/python3) on tiny run folders ----
add_test(NAME run_scripts
         COMMAND bash ${CMAKE_SOURCE_DIR}/test/run_scripts_test.sh
                 ${CMAKE_BINARY_DIR}/paco_mt10 ${CMAKE_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

#---- the peers (run/peers/): bad-input paths always; the Meta-World 3 cross-check and the env
# peers when the peers' venv exists (run/peers/setup.sh), skipped with the reason otherwise ----
add_test(NAME peers
         COMMAND bash ${CMAKE_SOURCE_DIR}/test/peers_test.sh
                 ${CMAKE_BINARY_DIR}/paco_mt10 ${CMAKE_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

#---- the sweep's Slurm launcher on a single-node Slurm of the test's own (slurm-wlm + munge, as
# root); skipped with the reason where they are missing ----
add_test(NAME sweep_slurm
         COMMAND bash ${CMAKE_SOURCE_DIR}/test/sweep_slurm_test.sh
                 ${CMAKE_BINARY_DIR}/paco_mt10 ${CMAKE_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(sweep_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# Slurm's own stop signals, each on a cluster of its own: a preemption by a job of a
# higher-priority partition (~25 s) with preempt_send_user_signal and without it (the SIGTERM
# then goes to the job's steps: the element's signal step relays it) and without a grace time
# (the kill's SIGTERM, KillWait before SIGKILL), and the time-limit warning of --signal (~45 s:
# slurmctld checks time limits every 30 s, so it has a suite of its own)
foreach(mode preempt preempt-nosignal preempt-nograce timelimit)
  string(REPLACE "-" "_" suite_mode ${mode})
  add_test(NAME sweep_slurm_${suite_mode}
           COMMAND bash ${CMAKE_SOURCE_DIR}/test/sweep_slurm_signals_test.sh
                   ${CMAKE_BINARY_DIR}/paco_mt10 ${CMAKE_SOURCE_DIR} ${mode}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sweep_slurm_${suite_mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
# mostly waiting for slurmctld: started first under ctest -j, it overlaps the CPU-bound suites
set_tests_properties(sweep_slurm_timelimit PROPERTIES COST 1000)

#---- the house style: every C++ file as clang-format writes it (.clang-format; run/format.sh) ----
add_test(NAME format COMMAND bash ${CMAKE_SOURCE_DIR}/test/format_test.sh ${CMAKE_SOURCE_DIR})

#---- our scenes and code share no line with Meta-World's genuine scene files ----
add_test(NAME originality COMMAND bash ${CMAKE_SOURCE_DIR}/test/originality_test.sh ${CMAKE_SOURCE_DIR})

#---- the tile kernels' fallbacks (AVX2, plain), compiled and tested on any x86 machine ----
foreach(isa avx2 generic)
  add_executable(tile_gemm_${isa} test/tile_gemm_isa.cpp src/nn/tile_gemm.cpp src/nn/bf16_gemm.cpp
                 $<TARGET_OBJECTS:paco_doctest_main>)
  target_include_directories(tile_gemm_${isa} PRIVATE ${DOCTEST_INCLUDE_DIR} ${CMAKE_SOURCE_DIR}/test)
  target_link_libraries(tile_gemm_${isa} PRIVATE paco_util)
  if(isa STREQUAL "avx2")
    target_compile_options(tile_gemm_${isa} PRIVATE -mno-avx512f -mavx2 -mfma)
  else()
    target_compile_options(tile_gemm_${isa} PRIVATE -mno-avx512f -mno-avx2 -mno-fma)
  endif()
  target_compile_definitions(tile_gemm_${isa} PRIVATE PACO_EXPECT_ISA="${isa}")
  add_test(NAME tile_gemm_${isa} COMMAND tile_gemm_${isa} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

