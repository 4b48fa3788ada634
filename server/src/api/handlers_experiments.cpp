// Experiments: submit (queued), list, get with progress, cancel, delete.
#include "app.hpp"
#include "mpbench/db/experiments.hpp"

namespace mpb::server {

namespace {

nlohmann::json load(App& app, int64_t id) {
  auto e = app.db.read([&](db::Connection& c) { return db::get_experiment(c, id); });
  if (!e) throw ApiError(ErrorCode::not_found, "no experiment " + std::to_string(id));
  return db::experiment_to_json(*e);
}

}  // namespace

void post_experiment(App& app, const httplib::Request& req, httplib::Response& res) {
  const auto spec = parse_body(req);
  if (!spec.is_object())
    throw ApiError(ErrorCode::bad_request, "the body must be an experiment spec (a JSON object)");
  // The owner is who submitted it, as far as the server can tell without accounts.
  std::string owner = req.get_header_value("X-Mpbench-Owner");
  if (owner.size() > 200) owner.resize(200);
  const int64_t id = app.queue.submit(spec, owner);
  res.set_header("Location", "/api/experiments/" + std::to_string(id));
  send_json(res, {{"id", id}}, 202);
}

void list_experiments(App& app, const httplib::Request&, httplib::Response& res) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : app.db.read([](db::Connection& c) { return db::list_experiments(c); }))
    list.push_back(db::experiment_to_json(e));
  send_json(res, {{"experiments", std::move(list)}});
}

void get_experiment(App& app, const httplib::Request& req, httplib::Response& res) {
  send_json(res, load(app, path_id(req)));
}

void cancel_experiment(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  app.queue.cancel(id);
  send_json(res, load(app, id));
}

void delete_experiment(App& app, const httplib::Request& req, httplib::Response& res) {
  app.queue.remove(path_id(req));
  res.status = 204;
}

}  // namespace mpb::server
