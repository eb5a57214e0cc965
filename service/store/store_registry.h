// Job stores by URL: one row per backend (store_registry.cpp), so that a new backend is
// its primitives, one row here and its place in the conformance suite.
#pragma once

#include <memory>
#include <string>

#include "service/store/job_store.h"
#include "service/store/store_policy.h"

namespace buoyplan::service {

// The store the URL names: "memory", redis://HOST:PORT[/DB] or unix:///PATH[?db=DB].
// Throws std::invalid_argument for a URL no backend takes, or one its backend refuses.
std::unique_ptr<JobStore> make_store(const std::string& url, const StoreOptions& options);

}  // namespace buoyplan::service
