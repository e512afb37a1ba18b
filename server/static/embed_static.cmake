# Regenerates server/static_assets.cpp from the dashboard files in server/static/:
#   cmake -P server/static/embed_static.cmake
# The generated file is committed, so `lookout serve` serves the dashboard without files
# beside the binary and without a build step of its own; tests/server/view_static_test
# fails when it is older than the files here.
get_filename_component(static_dir "${CMAKE_CURRENT_LIST_DIR}" ABSOLUTE)
get_filename_component(server_dir "${static_dir}" DIRECTORY)
set(output "${server_dir}/static_assets.cpp")
file(GLOB files RELATIVE "${static_dir}" "${static_dir}/*.html" "${static_dir}/*.js" "${static_dir}/*.css"
     "${static_dir}/*.svg")
list(SORT files)
set(delimiter "lookout_static")
set(body "")
foreach(name IN LISTS files)
    file(READ "${static_dir}/${name}" text)
    string(FIND "${text}" ")${delimiter}\"" clash)
    if(NOT clash EQUAL -1)
        message(FATAL_ERROR "${name} contains the raw-string delimiter )${delimiter}\"")
    endif()
    string(APPEND body "    {\"${name}\", R\"${delimiter}(${text})${delimiter}\"},\n")
endforeach()
file(WRITE "${output}.tmp"
    "// Generated from server/static/ by server/static/embed_static.cmake; do not edit.\n"
    "// Regenerate with: cmake -P server/static/embed_static.cmake\n"
    "#include \"server/static_assets.h\"\n\n"
    "namespace lookout::server {\n\n"
    "std::span<const StaticAsset> static_assets() {\n"
    "    static const StaticAsset kAssets[] = {\n"
    "${body}"
    "    };\n"
    "    return kAssets;\n"
    "}\n\n"
    "}  // namespace lookout::server\n")
file(COPY_FILE "${output}.tmp" "${output}" ONLY_IF_DIFFERENT)
file(REMOVE "${output}.tmp")
