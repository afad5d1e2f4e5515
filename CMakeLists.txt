cmake_minimum_required(VERSION 3.25)
project(ofc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")  # no -DNDEBUG: asserts guard programming errors and cost nothing measurable here
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OFC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OFC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OFC_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(OFC_SANITIZE "Build everything with ASan + UBSan (-O1 -g; scripts/sanitize.sh)" OFF)
option(OFC_WERROR "Warnings are errors in ofc's own code (scripts/test.sh turns it on; third-party headers are SYSTEM includes)" OFF)
# Precompiled headers for the large third-party headers every translation unit parses (Eigen,
# nlohmann-json, CLI11, GoogleTest): about a third of the CPU time of a clean build
# (docs/build_and_ci.md). Off by default under a compiler launcher: ccache does not cache the
# users of a precompiled header unless told to be sloppy about it.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(OFC_PCH_DEFAULT OFF)
else()
  set(OFC_PCH_DEFAULT ON)
endif()
option(OFC_PCH "Precompiled headers for Eigen, nlohmann-json, CLI11 and GoogleTest" ${OFC_PCH_DEFAULT})
option(OFC_SLURM_TEST "Add the SlurmSweep ctest (starts munged and a one-node Slurm as root; scripts/test_slurm.sh)" OFF)

if(OFC_SANITIZE)  # before any target, so that the library, the CLI and the tests all get it
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The warnings of ofc's own targets: none are expected from gcc 12 or clang 14 (docs/build_and_ci.md).
function(ofc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra ${ARGN} $<$<BOOL:${OFC_WERROR}>:-Werror>)
endfunction()
# Tests and benchmarks: the same warnings, fatal too under OFC_WERROR, but for two of gcc's.
# Their OFC_SOURCE_DIR string literals, whose length is the clone's path, trip libstdc++'s
# false positives in std::string's operator+ (-Warray-bounds "forming offset [32, N] is out of
# the bounds [0, 32]", -Wstringop-overflow "writing N bytes into a region of size 16": the
# moved temporary taken for a short string; reported against gcc 12 to 14 by other projects).
# Where they fire depends on the clone's path and the inlining, so they are off for these
# targets with gcc; the library and `ofc` keep them.
function(ofc_test_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra ${ARGN} $<$<BOOL:${OFC_WERROR}>:-Werror>)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
  endif()
endfunction()
function(ofc_pch target)
  if(OFC_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# Debian 12 packages only (scripts/install_deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# SUNDIALS: Debian's own source of the installed version built with optimisation by
# scripts/build_sundials.sh (called by scripts/install_deps.sh) into .deps/sundials, found first;
# the system package (compiled at -O0) when that is absent or OFC_SUNDIALS_PREFIX is empty. Every
# output is the same either way (scripts/sundials_equivalence.sh); docs/build_and_ci.md.
# Either is linked statically: `ofc` then maps two shared objects fewer at start-up and resolves
# about 1 100 relocations fewer (docs/studies/performance_limits.md, section 8). Both are
# position-independent archives (the prefix is built with -fPIC, Debian's are too), so the
# Python module, a shared object, links them as well.
set(OFC_SUNDIALS_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}/.deps/sundials" CACHE PATH
    "SUNDIALS built by scripts/build_sundials.sh, used when present; empty: the system package")
unset(SUNDIALS_DIR CACHE)  # searched afresh on every configure: the prefix may have appeared or gone
# The stamp is written last (scripts/build_sundials.sh): a prefix without it is a build that did
# not finish. A prefix without archives is one an older scripts/build_sundials.sh built (shared
# libraries only): running the script again replaces it.
if(OFC_SUNDIALS_PREFIX AND EXISTS "${OFC_SUNDIALS_PREFIX}/ofc-build-stamp"
   AND EXISTS "${OFC_SUNDIALS_PREFIX}/lib/cmake/sundials/SUNDIALSConfig.cmake"
   AND EXISTS "${OFC_SUNDIALS_PREFIX}/lib/libsundials_cvode.a")
  find_package(SUNDIALS 6.4 REQUIRED CONFIG PATHS "${OFC_SUNDIALS_PREFIX}/lib/cmake/sundials" NO_DEFAULT_PATH)
  file(STRINGS "${OFC_SUNDIALS_PREFIX}/ofc-build-stamp" OFC_SUNDIALS_STAMP LIMIT_COUNT 1)
  set(OFC_SUNDIALS_KIND "optimised build of Debian's source (scripts/build_sundials.sh): ${OFC_SUNDIALS_STAMP}")
else()
  if(OFC_SUNDIALS_PREFIX AND EXISTS "${OFC_SUNDIALS_PREFIX}/ofc-build-stamp")
    message(WARNING "${OFC_SUNDIALS_PREFIX} holds no static archives (built by an older "
                    "scripts/build_sundials.sh): run the script again to use it; using the system package")
  endif()
  find_package(SUNDIALS 6.4 REQUIRED)
  set(OFC_SUNDIALS_KIND "the system package, unoptimised (scripts/build_sundials.sh builds the optimised one)")
endif()
set(OFC_SUNDIALS_LIBRARIES SUNDIALS::cvode_static SUNDIALS::arkode_static SUNDIALS::nvecserial_static
    SUNDIALS::sunmatrixdense_static SUNDIALS::sunlinsoldense_static)
message(NOTICE "ofc: SUNDIALS ${SUNDIALS_VERSION} from ${SUNDIALS_DIR}, ${OFC_SUNDIALS_KIND}; linked statically")
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
# URDF parsing only (src/io/urdf_file.cpp): urdfdom and tinyxml2 (its XML parser, used first for
# well-formedness and line numbers). Debian's urdfdom CMake config lives outside CMake's search
# path, pkg-config finds it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom tinyxml2)

# The library: every concept under src/, the CLI a thin layer over it.
file(GLOB OFC_LIB_SOURCES CONFIGURE_DEPENDS
  src/math/*.cpp src/systems/*.cpp src/trajectory/*.cpp src/controllers/*.cpp
  src/sensors/*.cpp src/simulation/*.cpp src/scenario/*.cpp src/stability/*.cpp src/campaign/*.cpp src/tuning/*.cpp src/design/*.cpp src/io/*.cpp src/export/*.cpp src/api/*.cpp)
# The exported controller's C (src/export/templates/*.c.in, *.h.in), embedded as string literals
# into one generated translation unit at build time (cmake/embed_templates.cmake).
file(GLOB OFC_EXPORT_TEMPLATES CONFIGURE_DEPENDS src/export/templates/*.in)
# ... and the export tests' replay harness, which `ofc design` compiles for its SIL replay (src/design/sil_replay.hpp).
list(APPEND OFC_EXPORT_TEMPLATES ${CMAKE_CURRENT_SOURCE_DIR}/tests/export/replay.c)
set(OFC_EXPORT_TEMPLATES_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/export_templates.cpp)
add_custom_command(OUTPUT ${OFC_EXPORT_TEMPLATES_CPP}
  COMMAND ${CMAKE_COMMAND} "-DTEMPLATES=${OFC_EXPORT_TEMPLATES}" -DOUT=${OFC_EXPORT_TEMPLATES_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  DEPENDS ${OFC_EXPORT_TEMPLATES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  COMMENT "Embedding the export templates" VERBATIM)
add_library(ofc_core STATIC ${OFC_LIB_SOURCES} ${OFC_EXPORT_TEMPLATES_CPP})
# Position-independent: the Python module (src/python/) is a shared object that links it.
set_target_properties(ofc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ofc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
ofc_warnings(ofc_core -Wpedantic)
ofc_pch(ofc_core <Eigen/Dense> <nlohmann/json.hpp>)
target_compile_definitions(ofc_core PUBLIC OFC_VERSION="${PROJECT_VERSION}")
find_package(Threads REQUIRED)
target_link_libraries(ofc_core PUBLIC
  Eigen3::Eigen
  ${OFC_SUNDIALS_LIBRARIES}
  nlohmann_json::nlohmann_json NLopt::nlopt Threads::Threads PkgConfig::URDFDOM
  ${CMAKE_DL_LIBS})  # dlopen: src/export/loaded_controller.cpp

file(GLOB OFC_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
# ofc::version_string() (src/cli/version.hpp): one generated file, refreshed on every build and
# rewritten only when the git revision changes (cmake/version_stamp.cmake).
set(OFC_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
add_custom_target(ofc_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${OFC_VERSION_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version_stamp.cmake
  BYPRODUCTS ${OFC_VERSION_CPP} VERBATIM)
add_executable(ofc ${OFC_CLI_SOURCES} ${OFC_VERSION_CPP})
add_dependencies(ofc ofc_version_stamp)
ofc_warnings(ofc -Wpedantic)
ofc_pch(ofc <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Dense>)
target_link_libraries(ofc PRIVATE ofc_core CLI11::CLI11)

# The Python module `ofc` (src/python/, docs/python.md): Debian's pybind11 over the same library,
# built for Debian's /usr/bin/python3 (where python3-numpy is), into build/python/ (PYTHONPATH).
# Off under the sanitizers and the fuzzer (an instrumented module does not load into python3).
if(OFC_SANITIZE OR OFC_FUZZ)
  set(OFC_PYTHON_DEFAULT OFF)
else()
  set(OFC_PYTHON_DEFAULT ON)
endif()
option(OFC_PYTHON "Build the Python module ofc (pybind11) and its pytest tests" ${OFC_PYTHON_DEFAULT})
if(OFC_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built and tested for")
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB OFC_PYTHON_SOURCES CONFIGURE_DEPENDS src/python/*.cpp)
  pybind11_add_module(ofc_python MODULE ${OFC_PYTHON_SOURCES} ${OFC_VERSION_CPP})
  add_dependencies(ofc_python ofc_version_stamp)
  set_target_properties(ofc_python PROPERTIES OUTPUT_NAME ofc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python)
  ofc_warnings(ofc_python)
  target_link_libraries(ofc_python PRIVATE ofc_core)
endif()

if(OFC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)  # independent cross-check of the robot model, tests only
  # kdl_parser reads the same URDFs into KDL for the oracle tests (tests/io/urdf_kdl_test.cpp);
  # its pkg-config file requires ROS packages Debian does not ship, so the library is found directly.
  find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  file(GLOB_RECURSE OFC_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  add_executable(ofc_tests ${OFC_TEST_SOURCES})
  target_include_directories(ofc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_include_directories(ofc_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})  # Eigen's folder: its warnings are not ours
  ofc_test_warnings(ofc_tests -Wno-missing-field-initializers)  # C++20 designated initializers leave the rest at their defaults
  # The test files at -O1, the library they call at the build type's -O2/-O3: CI's time is mostly
  # compiling the tests, and -O1 compiles them 15-25% faster (docs/build_and_ci.md) while every
  # simulation, linearisation and optimisation runs in ofc_core at full optimisation.
  option(OFC_TESTS_O1 "Compile the test files at -O1 (the library keeps its optimisation)" ON)
  if(OFC_TESTS_O1 AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(ofc_tests PRIVATE -O1)
  endif()
  ofc_pch(ofc_tests <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>)
  # Unity build of the test files, a few per translation unit: each file instantiates the same
  # GoogleTest, Eigen and json templates, and compiling them once per batch instead of once per
  # file cuts the tests' compile time by about 40% (docs/build_and_ci.md). Test files therefore
  # keep their helpers distinct (shared ones are in tests/support/). Off under ccache, like the
  # precompiled headers: an edited test file then recompiles alone.
  set(OFC_UNITY_BATCH 6 CACHE STRING "Test files per unity translation unit")
  option(OFC_UNITY_TESTS "Compile the test files in batches (CMake UNITY_BUILD)" ${OFC_PCH_DEFAULT})
  if(OFC_UNITY_TESTS)
    set_target_properties(ofc_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${OFC_UNITY_BATCH})
  endif()
  target_link_libraries(ofc_tests PRIVATE ofc_core GTest::gtest GTest::gtest_main ${orocos_kdl_LIBRARIES} ${KDL_PARSER_LIBRARY})
  target_compile_definitions(ofc_tests PRIVATE
    OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    OFC_BINARY="$<TARGET_FILE:ofc>")
  add_dependencies(ofc_tests ofc)
  # tests/export compile the generated C at test time with the system's C compiler (and clang-14
  # when present): C is enabled for its path only, no target of ofc is written in C.
  enable_language(C)
  find_program(OFC_CLANG NAMES clang-14)
  if(NOT OFC_CLANG)
    set(OFC_CLANG "")
  endif()
  target_compile_definitions(ofc_tests PRIVATE OFC_C_COMPILER="${CMAKE_C_COMPILER}" OFC_CLANG="${OFC_CLANG}")
  # The export tests alone (tests/export), for iterating on the generator without the whole suite.
  file(GLOB OFC_EXPORT_TEST_SOURCES CONFIGURE_DEPENDS tests/export/*_test.cpp)
  add_executable(ofc_export_tests EXCLUDE_FROM_ALL ${OFC_EXPORT_TEST_SOURCES})
  target_include_directories(ofc_export_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  ofc_test_warnings(ofc_export_tests)
  target_link_libraries(ofc_export_tests PRIVATE ofc_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofc_export_tests PRIVATE
    OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    OFC_BINARY="$<TARGET_FILE:ofc>" OFC_C_COMPILER="${CMAKE_C_COMPILER}" OFC_CLANG="${OFC_CLANG}")
  add_dependencies(ofc_export_tests ofc)
  # The loop-margin tests alone (`ofc loop` and the margins' gain stress), for iterating on them
  # without the whole suite.
  set(OFC_LOOP_TEST_SOURCES tests/stability/loop_margins_test.cpp tests/stability/loop_analysis_test.cpp
      tests/cli/loop_cli_test.cpp tests/campaign/gain_stress_test.cpp
      # their neighbours: the margins' stresses, the linearisation with a delay
      tests/campaign/margins_test.cpp tests/cli/margins_limits_cli_test.cpp tests/stability/delay_linearisation_test.cpp
      tests/stability/linearisation_test.cpp)
  add_executable(ofc_loop_tests EXCLUDE_FROM_ALL ${OFC_LOOP_TEST_SOURCES})
  target_include_directories(ofc_loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  ofc_test_warnings(ofc_loop_tests -Wno-missing-field-initializers)
  target_link_libraries(ofc_loop_tests PRIVATE ofc_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofc_loop_tests PRIVATE
    OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    OFC_BINARY="$<TARGET_FILE:ofc>")
  add_dependencies(ofc_loop_tests ofc)
  # The loader tests alone (tests/io: bad-input corpus, scenario and robot readers), for the CI's
  # ASan + UBSan pass (scripts/test.sh) that cannot afford to compile the whole suite twice.
  file(GLOB OFC_IO_TEST_SOURCES CONFIGURE_DEPENDS tests/io/*_test.cpp)
  add_executable(ofc_io_tests EXCLUDE_FROM_ALL ${OFC_IO_TEST_SOURCES})
  target_include_directories(ofc_io_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  ofc_test_warnings(ofc_io_tests)
  target_link_libraries(ofc_io_tests PRIVATE ofc_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofc_io_tests PRIVATE
    OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    OFC_BINARY="$<TARGET_FILE:ofc>")
  add_dependencies(ofc_io_tests ofc)
  # The JSON layer alone under ASan + UBSan (two translation units), for every CI run
  # (scripts/test.sh); the whole suite under the sanitizers is scripts/sanitize.sh.
  add_executable(ofc_json_sanitized_tests EXCLUDE_FROM_ALL tests/io/json_layer_test.cpp src/io/json_reader.cpp
                 src/io/text_bytes.cpp)
  target_include_directories(ofc_json_sanitized_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  ofc_test_warnings(ofc_json_sanitized_tests)
  target_compile_options(ofc_json_sanitized_tests PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(ofc_json_sanitized_tests PRIVATE -fsanitize=address,undefined)
  target_link_libraries(ofc_json_sanitized_tests PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofc_json_sanitized_tests PRIVATE OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(ofc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # Every C++ file formatted as .clang-format says (scripts/check_format.sh, clang-format-14).
  add_test(NAME Format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_format.sh)
  # SIGKILL at random moments (scripts/kill_stress.py; the README's figures use --kills 150).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME KillStress COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/kill_stress.py
           --ofc $<TARGET_FILE:ofc> --kills 15 --seed 1)
  set_tests_properties(KillStress PROPERTIES TIMEOUT 300)
  # The Python module's pytest files (tests/python/), one ctest each so that they run in parallel,
  # with Debian's interpreter (python3-numpy, python3-pytest) and the module from the build tree.
  # pytest's exit status 5 (no test collected) fails the ctest like any other non-zero status.
  if(OFC_PYTHON)
    file(GLOB OFC_PYTEST_FILES CONFIGURE_DEPENDS tests/python/test_*.py)
    foreach(f ${OFC_PYTEST_FILES})
      get_filename_component(name ${f} NAME_WE)
      add_test(NAME Python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f})
      set_tests_properties(Python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=$<TARGET_FILE_DIR:ofc_python>;PYTHONDONTWRITEBYTECODE=1;OFC_BINARY=$<TARGET_FILE:ofc>;OFC_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}")
    endforeach()
  endif()
  # The exported controller on an emulated 32-bit ARM (scripts/export_pil.sh); 77: no toolchain.
  add_test(NAME ExportPil COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/export_pil.sh $<TARGET_FILE:ofc>
           ${CMAKE_CURRENT_BINARY_DIR}/export_pil)
  set_tests_properties(ExportPil PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  # scripts/report.py opened in headless Chromium (tests/report/report_browser_test.py); Debian's
  # python3 with matplotlib, jinja2 and selenium. Skipped (77) only when no browser can start.
  find_program(OFC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(OFC_SYSTEM_PYTHON)
    add_test(NAME ReportBrowser COMMAND ${OFC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/report_browser_test.py
             --ofc $<TARGET_FILE:ofc> --source ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(ReportBrowser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  endif()
endif()

if(OFC_SLURM_TEST)
  enable_testing()
  add_test(NAME SlurmSweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_slurm.sh $<TARGET_FILE:ofc>)
  set_tests_properties(SlurmSweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

if(OFC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB OFC_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(OFC_BENCH_SOURCES)
    add_executable(ofc_bench ${OFC_BENCH_SOURCES})
    target_compile_definitions(ofc_bench PRIVATE OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(ofc_bench PRIVATE ofc_core benchmark::benchmark benchmark::benchmark_main)
    ofc_test_warnings(ofc_bench)
    ofc_pch(ofc_bench <benchmark/benchmark.h> <Eigen/Dense> <nlohmann/json.hpp>)
  endif()
endif()

# The libFuzzer harnesses replayed on their seeds in every test run (fuzz/replay_main.cpp): each
# harness built with the project's compiler and a plain main, one ctest per harness over the seed
# files scripts/fuzz.sh starts from, so that a harness cannot silently stop compiling.
if(OFC_BUILD_TESTS AND NOT OFC_FUZZ)
  file(GLOB OFC_FUZZ_REPLAY_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  file(GLOB OFC_SEEDS_SCENARIO CONFIGURE_DEPENDS configs/*.json tests/io/bad_inputs/scenario/*)
  list(FILTER OFC_SEEDS_SCENARIO EXCLUDE REGEX "/(sweep|tune|design)_[^/]*$")
  file(GLOB OFC_SEEDS_ROBOT CONFIGURE_DEPENDS configs/robots/*.json tests/io/bad_inputs/robot/*)
  file(GLOB OFC_SEEDS_SWEEP CONFIGURE_DEPENDS configs/sweep_*.json tests/io/bad_inputs/sweep/*)
  file(GLOB OFC_SEEDS_TUNE CONFIGURE_DEPENDS configs/tune_*.json tests/io/bad_inputs/tune/*)
  file(GLOB OFC_SEEDS_URDF CONFIGURE_DEPENDS configs/robots/*.urdf tests/data/urdf/*.urdf fuzz/seeds/urdf_fuzz/*)
  file(GLOB OFC_SEEDS_DESIGN CONFIGURE_DEPENDS configs/design_*.json)
  file(GLOB OFC_SEEDS_TRACE CONFIGURE_DEPENDS fuzz/seeds/trace_fuzz/*)
  foreach(src ${OFC_FUZZ_REPLAY_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "_fuzz" "" kind ${name})
    string(TOUPPER ${kind} kind)
    add_executable(${name}_replay ${src} fuzz/replay_main.cpp)
    set_target_properties(${name}_replay PROPERTIES UNITY_BUILD OFF)
    target_include_directories(${name}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name}_replay PRIVATE OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(${name}_replay PRIVATE ofc_core)
    if(NOT OFC_SEEDS_${kind})
      message(FATAL_ERROR "fuzz/${name}.cpp: no seed list OFC_SEEDS_${kind} in CMakeLists.txt")
    endif()
    add_test(NAME FuzzReplay.${name} COMMAND ${name}_replay ${OFC_SEEDS_${kind}})
    set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 120)
  endforeach()
endif()

# libFuzzer harnesses (fuzz/*_fuzz.cpp, one per loader; scripts/fuzz.sh): clang only. The library
# gets coverage and sanitizer instrumentation, each harness links libFuzzer's main.
if(OFC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OFC_FUZZ=ON needs clang (scripts/fuzz.sh uses clang++-14)")
  endif()
  target_compile_options(ofc_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  file(GLOB OFC_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  foreach(src ${OFC_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE OFC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ofc_core)
  endforeach()
endif()
