#pragma once
// The plots' aggregates (docs/api.md, "Plots"): distributions per pair, success against each ECS
// component, and two pairs compared on their common problems. Registered in routes.cpp.
#include "app.hpp"

namespace mpb::server {

void get_distributions(App&, const httplib::Request&, httplib::Response&);
void get_success_by_ecs(App&, const httplib::Request&, httplib::Response&);
void get_paired_comparison(App&, const httplib::Request&, httplib::Response&);

}  // namespace mpb::server
