# Generated volumes (SPEC §3): ct, labels ("statues"), sheets, shells, as streaming VolumeSources.
add_library(svr_phantoms STATIC
    phantom.cpp
    solids.cpp
    ct_phantom.cpp
    label_phantom.cpp
    sheet_phantom.cpp
    shell_phantom.cpp)
add_library(svr::phantoms ALIAS svr_phantoms)
target_include_directories(svr_phantoms PUBLIC ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr_phantoms PUBLIC svr::volume PRIVATE svr::warnings)
