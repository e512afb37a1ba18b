# db library: the SQLite store (schema, migrations, every SQL statement).
add_library(lookout_db STATIC
    sqlite.cpp
    migrations.cpp
    snapshots.cpp
    forest_store.cpp
    fleet_store.cpp
    job_store.cpp
    job_queue_store.cpp
    store_sql.cpp
)
add_library(lookout::db ALIAS lookout_db)
target_link_libraries(lookout_db PUBLIC lookout_solver PRIVATE SQLite::SQLite3 lookout_options)
target_include_directories(lookout_db PUBLIC ${PROJECT_SOURCE_DIR})
