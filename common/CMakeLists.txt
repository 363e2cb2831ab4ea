# Everything svr-preprocess, svr-render, svr-server, svr-bench and the clients share.
# One library per folder; include paths are relative to common/ ("volume/volume_info.h").
add_subdirectory(core)
add_subdirectory(volume)
add_subdirectory(octree)
foreach(module store render image)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
        add_subdirectory(${module})
    endif()
endforeach()
if(SVR_ENABLE_CUDA)
    add_subdirectory(cuda)
endif()
