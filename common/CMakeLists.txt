# Everything svr-preprocess, svr-render, svr-server, svr-bench and the clients share.
# One library per folder; include paths are relative to common/ ("volume/volume_info.h").
add_subdirectory(core)
add_subdirectory(volume)
add_subdirectory(octree)
add_subdirectory(store)
add_subdirectory(render)
add_subdirectory(image)
if(SVR_ENABLE_CUDA)
    add_subdirectory(cuda)
endif()
