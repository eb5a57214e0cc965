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

// Whether a backend takes the URL (the configuration checks --store with it), and the URL forms
// of every backend ("memory, redis://HOST:PORT[/DB] or unix:///PATH[?db=DB]"), for messages.
bool takes_store_url(const std::string& url);
const std::string& store_url_forms();

}  // namespace buoyplan::service
