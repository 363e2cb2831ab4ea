# svr — split-voxel remote volume rendering. One build for every part; CUDA is optional.
cmake_minimum_required(VERSION 3.24)
project(svr VERSION 0.1.0 DESCRIPTION "Split-voxel remote volume rendering" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every binary lands in <build>/bin, libraries in <build>/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# CUDA: on by default when a CUDA compiler is found, Hopper (sm_90) unless told otherwise.
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
    set(svr_cuda_default ON)
else()
    set(svr_cuda_default OFF)
endif()
option(SVR_ENABLE_CUDA "Build the CUDA backend" ${svr_cuda_default})
option(SVR_STATIC_DEPS "Link LZO, Berkeley DB, libjpeg-turbo, zlib, libpng and the C++ runtime statically (for the GPU machine)" OFF)
option(SVR_BUILD_TESTS "Build the unit tests" ON)
option(SVR_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
# The libFuzzer targets of tests/fuzz (tests/fuzz/run.sh configures build-fuzz with it): clang,
# every object under ASan and UBSan (float-cast-overflow included). Only the fuzz targets and
# what they link are meant to be built there: the builder's split fit uses GCC vector
# extensions and is not part of any target.
option(SVR_FUZZ "Build the libFuzzer targets (clang-14, ASan + UBSan)" OFF)
if(SVR_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "SVR_FUZZ needs clang (libFuzzer): configure with "
                            "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14, as tests/fuzz/run.sh does")
    endif()
    set(svr_fuzz_sanitizers "-fsanitize=address,undefined,float-cast-overflow")
    add_compile_options(${svr_fuzz_sanitizers} -fno-sanitize-recover=undefined,float-cast-overflow
                        -fsanitize=fuzzer-no-link -fno-omit-frame-pointer -g)
    add_link_options(${svr_fuzz_sanitizers})
    set(SVR_ENABLE_CUDA OFF CACHE BOOL "" FORCE)
    set(SVR_BUILD_TESTS OFF CACHE BOOL "" FORCE)
endif()

if(SVR_ENABLE_CUDA)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
        set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SvrDependencies)
include(SvrWarnings)

add_subdirectory(common)
add_subdirectory(preprocess)
add_subdirectory(server)
add_subdirectory(client)

if(SVR_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SVR_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
