# The service layer and the `lookout` executable (subcommands serve | solve | bench).
file(GLOB LOOKOUT_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM LOOKOUT_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(lookout_server STATIC ${LOOKOUT_SERVER_SOURCES})
add_library(lookout::server ALIAS lookout_server)
target_link_libraries(lookout_server
    PUBLIC lookout_api PkgConfig::HTTPLIB
    PRIVATE spdlog::spdlog Threads::Threads lookout_options)
if(TARGET lookout_db)
    target_link_libraries(lookout_server PUBLIC lookout_db)
endif()

add_executable(lookout main.cpp)
target_link_libraries(lookout PRIVATE lookout_server lookout_options)
set_target_properties(lookout PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
