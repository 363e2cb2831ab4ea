# svr-preprocess: volume readers, the phantom generator, the octree builder, and the tool.
add_subdirectory(readers)
add_subdirectory(phantoms)
add_subdirectory(builder)

add_executable(svr-preprocess
    main.cpp
    commands/info_command.cpp
    commands/phantom_command.cpp
    commands/build_command.cpp
    commands/dataset_info.cpp
    commands/input.cpp)
target_include_directories(svr-preprocess PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(svr-preprocess PRIVATE svr::readers svr::phantoms svr::builder nlohmann_json::nlohmann_json)
svr_executable(svr-preprocess)
