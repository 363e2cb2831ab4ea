# The clients (SPEC §8): svr_client_core (camera paths, the stream's frame format, sample
# summaries) shared by svr-client (viewer/) and svr-loadtest (loadtest/).
add_subdirectory(core)
add_subdirectory(loadtest)

# svr-client needs SDL2 (libsdl2-dev, scripts/install-deps.sh); without it, and in the static
# build for the GPU machine, it is left out.
if(NOT SVR_STATIC_DEPS)
    find_package(SDL2 CONFIG QUIET)
endif()
if(TARGET SDL2::SDL2)
    message(STATUS "svr-client: building it (SDL2 ${SDL2_VERSION})")
    add_subdirectory(viewer)
elseif(SVR_STATIC_DEPS)
    message(STATUS "svr-client: not built (SVR_STATIC_DEPS: the GPU machine's build has no window)")
else()
    message(STATUS "svr-client: not built (SDL2 not found: apt-get install libsdl2-dev)")
endif()
