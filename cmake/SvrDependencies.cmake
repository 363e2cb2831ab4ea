# Finds the Debian-packaged dependencies and wraps each in an imported target svr::dep_<name>.
# With SVR_STATIC_DEPS the static archives from the -dev packages are used, so a binary built
# here runs on the GPU machine with only glibc (see shared/GPU.md).

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)                 # Beast and Asio are header-only
find_package(nlohmann_json 3.10 REQUIRED)

function(svr_find_dep target header)
    cmake_parse_arguments(ARG "" "" "NAMES;STATIC_NAMES" ${ARGN})
    find_path(${target}_INCLUDE_DIR ${header} REQUIRED)
    if(SVR_STATIC_DEPS)
        find_library(${target}_LIBRARY NAMES ${ARG_STATIC_NAMES} REQUIRED)
    else()
        find_library(${target}_LIBRARY NAMES ${ARG_NAMES} REQUIRED)
    endif()
    add_library(svr_dep_${target} INTERFACE)
    target_include_directories(svr_dep_${target} SYSTEM INTERFACE ${${target}_INCLUDE_DIR})
    target_link_libraries(svr_dep_${target} INTERFACE ${${target}_LIBRARY})
    add_library(svr::dep_${target} ALIAS svr_dep_${target})
endfunction()

svr_find_dep(lzo lzo/lzo1x.h NAMES lzo2 STATIC_NAMES liblzo2.a)
svr_find_dep(bdb db_cxx.h NAMES db_cxx-5.3 db_cxx STATIC_NAMES libdb_cxx-5.3.a libdb_cxx.a)
svr_find_dep(turbojpeg turbojpeg.h NAMES turbojpeg STATIC_NAMES libturbojpeg.a)
svr_find_dep(zlib zlib.h NAMES z STATIC_NAMES libz.a)
svr_find_dep(png png.h NAMES png16 png STATIC_NAMES libpng16.a libpng.a)
target_link_libraries(svr_dep_png INTERFACE svr_dep_zlib)
if(SVR_STATIC_DEPS)
    # Static archives resolve left to right and CMake lists libz.a once, where the store (which
    # also uses it) puts it: before libpng. libpng's inflate calls need it after libpng too.
    target_link_libraries(svr_dep_png INTERFACE -Wl,--push-state,-Bstatic,-lz,--pop-state)
endif()
target_link_libraries(svr_dep_bdb INTERFACE Threads::Threads)

add_library(svr_dep_boost INTERFACE)
target_link_libraries(svr_dep_boost INTERFACE Boost::headers Threads::Threads)
target_compile_definitions(svr_dep_boost INTERFACE BOOST_BEAST_USE_STD_STRING_VIEW BOOST_ASIO_NO_DEPRECATED)
add_library(svr::dep_boost ALIAS svr_dep_boost)

# Executables built for the GPU machine carry their own C++ runtime.
function(svr_executable target)
    target_link_libraries(${target} PRIVATE svr::warnings)
    if(SVR_STATIC_DEPS)
        target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
    endif()
endfunction()
