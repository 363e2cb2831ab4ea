# svr-bench (SPEC §9): speed against accuracy for the three methods, the working set, charts'
# CSV. The metric library lives in tests/bench/eval (also used by tests/unit/eval).
if(NOT TARGET svr_eval)
    add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/eval ${CMAKE_BINARY_DIR}/tests/bench/eval)
endif()
add_executable(svr-bench ${CMAKE_CURRENT_LIST_DIR}/svr_bench.cpp)
target_include_directories(svr-bench PRIVATE ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr-bench PRIVATE svr::eval svr::render svr::store svr::builder
                                        svr::phantoms svr::readers svr::image svr::warnings)
if(TARGET svr_cuda_render)
    target_link_libraries(svr-bench PRIVATE svr_cuda_render)
endif()
svr_executable(svr-bench)
target_compile_definitions(svr-bench PRIVATE SVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The metric and stability tests, until tests/unit/CMakeLists.txt lists eval and stability
# itself (it adds them first then, and these guards step aside).
foreach(module eval stability)
    if(NOT TARGET ${module}_test AND EXISTS ${PROJECT_SOURCE_DIR}/tests/unit/${module}/CMakeLists.txt)
        add_subdirectory(${PROJECT_SOURCE_DIR}/tests/unit/${module}
                         ${CMAKE_BINARY_DIR}/tests/unit/${module})
    endif()
endforeach()
