#include "native/fill_cache.hpp"

#include <nlohmann/json.hpp>

#include "core/hash.hpp"
#include "core/scenario_json.hpp"

namespace graincal::native {

std::string fill_key(const Scenario& s) {
  nlohmann::json j = to_json(s);
  for (const char* compression_only : {"material", "protocol", "compliance_m_per_n", "contact_plasticity_ratio",
                                       "cohesion_energy_density_j_m3"})
    j.erase(compression_only);
  for (const char* compression_only : {"piston_speedup", "preload_speedup", "approach_speedup", "vtk_output", "vtk_interval_s"})
    j["numerics"].erase(compression_only);
  return hash_hex("native-fill-1\n" + j.dump());
}

std::shared_ptr<const FillState> FillCache::get(const std::string& key, const std::function<FillState()>& make) {
  std::unique_lock lock(mutex_);
  made_.wait(lock, [&] { return !in_progress_.count(key); });
  if (auto it = held_.find(key); it != held_.end()) {
    ++reuses_;
    return it->second;
  }
  in_progress_.insert(key);
  lock.unlock();
  std::shared_ptr<const FillState> state;
  try {
    state = std::make_shared<const FillState>(make());
  } catch (...) {
    lock.lock();
    in_progress_.erase(key);
    made_.notify_all();
    throw;
  }
  lock.lock();
  in_progress_.erase(key);
  ++fills_made_;
  held_[key] = state;
  order_.push_back(key);
  while (held_.size() > capacity_) {
    held_.erase(order_.front());
    order_.pop_front();
  }
  made_.notify_all();
  return state;
}

int FillCache::fills_made() const {
  std::lock_guard guard(mutex_);
  return fills_made_;
}

int FillCache::reuses() const {
  std::lock_guard guard(mutex_);
  return reuses_;
}

}  // namespace graincal::native
