# The split-voxel octree database: Berkeley DB 5.3 environment per dataset, LZO1X brick payloads.
add_library(svr_store STATIC
    bdb_database.cpp
    brick_cache.cpp
    brick_codec.cpp
    brick_store.cpp
    dataset_dir.cpp
    dataset_registry.cpp
    dataset_verify.cpp
    dataset_metadata.cpp
    dataset_writer.cpp
    linear_apron.cpp
    uniform_normals.cpp
    page_guard.cpp
    db_reader.cpp
    store_format.cpp)
add_library(svr::store ALIAS svr_store)
target_link_libraries(svr_store
    PUBLIC svr::octree svr::volume nlohmann_json::nlohmann_json
    PRIVATE svr::dep_bdb svr::dep_lzo svr::dep_zlib svr::warnings)
