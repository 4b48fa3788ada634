// Tuning studies: submit (queued), list, get with history, best, importances and the held-out
// comparison, cancel, delete (docs/api.md, "Studies"; the runner is studies_runner.cpp).
#include "app.hpp"
#include "mpbench/db/studies.hpp"
#include "studies_runner.hpp"

namespace mpb::server {

void post_study(App& app, const httplib::Request& req, httplib::Response& res) {
  const auto body = parse_body(req);
  std::string owner = req.get_header_value("X-Mpbench-Owner");
  if (owner.size() > 200) owner.resize(200);
  const int64_t id = app.studies.submit(body, owner);
  res.set_header("Location", "/api/studies/" + std::to_string(id));
  send_json(res, {{"id", id}}, 202);
}

void list_studies(App& app, const httplib::Request&, httplib::Response& res) {
  nlohmann::json list = nlohmann::json::array();
  app.db.read([&](db::Connection& c) {
    for (const auto& s : db::list_studies(c)) {
      auto detail = study_detail(s, db::list_study_trials(c, s.id));
      detail.erase("history");  // the list stays small; GET /api/studies/{id} has it
      list.push_back(std::move(detail));
    }
  });
  send_json(res, {{"studies", std::move(list)}});
}

void get_study(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  auto body = app.db.read([&](db::Connection& c) -> nlohmann::json {
    auto s = db::get_study(c, id);
    if (!s) throw ApiError(ErrorCode::not_found, "no study " + std::to_string(id));
    return study_detail(*s, db::list_study_trials(c, id));
  });
  send_json(res, body);
}

void cancel_study(App& app, const httplib::Request& req, httplib::Response& res) {
  const int64_t id = path_id(req);
  app.studies.cancel(id);
  get_study(app, req, res);
}

void delete_study(App& app, const httplib::Request& req, httplib::Response& res) {
  app.studies.remove(path_id(req));
  res.status = 204;
}

}  // namespace mpb::server
