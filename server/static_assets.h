#pragma once
// The dashboard's files (server/static/), compiled into the binary by the generated
// server/static_assets.cpp (cmake -P server/static/embed_static.cmake).

#include <span>
#include <string_view>

namespace lookout::server {

struct StaticAsset {
    std::string_view name;  // file name in server/static/, e.g. "app.js"
    std::string_view body;
};

// Every file, sorted by name.
std::span<const StaticAsset> static_assets();

}  // namespace lookout::server
