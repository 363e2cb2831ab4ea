# svr-preprocess: volume readers, the phantom generator, the octree builder, and the tool.
add_subdirectory(readers)
add_subdirectory(phantoms)
add_subdirectory(builder)

# The subcommands, as a library so tests can call them without the process around them.
add_library(svr_commands STATIC
    commands/build_command.cpp
    commands/dataset_info.cpp
    commands/info_command.cpp
    commands/input.cpp
    commands/phantom_command.cpp
    commands/verify_command.cpp)
add_library(svr::commands ALIAS svr_commands)
target_include_directories(svr_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(svr_commands PUBLIC svr::readers svr::phantoms svr::builder
                                          nlohmann_json::nlohmann_json PRIVATE svr::warnings)

add_executable(svr-preprocess main.cpp)
target_link_libraries(svr-preprocess PRIVATE svr::commands)
svr_executable(svr-preprocess)
