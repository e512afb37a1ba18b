// Bases and no-fly zones of a forest: thin handlers, api parse -> db -> render. Every
// change is judged on the whole forest as it would be afterwards, with the checks and
// messages of a forest document (a base or point inside a zone, a point no base can
// reach, uavs < 1, a duplicate name, no base left): a refusal is a 422 and stores nothing.

#include <functional>

#include "api/forest_json.h"
#include "db/forest_store.h"
#include "server/config.h"
#include "server/documents.h"
#include "server/route_handlers.h"

namespace lookout::server {
namespace {


db::BaseId base_id(const Request& request) { return db::BaseId{path_id(request, 2, "base")}; }
db::ZoneId zone_id(const Request& request) { return db::ZoneId{path_id(request, 2, "no-fly zone")}; }

// The forest after a change, and where the changed base or zone sits in its document
// ("/bases/2", "/no_fly/0"; also "/base" for a single base named "base"). An error
// pointing into it is rewritten to point into the request body ("/bases/2/uavs" -> "/uavs").
struct Changed {
    solver::Forest forest;
    std::vector<std::string> own_prefixes;
};

void check_changed(const Changed& changed, const api::InputLimits& limits) {
    try {
        api::check_plannable(changed.forest, limits);
    } catch (const api::ValidationError& error) {
        std::vector<api::FieldError> errors;
        for (auto field : error.errors()) {
            for (const auto& prefix : changed.own_prefixes)
                if (field.pointer == prefix || field.pointer.rfind(prefix + "/", 0) == 0) {
                    field.pointer = field.pointer.substr(prefix.size());
                    break;
                }
            errors.push_back(std::move(field));
        }
        throw api::ValidationError(error.status(), error.title(), std::move(errors));
    }
}

std::vector<std::string> base_prefixes(const solver::Forest& forest, std::size_t index) {
    std::vector<std::string> prefixes{"/bases/" + std::to_string(index)};
    if (forest.bases.size() == 1 && forest.bases.front().name == solver::kSingleBaseName) prefixes.push_back("/base");
    return prefixes;
}

// Where the base or zone sits in the forest as read; NotFound when another request
// deleted it meanwhile.
template <class Id>
std::size_t index_of(const db::StoredForest& stored, const std::vector<Id>& ids, Id id, const char* what) {
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids[i] == id) return i;
    throw db::NotFound(std::string(what) + " " + std::to_string(db::raw(id)) + " of forest " +
                       std::to_string(db::raw(stored.id)));
}

// Checks the change on the forest as stored before taking the write lock (a refusal
// never waits for it), then again inside the transaction when another write changed the
// forest meanwhile, and runs `write` there.
using Change = std::function<Changed(const db::StoredForest&)>;
void change_forest(RequestContext& context, db::ForestId id, const Change& change,
                   const std::function<void(db::ForestStore&)>& write) {
    auto& connection = context.connection();
    db::ForestStore store(connection);
    const db::StoredForest before = store.get(id);
    check_changed(change(before), context.config.input);
    db::Transaction transaction(connection);
    store.lock(id);  // no other replica writes the forest until this commits
    const db::StoredForest now = store.get(id);
    if (!(now.forest == before.forest && now.base_ids == before.base_ids && now.zone_ids == before.zone_ids))
        check_changed(change(now), context.config.input);
    write(store);
    transaction.commit();
}

void apply(solver::Base& base, const api::BasePatch& patch) {
    if (patch.name) base.name = *patch.name;
    if (patch.uavs) base.uavs = *patch.uavs;
    if (patch.x) base.at.x = *patch.x;
    if (patch.y) base.at.y = *patch.y;
}

void apply(solver::Zone& zone, const api::ZonePatch& patch) {
    if (patch.name) zone.name = *patch.name;
    if (patch.ring) zone.ring = *patch.ring;
}

}  // namespace

void list_bases(RequestContext& context, const Request& request, Response& response) {
    db::ForestStore store(context.connection());
    const auto settings = store.get_settings(forest_id(request));
    nlohmann::json items = nlohmann::json::array();
    for (const auto& base : store.list_bases(settings.id)) items.push_back(base_document(base, api::frame_of(settings.forest)));
    send_json(response, 200, {{"items", std::move(items)}});
}

void create_base(RequestContext& context, const Request& request, Response& response) {
    require_media_type(request, {"application/json"});
    const auto id = forest_id(request);
    db::ForestStore store(context.connection());
    const auto frame = api::frame_of(store.get_settings(id).forest);
    const solver::Base base = api::parse_base(request.body, frame, context.config.input);
    db::BaseId created{};
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            Changed changed{stored.forest, {}};
            changed.forest.bases.push_back(base);
            changed.own_prefixes = base_prefixes(changed.forest, changed.forest.bases.size() - 1);
            return changed;
        },
        [&](db::ForestStore& writer) { created = writer.add_base(id, base); });
    response.set_header("Location", forest_path(id) + "/bases/" + std::to_string(db::raw(created)));
    send_json(response, 201, base_document(store.get_base(id, created), frame));
}

