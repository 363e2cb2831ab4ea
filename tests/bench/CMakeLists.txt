# Benchmarks: programs that print a table. Each has a fragment <name>.cmake beside it.
foreach(bench reader_bench split_fit_bench store_bench open_bench build_bench render_bench session_bench jpeg_bench stream_bench gpu_render_bench phantom_bench svr_bench)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${bench}.cmake)
        include(${CMAKE_CURRENT_SOURCE_DIR}/${bench}.cmake)
    endif()
endforeach()