void get_base(RequestContext& context, const Request& request, Response& response) {
    db::ForestStore store(context.connection());
    const auto id = forest_id(request);
    const auto frame = api::frame_of(store.get_settings(id).forest);
    send_json(response, 200, base_document(store.get_base(id, base_id(request)), frame));
}

void patch_base(RequestContext& context, const Request& request, Response& response) {
    require_media_type(request, {"application/json", "application/merge-patch+json"});
    const auto id = forest_id(request);
    const auto bid = base_id(request);
    db::ForestStore store(context.connection());
    store.get_base(id, bid);  // 404 before judging the body
    const auto frame = api::frame_of(store.get_settings(id).forest);
    const auto patch = api::parse_base_patch(request.body, frame, context.config.input);
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            const std::size_t index = index_of(stored, stored.base_ids, bid, "base");
            Changed changed{stored.forest, {}};
            apply(changed.forest.bases[index], patch);
            changed.own_prefixes = base_prefixes(changed.forest, index);
            return changed;
        },
        [&](db::ForestStore& writer) {
            solver::Base base = writer.get_base(id, bid).base;
            apply(base, patch);
            writer.update_base(id, bid, base);
        });
    send_json(response, 200, base_document(store.get_base(id, bid), frame));
}

void delete_base(RequestContext& context, const Request& request, Response& response) {
    const auto id = forest_id(request);
    const auto bid = base_id(request);
    db::ForestStore store(context.connection());
    store.get_base(id, bid);
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            const std::size_t index = index_of(stored, stored.base_ids, bid, "base");
            Changed changed{stored.forest, {}};
            changed.forest.bases.erase(changed.forest.bases.begin() + static_cast<std::ptrdiff_t>(index));
            return changed;
        },
        [&](db::ForestStore& writer) { writer.remove_base(id, bid); });
    response.status = 204;
}

void list_zones(RequestContext& context, const Request& request, Response& response) {
    db::ForestStore store(context.connection());
    const auto settings = store.get_settings(forest_id(request));
    nlohmann::json items = nlohmann::json::array();
    for (std::size_t i = 0; i < settings.forest.no_fly.size(); ++i)
        items.push_back(zone_document({settings.zone_ids[i], settings.id, settings.forest.no_fly[i]},
                                      api::frame_of(settings.forest)));
    send_json(response, 200, {{"items", std::move(items)}});
}

void create_zone(RequestContext& context, const Request& request, Response& response) {
    require_media_type(request, {"application/json"});
    const auto id = forest_id(request);
    db::ForestStore store(context.connection());
    const auto settings = store.get_settings(id);
    const auto frame = api::frame_of(settings.forest);
    const solver::Zone zone = api::parse_zone(request.body, frame, settings.forest.no_fly.size(), context.config.input);
    db::ZoneId created{};
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            Changed changed{stored.forest, {}};
            changed.forest.no_fly.push_back(zone);
            changed.own_prefixes = {"/no_fly/" + std::to_string(changed.forest.no_fly.size() - 1)};
            return changed;
        },
        [&](db::ForestStore& writer) { created = writer.add_zone(id, zone); });
    response.set_header("Location", forest_path(id) + "/zones/" + std::to_string(db::raw(created)));
    send_json(response, 201, zone_document(store.get_zone(id, created), frame));
}

void get_zone(RequestContext& context, const Request& request, Response& response) {
    db::ForestStore store(context.connection());
    const auto id = forest_id(request);
    const auto frame = api::frame_of(store.get_settings(id).forest);
    send_json(response, 200, zone_document(store.get_zone(id, zone_id(request)), frame));
}

void patch_zone(RequestContext& context, const Request& request, Response& response) {
    require_media_type(request, {"application/json", "application/merge-patch+json"});
    const auto id = forest_id(request);
    const auto zid = zone_id(request);
    db::ForestStore store(context.connection());
    store.get_zone(id, zid);
    const auto frame = api::frame_of(store.get_settings(id).forest);
    const auto patch = api::parse_zone_patch(request.body, frame, context.config.input);
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            const std::size_t index = index_of(stored, stored.zone_ids, zid, "no-fly zone");
            Changed changed{stored.forest, {"/no_fly/" + std::to_string(index)}};
            apply(changed.forest.no_fly[index], patch);
            return changed;
        },
        [&](db::ForestStore& writer) {
            solver::Zone zone = writer.get_zone(id, zid).zone;
            apply(zone, patch);
            writer.update_zone(id, zid, zone);
        });
    send_json(response, 200, zone_document(store.get_zone(id, zid), frame));
}

void delete_zone(RequestContext& context, const Request& request, Response& response) {
    const auto id = forest_id(request);
    const auto zid = zone_id(request);
    db::ForestStore store(context.connection());
    store.get_zone(id, zid);
    change_forest(
        context, id,
        [&](const db::StoredForest& stored) {
            const std::size_t index = index_of(stored, stored.zone_ids, zid, "no-fly zone");
            Changed changed{stored.forest, {}};
            changed.forest.no_fly.erase(changed.forest.no_fly.begin() + static_cast<std::ptrdiff_t>(index));
            return changed;
        },
        [&](db::ForestStore& writer) { writer.remove_zone(id, zid); });
    response.status = 204;
}

}  // namespace lookout::server
